"""The key of Log q near π (:mod:`.quat_log_pi`): the canonical q, then 2·atan2(‖λ‖, λ0)
along λ/‖λ‖; the known slips are the sign of q kept (‖v‖ = 2π − θ), the quaternion log
{0, θn/2} (half of it) and degrees."""

from __future__ import annotations

import math

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.quat_log_pi import ex_quat_log
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _mistakes(q):
    q = np.asarray(q, dtype=np.float64)
    v = rk.quat_log(q)
    vector = q[1:]
    naive = 2.0 * math.acos(q[0]) * vector / np.linalg.norm(vector)
    return [
        Mistake(
            naive,
            "wrong",
            N_(
                "The same rotation, with θ outside [0, π]: 2 acos(λ0) of a q with λ0 < 0 is "
                "2π − θ about −n. q and −q are one rotation: take the one with λ0 ≥ 0 first."
            ),
        ),
        Mistake(
            0.5 * v,
            "half_angle",
            N_(
                "This is the vector part of the quaternion logarithm, log q = {0, θn/2}: the "
                "rotation vector Log q = θ n is twice it."
            ),
        ),
        Mistake(v * 180.0 / math.pi, "degrees", N_("θ is in degrees: v = θ n with θ in radians.")),
    ]


answer_key(ex_quat_log, expected=lambda q: rk.quat_log(np.asarray(q)), mistakes=_mistakes)
