"""The key of the quaternion of an axis and angle (:mod:`.from_axis_angle`)."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.common import quaternion
from rotkit.grading.catalog.quaternions.from_axis_angle import ex_quat_axis_angle, usable_axis
from rotkit.grading.exercises import Mistake, answer_key


def _mistakes(w, theta):
    n = np.asarray(w, dtype=float) / np.linalg.norm(w)
    right = quaternion(n, theta)
    return [
        Mistake(rk.quat_conjugate(right), "inverse"),
        # the full angle where (11b') takes the half
        Mistake(np.concatenate([[np.cos(theta)], np.sin(theta) * n]), "half_angle"),
        Mistake(np.roll(right, -1), "scalar_last"),
        Mistake(
            np.concatenate([[np.cos(theta / 2)], np.sin(theta / 2) * np.asarray(w)]), "not_unit"
        ),
        Mistake(quaternion(n, np.degrees(theta)), "degrees"),
    ]


answer_key(
    ex_quat_axis_angle,
    factors=lambda w, theta: [(np.array(w, dtype=float), theta)],
    expected=lambda w, theta: quaternion(w, theta),
    mistakes=_mistakes,
    condition=lambda w, theta: usable_axis(w),
)
