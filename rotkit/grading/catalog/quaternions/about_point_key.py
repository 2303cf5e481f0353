"""The key of eq. (13) (:mod:`.about_point`): T(p) Rot T(−p)."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.about_point import ex_rotation_about_point
from rotkit.grading.exercises import Mistake, answer_key


def _about_point(axis, theta, p) -> np.ndarray:
    R = rk.rodrigues(axis, theta)
    return rk.homogeneous(R, np.asarray(p) - R @ np.asarray(p))


def _translation(p) -> np.ndarray:
    return rk.homogeneous(np.eye(3), p)


def _mistakes(axis, theta, p):
    R = rk.rodrigues(axis, theta)
    p = np.asarray(p, dtype=float)
    return [
        Mistake(rk.homogeneous(R, R @ p - p), "wrong_order"),
        Mistake(np.linalg.inv(_about_point(axis, theta, p)), "inverse"),
        Mistake(rk.homogeneous(R, p), "wrong"),
        Mistake(rk.homogeneous(R, np.zeros(3)), "wrong"),
    ]


answer_key(
    ex_rotation_about_point,
    expected=_about_point,
    # performed in order: move p to the origin, rotate, move back
    factors=lambda axis, theta, p: [
        _translation(-np.asarray(p)),
        rk.homogeneous(rk.rodrigues(axis, theta), [0.0, 0.0, 0.0]),
        _translation(p),
    ],
    mistakes=_mistakes,
)
