"""The key of the quaternion of a half turn (:mod:`.half_turn`): what the slide's sgn formula
gives there.

``generic=False``: a half turn is its own inverse (its conjugate is −q, the same rotation).
"""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.half_turn import ex_matrix_to_quat_half_turn
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_

_SGN = N_(
    "This is what the slide's sgn formula gives at ϑ = 180°: λ0 = 0 and the differences "
    "r32 − r23, r13 − r31, r21 − r12 are all 0, so their signs carry no information (erratum "
    "6). Take the largest of λ0², λ1², λ2², λ3² from the diagonal first, then the others "
    "from the off-diagonal sums."
)


def _mistakes(axis, R):
    R = np.asarray(R, dtype=float)
    q = rk.quat_from_matrix(R)
    return [
        Mistake(rk.textbook.quat_from_matrix_sgn(R), "not_unit", _SGN),
        Mistake(np.abs(q), "wrong_axis", _SGN),  # sgn(0) read as +1
        Mistake(np.roll(q, -1), "scalar_last"),
    ]


answer_key(
    ex_matrix_to_quat_half_turn,
    expected=lambda axis, R: rk.quat_from_matrix(np.asarray(R, dtype=float)),
    mistakes=_mistakes,
    generic=False,
)
