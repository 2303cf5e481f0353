"""Input checks shared by the numeric kernels.

Every public kernel passes its arguments through one of these functions, so a wrong shape,
a string, a NaN, a zero axis, a matrix that is not a rotation or a quaternion far from unit
is refused with a message that says what was expected and what came, instead of being
turned into garbage further down.
"""

from __future__ import annotations

import numpy as np

from rotkit._blocks import blockwise, columns

#: The course's one tolerance (absolute): what float64 hand work reaches, and what rounding
#: to three decimals does not. Every other module imports it from here.
TOL = 1e-6
#: Tolerance on ‖RᵀR − I‖ (largest entry) and on |det R − 1| for a matrix to count as a rotation.
ORTHOGONALITY_TOL = TOL
#: Tolerance on | ‖q‖ − 1 | for a quaternion to count as a rotation.
UNIT_TOL = TOL
#: An axis shorter than this cannot be normalised and is refused.
MIN_AXIS_NORM = 1e-12


def as_float_array(value, name: str, *, finite: bool = True) -> np.ndarray:
    """``value`` as a float64 array, refusing what is not real-valued or not finite.

    ``finite=False`` leaves NaN and ∞ to the caller, for a kernel whose own check of the
    batch already fails on them (the unit norm of a quaternion), so that the batch is not
    read once more only for them.
    """
    if isinstance(value, (str, bytes)) or value is None:
        raise TypeError(f"{name}: expected real numbers, got {type(value).__name__} {value!r:.60}")
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise TypeError(
            f"{name}: expected real numbers (a number, list or array), "
            f"got {type(value).__name__} that cannot be read as float ({error})"
        ) from None
    if finite and not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: expected finite numbers, got NaN or infinity in {array!r:.80}")
    return array


def as_angle(angle, name: str = "angle") -> np.ndarray:
    """An angle in radians, any shape ``(...)``."""
    return as_float_array(angle, name)


def as_vectors(value, size: int = 3, name: str = "vector", *, finite: bool = True) -> np.ndarray:
    """An array of shape ``(..., size)`` (``finite`` as in :func:`as_float_array`)."""
    array = as_float_array(value, name, finite=finite)
    if array.ndim == 0 or array.shape[-1] != size:
        raise ValueError(f"{name}: expected shape (..., {size}), got shape {array.shape}")
    return array


def as_axis(axis, name: str = "axis") -> np.ndarray:
    """A direction of shape ``(..., 3)``, returned normalised to unit length.

    A non-unit axis is accepted and normalised (a rotation "about [1, 1, 0]" is meant as
    about its direction); an axis shorter than ``MIN_AXIS_NORM`` has no direction and is refused.
    """
    array = as_vectors(axis, 3, name)
    norm = np.linalg.norm(array, axis=-1, keepdims=True)
    if np.any(norm < MIN_AXIS_NORM):
        raise ValueError(
            f"{name}: expected a nonzero direction, got a vector of norm {float(norm.min()):.3g}"
        )
    return array / norm


def as_rotation_matrix(matrix, name: str = "R", tol: float = ORTHOGONALITY_TOL) -> np.ndarray:
    """A stack of rotation matrices ``(..., 3, 3)``: orthogonal with det +1 within ``tol``."""
    array = as_float_array(matrix, name)
    if array.ndim < 2 or array.shape[-2:] != (3, 3):
        raise ValueError(
            f"{name}: expected a rotation matrix of shape (..., 3, 3), got shape {array.shape}"
        )
    defects = blockwise(_rotation_defects, [(array, 2)], (2,))
    worst = float(defects[..., 0].max(initial=0.0))
    if worst > tol:
        raise ValueError(
            f"{name}: expected an orthogonal matrix (RᵀR = I within {tol:g}), "
            f"got max |RᵀR − I| = {worst:.3g}"
        )
    det = defects[..., 1]
    if np.any(det < 0):
        raise ValueError(
            f"{name}: expected a rotation (det = +1), got det = {float(det.min()):.6g}: "
            "a reflection is not a rotation"
        )
    return array


def _rotation_defects(R: np.ndarray, out: np.ndarray) -> None:
    """Rows (m, 3, 3) → ``out`` (m, 2): max |RᵀR − I| and det R."""
    r = columns(R)  # r[i, j] is the entry (i, j) of every matrix of the block
    # (RᵀR)_jk = column j · column k: the three norms, then the three products off the diagonal.
    c0, c1, c2 = r[:, 0], r[:, 1], r[:, 2]
    gram = np.empty((6, len(R)))
    for row, (a, b) in enumerate([(c0, c0), (c1, c1), (c2, c2), (c0, c1), (c0, c2), (c1, c2)]):
        np.einsum("in,in->n", a, b, out=gram[row])
    gram[:3] -= 1.0
    np.abs(gram).max(axis=0, out=out[:, 0])
    (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = r
    out[:, 1] = r11 * (r22 * r33 - r23 * r32) - r12 * (r21 * r33 - r23 * r31)
    out[:, 1] += r13 * (r21 * r32 - r22 * r31)


def as_quaternion(q, name: str = "q", unit: bool = True, tol: float = UNIT_TOL) -> np.ndarray:
    """A stack of scalar-first quaternions ``(..., 4)``.

    With ``unit=True`` (a quaternion meant as a rotation) the norm must be 1 within ``tol``
    and the result is renormalised; with ``unit=False`` any finite quaternion is accepted.
    """
    array = as_vectors(q, 4, name)
    if unit:
        norm2 = np.einsum("...i,...i->...", array, array)
        if not unit_norms(norm2, tol):
            worst = float(np.abs(np.sqrt(norm2) - 1.0).max())
            raise ValueError(
                f"{name}: expected a unit quaternion (‖q‖ = 1 within {tol:g}, eq. 11c), "
                f"got ‖q‖ off by {worst:.3g}"
            )
        array = array / np.sqrt(norm2)[..., None]
    return array


def unit_norms(norm2: np.ndarray, tol: float = UNIT_TOL) -> bool:
    """Whether every ‖q‖ = √``norm2`` is 1 within ``tol`` (False if one is NaN).

    Compared on the squares, (1 − tol)² ≤ ‖q‖² ≤ (1 + tol)²: two reductions and no square
    root over the batch. The one criterion of :func:`as_quaternion` and of the kernels that
    check their blocks themselves (:class:`Refused`).
    """
    return bool(
        norm2.min(initial=1.0) >= (1.0 - tol) ** 2 and norm2.max(initial=1.0) <= (1.0 + tol) ** 2
    )


class Refused(Exception):
    """Raised by a block kernel whose block fails the check it makes in passing.

    A kernel that needs ‖q‖² anyway (to renormalise) checks it block by block instead of in
    a pass of its own before; on a refusal its caller runs the full check over the whole
    batch, which raises the error the user reads (the same as if it had run first).
    """


def require_unit_norms(norm2: np.ndarray) -> None:
    """Raise :class:`Refused` unless :func:`unit_norms` accepts ``norm2`` (within ``UNIT_TOL``)."""
    if not unit_norms(norm2):
        raise Refused


def as_transform(matrix, name: str = "T", tol: float = ORTHOGONALITY_TOL) -> np.ndarray:
    """A stack of homogeneous transforms ``(..., 4, 4)`` = [[R, t], [0 0 0 1]] (eq. 12)."""
    array = as_float_array(matrix, name)
    if array.ndim < 2 or array.shape[-2:] != (4, 4):
        raise ValueError(
            f"{name}: expected a homogeneous transform of shape (..., 4, 4), "
            f"got shape {array.shape}"
        )
    bottom = array[..., 3, :]
    worst = float(np.abs(bottom - [0.0, 0.0, 0.0, 1.0]).max(initial=0.0))
    if worst > tol:
        raise ValueError(f"{name}: expected the last row [0, 0, 0, 1], off by {worst:.3g}")
    as_rotation_matrix(array[..., :3, :3], f"{name}[:3, :3]", tol)
    return array
