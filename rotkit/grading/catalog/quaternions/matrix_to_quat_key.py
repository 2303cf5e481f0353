"""The key of matrix → quaternion on Exercice 3.2 b) (:mod:`.matrix_to_quat`)."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.matrix_to_quat import ex_matrix_to_quat_3_2b
from rotkit.grading.catalog.quaternions.quat_to_matrix_key import OTHER_ORDER
from rotkit.grading.exercises import Mistake, answer_key


def _mistakes(alpha, beta, R):
    q = rk.quat_from_matrix(np.asarray(R))
    return [
        Mistake(np.roll(q, -1), "scalar_last"),
        Mistake(rk.quat_conjugate(q), "inverse"),
        Mistake(rk.quat_from_matrix(rk.rot_y(alpha) @ rk.rot_z(beta)), "wrong_order", OTHER_ORDER),
    ]


answer_key(
    ex_matrix_to_quat_3_2b,
    expected=lambda alpha, beta, R: rk.quat_from_matrix(np.asarray(R)),
    mistakes=_mistakes,
)
