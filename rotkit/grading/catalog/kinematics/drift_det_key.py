"""The key of the drift of det R (:mod:`.drift_det`): det(I + Δt[ω]×) = 1 + Δt²‖ω‖² per step
(the eigenvalues 1, 1 ± iΔt‖ω‖), compounded over n steps."""

from __future__ import annotations

import numpy as np

from rotkit.grading.catalog.kinematics.drift_det import ex_drift_det
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def h2(omega, dt) -> float:
    """Δt²‖ω‖², the growth of det (and of ‖q‖², by a quarter) per step, less one."""
    return dt * dt * float(np.dot(omega, omega))


def _expected(omega, dt, steps):
    return (1 + h2(omega, dt)) ** steps


def _mistakes(omega, dt, steps):
    return [
        Mistake(
            (1 + h2(omega, dt)) ** (1.5 * steps),
            "wrong",
            N_(
                "This assumes all three directions stretch by √(1 + Δt²‖ω‖²) per step; the "
                "direction of ω is not stretched at all (it is an eigenvector of [ω]× with "
                "eigenvalue 0). det(I + Δt[ω]×) is the product of its eigenvalues."
            ),
        ),
        Mistake(
            (1 + h2(omega, dt)) ** (0.5 * steps),
            "wrong",
            N_(
                "This is the growth of one column's length (√(1 + Δt²‖ω‖²) per step for a "
                "column perpendicular to ω); the determinant is the product of the three "
                "eigenvalues of I + Δt[ω]×."
            ),
        ),
        Mistake(
            1 + steps * h2(omega, dt),
            "wrong",
            N_(
                "This is the first-order estimate n Δt²‖ω‖²: the factor multiplies at every "
                "step, so it compounds."
            ),
        ),
        Mistake(
            1.0, "wrong", N_("Explicit Euler does not keep det R = 1: compute det(I + Δt[ω]×).")
        ),
    ]


answer_key(ex_drift_det, expected=_expected, mistakes=_mistakes)
