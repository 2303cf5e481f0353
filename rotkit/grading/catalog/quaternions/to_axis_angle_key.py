"""The key of the axis and angle of a quaternion (:mod:`.to_axis_angle`)."""

from __future__ import annotations

import math

import numpy as np

from rotkit.grading.catalog.quaternions.to_axis_angle import ex_quat_to_axis_angle
from rotkit.grading.exercises import Mistake, answer_key


def _expected(q):
    q = np.asarray(q, dtype=float)
    return (q[1:] / np.linalg.norm(q[1:]), 2 * math.acos(q[0]))


def _mistakes(q):
    n, theta = _expected(q)
    return [
        Mistake((n, theta / 2), "half_angle"),  # ϑ = arccos(λ0), the factor 2 forgotten
        Mistake((n, np.degrees(theta)), "degrees"),
        Mistake((n, 2 * math.pi - theta), "inverse"),  # the sign of λ0 ignored: 2 arccos |λ0|
    ]


answer_key(ex_quat_to_axis_angle, expected=_expected, mistakes=_mistakes)
