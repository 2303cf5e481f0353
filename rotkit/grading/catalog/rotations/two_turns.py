"""Exercice 3.2: successive rotations about fixed axes, R = R_n ⋯ R_1 (02-successive-rotations),
and (11) applied to the same two rotations (03-axis-angle): one draw for the four exercises.

a) α about the first axis, then β about the second; b) the same turns in the other order.
"""

from __future__ import annotations

from math import pi

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import (
    GRADING_INSIDES,
    OTHER_LIBRARIES,
    PRODUCT_BY_HAND,
)
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

#: The lecture's numbers; the axes (``first``, ``second``, drawn per student) default to the
#: slide's z and y.
TWO_TURNS = {"alpha": pi / 2, "beta": pi / 2}


def turns_a(alpha, beta, first="z", second="y", **_):
    """The turns of 3.2 a) in the order performed: α about the first axis, then β."""
    return [(first, alpha), (second, beta)]


def turns_b(alpha, beta, first="z", second="y", **_):
    """The turns of 3.2 b): the same, in the other order."""
    return [(second, beta), (first, alpha)]


def draw_two_turns(rng):
    """Two different axes and two angles (also the draw of 3.3's body-axes pair)."""
    first, second = variants.two_axes(rng)
    return {
        "first": first,
        "alpha": variants.angle(rng),
        "second": second,
        "beta": variants.angle(rng),
    }


def two_turns_text(turns, frame="fixed"):
    """Two turns in words: "a rotation by 35° about $z$, then by −70° about the fixed $y$"."""
    (a1, t1), (a2, t2) = turns
    if frame == "fixed":
        text = _(
            "a rotation by {angle1} about ${axis1}$, then by {angle2} about the fixed "
            "${axis2}$ axis"
        )
    else:
        text = _(
            "a rotation by {angle1} about ${axis1}$, then by {angle2} about the body's new "
            "${axis2}'$ axis (*axes liés au corps*)"
        )
    return text.format(angle1=deg(t1), axis1=a1, angle2=deg(t2), axis2=a2)


def two_turns_families(p) -> dict:
    """The variant families of two turns (3.2 and 3.3 a): the axes, each angle's band."""
    return {
        "axes": p["first"] + p["second"],
        "alpha": sc.angle_band(p["alpha"]),
        "beta": sc.angle_band(p["beta"]),
    }


SCENARIO = Scenario(
    "ex3_2a",
    TWO_TURNS,
    draw_two_turns,
    families=two_turns_families,
)

ex3_2a = register(
    Exercise(
        id="ex3_2a",
        kind="matrix",
        title=N_("Exercice 3.2 a): two turns about fixed axes"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        statement=lambda **p: _("a) {turns}. Give `R_a`.").format(
            turns=two_turns_text(turns_a(**p))
        ),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)
ex3_2b = register(
    Exercise(
        id="ex3_2b",
        kind="matrix",
        title=N_("Exercice 3.2 b): the same turns in the other order"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        statement=lambda **p: _(
            "b) the same two turns in the other order: {turns}. Give `R_b`."
        ).format(turns=two_turns_text(turns_b(**p))),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)

# --- Application de (11) à l'ex. 3.2: axis and angle of the student's rotations of 3.2 a), b) ---
EQ11_TOOLS = Tools(
    (
        "rotkit.axis_angle",
        "rotkit.textbook",
        "rotkit.so3_log",
        "rotkit.quat_from_matrix",
        "rotkit.quat_to_axis_angle",
        "rotkit.screw_from_transform",
        "rotkit.sym.axis_angle",
        "rotkit.sym.axis_angle_eq11",
        "rotkit.sym.so3_log",
    )
    + OTHER_LIBRARIES
    + GRADING_INSIDES,
    N_(
        "This exercise asks you to apply (11) yourself (trace and differences f − h, g − c, "
        "b − d, with NumPy): not rk.axis_angle, axis_angle_eq11 or another converter."
    ),
)


def _eq11_statement(case):
    turns = turns_a if case == "a" else turns_b

    def statement(**p):
        return _(
            "the rotation of your Exercise 3.2 {case}): {turns}. Give its unit axis and its "
            "angle in radians, $0 \\le \\theta \\le \\pi$."
        ).format(case=case, turns=two_turns_text(turns(**p)))

    return statement


ex3_2a_axis_angle = register(
    Exercise(
        id="ex3_2a_axis_angle",
        kind="axis_angle",
        title=N_("Application de (11) à l'ex. 3.2 a): axis and angle"),
        notebook="03-axis-angle",
        scenario=SCENARIO,
        statement=_eq11_statement("a"),
        tools=EQ11_TOOLS,
        points=1,
    )
)
ex3_2b_axis_angle = register(
    Exercise(
        id="ex3_2b_axis_angle",
        kind="axis_angle",
        title=N_("Application de (11) à l'ex. 3.2 b): axis and angle"),
        notebook="03-axis-angle",
        scenario=SCENARIO,
        statement=_eq11_statement("b"),
        tools=EQ11_TOOLS,
        points=1,
    )
)
