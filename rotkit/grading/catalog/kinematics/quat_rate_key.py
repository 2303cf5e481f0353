"""The key of the quaternion rate (:mod:`.quat_rate`)."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.quat_rate import ex_quat_rate
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _mistakes(q, omega):
    right = rk.quat_derivative(q, omega, "fixed")
    return [
        Mistake(
            rk.quat_derivative(q, omega, "body"),
            "wrong_order",
            N_(
                "This is ½ q ⊗ {0, ω}, the body form (ω in the axes liés au corps). With ω in "
                "the fixed frame the pure quaternion stands on the left: q̇ = ½ {0, ω} ⊗ q."
            ),
        ),
        Mistake(
            2 * right,
            "half_angle",
            N_(
                "The factor ½ is missing: q̇ = ½ {0, ω} ⊗ q (a small turn ω dt is the "
                "quaternion {1, ½ ω dt}: the half angle)."
            ),
        ),
        Mistake(
            rk.quat_derivative(q, -np.asarray(omega), "fixed"),
            "inverse",
            N_("This is the rate for −ω: the pure quaternion is {0, ω}, not its conjugate."),
        ),
    ]


answer_key(
    ex_quat_rate,
    expected=lambda q, omega: rk.quat_derivative(q, omega, "fixed"),
    mistakes=_mistakes,
)
