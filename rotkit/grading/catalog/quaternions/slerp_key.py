"""The key of slerp (:mod:`.slerp`): the longer arc, t and 1 − t swapped, nlerp and lerp."""

from __future__ import annotations

import math

import numpy as np

from rotkit.grading.catalog.quaternions.slerp import arc_apart, ex_slerp
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _slerp(q0, q1, t, shorter=True) -> np.ndarray:
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    if shorter and q0 @ q1 < 0:
        q1 = -q1
    omega = math.acos(max(-1.0, min(1.0, float(q0 @ q1))))
    return (math.sin((1 - t) * omega) * q0 + math.sin(t * omega) * q1) / math.sin(omega)


def _mistakes(q0, q1, t):
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    near = -q1 if q0 @ q1 < 0 else q1
    lerp = (1 - t) * q0 + t * near
    return [
        Mistake(
            _slerp(q0, q1, t, shorter=False),
            "wrong",
            N_(
                "This is the longer arc: Q0·Q1 < 0, so go to −Q1 (the same rotation as Q1) instead."
            ),
        ),
        Mistake(
            _slerp(q0, q1, 1 - t),
            "wrong_order",
            N_("This is t and 1 − t swapped: at t = 0 the path starts at Q0."),
        ),
        Mistake(
            lerp / np.linalg.norm(lerp),
            "wrong",
            N_(
                "This is the normalised linear interpolation (nlerp): it follows the same arc "
                "but not at constant speed; slerp weighs with sin((1 − t)Ω)/sin Ω and "
                "sin(tΩ)/sin Ω."
            ),
        ),
        Mistake(
            lerp,
            "not_unit",
            N_("This is the linear interpolation (1 − t)Q0 + tQ1, not normalised and not slerp."),
        ),
    ]


answer_key(
    ex_slerp,
    expected=lambda q0, q1, t: _slerp(q0, q1, t),
    mistakes=_mistakes,
    condition=lambda q0, q1, t: arc_apart(q0, q1),
)
