"""Exercises of part 1, the rotation-matrix assignment ``rotations`` (solutions/rotations/):
direction cosines, passive transform, elementary rotations (Exercice 3.1), successive
rotations about fixed and body axes (Exercices 3.2, 3.3, with "predict the frame", the order
that makes a given matrix and three turns about body axes), rotation about an axis
(Exercice 3.4, in the plane and tilted), Rodrigues (10) and matrix → axis/angle (11).

Every exercise is defined by its parameters; the expected answer is computed from them
(``expected`` or the composition of ``factors``), so the notebooks never spell it out.
``params`` are the lecture's numbers (the worked example of the text); ``draw`` gives each
student their own (whole degrees, not multiples of 45°, axes and order drawn), redrawn until
the diagnosable mistakes stay distinct; ``statement`` is what the student reads; ``tools`` what
the answer may not use. Exercises are registered in the order of the notebooks
(01-direction-cosines, 02-successive-rotations, 03-axis-angle); the ids and the total are
computed from them (:data:`IDS`, :data:`TOTAL_POINTS`). The inputs of the
write-your-own-function exercises stand beside those exercises.

Some exercises share one student's numbers (``same_numbers_as``: 3.2 b) is 3.2 a)'s turns in
the other order; 3.1 a) and b) are one turn; (11) applied to 3.2 works on the student's 3.2
rotations): their draws check every exercise they serve (``_well_posed``), so that the
shared numbers are well posed for each. A choice answer's ``mistakes`` name which wrong
frame or which wrong order was picked.
"""

from __future__ import annotations

import functools
import math
import random
from math import pi, sqrt

import numpy as np
import sympy

import rotkit as rk
from rotkit._validate import TOL
from rotkit.grading import registry, variants
from rotkit.grading.checks import check_axis_angle_data, check_matrix_data
from rotkit.grading.diagnose import ambiguous_mistakes, compose_factors, normalize_factors
from rotkit.grading.exercises import Exercise
from rotkit.grading.feedback import Feedback
from rotkit.grading.functions import (
    EDGE_ANGLES,
    FunctionSpec,
    edge_axes,
    random_axis,
    shown_part,
)
from rotkit.grading.i18n import N_, _
from rotkit.grading.tools import NOTEBOOK_API, ROTATION_LIBRARIES, Tools, numpy_only

register = registry.registrar("rotations")

phi = sympy.Symbol("phi")


def _sym():
    # rotkit.sym is imported on first use, so that a self-check stays fast to import
    from rotkit import sym

    return sym


# --- what the statements and the draws share ------------------------------------------------


def deg(angle: float) -> str:
    """An angle in radians as whole degrees for a statement: "35°", "−70°"."""
    d = round(math.degrees(angle))
    return f"−{-d}°" if d < 0 else f"{d}°"


def _drawn_angle(rng: random.Random, low: int = 20, high: int = 160) -> float:
    return variants.radians(variants.angle_deg(rng, low, high))


def _num(x: float, digits: int = 3) -> str:
    text = f"{x:.{digits}f}".rstrip("0").rstrip(".")
    text = "0" if text in ("-0", "") else text
    return text.replace("-", "−")


def _vec(v, digits: int = 3) -> str:
    return "(" + ",\\ ".join(_num(float(c), digits) for c in v) + ")"


def _bmatrix(M, digits: int = 4) -> str:
    rows = [" & ".join(_num(float(c), digits) for c in row) for row in np.asarray(M)]
    return r"\begin{bmatrix}" + r"\\ ".join(rows) + r"\end{bmatrix}"


def _well_posed(factor_lists, separation: float = 1e-3) -> bool:
    """No diagnosable mistake of any of these (factors, frame) gives the right answer or
    looks like another (the shared check of draws whose numbers serve several exercises)."""
    return all(not ambiguous_mistakes(f, frame, "matrix", separation) for f, frame in factor_lists)


def _angle_of(R) -> float:
    return float(rk.axis_angle(np.asarray(R, dtype=float))[1])


def _retry(make, ok):
    """Draw with ``make()`` until ``ok(drawn)`` (at most :data:`variants.MAX_REDRAWS` times)."""
    for _attempt in range(variants.MAX_REDRAWS):
        drawn = make()
        if ok(drawn):
            return drawn
    raise RuntimeError("no well-posed variant")


_R = {"x": rk.rot_x, "y": rk.rot_y, "z": rk.rot_z}

#: What an answer reached through the catalog would be (every exercise refuses it).
GRADING_INSIDES = (
    "rotkit.grading.exercise",
    "rotkit.grading.notebook.exercise",
    "rotkit.grading.catalog",
    "rotkit.grading.registry",
    "rotkit.grading.exercises",
)
#: Libraries that turn and compose rotations for you.
OTHER_LIBRARIES = tuple(lib for lib in ROTATION_LIBRARIES if lib not in ("rotkit", "sympy"))
#: What does the ordering of successive rotations for you.
COMPOSERS = (
    "rotkit.compose",
    "rotkit.rotation_from_factors",
    "rotkit.successive_frames",
    "rotkit.euler_to_matrix",
    "rotkit.euler",
    "rotkit.rodrigues",
    "rotkit.so3_exp",
    "rotkit.quat_to_matrix",
    "rotkit.quat_multiply",
    "rotkit.quat_from_axis_angle",
    "rotkit.rotation_about_point",
    "rotkit.sym",
)

PRODUCT_BY_HAND = Tools(
    COMPOSERS + OTHER_LIBRARIES + GRADING_INSIDES,
    N_(
        "This exercise asks for the product of elementary rotations written by you, with "
        "rk.rot_x / rk.rot_y / rk.rot_z and @ (or NumPy): not compose, rotation_from_factors, "
        "successive_frames or Euler angles, which do the ordering for you, nor SciPy's Rotation."
    ),
)
CONJUGATION_BY_HAND = Tools(
    COMPOSERS + ("rotkit.axis_angle", "rotkit.skew") + OTHER_LIBRARIES + GRADING_INSIDES,
    N_(
        "Exercise 3.4 asks for a product of elementary rotations (bring w onto x, turn, bring "
        "it back), written by you with rk.rot_x / rk.rot_y / rk.rot_z and @: not rodrigues, nor "
        "compose, quaternions or SciPy's Rotation."
    ),
)
BY_REASONING = Tools(
    tuple(g for g in GRADING_INSIDES if g != "rotkit.grading.catalog")
    + ("rotkit.grading.catalog.get", "rotkit.grading.catalog.rotations.registry"),
    N_(
        "Answer from the drawing and your own products of rk.rot_x / rk.rot_y / rk.rot_z, not "
        "from the grader's catalog."
    ),
    # the question's own data (the candidate frames, the four options), not its answer
    allow=NOTEBOOK_API
    + (
        "rotkit.grading.catalog.rotations.predict_candidates",
        "rotkit.grading.catalog.rotations.order_options",
    ),
)


# --- Matrice des Cosinus directeurs: R from two frames ---------------------------------------
# Both frames are given by their basis vectors (the columns) in one common reference frame {0}.
_H = 1 / sqrt(2)
FRAMES = {
    # {1}: {0} turned by 90° about z0
    "frame1": ((0.0, 1.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    # {2}: x2 = z0, y2 = (x0 + y0)/√2, z2 = x2 × y2 = (−x0 + y0)/√2
    "frame2": ((0.0, 0.0, 1.0), (_H, _H, 0.0), (-_H, _H, 0.0)),
}


def _columns(basis) -> np.ndarray:
    """The 3×3 matrix whose columns are the given basis vectors."""
    return np.array(basis, dtype=np.float64).T


def _basis(R) -> tuple:
    """The columns of R as a tuple of basis vectors (plain floats)."""
    return tuple(tuple(float(c) for c in col) for col in np.asarray(R, dtype=float).T)


def _dcm_mistakes(frame1, frame2):
    F1, F2 = _columns(frame1), _columns(frame2)
    return [
        (
            F2 @ F1.T,
            "wrong_order",
            N_(
                "This is the turn from {1} to {2} written in the reference {0} (F2 F1ᵀ), not in "
                "{1}: entry (i, j) of R is (basis vector j of {2})·(basis vector i of {1}), "
                "R = F1ᵀ F2."
            ),
        ),
    ]


def _draw_frames(rng):
    def make():
        F1 = rk.rodrigues(np.array(variants.unit_axis(rng)), _drawn_angle(rng))
        F2 = rk.rodrigues(np.array(variants.unit_axis(rng)), _drawn_angle(rng))
        return {"frame1": _basis(F1), "frame2": _basis(F2)}

    def ok(p):
        F1, F2 = _columns(p["frame1"]), _columns(p["frame2"])
        E = F1.T @ F2
        others = [E.T, F2 @ F1.T, F1 @ F2.T, np.eye(3)]
        return all(np.abs(E - M).max() > 0.05 for M in others) and (
            np.abs(E.T - F2 @ F1.T).max() > 0.05
        )

    return _retry(make, ok)


def _dcm_statement(frame1, frame2):
    x1, y1, z1 = (_vec(v) for v in frame1)
    x2, y2, z2 = (_vec(v) for v in frame2)
    return _(
        "both frames (*repères*) are given by their basis vectors in a common reference {{0}} "
        '(rounded here; `params("ex_dcm_frames")` has all the digits): '
        "{{1}}: $\\underline x_1 = {x1}$, $\\underline y_1 = {y1}$, $\\underline z_1 = {z1}$; "
        "{{2}}: $\\underline x_2 = {x2}$, $\\underline y_2 = {y2}$, $\\underline z_2 = {z2}$. "
        "Give the direction cosine matrix $R$ of {{2}} relative to {{1}}, $V_1 = R\\,V_2$."
    ).format(x1=x1, y1=y1, z1=z1, x2=x2, y2=y2, z2=z2)


register(
    Exercise(
        id="ex_dcm_frames",
        kind="matrix",
        title=N_("Matrice des Cosinus directeurs: R with V1 = R V2 from two given frames"),
        params=FRAMES,
        expected=lambda frame1, frame2: rk.dcm_from_frames(_columns(frame1), _columns(frame2)),
        mistakes=_dcm_mistakes,
        draw=_draw_frames,
        statement=_dcm_statement,
        tools=Tools(
            ("rotkit.dcm_from_frames", "rotkit.sym.dcm", "rotkit.sym.dcm_passive")
            + OTHER_LIBRARIES
            + GRADING_INSIDES,
            N_(
                "This exercise asks for the dot products written by you (NumPy's @ or np.dot): "
                "not dcm_from_frames, the converter being practised."
            ),
        ),
        points=2,
    )
)

# --- Transformation passive: R_p = Rᵀ for frame {2} = frame {1} turned about one of its axes ----


def _draw_passive(rng):
    return _retry(
        lambda: {"axis": rng.choice("xyz"), "angle": _drawn_angle(rng, 20, 70)},
        lambda p: _well_posed([([(p["axis"], -p["angle"])], "fixed")]),
    )


register(
    Exercise(
        id="ex_passive",
        kind="matrix",
        title=N_("Transformation passive: R_p (V2 = R_p V1) for {2} = {1} turned about one axis"),
        params={"angle": pi / 6},  # about z, the default axis
        # R_p = R_axis(angle)ᵀ = R_axis(−angle): as a rotation, −angle about the axis
        factors=lambda angle, axis="z": [(axis, -angle)],
        draw=_draw_passive,
        statement=lambda angle, axis="z": _(
            "frame (*repère*) {{2}} is frame {{1}} turned by **{angle} about ${axis}_1$**. "
            "Give $R_p$, the matrix with $V_2 = R_p\\,V_1$."
        ).format(angle=deg(angle), axis=axis),
        tools=Tools(
            ("rotkit.dcm_from_frames", "rotkit.sym.dcm", "rotkit.sym.dcm_passive")
            + OTHER_LIBRARIES
            + GRADING_INSIDES,
            N_(
                "This exercise asks for R_p from an elementary rotation (rk.rot_x / rk.rot_y / "
                "rk.rot_z, transposed or not): not dcm_from_frames or dcm_passive."
            ),
        ),
        points=1,
    )
)

# --- Exercice 3.1: the elementary rotation from the direction cosines, symbolic in φ ----------
# The slide gives R_x and R_z and asks for R_y. Each student gets one axis and one multiple of
# φ (the turn k φ about it; not the R_x(φ), R_z(φ) the slide and the notebook derive). First
# the table of the angles between the axes (valid for 0 ≤ φ ≤ π/4, where they are the
# geometric angles, in [0, π]), then the matrix, the cosines of that table.
#: The variants (axis, k) of 3.1: the lecture's (y, 1) and the derived (x, 1), (z, 1) apart.
VARIANTS_31 = [(a, k) for a in "xyz" for k in (-1, 2, -2)] + [("y", 1)]


def _draw_31(rng):
    axis, k = rng.choice(VARIANTS_31[:-1])
    return {"axis": axis, "k": k}


def _turn_31(k):
    return sympy.Integer(k) * phi


def _angles_31(axis="y", k=1):
    table = _sym().angle_table(axis, _turn_31(k))
    # the geometric angle between two axes is in [0, π]: |k| φ on the diagonal of the plane
    return table.applyfunc(lambda e: sympy.Abs(k) * phi if e == _turn_31(k) else e)


_TURNS_31 = {1: r"\varphi", -1: r"-\varphi", 2: r"2\varphi", -2: r"-2\varphi"}


def _statement_31_angles(axis="y", k=1):
    return _(
        "frame (*repère*) {{2}} is frame {{1}} turned by ${turn}$ about ${axis}$; the angles "
        "of the table of $R_{axis}({turn})$, in the symbol `phi` (φ). Entry $(i, j)$: the "
        "angle between basis vector j of {{2}} and basis vector i of {{1}}, for "
        "$0 \\le \\varphi \\le \\pi/4$."
    ).format(turn=_TURNS_31[k], axis=axis)


def _statement_31_matrix(axis="y", k=1):
    return _(
        "frame (*repère*) {{2}} is frame {{1}} turned by ${turn}$ about ${axis}$; the rotation "
        "matrix $R_{axis}({turn})$, in the symbol `phi` (φ)."
    ).format(turn=_TURNS_31[k], axis=axis)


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

register(
    Exercise(
        id="ex3_1_angles",
        kind="symbolic",
        title=N_("Exercice 3.1 a): the angles between the axes of {2} and {1}"),
        params={},  # the slide's R_y(φ): axis "y", k = 1 by default
        expected=_angles_31,
        options={"symbols": {"phi": (0.05, pi / 4 - 0.05)}},
        draw=_draw_31,
        statement=_statement_31_angles,
        tools=SYMBOLIC_BY_HAND,
        points=1,
    )
)
register(
    Exercise(
        id="ex3_1",
        kind="symbolic",
        title=N_("Exercice 3.1 b): the elementary rotation matrix"),
        params={},  # the slide's R_y(φ): axis "y", k = 1 by default
        expected=lambda axis="y", k=1: _sym().rot(axis, _turn_31(k)),
        factors=lambda axis="y", k=1: [(axis, _turn_31(k))],
        options={"symbols": {"phi": (-1.5, 1.5)}},
        draw=_draw_31,
        same_numbers_as="ex3_1_angles",
        statement=_statement_31_matrix,
        tools=SYMBOLIC_BY_HAND,
        points=1,
    )
)

# --- Exercice 3.2: successive rotations about fixed axes, R = R_n ⋯ R_1 ------------------------
# a) α about the first axis, then β about the second; b) the same turns in the other order.
# (11) is applied to the same two rotations in 03-axis-angle: one draw for the four exercises.
#: The lecture's numbers; the axes (``first``, ``second``, drawn per student) default to the
#: slide's z and y.
TWO_TURNS = {"alpha": pi / 2, "beta": pi / 2}


def _turns_a(alpha, beta, first="z", second="y", **_):
    return [(first, alpha), (second, beta)]


def _turns_b(alpha, beta, first="z", second="y", **_):
    return [(second, beta), (first, alpha)]


def _draw_two_turns(rng, frame: str = "fixed"):
    def make():
        first, second = variants.two_axes(rng)
        return {
            "first": first,
            "alpha": _drawn_angle(rng),
            "second": second,
            "beta": _drawn_angle(rng),
        }

    def ok(p):
        a, b = _turns_a(**p), _turns_b(**p)
        if not _well_posed([(a, frame), (b, frame)]):
            return False
        angles = [_angle_of(compose_factors(normalize_factors(f), frame)) for f in (a, b)]
        return all(0.3 < t < pi - 0.3 for t in angles)

    return _retry(make, ok)


def _two_turns_text(turns, frame="fixed"):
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


register(
    Exercise(
        id="ex3_2a",
        kind="matrix",
        title=N_("Exercice 3.2 a): two turns about fixed axes"),
        params=TWO_TURNS,
        factors=_turns_a,
        draw=_draw_two_turns,
        statement=lambda **p: _("a) {turns}. Give `R_a`.").format(
            turns=_two_turns_text(_turns_a(**p))
        ),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)
register(
    Exercise(
        id="ex3_2b",
        kind="matrix",
        title=N_("Exercice 3.2 b): the same turns in the other order"),
        params=TWO_TURNS,
        factors=_turns_b,
        draw=_draw_two_turns,
        same_numbers_as="ex3_2a",
        statement=lambda **p: _(
            "b) the same two turns in the other order: {turns}. Give `R_b`."
        ).format(turns=_two_turns_text(_turns_b(**p))),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)

# --- Exercice 3.3, predict the frame: which of four drawn end frames is right? ----------------
# Three turns about fixed axes; the candidates: the right end frame, the turns about body axes
# instead (R1 R2 R3), the first two turns swapped (R3 R1 R2), one turn with its sign wrong.
#: The candidates of "predict the frame", and what picking a wrong one means.
PREDICT_KINDS = ("right", "body", "order", "sign")
LETTERS = ("A", "B", "C", "D")
THREE_TURNS = {
    "first": "z",
    "alpha": pi / 2,
    "second": "y",
    "beta": pi / 2,
    "third": "x",
    "gamma": pi / 2,
    "labels": "0123",
    "sign_turn": 2,
}


def _turns_3(first, alpha, second, beta, third, gamma, **_):
    return [(first, alpha), (second, beta), (third, gamma)]


def predict_candidates(**p) -> dict:
    """Letter → the 3×3 end frame of each candidate of "predict the frame" (composed by
    :func:`rotkit.rotation_from_factors`), in the student's order of letters."""
    turns = _turns_3(**p)
    wrong_sign = list(turns)
    k = p["sign_turn"]
    wrong_sign[k] = (turns[k][0], -turns[k][1])
    frames = {
        "right": rk.rotation_from_factors(turns, "fixed"),
        "body": rk.rotation_from_factors(turns, "body"),
        "order": rk.rotation_from_factors([turns[1], turns[0], turns[2]], "fixed"),
        "sign": rk.rotation_from_factors(wrong_sign, "fixed"),
    }
    kinds = _decode(p["labels"], PREDICT_KINDS)
    return {letter: frames[kind] for letter, kind in zip(LETTERS, kinds, strict=True)}


def _decode(labels: str, kinds: tuple) -> tuple:
    """The kinds shown as A, B, C, D: ``labels`` is a string of four digits, digit i the
    index in ``kinds`` of the option lettered LETTERS[i] (a shuffle per student)."""
    return tuple(kinds[int(c)] for c in labels)


def _shuffled(rng) -> str:
    order = list("0123")
    rng.shuffle(order)
    return "".join(order)


def _letter(labels, kind):
    return LETTERS[_decode(labels, PREDICT_KINDS).index(kind)]


def _draw_predict(rng):
    def make():
        axes = [rng.choice("xyz")]
        for _turn in range(2):
            axes.append(rng.choice([a for a in "xyz" if a != axes[-1]]))
        return {
            "first": axes[0],
            "alpha": _drawn_angle(rng, 30, 120),
            "second": axes[1],
            "beta": _drawn_angle(rng, 30, 120),
            "third": axes[2],
            "gamma": _drawn_angle(rng, 30, 120),
            "labels": _shuffled(rng),
            "sign_turn": rng.randrange(3),
        }

    def ok(p):
        frames = list(predict_candidates(**p).values()) + [np.eye(3)]
        return all(
            np.abs(frames[i] - frames[j]).max() > 0.5 for i in range(len(frames)) for j in range(i)
        )

    return _retry(make, ok)


def _three_turns_text(turns, frame="fixed"):
    (a1, t1), (a2, t2), (a3, t3) = turns
    if frame == "fixed":
        text = _(
            "{angle1} about ${axis1}$, then {angle2} about the fixed ${axis2}$, "
            "then {angle3} about the fixed ${axis3}$"
        )
    else:
        text = _(
            "{angle1} about ${axis1}$, then {angle2} about the body's new ${axis2}'$, "
            "then {angle3} about the body's ${axis3}''$ (*axes liés au corps*)"
        )
    return text.format(angle1=deg(t1), axis1=a1, angle2=deg(t2), axis2=a2, angle3=deg(t3), axis3=a3)


#: The wrong-sign candidate of "predict the frame", by the turn whose sign is wrong.
_WRONG_SIGN = (
    N_(
        "That frame has the first turn the wrong way round: counter-clockwise seen from the "
        "tip of the axis is positive (right-hand rule)."
    ),
    N_(
        "That frame has the second turn the wrong way round: counter-clockwise seen from the "
        "tip of the axis is positive (right-hand rule)."
    ),
    N_(
        "That frame has the third turn the wrong way round: counter-clockwise seen from the "
        "tip of the axis is positive (right-hand rule)."
    ),
)


def _predict_mistakes(**p):
    labels = p["labels"]
    return [
        (
            {_letter(labels, "body")},
            "wrong_order",
            N_(
                "That frame is where the turns lead about the body's own axes (R = R₁R₂R₃); "
                "about fixed axes the last turn stands on the left, R = R₃R₂R₁."
            ),
        ),
        (
            {_letter(labels, "order")},
            "wrong_order",
            N_(
                "That frame has the first two turns swapped: about fixed axes every turn acts "
                "on the frame the earlier ones left, in the order performed."
            ),
        ),
        (
            {_letter(labels, "sign")},
            "inverse",
            _WRONG_SIGN[p["sign_turn"]],
        ),
    ]


register(
    Exercise(
        id="ex3_3_predict",
        kind="choice",
        title=N_("Exercice 3.3: predict the end frame of three turns about fixed axes"),
        params=THREE_TURNS,
        expected=lambda **p: {_letter(p["labels"], "right")},
        options={"choices": LETTERS, "shuffled": True},
        draw=_draw_predict,
        mistakes=_predict_mistakes,
        statement=lambda **p: _(
            "the turns {turns} (fixed axes of the *repère*). Which of the frames A, B, C, D "
            'drawn below is the end frame? Answer one letter, e.g. `{{"A"}}`.'
        ).format(turns=_three_turns_text(_turns_3(**p))),
        tools=BY_REASONING,
        points=1,
    )
)

# --- Exercice 3.3: the same turns about the body's own axes, R = R_1 R_2 ⋯ R_n -----------------
# cas a: α about the first axis, then β about the body's new second axis; cas b: the turns in
# the other order.
register(
    Exercise(
        id="ex3_3a",
        kind="matrix",
        title=N_("Exercice 3.3 cas a: two turns about body axes"),
        params=TWO_TURNS,
        factors=_turns_a,
        options={"frame": "body"},
        draw=functools.partial(_draw_two_turns, frame="body"),
        statement=lambda **p: _("cas a: {turns}. Give `R_body_a`.").format(
            turns=_two_turns_text(_turns_a(**p), "body")
        ),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)
register(
    Exercise(
        id="ex3_3b",
        kind="matrix",
        title=N_("Exercice 3.3 cas b: the same turns about body axes, in the other order"),
        params=TWO_TURNS,
        factors=_turns_b,
        options={"frame": "body"},
        draw=functools.partial(_draw_two_turns, frame="body"),
        same_numbers_as="ex3_3a",
        statement=lambda **p: _(
            "cas b: the same two turns in the other order, {turns}. Give `R_body_b`."
        ).format(turns=_two_turns_text(_turns_b(**p), "body")),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)

# --- The inverse problem: which sequences (fixed or body axes, which first) give a matrix M? ---
# Four descriptions of the same two turns; M is the product of one of them. The right set is
# always one fixed and one body description (body axes = fixed axes in the reverse order).
ORDER_KINDS = ("fixed_ab", "fixed_ba", "body_ab", "body_ba")
ORDER_PARAMS = {**TWO_TURNS, "truth": 0, "labels": "0123"}
#: the description → the (order of the turns, frame) it composes
_ORDER_OF = {
    "fixed_ab": ("ab", "fixed"),
    "fixed_ba": ("ba", "fixed"),
    "body_ab": ("ab", "body"),
    "body_ba": ("ba", "body"),
}


def _order_factors(kind, p):
    order, frame = _ORDER_OF[kind]
    return (_turns_a(**p) if order == "ab" else _turns_b(**p)), frame


def order_matrix(**p) -> np.ndarray:
    """M of the inverse problem: the rotation made by the description ``truth``."""
    factors, frame = _order_factors(ORDER_KINDS[p["truth"]], p)
    return rk.rotation_from_factors(factors, frame)


def _plain_matrix(M) -> tuple:
    return tuple(tuple(float(c) for c in row) for row in np.asarray(M))


def order_options(**p) -> dict:
    """Letter → (turns in the order performed, "fixed" or "body"): the options of the
    inverse problem as data (what the statement lists)."""
    kinds = _decode(p["labels"], ORDER_KINDS)
    return {LETTERS[i]: _order_factors(kind, p) for i, kind in enumerate(kinds)}


def _order_right(p) -> set:
    M = order_matrix(**p)
    return {
        LETTERS[i]
        for i, kind in enumerate(_decode(p["labels"], ORDER_KINDS))
        if np.allclose(rk.rotation_from_factors(*_order_factors(kind, p)), M, atol=1e-9)
    }


def _draw_order(rng):
    def make():
        p = _draw_two_turns(rng)
        return {**p, "truth": rng.randrange(4), "labels": _shuffled(rng)}

    return _retry(make, lambda p: len(_order_right(p)) == 2)


def _order_text(kind, p):
    factors, frame = _order_factors(kind, p)
    return _two_turns_text(factors, frame)


def _order_statement(**p):
    lines = "; ".join(
        _("**{letter}**: {sequence}").format(letter=LETTERS[i], sequence=_order_text(kind, p))
        for i, kind in enumerate(_decode(p["labels"], ORDER_KINDS))
    )
    return _(
        'the matrix $M = {matrix}$ (`params("ex3_3_order")["M"]`). Which of these sequences '
        "turn the frame by $M$? {options}. Answer the set of all the right letters, e.g. "
        '`{{"A", "C"}}`.'
    ).format(matrix=_bmatrix(order_matrix(**p)), options=lines)


def _order_mistakes(**p):
    right = sorted(_order_right(p))
    wrong = sorted(set(LETTERS) - set(right))
    kinds = dict(zip(LETTERS, _decode(p["labels"], ORDER_KINDS), strict=True))
    fixed_right = [x for x in right if kinds[x].startswith("fixed")]
    body_right = [x for x in right if kinds[x].startswith("body")]
    same_order = {x for x in LETTERS if kinds[x].endswith(kinds[fixed_right[0]][-2:])}
    return [
        (
            set(fixed_right),
            "wrong",
            N_(
                "One is missing: a sequence about the body's own axes (*axes liés au corps*) "
                "gives M too, with the turns in the reverse order (R = R₁R₂ about body axes)."
            ),
        ),
        (
            set(body_right),
            "wrong",
            N_(
                "One is missing: a sequence about fixed axes gives M too, with the turns in the "
                "reverse order (R = R₂R₁ about fixed axes)."
            ),
        ),
        (
            same_order,
            "wrong_order",
            N_(
                "The same turns in the same order do not give the same matrix about fixed and "
                "about body axes: about body axes the product reverses (R = R₁R₂ instead of "
                "R₂R₁)."
            ),
        ),
        (
            set(wrong),
            "inverse",
            N_(
                "These give M's turns in the other order: about fixed axes the last turn stands "
                "on the left, R = R₂R₁; about body axes the first, R = R₁R₂."
            ),
        ),
    ]


register(
    Exercise(
        id="ex3_3_order",
        kind="choice",
        title=N_("Rotation autour d'axes liés au corps: which orders give this matrix?"),
        params={**ORDER_PARAMS, "M": _plain_matrix(order_matrix(**ORDER_PARAMS))},
        expected=lambda **p: _order_right(p),
        options={"choices": LETTERS, "shuffled": True},
        draw=lambda rng: (lambda d: {**d, "M": _plain_matrix(order_matrix(**d))})(_draw_order(rng)),
        mistakes=_order_mistakes,
        statement=_order_statement,
        tools=BY_REASONING,
        points=1,
    )
)

# --- Three turns about body axes (and the equivalence: reversed fixed) ------------------------


def _draw_three_body(rng):
    def make():
        axes = [rng.choice("xyz")]
        for _turn in range(2):
            axes.append(rng.choice([a for a in "xyz" if a != axes[-1]]))
        return {
            "first": axes[0],
            "alpha": _drawn_angle(rng),
            "second": axes[1],
            "beta": _drawn_angle(rng),
            "third": axes[2],
            "gamma": _drawn_angle(rng),
        }

    return _retry(make, lambda p: _well_posed([(_turns_3(**p), "body")]))


THREE_BODY = {k: THREE_TURNS[k] for k in ("first", "alpha", "second", "beta", "third", "gamma")}
register(
    Exercise(
        id="ex3_3_three",
        kind="matrix",
        title=N_("Rotation autour d'axes liés au corps: three turns about body axes"),
        params=THREE_BODY,
        factors=_turns_3,
        options={"frame": "body"},
        draw=_draw_three_body,
        statement=lambda **p: _(
            "the turns {turns}. Give `R_three`, the matrix of the whole motion."
        ).format(turns=_three_turns_text(_turns_3(**p), "body")),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)

# --- Exercice 3.4: rotation by θ about w = R_z(φ) x̂ = (cos φ, sin φ, 0) ---------------------------
# Erratum 3: bring w onto x (R_z(−φ)), turn by θ about x, bring it back (R_z(φ)):
# R = R_z(φ) R_x(θ) R_z(−φ). The slide prints R(−φ) R(θ) R(φ), the same product for the
# mirrored axis (cos φ, −sin φ, 0); the statement says so and the diagnosis recognises it.
# W_PARAMS and _w are also used by Exercice 3.5 (catalog.quaternions).
W_PARAMS = {"phi": pi / 4, "theta": pi / 3}


def _w(phi):
    """The axis of Exercice 3.4, w = (cos φ, sin φ, 0)."""
    return np.array([np.cos(phi), np.sin(phi), 0.0])


def _factors_34(phi, theta):
    return [("z", -phi), ("x", theta), ("z", phi)]


def _mistakes_34(phi, theta):
    return [
        (
            rk.rot_z(-phi) @ rk.rot_x(theta) @ rk.rot_z(phi),
            "wrong_order",
            N_(
                "This is the slide's product R_z(−φ) R_x(θ) R_z(φ) as printed: it turns about "
                "the mirrored axis (cos φ, −sin φ, 0). Here w = (cos φ, sin φ, 0): the factor "
                "applied first, R_z(−φ) (bring w onto x), stands on the right: "
                "R = R_z(φ) R_x(θ) R_z(−φ). Both conventions are right for their own axis."
            ),
        ),
    ]


def _draw_34(rng):
    return _retry(
        lambda: {"phi": _drawn_angle(rng, 20, 160), "theta": _drawn_angle(rng, 20, 160)},
        lambda p: _well_posed([(_factors_34(**p), "fixed")]),
    )


register(
    Exercise(
        id="ex3_4",
        kind="matrix",
        title=N_("Exercice 3.4: rotation by θ about w = (cos φ, sin φ, 0)"),
        params=W_PARAMS,
        factors=_factors_34,
        expected=lambda phi, theta: rk.rodrigues(_w(phi), theta),
        mistakes=_mistakes_34,
        draw=_draw_34,
        statement=lambda phi, theta: _(
            "the rotation by $\\theta = {theta}$ about "
            "$\\underline w = (\\cos\\varphi, \\sin\\varphi, 0)$, $\\varphi = {phi}$, as "
            "a product of elementary rotations. (The slide's $R(-\\varphi)R(\\theta)R(\\varphi)$ "
            "is the same construction for the axis $(\\cos\\varphi, -\\sin\\varphi, 0)$; with "
            "this $\\underline w$ the factors are in the reverse order.)"
        ).format(theta=deg(theta), phi=deg(phi)),
        tools=CONJUGATION_BY_HAND,
        points=1,
    )
)

# --- Exercice 3.4, the axis off the plane: w at azimuth φ and elevation ψ ---------------------
# w = R_z(φ) R_y(−ψ) x̂ = (cos ψ cos φ, cos ψ sin φ, sin ψ). Bring it onto x: R_z(−φ), then
# R_y(ψ); turn by θ about x; bring it back: R_y(−ψ), then R_z(φ).
TILTED = {"phi": pi / 4, "psi": pi / 6, "theta": pi / 3}


def _w_tilted(phi, psi):
    return np.array([np.cos(psi) * np.cos(phi), np.cos(psi) * np.sin(phi), np.sin(psi)])


def _factors_tilted(phi, psi, theta):
    return [("z", -phi), ("y", psi), ("x", theta), ("y", -psi), ("z", phi)]


def _mistakes_tilted(phi, psi, theta):
    mirrored = _w_tilted(phi, -psi)
    return [
        (
            rk.rodrigues(mirrored, theta),
            "wrong_axis",
            N_(
                "This turns about (cos ψ cos φ, cos ψ sin φ, −sin ψ), w mirrored in the "
                "xy-plane: the turns about y have the wrong signs. After R_z(−φ), "
                "w = (cos ψ, 0, sin ψ); R_y(+ψ) brings it down onto x (check with the "
                "right-hand rule about y)."
            ),
        ),
    ]


def _draw_tilted(rng):
    return _retry(
        lambda: {
            "phi": _drawn_angle(rng, 20, 160),
            "psi": _drawn_angle(rng, 15, 70),
            "theta": _drawn_angle(rng, 20, 160),
        },
        lambda p: _well_posed([(_factors_tilted(**p), "fixed")]),
    )


register(
    Exercise(
        id="ex3_4_tilted",
        kind="matrix",
        title=N_("Exercice 3.4 with the axis off the xy-plane (azimuth φ, elevation ψ)"),
        params=TILTED,
        factors=_factors_tilted,
        expected=lambda phi, psi, theta: rk.rodrigues(_w_tilted(phi, psi), theta),
        mistakes=_mistakes_tilted,
        draw=_draw_tilted,
        statement=lambda phi, psi, theta: _(
            "the rotation by $\\theta = {theta}$ about "
            "$\\underline w = (\\cos\\psi\\cos\\varphi, \\cos\\psi\\sin\\varphi, \\sin\\psi)$, "
            "$\\varphi = {phi}$, $\\psi = {psi}$, as a product of elementary "
            "rotations (bring w onto x in two turns, turn, bring it back)."
        ).format(theta=deg(theta), phi=deg(phi), psi=deg(psi)),
        tools=CONJUGATION_BY_HAND,
        points=1,
    )
)

# --- inputs of the write-your-own-function exercises (10), (11) ----------------------------


#: A case's label (data, English) → the labels of its angle and axis, to show it translated.
_CASE_PARTS: dict[str, tuple[str, str, str]] = {}


def _case_label(template: str, a_label: str, n_label: str) -> str:
    """The label of a case of (10) or (11), ``template`` (marked with ``N_``) filled in
    English; its parts are kept to show it in the current language (:func:`shown_case`)."""
    label = template.format(angle=a_label, axis=n_label)
    _CASE_PARTS[label] = (template, a_label, n_label)
    return label


def shown_case(label: str) -> str | None:
    """A case's label of (10) or (11) in the current language (None for another label)."""
    parts = _CASE_PARTS.get(label)
    if parts is None:
        return None
    template, a_label, n_label = parts
    return _(template).format(angle=shown_part(a_label), axis=shown_part(n_label))


@functools.cache
def _rodrigues_cases() -> tuple:
    return tuple(
        (_case_label(N_("angle {angle} about {axis}"), a_label, n_label), [n, angle])
        for n_label, n in edge_axes()
        for a_label, angle in EDGE_ANGLES
    )


def rodrigues_cases() -> list:
    """Inputs (axis, angle) for a student's Rodrigues formula: 7 axes × 8 angles."""
    return [(label, [list(n), a]) for label, (n, a) in _rodrigues_cases()]


def rodrigues_fresh(rng: random.Random) -> list:
    """A random axis and an angle in [−2π, 2π]."""
    return [random_axis(rng), rng.uniform(-2 * math.pi, 2 * math.pi)]


def compare_rodrigues(output, args, diagnose: bool = True) -> Feedback:
    axis, angle = args
    factors = [(axis, angle)] if diagnose else None
    return check_matrix_data(output, rk.rodrigues(axis, angle), factors)


@functools.cache
def _axis_angle_cases() -> tuple:
    out = []
    for n_label, n in edge_axes():
        for a_label, angle in EDGE_ANGLES[:6]:
            R = rk.rodrigues(n, angle).tolist()
            label = _case_label(N_("R = rotation by {angle} about {axis}"), a_label, n_label)
            out.append((label, R))
    return tuple(out)


def axis_angle_cases() -> list:
    """Inputs R for a student's matrix → axis/angle (11): rotations by 0 … π about 7 axes."""
    return [(label, [[list(row) for row in R]]) for label, R in _axis_angle_cases()]


def axis_angle_fresh(rng: random.Random) -> list:
    """The matrix of a rotation by a random angle in [0, π] about a random axis."""
    return [rk.rodrigues(random_axis(rng), rng.uniform(0.0, math.pi)).tolist()]


def compare_axis_angle(output, args, diagnose: bool = True) -> Feedback:
    (R,) = args
    axis, angle = rk.axis_angle(np.array(R))
    return check_axis_angle_data(output, axis, angle)


def _angle_category(angle: float) -> str:
    """Which kind of input a rotation by ``angle`` is, for partial credit."""
    reduced = abs(math.remainder(float(angle), 2 * math.pi))
    if reduced < TOL:
        return "near 0"
    if abs(reduced - math.pi) < TOL:
        return "near π"
    return "generic"


#: Partial credit of the write-your-own (10) and (11): half for the generic inputs, a quarter
#: for the angles near 0 and near 180° each, where the textbook formulas break.
EDGE_WEIGHTS = {
    "generic": (0.5, N_("generic inputs")),
    "near 0": (0.25, N_("angles near 0")),
    "near π": (0.25, N_("angles near 180° (see Limitations)")),
}


# --- The student's own Rodrigues formula (10) and matrix → axis/angle (11), robust at 0 and π --
register(
    Exercise(
        id="ex_rodrigues",
        kind="function",
        title=N_("Your Rodrigues formula (10): rodrigues(axis, angle) → 3×3"),
        function=FunctionSpec(
            reference="rodrigues",
            cases=rodrigues_cases,
            compare=compare_rodrigues,
            fresh=rodrigues_fresh,
            forbidden=("quat_to_matrix", "screw_to_transform"),
            signature="def rodrigues(axis, angle)",
            category=lambda label, args: _angle_category(args[1]),
            weights=EDGE_WEIGHTS,
            shown=shown_case,
        ),
        tools=numpy_only(N_("the Rodrigues formula (10)")),
        points=2,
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
    turns = _turns_a if case == "a" else _turns_b

    def statement(**p):
        return _(
            "the rotation of your Exercise 3.2 {case}): {turns}. Give its unit axis and its "
            "angle in radians, $0 \\le \\theta \\le \\pi$."
        ).format(case=case, turns=_two_turns_text(turns(**p)))

    return statement


register(
    Exercise(
        id="ex3_2a_axis_angle",
        kind="axis_angle",
        title=N_("Application de (11) à l'ex. 3.2 a): axis and angle"),
        params=TWO_TURNS,
        expected=lambda **p: rk.axis_angle(rk.rotation_from_factors(_turns_a(**p))),
        draw=_draw_two_turns,
        same_numbers_as="ex3_2a",
        statement=_eq11_statement("a"),
        tools=EQ11_TOOLS,
        points=1,
    )
)
register(
    Exercise(
        id="ex3_2b_axis_angle",
        kind="axis_angle",
        title=N_("Application de (11) à l'ex. 3.2 b): axis and angle"),
        params=TWO_TURNS,
        expected=lambda **p: rk.axis_angle(rk.rotation_from_factors(_turns_b(**p))),
        draw=_draw_two_turns,
        same_numbers_as="ex3_2a",
        statement=_eq11_statement("b"),
        tools=EQ11_TOOLS,
        points=1,
    )
)


register(
    Exercise(
        id="ex_axis_angle",
        kind="function",
        title=N_(
            "Your matrix → axis/angle (11), robust near 0 and π: axis_angle(R) → (axis, angle)"
        ),
        function=FunctionSpec(
            reference="axis_angle",
            cases=axis_angle_cases,
            compare=compare_axis_angle,
            fresh=axis_angle_fresh,
            forbidden=("quat_from_matrix", "quat_to_axis_angle", "screw_from_transform"),
            signature="def axis_angle(R)",
            category=lambda label, args: _angle_category(rk.axis_angle(np.array(args[0]))[1]),
            weights=EDGE_WEIGHTS,
            shown=shown_case,
        ),
        tools=numpy_only(N_("the conversion matrix → axis/angle (11)")),
        points=2,
    )
)

#: The ids of this assignment's exercises, in the order of the notebooks (computed).
IDS = registry.assignment_ids("rotations")
#: The assignment's total: the points of its graded cells (computed).
TOTAL_POINTS = sum(registry.lookup(i).points for i in IDS)
