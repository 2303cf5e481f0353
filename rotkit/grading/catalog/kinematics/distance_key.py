"""The key of the distance (:mod:`.distance`): 2·acos|q1·q2|; the known slips are the
absolute value left out (q ≡ −q), the factor 2 left out, and ‖R1 − R2‖, which is not an
angle."""

from __future__ import annotations

import math

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.distance import ex_orientation_distance
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _dot(q1, q2) -> float:
    return float(np.clip(np.dot(q1, q2), -1.0, 1.0))


def _mistakes(q1, q2):
    dot = _dot(q1, q2)
    R1, R2 = rk.quat_to_matrix(q1), rk.quat_to_matrix(q2)
    return [
        Mistake(
            2.0 * math.acos(dot),
            "wrong",
            N_(
                "This is 2 acos(q₁·q₂) without the absolute value: q₂ and −q₂ are one "
                "orientation, and with q₁·q₂ < 0 it gives 2π − d. Use |q₁·q₂|."
            ),
        ),
        Mistake(
            math.acos(abs(dot)),
            "half_angle",
            N_(
                "This is acos|q₁·q₂| = d/2: the scalar part of q₁* ⊗ q₂ is cos(d/2), "
                "so d = 2 acos|q₁·q₂|."
            ),
        ),
        Mistake(
            float(np.linalg.norm(R1 - R2)),
            "wrong",
            N_(
                "This is ‖R₁ − R₂‖ (Frobenius), 2√2 sin(d/2): a chord, not an angle. The "
                "distance is the angle of R₁ᵀR₂, ‖log(R₁ᵀR₂)‖."
            ),
        ),
    ]


answer_key(
    ex_orientation_distance,
    expected=lambda q1, q2: 2.0 * math.acos(abs(_dot(q1, q2))),
    mistakes=_mistakes,
)
