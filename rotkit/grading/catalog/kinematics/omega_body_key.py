"""The key of ω_body from Euler angles of time (:mod:`.omega_body`): the rates
(a, 2 b t₁, c), J_body at the angles of t₁; the mistakes are the fixed-frame ω, the rates
taken for ω, the derivative of b t² taken as b t, and J at the angles of t = 0."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.frames_key import FRAME_FIXED
from rotkit.grading.catalog.kinematics.omega_body import angles_at, ex_omega_body
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _rates(a, b, c, t1) -> np.ndarray:
    return np.array([a, 2 * b * t1, c])


def _omega(angles, rates, frame="body") -> np.ndarray:
    return rk.euler_rates_matrix(np.asarray(angles), "ZYX", frame) @ rates


def _expected(psi0, theta0, phi0, a, b, c, t1):
    return _omega(angles_at(psi0, theta0, phi0, a, b, c, t1), _rates(a, b, c, t1))


def _mistakes(psi0, theta0, phi0, a, b, c, t1):
    p = {"psi0": psi0, "theta0": theta0, "phi0": phi0, "a": a, "b": b, "c": c, "t1": t1}
    now, rates = angles_at(**p), _rates(a, b, c, t1)
    return [
        Mistake(_omega(now, rates, "fixed"), "wrong_order", FRAME_FIXED),
        Mistake(
            rates,
            "wrong",
            N_(
                "These are the angle rates (ψ̇, θ̇, φ̇), not ω: each rate turns about its own "
                "axis (z, then the new y′, then x″), and ω is their sum, ω_body = J_body · "
                "(ψ̇, θ̇, φ̇)."
            ),
        ),
        Mistake(
            _omega(now, np.array([a, b * t1, c])),
            "wrong",
            N_("θ̇ is not b t: the derivative of b t² is 2 b t."),
        ),
        Mistake(
            _omega(angles_at(**p, t=0.0), rates),
            "wrong",
            N_(
                "J is taken at the angles of t = 0: the turn axes move with the angles, so J "
                "is evaluated at ψ(t), θ(t), φ(t) of the instant asked."
            ),
        ),
    ]


answer_key(ex_omega_body, expected=_expected, mistakes=_mistakes)
