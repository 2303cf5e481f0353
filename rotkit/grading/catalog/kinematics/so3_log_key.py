"""The key of the rotation vector of R (:mod:`.so3_log`)."""

from __future__ import annotations

import math

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.so3_log import ex_so3_log
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _mistakes(R):
    axis, angle = rk.axis_angle(np.array(R))
    return [
        Mistake(
            axis * math.degrees(float(angle)),
            "degrees",
            N_("θ is in degrees: v = θ n with θ in radians."),
        ),
        Mistake(
            -axis * angle,
            "inverse",
            N_(
                "This is the rotation vector of Rᵀ, the inverse rotation: "
                "the axis comes from R − Rᵀ = 2 sin θ [n]×, in that order."
            ),
        ),
        Mistake(
            axis * (float(angle) - 2 * math.pi),
            "wrong",
            N_(
                "This is a rotation vector of the same rotation, of length 2π − θ: its angle "
                "is outside [0, π]. Take θ = arccos((tr R − 1)/2) in [0, π] and the axis with "
                "the sign that goes with it."
            ),
        ),
        Mistake(
            axis, "wrong", N_("This is the unit axis n alone; the rotation vector is v = θ n.")
        ),
        Mistake(
            axis * np.sin(angle),
            "wrong",
            N_(
                "This is sin θ n, the vector of ½(R − Rᵀ): log R = θ/(2 sin θ) (R − Rᵀ), so "
                "scale by θ / sin θ."
            ),
        ),
    ]


answer_key(ex_so3_log, expected=lambda R: rk.so3_log(np.array(R)), mistakes=_mistakes)
