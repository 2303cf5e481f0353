"""The key of the nearest rotation (:mod:`.project`): the polar factor, and the
orthonormalisations that are not the nearest."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.project import ex_project
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def gram_schmidt(M) -> np.ndarray:
    """The columns of M made orthonormal in the order x, y, z (a rotation, not the nearest)."""
    M = np.asarray(M, dtype=np.float64)
    x = M[:, 0] / np.linalg.norm(M[:, 0])
    y = M[:, 1] - (x @ M[:, 1]) * x
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


def _columns_normalised(M) -> np.ndarray:
    M = np.asarray(M, dtype=np.float64)
    return M / np.linalg.norm(M, axis=0)


def _mistakes(M):
    return [
        Mistake(
            gram_schmidt(M),
            "wrong",
            N_(
                "This is Gram–Schmidt on the columns (x first): a rotation, but not the nearest "
                "to M, it favours x. The nearest is the polar factor, from the SVD."
            ),
        ),
        Mistake(
            gram_schmidt(np.asarray(M).T).T,
            "wrong",
            N_(
                "This is Gram–Schmidt on the rows: a rotation, but not the nearest to M. The "
                "nearest is the polar factor, from the SVD."
            ),
        ),
        Mistake(
            _columns_normalised(M),
            "not_orthogonal",
            N_(
                "Normalising the columns is not enough: they are not perpendicular. Use the "
                "SVD M = U S Vᵀ."
            ),
        ),
    ]


answer_key(ex_project, expected=lambda M: rk.project_to_so3(np.array(M)), mistakes=_mistakes)
