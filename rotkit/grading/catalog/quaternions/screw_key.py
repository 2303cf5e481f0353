"""The key of the screw parameters (:mod:`.screw`)."""

from __future__ import annotations

import math

import numpy as np

from rotkit.grading.catalog.quaternions.screw import ex_screw
from rotkit.grading.exercises import Mistake, answer_key


def _mistakes(axis, point, theta, d, T):
    n, c = np.asarray(axis, dtype=float), np.asarray(point, dtype=float)
    t = np.asarray(T, dtype=float)[:3, 3]
    return [
        Mistake((n, c, math.degrees(theta), d), "degrees"),
        Mistake((n, c, -theta, d), "inverse"),
        Mistake((n, c, theta, -d), "wrong"),
        Mistake((n, t - d * n, theta, d), "wrong_axis"),  # u = t − d n taken for the point
    ]


answer_key(
    ex_screw,
    expected=lambda axis, point, theta, d, T: (axis, point, theta, d),
    mistakes=_mistakes,
)
