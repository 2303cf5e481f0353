"""The key of the direction out of reach at gimbal lock (:mod:`.lock_direction`): the normal
of the turn axes z and R_z(ψ) y, that is R_z(ψ) x up to sign, whatever φ."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.lock_direction import ex_lock_direction
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _expected(psi, theta, phi):
    n = rk.rot_z(psi) @ np.array([1.0, 0.0, 0.0])
    return n if n[0] > 0 else -n


def _mistakes(psi, theta, phi):
    n = _expected(psi, theta, phi)
    R = rk.rot_z(psi) @ rk.rot_y(theta) @ rk.rot_x(phi)
    pitch_axis = rk.rot_z(psi) @ np.array([0.0, 1.0, 0.0])
    z = np.array([0.0, 0.0, 1.0])
    # Rᵀ n = ±(0, sin φ, cos φ) has no x component to choose its sign by: both signs named
    body = R.T @ n
    return [
        Mistake(
            -n,
            "inverse",
            N_(
                "This is the missing direction, but of the two unit vectors along it the "
                "statement asks for the one with a positive x component."
            ),
        ),
        *(
            Mistake(
                s * z,
                "wrong",
                N_(
                    "z is the axis the first and third turns share at the lock: ψ̇ and φ̇ both "
                    "turn about it, so rates do produce ω along it. The missing direction is "
                    "perpendicular to every column of J."
                ),
            )
            for s in (1, -1)
        ),
        Mistake(
            pitch_axis if pitch_axis[0] > 0 else -pitch_axis,
            "wrong",
            N_(
                "This is the pitch axis R_z(ψ) y, a column of J: θ̇ alone produces ω along it. "
                "The missing direction is perpendicular to every column of J."
            ),
        ),
        *(
            Mistake(
                s * body,
                "wrong_order",
                N_(
                    "This is the missing direction in the body frame (axes liés au corps), "
                    "Rᵀ n; the question asks for it in the fixed frame (repère fixe)."
                ),
            )
            for s in (1, -1)
        ),
    ]


answer_key(ex_lock_direction, expected=_expected, mistakes=_mistakes)
