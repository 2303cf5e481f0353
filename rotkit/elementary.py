"""Elementary rotations about x, y, z and their composition (Exercice 3.1, "Rotations successives").

The rule of successive rotations lives here and only here: :func:`compose` for matrices,
:func:`rotation_from_factors` / :func:`successive_frames` for turns given as
``(axis, angle)``, and :func:`axis_vector` / :func:`axis_index` to read an axis name.

Conventions (docs/DESIGN.md): active rotations, right-hand rule, angles in radians. Every function
broadcasts over leading axes: an angle of shape ``(...)`` gives matrices of shape ``(..., 3, 3)``.
The matrices are the ones derived in :mod:`rotkit.sym.elementary` from the cosines of the
angles between the axes; ``tests/test_sym_vs_numeric.py`` checks them entry by entry.
"""

from __future__ import annotations

import numpy as np

from rotkit._validate import as_angle, as_axis, as_rotation_matrix

#: The coordinate axes by name, in index order.
AXIS_NAMES = ("x", "y", "z")
FRAMES = ("fixed", "body")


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


def axis_index(name: str) -> int:
    """The index 0, 1, 2 of a coordinate axis named ``"x"``, ``"y"``, ``"z"`` (any case,
    surrounding spaces ignored); ValueError for anything else."""
    key = name.strip().lower() if isinstance(name, str) else None
    if key not in AXIS_NAMES:
        raise ValueError(f"axis: expected 'x', 'y' or 'z', got {name!r}")
    return AXIS_NAMES.index(key)


def axis_vector(axis) -> np.ndarray:
    """A turn's axis as a unit float64 3-vector: a name ``"x"``/``"y"``/``"z"`` or a nonzero
    3-vector (normalised)."""
    if isinstance(axis, str):
        return np.eye(3)[axis_index(axis)]
    return as_axis(axis)


def factor_rotation(axis, angle) -> np.ndarray:
    """The rotation of one turn ``(axis, angle)``: R_x, R_y, R_z for a named axis, Rodrigues
    (10) for a vector axis. (3, 3)."""
    if isinstance(axis, str):
        return _elementary(angle, axis_index(axis))
    from rotkit.axis_angle import rodrigues  # axis_angle imports quaternions, not this module

    return rodrigues(axis, float(angle))


def _check_frame(frame: str) -> None:
    if frame not in FRAMES:
        raise ValueError(f"frame: expected 'fixed' or 'body', got {frame!r}")


def _accumulate(matrices, frame: str) -> list[np.ndarray]:
    """[I, R after 1, ..., R after n]: about fixed axes each turn multiplies on the left,
    about body axes on the right (the one statement of the rule)."""
    frames = [np.eye(3)]
    for M in matrices:
        frames.append(M @ frames[-1] if frame == "fixed" else frames[-1] @ M)
    return frames


def compose(*rotations, frame: str = "fixed") -> np.ndarray:
    """The rotation obtained by performing ``rotations`` in the order given.

    ``frame="fixed"``: each rotation is about the axes of the fixed frame, so the last one
    performed stands on the left, R = R_n ⋯ R_2 R_1 (slide "Rotations successives").
    ``frame="body"``: each rotation is about the axes of the body as it has been moved so far,
    and the order of the product flips, R = R_1 R_2 ⋯ R_n ("Rotation autour d'axes liés au corps").

    Each rotation is a matrix (..., 3, 3); leading axes broadcast.
    """
    _check_frame(frame)
    if not rotations:
        raise TypeError("compose: expected at least one rotation matrix, got none")
    matrices = [as_rotation_matrix(R, f"rotations[{k}]") for k, R in enumerate(rotations)]
    return _accumulate(matrices, frame)[-1]


def successive_frames(factors, frame: str = "fixed", *, turn=factor_rotation) -> list[np.ndarray]:
    """The frame after each turn: ``[I, R after 1, ..., R after n]``, each (3, 3).

    ``factors``: ``[(axis, angle), ...]`` in the order performed, axis a name or a 3-vector,
    angle in radians. ``frame="fixed"``: R_k = Rot_k R_(k−1); ``"body"``: R_k = R_(k−1) Rot_k.
    The last item is :func:`rotation_from_factors`. ``turn(axis, angle)`` gives each turn's
    matrix (default :func:`factor_rotation`; the grader passes a deliberately wrong one to
    rebuild a student's mistake).
    """
    _check_frame(frame)
    return _accumulate([turn(a, t) for a, t in factors], frame)


def rotation_from_factors(factors, frame: str = "fixed", *, turn=factor_rotation) -> np.ndarray:
    """The rotation of turns ``[(axis, angle), ...]`` performed in order: about fixed axes
    R = R_n ⋯ R_1, about body axes R = R_1 ⋯ R_n. (3, 3); the identity for no turn."""
    return successive_frames(factors, frame, turn=turn)[-1]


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
