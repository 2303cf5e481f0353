"""Exercises of the homogeneous-transform part: rotation about an axis off the origin (13),
screw parameters of a rigid motion, polar and axial vectors."""

from __future__ import annotations

from math import pi

import numpy as np

import rotkit as rk
from rotkit.grading.exercises import Exercise, register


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
