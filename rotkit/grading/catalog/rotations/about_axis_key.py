"""The key of Exercice 3.4 (:mod:`.about_axis`)."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.rotations.about_axis import ex3_4
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _w(phi):
    """The axis of Exercice 3.4, w = (cos φ, sin φ, 0)."""
    return np.array([np.cos(phi), np.sin(phi), 0.0])


def _mistakes(phi, theta):
    return [
        Mistake(
            rk.rot_z(-phi) @ rk.rot_x(theta) @ rk.rot_z(phi),
            "wrong_order",
            N_(
                "This is the slide's product R_z(−φ) R_x(θ) R_z(φ) as printed: it turns about "
                "the mirrored axis (cos φ, −sin φ, 0). Here w = (cos φ, sin φ, 0): the factor "
                "applied first, R_z(−φ) (bring w onto x), stands on the right: "
                "R = R_z(φ) R_x(θ) R_z(−φ). Both conventions are right for their own axis."
            ),
        ),
    ]


answer_key(
    ex3_4,
    factors=lambda phi, theta: [("z", -phi), ("x", theta), ("z", phi)],
    expected=lambda phi, theta: rk.rodrigues(_w(phi), theta),
    mistakes=_mistakes,
)
