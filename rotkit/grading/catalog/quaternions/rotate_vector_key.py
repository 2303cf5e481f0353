"""The key of the vector Q {0, v} Q* (:mod:`.rotate_vector`)."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.rotate_vector import ex_quat_rotate_vector
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def sandwich(a, v, b) -> np.ndarray:
    """The vector part of a {0, v} b."""
    return rk.quat_multiply(rk.quat_multiply(a, np.concatenate([[0.0], v])), b)[1:]


ROTATE_MISTAKES = {
    "inverse": N_(
        "This is Q* {0, v} Q, the rotation by −ϑ: the conjugate goes on the right, "
        "v' = Q {0, v} Q*."
    ),
    "wrong": N_("The second factor is Q again: it must be the conjugate Q* = {λ0, −λ}."),
    "scalar_last": N_("This reads the given Q scalar last: its first number is λ0 (scalar first)."),
}


def _mistakes(q, v):
    q, v = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
    qc = rk.quat_conjugate(q)
    last = np.roll(q, 1)  # the given numbers read scalar last
    wrong = {
        "inverse": sandwich(qc, v, q),
        "wrong": sandwich(q, v, q),
        "scalar_last": sandwich(last, v, rk.quat_conjugate(last)),
    }
    return [Mistake(wrong[code], code, message) for code, message in ROTATE_MISTAKES.items()]


answer_key(
    ex_quat_rotate_vector,
    expected=lambda q, v: sandwich(
        np.asarray(q, dtype=float), np.asarray(v, dtype=float), rk.quat_conjugate(q)
    ),
    mistakes=_mistakes,
)
