"""The key of the drift of ‖q‖ (:mod:`.quat_drift`): one step multiplies q by {1, ½ Δt ω},
of norm √(1 + Δt²‖ω‖²/4)."""

from __future__ import annotations

from rotkit.grading.catalog.kinematics.drift_det_key import h2
from rotkit.grading.catalog.kinematics.quat_drift import ex_quat_drift
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _expected(omega, dt, steps):
    return (1 + h2(omega, dt) / 4) ** (steps / 2)


def _mistakes(omega, dt, steps):
    return [
        Mistake(
            (1 + h2(omega, dt)) ** (steps / 2),
            "half_angle",
            N_("The ½ of q̇ = ½ {0, ω} ⊗ q is missing: one step multiplies q by {1, ½ Δt ω}."),
        ),
        Mistake(
            (1 + h2(omega, dt) / 4) ** steps,
            "wrong",
            N_("This is ‖q‖², not ‖q‖: one step multiplies the norm by √(1 + Δt²‖ω‖²/4)."),
        ),
        Mistake(
            1.0,
            "wrong",
            N_("Explicit Euler does not keep ‖q‖ = 1: compute the norm of {1, ½ Δt ω} ⊗ q."),
        ),
    ]


answer_key(ex_quat_drift, expected=_expected, mistakes=_mistakes)
