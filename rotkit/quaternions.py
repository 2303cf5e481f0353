"""Unit quaternions as rotations (eqs. 11a–11g, "Passage entre quaternions et matrice").

Conventions (docs/DESIGN.md): scalar first, q = (λ0, λ1, λ2, λ3) = λ0 + iλ1 + jλ2 + kλ3 with
Hamilton's rules i² = j² = k² = ijk = −1; λ0 = cos(θ/2), (λ1, λ2, λ3) = sin(θ/2) n (11b');
q and −q are the same rotation, and the canonical form returned here has λ0 ≥ 0 (where
λ0 = 0 exactly, the first nonzero of λ1, λ2, λ3 is made positive). Q_M Q_L applies Q_L
first (11g). Shapes: quaternions (..., 4), vectors (..., 3), matrices (..., 3, 3), angles
(...); leading axes broadcast. The formulas are those derived in :mod:`rotkit.sym.quaternions`
and are checked against them in ``tests/test_sym_vs_numeric.py``.
"""

from __future__ import annotations

import numpy as np

from rotkit._blocks import blockwise, columns
from rotkit._validate import (
    Refused,
    as_angle,
    as_axis,
    as_quaternion,
    as_rotation_matrix,
    as_vectors,
    require_unit_norms,
)

#: Axis returned where the angle is 0 and the axis is undefined.
DEFAULT_AXIS = np.array([1.0, 0.0, 0.0])


def canonical(q) -> np.ndarray:
    """The representative of ±q with λ0 ≥ 0 (ties at λ0 = 0: first nonzero λi > 0). (..., 4)."""
    return _canonical(as_quaternion(q, unit=False))


def _canonical(q: np.ndarray) -> np.ndarray:
    # The sign is taken from the first nonzero component, scalar first.
    nonzero = q != 0.0
    first = np.argmax(nonzero, axis=-1)[..., None]
    lead = np.take_along_axis(q, first, axis=-1)
    return np.where(lead < 0.0, -q, q)


def quat_from_axis_angle(axis, angle) -> np.ndarray:
    """(11b'): λ0 = cos(θ/2), λ = sin(θ/2) n. ``axis`` (..., 3) is normalised; → (..., 4).

    The result is not made canonical: θ and θ + 2π give q and −q (360° gives −1), as in
    the lecture.
    """
    n = as_axis(axis)
    half = 0.5 * as_angle(angle)
    half, n = np.broadcast_arrays(half[..., None], n)
    return np.concatenate([np.cos(half[..., :1]), np.sin(half) * n], axis=-1)


def quat_to_axis_angle(q) -> tuple[np.ndarray, np.ndarray]:
    """Axis (..., 3) and angle (...) ∈ [0, π] of a unit quaternion (inverse of 11b').

    θ = 2·atan2(‖λ‖, |λ0|), accurate to machine precision over the whole range, unlike
    θ = 2·arccos(λ0), which loses half the digits near 0. At θ = 0 the axis is undefined and
    ``DEFAULT_AXIS`` (x) is returned; at θ = π the axis of the canonical q is returned.
    """
    q = _canonical(as_quaternion(q))
    vector = q[..., 1:]
    # Scaled by its largest component first: the squares of a vector part of 1e-162 (an angle
    # of 2e-162) would underflow, and the axis would come out of unit length.
    scale = np.max(np.abs(vector), axis=-1, keepdims=True)
    rotating = scale > 0.0
    scaled = vector / np.where(rotating, scale, 1.0)
    scaled_norm = np.linalg.norm(scaled, axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2((scale * scaled_norm)[..., 0], q[..., 0])
    axis = np.where(rotating, scaled / np.where(rotating, scaled_norm, 1.0), DEFAULT_AXIS)
    return axis, angle


def quat_multiply(q_m, q_l) -> np.ndarray:
    """Q_M Q_L = {μ0λ0 − μᵀλ, μ0λ + λ0μ + μ × λ} (11g): the rotation Q_L, then Q_M.

    Any quaternions (not only unit ones), (..., 4) each, broadcast; → (..., 4).
    """
    m = as_quaternion(q_m, "q_m", unit=False)
    l = as_quaternion(q_l, "q_l", unit=False)
    return blockwise(_multiply_rows, [(m, 1), (l, 1)], (4,))


def _multiply_rows(m: np.ndarray, l: np.ndarray, out: np.ndarray) -> None:
    m0, m1, m2, m3 = m.T
    l0, l1, l2, l3 = l.T
    out[:, 0] = m0 * l0 - m1 * l1 - m2 * l2 - m3 * l3
    out[:, 1] = m0 * l1 + l0 * m1 + m2 * l3 - m3 * l2
    out[:, 2] = m0 * l2 + l0 * m2 + m3 * l1 - m1 * l3
    out[:, 3] = m0 * l3 + l0 * m3 + m1 * l2 - m2 * l1


def quat_conjugate(q) -> np.ndarray:
    """Q* = {λ0, −λ}: the inverse rotation for a unit quaternion. (..., 4) → (..., 4)."""
    q = as_quaternion(q, unit=False)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_to_matrix(q) -> np.ndarray:
    """Direction cosine matrix of a unit quaternion (slide "Passage entre quaternions et matrice").

    R = [[2(λ0²+λ1²)−1, 2(λ1λ2−λ0λ3), 2(λ1λ3+λ0λ2)],
         [2(λ1λ2+λ0λ3), 2(λ0²+λ2²)−1, 2(λ2λ3−λ0λ1)],
         [2(λ1λ3−λ0λ2), 2(λ2λ3+λ0λ1), 2(λ0²+λ3²)−1]],  (..., 4) → (..., 3, 3).
    """
    q = as_vectors(q, 4, "q", finite=False)  # NaN and ∞ fail the unit check of the blocks
    try:
        return blockwise(_matrix_rows, [(q, 1)], (3, 3))
    except Refused:
        as_quaternion(q)  # raises the error of the full check, over the whole batch
        raise


def _matrix_rows(q: np.ndarray, out: np.ndarray) -> None:
    w, x, y, z = columns(q)
    # The unit check is made here, on the ‖q‖² that renormalises (no pass of its own).
    norm2 = w * w + x * x + y * y + z * z
    require_unit_norms(norm2)
    # 2(λ0² + λ1²) − 1 = 1 − 2(λ2² + λ3²) on the unit sphere (11c); with the factor 2/‖q‖²
    # folded into one side of every product, the matrix is that of q/‖q‖.
    scale = 2.0 / norm2
    x2, y2, z2 = x * scale, y * scale, z * scale
    xx, yy, zz, xy, xz, yz = x * x2, y * y2, z * z2, x * y2, x * z2, y * z2
    wx, wy, wz = w * x2, w * y2, w * z2
    # The nine entries are made as contiguous rows, then written out in one transposing copy
    # (faster than nine strided writes into the (m, 3, 3) block).
    R = np.empty((9, len(q)))
    np.subtract(1.0, yy + zz, out=R[0])
    np.subtract(xy, wz, out=R[1])
    np.add(xz, wy, out=R[2])
    np.add(xy, wz, out=R[3])
    np.subtract(1.0, xx + zz, out=R[4])
    np.subtract(yz, wx, out=R[5])
    np.subtract(xz, wy, out=R[6])
    np.add(yz, wx, out=R[7])
    np.subtract(1.0, xx + yy, out=R[8])
    out.reshape(-1, 9)[:] = R.T


def quat_from_matrix(R) -> np.ndarray:
    """Canonical unit quaternion (λ0 ≥ 0) of a rotation matrix (..., 3, 3) → (..., 4).

    Robust over all of SO(3) (erratum 6 of docs/DESIGN.md): the slide's λ0 = ½√(tr R + 1) with
    sgn(…) signs fails near θ = π, where λ0 → 0 and the signs are those of ≈ 0. Here the
    component of largest magnitude is computed from the diagonal, 4λi² = 1 ± r11 ± r22 ± r33,
    and the three others from the off-diagonal sums and differences divided by 4λi
    (the branches of :func:`rotkit.sym.quaternions.quat_from_matrix_branches`).
    """
    return blockwise(_from_matrix_rows, [(as_rotation_matrix(R), 2)], (4,))


def _from_matrix_rows(R: np.ndarray, out: np.ndarray) -> None:
    out[:] = _canonical(_scaled_quaternions(R))
    out /= np.sqrt(np.einsum("ni,ni->n", out, out))[:, None]


def _scaled_quaternions(R: np.ndarray) -> np.ndarray:
    """Rows (m, 3, 3) of rotations → (m, 4): 4λi·q for the i of largest |λi| (the branch of
    :func:`quat_from_matrix`), a multiple of the quaternion of either sign, still to be
    normalised."""
    (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = columns(R)
    # Row i: 4λiλ0, 4λiλ1, 4λiλ2, 4λiλ3 (its own entry i is 4λi² = 1 ± r11 ± r22 ± r33).
    branches = np.empty((4, 4, len(R)))
    d32, d13, d21 = r32 - r23, r13 - r31, r21 - r12
    s12, s13, s23 = r12 + r21, r13 + r31, r23 + r32
    plus, minus = 1.0 + r33, 1.0 - r33
    branches[0] = (plus + (r11 + r22), d32, d13, d21)
    branches[1] = (d32, minus + (r11 - r22), s12, s13)
    branches[2] = (d13, s12, minus - (r11 - r22), s23)
    branches[3] = (d21, s13, s23, plus - (r11 + r22))
    # The largest 4λi² is at least 1 (the four sum to 4), and so a safe divisor.
    best = np.argmax(np.einsum("iin->in", branches), axis=0)
    return np.take_along_axis(branches, best[None, None, :], axis=0)[0].T


def quat_rotate(q, v) -> np.ndarray:
    """The vector v rotated by the unit quaternion q: the vector part of Q v Q*. → (..., 3).

    Computed as v + 2λ0 (λ × v) + 2 λ × (λ × v), the expansion of Q v Q* for ‖q‖ = 1;
    q (..., 4) and v (..., 3) broadcast.
    """
    q = as_vectors(q, 4, "q", finite=False)  # NaN and ∞ fail the unit check of the blocks
    v = as_vectors(v, 3, "v")
    try:
        return blockwise(_rotate_rows, [(q, 1), (v, 1)], (3,))
    except Refused:
        as_quaternion(q)  # raises the error of the full check, over the whole batch
        raise


def _rotate_rows(q: np.ndarray, v: np.ndarray, out: np.ndarray) -> None:
    norm2 = np.einsum("ni,ni->n", q, q)
    require_unit_norms(norm2)
    w, x, y, z = columns(q)
    a, b, c = columns(v)
    # t = 2 λ × v / ‖q‖²: the factor 2/‖q‖² makes it the rotation by q/‖q‖.
    scale = 2.0 / norm2
    tx, ty, tz = (y * c - z * b) * scale, (z * a - x * c) * scale, (x * b - y * a) * scale
    out[:, 0] = a + w * tx + (y * tz - z * ty)
    out[:, 1] = b + w * ty + (z * tx - x * tz)
    out[:, 2] = c + w * tz + (x * ty - y * tx)


def slerp(q0, q1, t) -> np.ndarray:
    """Spherical linear interpolation from q0 (t = 0) to q1 (t = 1) along the shorter arc.

    q0, q1 unit quaternions (..., 4); t (...) any real (0..1 interpolates); → (..., 4) unit.
    q1 is flipped to −q1 where q0·q1 < 0, so the path is the shorter rotation; where the
    two are nearly equal, the normalised linear interpolation is used (no division by ≈0).
    """
    a = as_quaternion(q0, "q0")
    b = as_quaternion(q1, "q1")
    t = as_angle(t, "t")[..., None]
    dot = np.sum(a * b, axis=-1, keepdims=True)
    b = np.where(dot < 0.0, -b, b)
    dot = np.abs(dot)
    omega = np.arccos(np.clip(dot, -1.0, 1.0))
    sin_omega = np.sin(omega)
    near = sin_omega < 1e-9
    safe = np.where(near, 1.0, sin_omega)
    wa = np.where(near, 1.0 - t, np.sin((1.0 - t) * omega) / safe)
    wb = np.where(near, t, np.sin(t * omega) / safe)
    q = wa * a + wb * b
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


#: Below this angle, sin(θ/2)/θ is taken from its Taylor series (first omitted term θ⁶/322560).
SERIES_ANGLE = 1e-4


def quat_exp(rotvec) -> np.ndarray:
    """Exp(v) = {cos(θ/2), sin(θ/2) v/θ}, θ = ‖v‖: the unit quaternion of a rotation vector
    v = θ n (beyond the slides), (..., 3) → (..., 4).

    The quaternion exponential of the pure quaternion {0, v/2}: since {0, n}² = −1 for a unit
    n, its series sums to cos(θ/2) + sin(θ/2) n (:func:`rotkit.sym.quat_exp_derivation`), the
    quaternion of (11b') for the rotation :func:`rotkit.so3_exp` makes of v. Capital Exp is
    the map from rotation vectors (Solà, "Quaternion kinematics for the error-state Kalman
    filter", 2017, §4.3; Modern Robotics §3.2.3.3 for SO(3)). sin(θ/2)/θ comes from its series
    near θ = 0, so Exp(0) = {1, 0, 0, 0} exactly and a tiny v gives {1, v/2} to full precision.
    Not made canonical: θ > π gives λ0 < 0, as the lecture's (11b') does.
    """
    return blockwise(_exp_rows, [(as_vectors(rotvec, 3, "rotvec"), 1)], (4,))


def _exp_rows(v: np.ndarray, out: np.ndarray) -> None:
    # (the fastest of the forms measured, December 2026: this kernel is SciPy's speed only
    # just) θ² as a matrix-vector product, the outputs written column by column: a broadcast
    # multiply into the strided out[:, 1:] took twice as long
    theta = np.sqrt(np.square(v) @ _ONES3)
    half = 0.5 * theta
    np.cos(half, out=out[:, 0])
    # sin(θ/2)/θ, from its series ½ (1 − θ²/24 + θ⁴/1920 − …) below SERIES_ANGLE
    half_sinc = np.sin(half, out=half)
    half_sinc /= np.maximum(theta, SERIES_ANGLE)
    if theta.min(initial=np.inf) < SERIES_ANGLE:
        small = theta < SERIES_ANGLE
        t2 = theta[small] ** 2
        half_sinc[small] = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0
    for k in range(3):
        np.multiply(v[:, k], half_sinc, out=out[:, k + 1])


_ONES3 = np.ones(3)


def quat_log(q) -> np.ndarray:
    """Log(q) = θ n with θ ∈ [0, π]: the rotation vector of a unit quaternion (beyond the
    slides), (..., 4) → (..., 3); the inverse of :func:`quat_exp`.

    q and −q are the same rotation, so q is made canonical (λ0 ≥ 0) first; then
    θ = 2·atan2(‖λ‖, λ0) ∈ [0, π] and v = θ λ/‖λ‖. Without that step, q with λ0 < 0 gives
    ‖v‖ = 2π − θ > π about −n: the same rotation, not the principal logarithm. The
    quaternion logarithm proper, log q = {0, θ n/2}, is half of it. At θ = π (λ0 = 0) v and
    −v are both logarithms; the one of the canonical quaternion is returned (as
    :func:`rotkit.so3_log` does). Near θ = 0, θ/‖λ‖ = 2 atan2(s, c)/s is taken from its series
    (s = ‖λ‖, c = λ0), so Log(1) = 0 and Log({1, v/2}) = v to full precision.
    """
    q = _canonical(as_quaternion(q))
    vector = q[..., 1:]
    s = np.sqrt(np.einsum("...i,...i->...", vector, vector))
    c = q[..., 0]
    small = s < 1e-8
    safe = np.where(small, 1.0, s)
    # 2 atan2(s, c)/s = (2/c)(1 − s²/(3c²) + …) for s ≪ c
    factor = np.where(small, 2.0 / np.where(small, c, 1.0), 2.0 * np.arctan2(s, c) / safe)
    return factor[..., None] * vector


def quat_distance(q1, q2) -> np.ndarray:
    """The angle of the rotation between two orientations, (..., 4), (..., 4) → (...), in
    [0, π] (beyond the slides): ‖Log(q1* ⊗ q2)‖ = 2·acos|q1·q2|, the geodesic distance
    on SO(3), equal to ‖log(R1ᵀR2)‖ of :func:`rotkit.so3_log`.

    The absolute value is q ≡ −q: without it, q2 and −q2 (one orientation) would be θ and
    2π − θ away. Computed as 2·atan2(‖vec(q1* ⊗ q2)‖, |q1·q2|), which keeps its digits near 0
    and near π where acos is flat.
    """
    a = as_quaternion(q1, "q1")
    b = as_quaternion(q2, "q2")
    relative = quat_multiply(quat_conjugate(a), b)
    s = np.sqrt(np.einsum("...i,...i->...", relative[..., 1:], relative[..., 1:]))
    return 2.0 * np.arctan2(s, np.abs(relative[..., 0]))
