"""Exercises of part 2, the quaternion assignment ``quaternions`` (solutions/quaternions/),
registered in the order of its notebooks: 01-quaternions (Hamilton's rules (11e), quaternion
of an axis/angle (11b'), axis and angle of a quaternion (11b)); 02-combined-rotations (the
Hamilton product (11g), Exercice 3.5, quaternion ↔ matrix); 03-cost-and-transforms (the
computational effort, rotation about an axis off the origin (13), screws, polar and axial
vectors). Ids and total are computed (:data:`IDS`, :data:`TOTAL_POINTS`).

Some exercises name a mistake the generic checks cannot know about (units taken to commute,
the slide's sgn formula at 180°): their ``mistakes`` list such wrong answers; messages never
contain the expected answer.
"""

from __future__ import annotations

import functools
import random
from math import pi

import numpy as np

import rotkit as rk
from rotkit.grading import registry
from rotkit.grading.catalog.rotations import W_PARAMS, _w
from rotkit.grading.checks import ATOL
from rotkit.grading.coerce import Invalid, as_array
from rotkit.grading.exercises import Exercise
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.functions import FunctionSpec, unit

register = registry.registrar("quaternions")


# === 01-quaternions ==========================================================================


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
    Exercise(
        id="ex_unit_products",
        kind="vector",
        title="Products of imaginary units (11e): " + ", ".join(UNIT_PRODUCTS),
        params={"products": UNIT_PRODUCTS},
        expected=lambda products: _products(rk.quat_multiply),
        mistakes=lambda products: [
            (_commuting(), "wrong", _COMMUTE),
            (_products(lambda a, b: rk.quat_multiply(b, a)), "wrong_order", _COMMUTE),
            (-_products(rk.quat_multiply), "wrong", "Every sign is wrong."),
        ],
        options={"rows": UNIT_PRODUCTS},
        points=2,
    )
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


# === 02-combined-rotations ===================================================================


# --- inputs of the write-your-own Hamilton product (11g) ---


@functools.cache
def _quat_cases() -> tuple:
    rng = np.random.default_rng(5)
    one, i, j, k = np.eye(4)
    out = [
        ("1·q", [one, rk.quat_from_axis_angle([1, 2, 3], 0.7)]),
        ("i·j", [i, j]),
        ("j·i", [j, i]),
        ("k·k", [k, k]),
        ("j·k", [j, k]),
    ]
    for n in range(5):
        q_m, q_l = rng.normal(size=(2, 4))
        out.append(
            (
                f"random unit quaternions {n + 1}",
                [q_m / np.linalg.norm(q_m), q_l / np.linalg.norm(q_l)],
            )
        )
    q = rk.quat_from_axis_angle([0, 1, 1], 2.0)
    out.append(("q·q*", [q, rk.quat_conjugate(q)]))
    out.append(
        ("non-unit quaternions", [np.array([1.0, 2.0, -1.0, 0.5]), np.array([0.3, 0.0, 4.0, -2.0])])
    )
    return tuple((label, tuple(tuple(float(x) for x in a) for a in args)) for label, args in out)


def quat_multiply_cases() -> list:
    """Inputs (q_m, q_l) for a student's Hamilton product (11g)."""
    return [(label, [list(a) for a in args]) for label, args in _quat_cases()]


def quat_multiply_fresh(rng: random.Random) -> list:
    """Two random unit quaternions."""
    return [unit([rng.gauss(0.0, 1.0) for _ in range(4)]) for _ in range(2)]


def compare_quat_multiply(output, args, diagnose: bool = True) -> Feedback:
    q_m, q_l = args
    try:
        q = as_array(output, (4,), "the product")
    except Invalid as invalid:
        return fail(invalid.code, invalid.message[0].upper() + invalid.message[1:] + ".")
    e = rk.quat_multiply(q_m, q_l)
    if np.all(np.abs(q - e) <= ATOL):
        return ok("Correct.")
    if np.all(np.abs(q - rk.quat_multiply(q_l, q_m)) <= ATOL):
        return fail(
            "wrong_order",
            "This is Q_L Q_M, not Q_M Q_L: the cross product μ × λ has the wrong sign (11g).",
        )
    if np.all(np.abs(q - rk.quat_conjugate(e)) <= ATOL):
        return fail("inverse", "This is the conjugate of the product.")
    if np.all(np.abs(q + e) <= ATOL):
        return fail("wrong", "This is −(Q_M Q_L): as a rotation the same, as a product wrong.")
    return fail("wrong", "This is not the Hamilton product Q_M Q_L (11g).")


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


# "Passage entre quaternions et matrice des cosinus directeurs", on Exercice 3.2's results.
EX3_2_PARAMS = {"alpha": pi / 2, "beta": pi / 2}

# The quaternion of Exercice 3.2 a) (90° about z, then 90° about y, fixed axes) → R.
register(
    Exercise(
        id="ex_quat_to_matrix_3_2a",
        kind="matrix",
        title="Quaternion → matrix on Exercice 3.2 a)",
        params=EX3_2_PARAMS,
        factors=lambda alpha, beta: [("z", alpha), ("y", beta)],
        mistakes=lambda alpha, beta: [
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
    Exercise(
        id="ex_matrix_to_quat_half_turn",
        kind="quaternion",
        title="Matrix → quaternion of a half turn (θ = 180°)",
        params={"first": pi, "second": -pi / 2},
        factors=lambda first, second: [("x", first), ("z", second)],
        mistakes=_sgn_candidates,
        points=1,
    )
)


# === 03-cost-and-transforms ==================================================================


def _counted(name: str) -> tuple[int, int]:
    """(multiplications, additions) counted by rotkit.sym.counts from the expressions themselves
    (imported on first use: a self-check stays fast to import)."""
    from rotkit import sym

    count = getattr(sym, name)()
    return (count.mul, count.add)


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


# "Effort de calcul": rotating one vector with a matrix, v' = R v: (multiplications, additions).
register(
    Exercise(
        id="ex_ops_rotate_vector",
        kind="vector",
        title="Rotating a vector with a matrix, R v: (multiplications, additions)",
        expected=lambda: _counted("cost_matrix_rotate_vector"),
        mistakes=lambda: [
            ((9, 9), "wrong", "Each entry of R v sums 3 products: that is 2 additions, not 3."),
            ((6, 9), "wrong", "Multiplications and additions are swapped."),
            ((27, 18), "wrong", "That is a matrix times a matrix, not a matrix times a vector."),
            ((3, 2), "wrong", "That is one entry of R v; there are three."),
        ],
        points=1,
    )
)


def _translation(p) -> np.ndarray:
    return rk.homogeneous(np.eye(3), p)


# Eq. (13): rotation by θ about the axis along z through the point p.
register(
    Exercise(
        id="ex_rotation_about_point",
        kind="transform",
        title="Rotation by θ about the z axis through p (eq. 13)",
        params={"theta": pi / 2, "p": (1.0, 2.0, 0.0)},
        expected=lambda theta, p: rk.rotation_about_point(rk.rot_z(theta), p),
        # performed in order: move p to the origin, rotate, move back
        factors=lambda theta, p: [
            _translation(-np.asarray(p)),
            rk.homogeneous(rk.rot_z(theta), [0.0, 0.0, 0.0]),
            _translation(p),
        ],
        points=2,
    )
)

# Screw parameters (axis, point, angle, translation) of a given motion.
register(
    Exercise(
        id="ex_screw",
        kind="screw",
        title="Screw parameters of T: (axis, point on the axis, angle, translation)",
        params={"axis": (0.0, 0.0, 1.0), "point": (1.0, 0.0, 0.0), "theta": pi / 2, "d": 0.5},
        expected=lambda axis, point, theta, d: (axis, point, theta, d),
        points=2,
    )
)

AXIAL_CHOICES = (
    "force",
    "velocity",
    "acceleration",
    "momentum",
    "electric field",
    "poynting vector",
    "moment",
    "angular velocity",
    "angular momentum",
    "magnetic flux density",
    "spin",
)

register(
    Exercise(
        id="ex_axial_vectors",
        kind="choice",
        title="Which of these quantities are axial vectors?",
        expected=lambda: {
            "moment",
            "angular velocity",
            "angular momentum",
            "magnetic flux density",
            "spin",
        },
        options={"choices": AXIAL_CHOICES},
        points=1,
    )
)


#: The ids of this assignment's exercises, in the order of the notebooks (computed).
IDS = registry.assignment_ids("quaternions")
#: The assignment's total: the points of its graded cells (computed).
TOTAL_POINTS = sum(registry.lookup(i).points for i in IDS)
