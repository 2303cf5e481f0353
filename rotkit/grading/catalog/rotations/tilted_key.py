"""The key of Exercice 3.4 with a tilted axis (:mod:`.tilted`)."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.rotations.tilted import ex3_4_tilted
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _w(phi, psi):
    return np.array([np.cos(psi) * np.cos(phi), np.cos(psi) * np.sin(phi), np.sin(psi)])


def _mistakes(phi, psi, theta):
    return [
        Mistake(
            rk.rodrigues(_w(phi, -psi), theta),
            "wrong_axis",
            N_(
                "This turns about (cos ψ cos φ, cos ψ sin φ, −sin ψ), w mirrored in the "
                "xy-plane: the turns about y have the wrong signs. After R_z(−φ), "
                "w = (cos ψ, 0, sin ψ); R_y(+ψ) brings it down onto x (check with the "
                "right-hand rule about y)."
            ),
        ),
    ]


answer_key(
    ex3_4_tilted,
    factors=lambda phi, psi, theta: [
        ("z", -phi),
        ("y", psi),
        ("x", theta),
        ("y", -psi),
        ("z", phi),
    ],
    expected=lambda phi, psi, theta: rk.rodrigues(_w(phi, psi), theta),
    mistakes=_mistakes,
)
