"""The key of the frame of a quaternion turned by hand (:mod:`.quat_frame`): the frame of Q,
and its known wrong frames (Q read scalar last, the angle halved or doubled, the conjugate),
told within the exercise's angle."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.quat_frame import ex_quat_turn_frame
from rotkit.grading.checks import FRAME_CLOSE, FRAME_WITHIN, geodesic_angle
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_

_SCALAR_LAST = N_(
    "This is the frame of the given numbers read scalar last (λ1, λ2, λ3, λ0): the course "
    "writes Q scalar first, λ0 = cos(ϑ/2) is the first number."
)
_CONJUGATE = N_(
    "This is the frame of the conjugate Q*, the inverse rotation: the axis is λ/‖λ‖ and the "
    "turn is counter-clockwise seen from its tip."
)
_HALF = N_(
    "The frame is turned by half the angle: λ0 = cos(ϑ/2), so ϑ = 2 arccos λ0 (eq. 11b), not "
    "arccos λ0."
)
_DOUBLE = N_(
    "The frame is turned by twice the angle: 2 arccos λ0 is already ϑ itself (eq. 11b), do "
    "not double it again."
)


def _mistakes(q):
    q = np.asarray(q, dtype=np.float64)
    axis, theta = rk.quat_to_axis_angle(q)
    return [
        Mistake(rk.quat_to_matrix(np.roll(q, 1)), "scalar_last", _SCALAR_LAST),
        Mistake(rk.quat_to_matrix(q).T, "inverse", _CONJUGATE),
        Mistake(rk.rodrigues(axis, float(theta) / 2), "half_angle", _HALF),
        Mistake(rk.rodrigues(axis, 2 * float(theta)), "half_angle", _DOUBLE),
    ]


def _away_from_the_start(q) -> bool:
    """The untouched frame (the identity) is far from the answer and from every mistake."""
    far = FRAME_CLOSE * FRAME_WITHIN + np.radians(5)
    frames = [rk.quat_to_matrix(q)] + [m.answer for m in _mistakes(q)]
    return all(geodesic_angle(R, np.eye(3)) > far for R in frames)


answer_key(
    ex_quat_turn_frame,
    expected=lambda q: rk.quat_to_matrix(q),
    mistakes=_mistakes,
    condition=_away_from_the_start,
)
