"""Exercises of the quaternion part: quaternion of an axis/angle (11b'), Exercice 3.5,
the Hamilton product (11g), the computational effort ("Effort de calcul")."""

from __future__ import annotations

from math import pi

import numpy as np

import rotkit as rk
from rotkit.grading import checks
from rotkit.grading.catalog.rotations import W_PARAMS, _w
from rotkit.grading.exercises import Exercise, register
from rotkit.grading.functions import (
    FunctionSpec,
    compare_quat_multiply,
    quat_multiply_cases,
    quat_multiply_fresh,
)

# The quaternion of a rotation by 120° about (1, 1, 1) (to be normalised by the student).
register(
    Exercise(
        id="ex_quat_axis_angle",
        kind="quaternion",
        title="Quaternion of the rotation by θ about w (11b')",
        params={"w": (1.0, 1.0, 1.0), "theta": 2 * pi / 3},
        factors=lambda w, theta: [(np.array(w, dtype=float), theta)],
        expected=lambda w, theta: rk.quat_from_axis_angle(w, theta),
        points=1,
    )
)


def _counted(name: str) -> tuple[int, int]:
    """(multiplications, additions) counted by rotkit.sym.counts from the expressions themselves
    (imported on first use: a self-check stays fast to import)."""
    from rotkit import sym

    count = getattr(sym, name)()
    return (count.mul, count.add)


# Exercice 3.5: Exercice 3.4 with quaternions, Q = Q_z(φ) Q_x(θ) Q_z(−φ).
register(
    Exercise(
        id="ex3_5",
        kind="quaternion",
        title="Exercice 3.5: Exercice 3.4 with quaternions",
        params=W_PARAMS,
        factors=lambda phi, theta: [("z", -phi), ("x", theta), ("z", phi)],
        expected=lambda phi, theta: rk.quat_from_axis_angle(_w(phi), theta),
        points=2,
    )
)

# The student's own Hamilton product.
register(
    Exercise(
        id="ex_quat_multiply",
        kind="function",
        title="Your Hamilton product (11g): quat_multiply(q_m, q_l) → Q_M Q_L",
        function=FunctionSpec(
            reference="quat_multiply",
            cases=quat_multiply_cases,
            compare=compare_quat_multiply,
            fresh=quat_multiply_fresh,
            signature="def quat_multiply(q_m, q_l)",
        ),
        points=3,
    )
)

# "Effort de calcul": (multiplications, additions) to compose two rotations (slide table).
register(
    Exercise(
        id="ex_ops_matrix",
        kind="vector",
        title="Composing two rotation matrices: (multiplications, additions)",
        expected=lambda: _counted("cost_matrix_composition"),
        points=1,
    )
)
register(
    Exercise(
        id="ex_ops_quaternion",
        kind="vector",
        title="Composing two quaternions: (multiplications, additions)",
        expected=lambda: _counted("cost_quaternion_composition"),
        points=1,
    )
)


# --- the exercises of the part-2 notebooks (solutions/quaternions/) ----------------------------
#
# Some of these name a mistake the generic checks cannot know about (units taken to commute,
# the slide's sgn formula at 180°). DiagnosedExercise adds such candidates: when the generic
# check fails, the answer is compared with each known wrong answer and the first that matches
# gives the diagnosis; for a vector with named rows, the wrong rows are named. Messages never
# contain the expected answer.

from dataclasses import dataclass  # noqa: E402
from typing import Any  # noqa: E402

from rotkit.grading.coerce import Invalid, as_array  # noqa: E402
from rotkit.grading.feedback import Feedback, fail  # noqa: E402

_SHAPES = {"quaternion": (4,), "matrix": (3, 3), "transform": (4, 4)}


@dataclass(frozen=True, eq=False)
class DiagnosedExercise(Exercise):
    """An Exercise with known wrong answers.

    ``diagnoses(**params)`` returns a list of ``(wrong_answer, code, message)``; a wrong
    answer equal to one of them (entries within the exercise's ``atol``, 1e-6; up to the
    global sign for a quaternion) gets that code and message. For kind ``vector``,
    ``options["rows"]`` names the rows of the expected array, and an answer of the right
    shape matching no known mistake is told which rows are wrong.
    """

    diagnoses: Any = None

    def check_data(self, data, params=None) -> Feedback:
        feedback = super().check_data(data, params)
        if feedback.passed:
            return feedback
        expected = np.asarray(self.expected_for(params), dtype=float)
        shape = _SHAPES.get(self.kind, expected.shape)
        try:
            answer = as_array(data, shape, "the answer")
        except Invalid:
            return feedback
        atol = self.options.get("atol", checks.ATOL)
        signs = (1.0, -1.0) if self.kind == "quaternion" else (1.0,)
        for wrong, code, message in (
            self.diagnoses(**self._resolve(params)) if self.diagnoses else ()
        ):
            wrong = np.asarray(wrong, dtype=float)
            if any(np.all(np.abs(answer - s * wrong) <= atol) for s in signs):
                return fail(code, message)
        rows = self.options.get("rows")
        if rows and self.kind == "vector" and expected.ndim == 2:
            bad = [
                name
                for name, a, e in zip(rows, answer, expected, strict=True)
                if not np.all(np.abs(a - e) <= atol)
            ]
            return fail("wrong", f"Not right: {', '.join(bad)} (the other rows are right).")
        return feedback


def _unit(name: str) -> np.ndarray:
    return np.eye(4)["1ijk".index(name)]


#: "Parties imaginaires" (11e): the products asked for, one row each, scalar first.
UNIT_PRODUCTS = ("j·i", "i·k", "k·j·i", "(i + j)·(i − j)")


def _products(multiply):
    i, j, k = _unit("i"), _unit("j"), _unit("k")
    return np.array(
        [multiply(j, i), multiply(i, k), multiply(multiply(k, j), i), multiply(i + j, i - j)]
    )


def _commuting():
    """The products of a student who lets the units commute: ji = ij = k, ik = ki = j,
    kji = ijk = −1, (i + j)(i − j) = i² − j² = 0."""
    return np.array([_unit("k"), _unit("j"), -_unit("1"), np.zeros(4)])


_COMMUTE = (
    "These are the products as if the units commuted: they do not, ij = k but ji = −k "
    "(11e, non-commutativity). Keep every factor in its place."
)

register(
    DiagnosedExercise(
        id="ex_unit_products",
        kind="vector",
        title="Products of imaginary units (11e): " + ", ".join(UNIT_PRODUCTS),
        params={"products": UNIT_PRODUCTS},
        expected=lambda products: _products(rk.quat_multiply),
        diagnoses=lambda products: [
            (_commuting(), "wrong", _COMMUTE),
            (_products(lambda a, b: rk.quat_multiply(b, a)), "wrong_order", _COMMUTE),
            (-_products(rk.quat_multiply), "wrong", "Every sign is wrong."),
        ],
        options={"rows": UNIT_PRODUCTS},
        points=2,
    )
)

# "Angle et quaternions" (11b): the axis and angle of a given quaternion (λ0 < 0 on purpose).
register(
    Exercise(
        id="ex_quat_to_axis_angle",
        kind="axis_angle",
        title="Axis and angle of the quaternion q (11b)",
        params={"q": (-(3**0.5) / 2, 0.0, 0.3, 0.4)},
        expected=lambda q: rk.quat_to_axis_angle(q),
        points=1,
    )
)

# "Passage entre quaternions et matrice des cosinus directeurs", on Exercice 3.2's results.
EX3_2_PARAMS = {"alpha": pi / 2, "beta": pi / 2}

# The quaternion of Exercice 3.2 a) (90° about z, then 90° about y, fixed axes) → R.
register(
    DiagnosedExercise(
        id="ex_quat_to_matrix_3_2a",
        kind="matrix",
        title="Quaternion → matrix on Exercice 3.2 a)",
        params=EX3_2_PARAMS,
        factors=lambda alpha, beta: [("z", alpha), ("y", beta)],
        diagnoses=lambda alpha, beta: [
            (
                rk.rot_y(beta) @ rk.rot_z(alpha) + np.eye(3),
                "wrong",
                "The diagonal is off by one: it is 2(λ0² + λ1²) − 1, not 2(λ0² + λ1²).",
            ),
        ],
        points=1,
    )
)

# The matrix of Exercice 3.2 b) (90° about y, then 90° about z, fixed axes) → quaternion.
register(
    Exercise(
        id="ex_matrix_to_quat_3_2b",
        kind="quaternion",
        title="Matrix → quaternion on Exercice 3.2 b)",
        params=EX3_2_PARAMS,
        factors=lambda alpha, beta: [("y", alpha), ("z", beta)],
        points=1,
    )
)


def half_turn_matrix(first, second) -> np.ndarray:
    """R = R_z(second) R_x(first), rounded to the exact integers it has for the given angles
    (180° and −90°), as printed in the notebook."""
    return np.round(rk.rot_z(second) @ rk.rot_x(first), 12) + 0.0


_SGN = (
    "This is what the slide's sgn formula gives at θ = 180°: λ0 = 0 and the differences "
    "r32 − r23, r13 − r31, r21 − r12 are all 0, so their signs carry no information (erratum "
    "6). Take the largest of λ0², λ1², λ2², λ3² from the diagonal first, then the others "
    "from the off-diagonal sums."
)


def _sgn_candidates(first, second):
    R = half_turn_matrix(first, second)
    magnitudes = np.abs(rk.quat_from_matrix(R))
    return [
        (rk.textbook.quat_from_matrix_sgn(R), "not_unit", _SGN),
        (magnitudes, "wrong_axis", _SGN),  # sgn(0) read as +1
    ]


# A half turn: 180° about x, then −90° about z (fixed axes): R = R_z(−90°) R_x(180°), θ = 180°.
register(
    DiagnosedExercise(
        id="ex_matrix_to_quat_half_turn",
        kind="quaternion",
        title="Matrix → quaternion of a half turn (θ = 180°)",
        params={"first": pi, "second": -pi / 2},
        factors=lambda first, second: [("x", first), ("z", second)],
        diagnoses=_sgn_candidates,
        points=1,
    )
)

# "Effort de calcul": rotating one vector with a matrix, v' = R v: (multiplications, additions).
register(
    DiagnosedExercise(
        id="ex_ops_rotate_vector",
        kind="vector",
        title="Rotating a vector with a matrix, R v: (multiplications, additions)",
        expected=lambda: _counted("cost_matrix_rotate_vector"),
        diagnoses=lambda: [
            ((9, 9), "wrong", "Each entry of R v sums 3 products: that is 2 additions, not 3."),
            ((6, 9), "wrong", "Multiplications and additions are swapped."),
            ((27, 18), "wrong", "That is a matrix times a matrix, not a matrix times a vector."),
            ((3, 2), "wrong", "That is one entry of R v; there are three."),
        ],
        points=1,
    )
)
