"""Exercises of part 1, the rotation-matrix assignment ``rotations`` (solutions/rotations/):
direction cosines, passive transform, elementary rotations (Exercice 3.1), successive
rotations about fixed and body axes (Exercices 3.2, 3.3), rotation about an axis
(Exercice 3.4), Rodrigues (10) and matrix → axis/angle (11).

Every exercise is defined by its parameters; the expected answer is computed from them
(``expected`` or the composition of ``factors``), so the notebooks never spell it out and
the parameters can later be drawn per student. Exercises are registered in the order of
the notebooks (01-direction-cosines, 02-successive-rotations, 03-axis-angle); the ids and the
total are computed from them (:data:`IDS`, :data:`TOTAL_POINTS`). The inputs of the
write-your-own-function exercises stand beside those exercises.
"""

from __future__ import annotations

import functools
import math
import random
from math import pi, sqrt

import numpy as np
import sympy

import rotkit as rk
from rotkit.grading import registry
from rotkit.grading.checks import check_axis_angle_data, check_matrix_data
from rotkit.grading.exercises import Exercise
from rotkit.grading.feedback import Feedback
from rotkit.grading.functions import (
    EDGE_ANGLES,
    FunctionSpec,
    edge_axes,
    random_axis,
)

register = registry.registrar("rotations")

phi = sympy.Symbol("phi")


def _r_y_symbolic():
    from rotkit.sym import rot_y

    return rot_y(phi)


def _sym():
    # rotkit.sym is imported on first use, so that a self-check stays fast to import
    from rotkit import sym

    return sym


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


register(
    Exercise(
        id="ex_dcm_frames",
        kind="matrix",
        title="Matrice des Cosinus directeurs: R with V1 = R V2 from two given frames",
        params=FRAMES,
        expected=lambda frame1, frame2: rk.dcm_from_frames(_columns(frame1), _columns(frame2)),
        points=2,
    )
)

# --- Transformation passive: R_p = Rᵀ for frame {2} = frame {1} turned by 30° about z1 ----------
register(
    Exercise(
        id="ex_passive",
        kind="matrix",
        title="Transformation passive: R_p (V2 = R_p V1) for {2} = {1} turned by 30° about z",
        params={"angle": pi / 6},
        # R_p = R_z(angle)ᵀ = R_z(−angle): as a rotation, −angle about z
        factors=lambda angle: [("z", -angle)],
        points=1,
    )
)

# --- Exercice 3.1: R_y(φ) from the direction cosines, symbolic in φ ------------------------------
# First the table of the angles between the axes (valid for 0 ≤ φ ≤ π/2, where they are the
# geometric angles), then R_y, the cosines of that table.
register(
    Exercise(
        id="ex3_1_angles",
        kind="symbolic",
        title="Exercice 3.1: the angles between the axes of {2} and {1} for a turn φ about y",
        expected=lambda: _sym().angle_table("y", phi),
        options={"symbols": {"phi": (0.05, pi / 2 - 0.05)}},
        points=1,
    )
)
register(
    Exercise(
        id="ex3_1",
        kind="symbolic",
        title="Exercice 3.1: R_y(φ)",
        expected=lambda: _sym().rot_y(phi),
        factors=lambda: [("y", phi)],
        options={"symbols": {"phi": (-3.0, 3.0)}},
        points=2,
    )
)

# --- Exercice 3.2: successive rotations about fixed axes, R = R_n ⋯ R_1 ------------------------
register(
    Exercise(
        id="ex3_2a",
        kind="matrix",
        title="Exercice 3.2 a): 90° about z, then 90° about y (fixed axes)",
        params={"alpha": pi / 2, "beta": pi / 2},
        factors=lambda alpha, beta: [("z", alpha), ("y", beta)],
        points=1,
    )
)
register(
    Exercise(
        id="ex3_2b",
        kind="matrix",
        title="Exercice 3.2 b): 90° about y, then 90° about z (fixed axes)",
        params={"alpha": pi / 2, "beta": pi / 2},
        factors=lambda alpha, beta: [("y", alpha), ("z", beta)],
        points=1,
    )
)

# --- Exercice 3.3: the same turns about the body's own axes, R = R_1 R_2 ⋯ R_n -----------------
register(
    Exercise(
        id="ex3_3a",
        kind="matrix",
        title="Exercice 3.3 cas a: 90° about z, then 90° about the new y' (body axes)",
        params={"alpha": pi / 2, "beta": pi / 2},
        factors=lambda alpha, beta: [("z", alpha), ("y", beta)],
        options={"frame": "body"},
        points=1,
    )
)
register(
    Exercise(
        id="ex3_3b",
        kind="matrix",
        title="Exercice 3.3 cas b: 90° about y, then 90° about the new z' (body axes)",
        params={"alpha": pi / 2, "beta": pi / 2},
        factors=lambda alpha, beta: [("y", alpha), ("z", beta)],
        options={"frame": "body"},
        points=1,
    )
)

# --- Exercice 3.4: rotation by θ about w = R_z(φ) x̂ = (cos φ, sin φ, 0) ---------------------------
# Erratum 3: bring w onto x (R_z(−φ)), turn by θ about x, bring it back (R_z(φ)):
# R = R_z(φ) R_x(θ) R_z(−φ). Also used by Exercice 3.5 (catalog.quaternions).
W_PARAMS = {"phi": pi / 4, "theta": pi / 3}


def _w(phi):
    """The axis of Exercice 3.4, w = (cos φ, sin φ, 0)."""
    return np.array([np.cos(phi), np.sin(phi), 0.0])


register(
    Exercise(
        id="ex3_4",
        kind="matrix",
        title="Exercice 3.4: rotation by θ about w = (cos φ, sin φ, 0)",
        params=W_PARAMS,
        factors=lambda phi, theta: [("z", -phi), ("x", theta), ("z", phi)],
        expected=lambda phi, theta: rk.rodrigues(_w(phi), theta),
        points=2,
    )
)

# --- inputs of the write-your-own-function exercises (10), (11) ----------------------------


@functools.cache
def _rodrigues_cases() -> tuple:
    return tuple(
        (f"angle {a_label} about {n_label}", [n, angle])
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
            out.append((f"R = rotation by {a_label} about {n_label}", R))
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


# --- The student's own Rodrigues formula (10) and matrix → axis/angle (11), robust at 0 and π --
register(
    Exercise(
        id="ex_rodrigues",
        kind="function",
        title="Your Rodrigues formula (10): rodrigues(axis, angle) → 3×3",
        function=FunctionSpec(
            reference="rodrigues",
            cases=rodrigues_cases,
            compare=compare_rodrigues,
            fresh=rodrigues_fresh,
            forbidden=("quat_to_matrix", "screw_to_transform"),
            signature="def rodrigues(axis, angle)",
        ),
        points=3,
    )
)

# --- Application de (11) à l'ex. 3.2: axis and angle of the rotations of 3.2 a) and b) ----------
register(
    Exercise(
        id="ex3_2a_axis_angle",
        kind="axis_angle",
        title="Application de (11) à l'ex. 3.2 a): axis and angle",
        params={"alpha": pi / 2, "beta": pi / 2},
        expected=lambda alpha, beta: rk.axis_angle(rk.rot_y(beta) @ rk.rot_z(alpha)),
        points=1,
    )
)
register(
    Exercise(
        id="ex3_2b_axis_angle",
        kind="axis_angle",
        title="Application de (11) à l'ex. 3.2 b): axis and angle",
        params={"alpha": pi / 2, "beta": pi / 2},
        expected=lambda alpha, beta: rk.axis_angle(rk.rot_z(beta) @ rk.rot_y(alpha)),
        points=1,
    )
)


register(
    Exercise(
        id="ex_axis_angle",
        kind="function",
        title="Your matrix → axis/angle (11), robust near 0 and π: axis_angle(R) → (axis, angle)",
        function=FunctionSpec(
            reference="axis_angle",
            cases=axis_angle_cases,
            compare=compare_axis_angle,
            fresh=axis_angle_fresh,
            forbidden=("quat_from_matrix", "quat_to_axis_angle", "screw_from_transform"),
            signature="def axis_angle(R)",
        ),
        points=3,
    )
)

#: The ids of this assignment's exercises, in the order of the notebooks (computed).
IDS = registry.assignment_ids("rotations")
#: The assignment's total: the points of its graded cells (computed).
TOTAL_POINTS = sum(registry.lookup(i).points for i in IDS)
