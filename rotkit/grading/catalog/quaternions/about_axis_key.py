"""The key of Exercice 3.5 (:mod:`.about_axis`).

No ``factors``: the exercise names its own mistakes (the factors in the other order, the full
angles), and the quaternion kind's generic check the conjugate and the scalar-last reading.
"""

from __future__ import annotations

import math

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.about_axis import ex3_5
from rotkit.grading.catalog.quaternions.common import quaternion
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def ex3_5_axis(phi) -> np.ndarray:
    """The axis of Exercice 3.5 in this course: w = (cos φ, sin φ, 0) = R_z(φ) x̂."""
    return np.array([math.cos(phi), math.sin(phi), 0.0])


def _mistakes(phi, theta):
    qz, qx, qz_back = (
        quaternion([0, 0, 1], phi),
        quaternion([1, 0, 0], theta),
        quaternion([0, 0, 1], -phi),
    )
    m = rk.quat_multiply
    right = m(qz, m(qx, qz_back))
    full = [
        np.array([math.cos(a), *(math.sin(a) * np.asarray(e))])
        for e, a in (([0, 0, 1], phi), ([1, 0, 0], theta), ([0, 0, 1], -phi))
    ]
    return [
        Mistake(
            m(qz_back, m(qx, qz)),
            "wrong_order",
            N_(
                "This is Q_z(−φ) Q_x(ϑ) Q_z(φ), the factors in the other order: it turns about "
                "(cos φ, −sin φ, 0), not about w (erratum 3). The rightmost factor acts first."
            ),
        ),
        Mistake(rk.quat_conjugate(right), "inverse"),
        Mistake(
            m(full[0], m(full[1], full[2])),
            "half_angle",
            N_(
                "Each elementary quaternion has the full angle: (11b') takes the half angle, "
                "{cos(ϑ/2), sin(ϑ/2) n}."
            ),
        ),
        Mistake(np.roll(right, -1), "scalar_last"),
    ]


answer_key(
    ex3_5,
    expected=lambda phi, theta: quaternion(ex3_5_axis(phi), theta),
    mistakes=_mistakes,
)
