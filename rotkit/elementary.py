"""Elementary rotations about x, y, z and their composition (Exercice 3.1, "Rotations successives").

Conventions (DESIGN.md): active rotations, right-hand rule, angles in radians. Every function
broadcasts over leading axes: an angle of shape ``(...)`` gives matrices of shape ``(..., 3, 3)``.
The matrices are the ones derived in :mod:`rotkit.sym.elementary` from the cosines of the
angles between the axes; ``tests/test_sym_vs_numeric.py`` checks them entry by entry.
"""

from __future__ import annotations

from functools import reduce

import numpy as np

from rotkit._validate import as_angle, as_rotation_matrix


def _elementary(angle, axis: int) -> np.ndarray:
    theta = as_angle(angle)
    c, s = np.cos(theta), np.sin(theta)
    R = np.zeros(theta.shape + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]  # the plane turned by a rotation about `axis`
    R[..., axis, axis] = 1.0
    R[..., i, i] = c
    R[..., j, j] = c
    R[..., i, j] = -s
    R[..., j, i] = s
    return R


def rot_x(angle) -> np.ndarray:
    """R_x(φ) = [[1, 0, 0], [0, c, −s], [0, s, c]]; ``angle`` (...) in radians → (..., 3, 3)."""
    return _elementary(angle, 0)


def rot_y(angle) -> np.ndarray:
    """R_y(φ) = [[c, 0, s], [0, 1, 0], [−s, 0, c]] (Exercice 3.1); (...) → (..., 3, 3)."""
    return _elementary(angle, 1)


def rot_z(angle) -> np.ndarray:
    """R_z(φ) = [[c, −s, 0], [s, c, 0], [0, 0, 1]]; (...) → (..., 3, 3)."""
    return _elementary(angle, 2)


def compose(*rotations, frame: str = "fixed") -> np.ndarray:
    """The rotation obtained by performing ``rotations`` in the order given.

    ``frame="fixed"``: each rotation is about the axes of the fixed frame, so the last one
    performed stands on the left, R = R_n ⋯ R_2 R_1 (slide "Rotations successives").
    ``frame="body"``: each rotation is about the axes of the body as it has been moved so far,
    and the order of the product flips, R = R_1 R_2 ⋯ R_n ("Rotation autour d'axes liés au corps").

    Each rotation is a matrix (..., 3, 3); leading axes broadcast.
    """
    if frame not in ("fixed", "body"):
        raise ValueError(f"frame: expected 'fixed' or 'body', got {frame!r}")
    if not rotations:
        raise TypeError("compose: expected at least one rotation matrix, got none")
    matrices = [as_rotation_matrix(R, f"rotations[{k}]") for k, R in enumerate(rotations)]
    if frame == "fixed":
        matrices.reverse()
    return reduce(np.matmul, matrices)


def dcm_from_frames(frame1, frame2) -> np.ndarray:
    """Direction cosine matrix R with V1 = R V2 (slide "Matrice des Cosinus directeurs").

    ``frame1`` and ``frame2`` are (..., 3, 3) matrices whose columns are the unit basis
    vectors x, y, z of frames {1} and {2}, written in one common reference. Entry (i, j) is
    the cosine between basis vector j of {2} and basis vector i of {1}: R = F1ᵀ F2. The
    passive transform is its transpose, R_p = Rᵀ (V2 = R_p V1).
    """
    f1 = as_rotation_matrix(frame1, "frame1")
    f2 = as_rotation_matrix(frame2, "frame2")
    return np.swapaxes(f1, -1, -2) @ f2
