"""The key of the exact update (:mod:`.exact_step`): R₀, then the turn Δt‖ω‖ about ω/‖ω‖
about fixed axes (the diagnosis of that product is the core's), and one explicit Euler step
for it."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.exact_step import ex_exact_step
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _step_turn(omega, dt):
    w = np.asarray(omega, dtype=np.float64)
    return (w / np.linalg.norm(w), dt * float(np.linalg.norm(w)))


def _factors(axis0, theta0, omega, dt):
    """R₀ first, then the turn Δt‖ω‖ about ω/‖ω‖ (fixed axes: exp(Δt[ω]×) R₀)."""
    return [(np.asarray(axis0), theta0), _step_turn(omega, dt)]


def _mistakes(axis0, theta0, omega, dt):
    R0 = rk.rodrigues(axis0, theta0)
    return [
        # the same product as the factors' "other order": the code stays, the message says
        # what the student did (the core's message would be about the order of turns)
        Mistake(
            R0 @ rk.so3_exp(dt * np.asarray(omega)),
            "wrong_order",
            N_(
                "This is R₀ exp(Δt[ω]×): it reads ω as a body-frame vector (axes liés au "
                "corps), the update for Ṙ = R[ω]×. This ω is given in the fixed frame (repère "
                "fixe), Ṙ = [ω]× R: the turn goes on the left."
            ),
        ),
        Mistake(
            (np.eye(3) + dt * rk.skew(omega)) @ R0,
            "not_orthogonal",
            N_(
                "This is one explicit Euler step, (I + Δt[ω]×) R₀: not a rotation. The "
                "exact update is exp(Δt[ω]×) R₀ (Rodrigues with θ = Δt‖ω‖ about ω/‖ω‖)."
            ),
        ),
    ]


answer_key(
    ex_exact_step,
    expected=lambda axis0, theta0, omega, dt: (
        rk.so3_exp(dt * np.asarray(omega)) @ rk.rodrigues(axis0, theta0)
    ),
    factors=_factors,
    mistakes=_mistakes,
)
