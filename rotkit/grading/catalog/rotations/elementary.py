"""Exercice 3.1: the elementary rotation from the direction cosines, symbolic in φ
(01-direction-cosines).

The slide gives R_x and R_z and asks for R_y. Each student gets one axis and one multiple of
φ (the turn k φ about it; not the R_x(φ), R_z(φ) the slide and the notebook derive). First
the table of the angles between the axes (valid for 0 ≤ φ ≤ π/4, where they are the
geometric angles, in [0, π]), then the matrix, the cosines of that table.
"""

from __future__ import annotations

from math import pi

from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import GRADING_INSIDES, OTHER_LIBRARIES
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

#: The variants (axis, k) of 3.1: the lecture's (y, 1) and the derived (x, 1), (z, 1) apart.
VARIANTS_31 = [(a, k) for a in "xyz" for k in (-1, 2, -2)] + [("y", 1)]
_TURNS = {1: r"\varphi", -1: r"-\varphi", 2: r"2\varphi", -2: r"-2\varphi"}


def _draw(rng):
    axis, k = rng.choice(VARIANTS_31[:-1])
    return {"axis": axis, "k": k}


def _statement_angles(axis="y", k=1):
    return _(
        "frame (*repère*) {{2}} is frame {{1}} turned by ${turn}$ about ${axis}$; the angles "
        "of the table of $R_{axis}({turn})$, in the symbol `phi` (φ). Entry $(i, j)$: the "
        "angle between basis vector j of {{2}} and basis vector i of {{1}}, for "
        "$0 \\le \\varphi \\le \\pi/4$."
    ).format(turn=_TURNS[k], axis=axis)


def _statement_matrix(axis="y", k=1):
    return _(
        "frame (*repère*) {{2}} is frame {{1}} turned by ${turn}$ about ${axis}$; the rotation "
        "matrix $R_{axis}({turn})$, in the symbol `phi` (φ)."
    ).format(turn=_TURNS[k], axis=axis)


SYMBOLIC_BY_HAND = Tools(
    (
        "rotkit.sym.angle_table",
        "rotkit.sym.rot",
        "rotkit.sym.rot_x",
        "rotkit.sym.rot_y",
        "rotkit.sym.rot_z",
        "rotkit.sym.rotation_from_angles",
        "rotkit.sym.rodrigues",
        "rotkit.sym.rodrigues_slide",
        "rotkit.sym.compose",
        "rotkit.sym.elementary",
        "rotkit.rot_x",
        "rotkit.rot_y",
        "rotkit.rot_z",
        "sympy.rot_axis1",
        "sympy.rot_axis2",
        "sympy.rot_axis3",
        "sympy.rot_ccw_axis1",
        "sympy.rot_ccw_axis2",
        "sympy.rot_ccw_axis3",
        "sympy.algebras",
        "sympy.physics",
    )
    + OTHER_LIBRARIES
    + GRADING_INSIDES,
    N_(
        "Exercise 3.1 asks you to build the matrix yourself from the angles between the axes "
        "(sp.Matrix, sp.cos, sp.sin, sp.pi): not rs.angle_table, rs.rot_x/y/z or SymPy's "
        "rot_axis."
    ),
)

# the slide's R_y(φ): axis "y", k = 1 by default
SCENARIO = Scenario(
    "ex3_1_angles", {}, _draw, families=lambda p: {"axis": p["axis"], "turn": f"{p['k']:+d}φ"}
)

ex3_1_angles = register(
    Exercise(
        id="ex3_1_angles",
        kind="symbolic",
        title=N_("Exercice 3.1 a): the angles between the axes of {2} and {1}"),
        notebook="01-direction-cosines",
        scenario=SCENARIO,
        options={"symbols": {"phi": (0.05, pi / 4 - 0.05)}},
        statement=_statement_angles,
        tools=SYMBOLIC_BY_HAND,
        points=1,
    )
)
ex3_1 = register(
    Exercise(
        id="ex3_1",
        kind="symbolic",
        title=N_("Exercice 3.1 b): the elementary rotation matrix"),
        notebook="01-direction-cosines",
        scenario=SCENARIO,
        options={"symbols": {"phi": (-1.5, 1.5)}},
        statement=_statement_matrix,
        tools=SYMBOLIC_BY_HAND,
        points=1,
    )
)
