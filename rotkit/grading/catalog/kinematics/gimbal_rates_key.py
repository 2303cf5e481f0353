"""The key of the angle rates near gimbal lock (:mod:`.gimbal_rates`)."""

from __future__ import annotations

import math

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.gimbal_rates import ex_gimbal_rates
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_

#: The rates solved with the body-frame Jacobian: the answer is rates, not an ω, so the
#: message of ω read in the other frame would not fit.
BODY_JACOBIAN = N_(
    "These rates give the wanted ω as a body-frame vector (axes liés au corps): they solve "
    "ω = J_body · (ψ̇, θ̇, φ̇) with J_body = RᵀJ. The ω asked is in the fixed frame (repère "
    "fixe): solve with J, whose columns are the turn axes in the fixed frame."
)


def _rates(psi, theta, phi, omega, frame="fixed", scale=1.0):
    angles = np.array([psi, theta, phi]) * scale
    return np.linalg.solve(rk.euler_rates_matrix(angles, "ZYX", frame), np.asarray(omega))


def _mistakes(psi, theta, phi, omega):
    J = rk.euler_rates_matrix([psi, theta, phi], "ZYX")
    right = _rates(psi, theta, phi, omega)
    return [
        Mistake(
            J @ np.asarray(omega),
            "inverse",
            N_(
                "This is J ω. The Jacobian goes the other way, ω = J · (ψ̇, θ̇, φ̇): the rates "
                "are the solution of that linear system (np.linalg.solve)."
            ),
        ),
        Mistake(_rates(psi, theta, phi, omega, "body"), "wrong_order", BODY_JACOBIAN),
        Mistake(
            right[::-1],
            "wrong_order",
            N_(
                "These are the rates in the order (φ̇, θ̇, ψ̇): give them in the order of the "
                "angles, (ψ̇, θ̇, φ̇)."
            ),
        ),
        Mistake(
            _rates(psi, theta, phi, omega, scale=180 / math.pi),
            "degrees",
            N_(
                "The angles of J look like degrees used as radians: np.cos and np.sin take "
                "radians (np.radians converts)."
            ),
        ),
    ]


answer_key(ex_gimbal_rates, expected=_rates, mistakes=_mistakes)
