"""The key of quaternion → matrix on Exercice 3.2 a) (:mod:`.quat_to_matrix`).

No ``factors`` for the conversions on Exercice 3.2's rotations: the given numbers are the
question, so each exercise names its own mistakes (and the kind's generic check the
transpose or the conjugate).
"""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.quat_to_matrix import ex_quat_to_matrix_3_2a
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_

OTHER_ORDER = N_(
    "This is the matrix of the two rotations in the other order (the rightmost factor acts "
    "first): convert the given numbers instead."
)
_DIAGONAL = N_("The diagonal is off by one: it is 2(λ0² + λ1²) − 1, not 2(λ0² + λ1²).")
_Q_SCALAR_LAST = N_(
    "This is the matrix of the given numbers read scalar last (λ1, λ2, λ3, λ0): the course "
    "writes Q scalar first, λ0 = cos(ϑ/2) is the first number."
)


def _mistakes(alpha, beta, q):
    R = rk.quat_to_matrix(q)
    return [
        Mistake(R.T, "inverse"),
        Mistake(rk.rot_z(alpha) @ rk.rot_y(beta), "wrong_order", OTHER_ORDER),
        Mistake(R + np.eye(3), "wrong", _DIAGONAL),
        Mistake(
            rk.quat_to_matrix(np.roll(np.asarray(q, dtype=float), 1)), "scalar_last", _Q_SCALAR_LAST
        ),
    ]


answer_key(
    ex_quat_to_matrix_3_2a,
    expected=lambda alpha, beta, q: rk.quat_to_matrix(q),
    mistakes=_mistakes,
)
