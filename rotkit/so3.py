"""SO(3) as a group you move on: exp, log, and the way back onto it (beyond the slides).

Named after the rotation group SO(3) and its Lie algebra so(3) (the skew matrices [v]×):
everything here maps between the two, or brings a matrix or quaternion that has drifted off
the group (numerical integration, rounding) back onto it.

- :func:`so3_exp`: rotation vector v = θ n (..., 3) → R = exp([v]×) (..., 3, 3). This is
  Rodrigues (10) read as a matrix exponential, exp(θ[n]×) = I + sin θ [n]× + (1 − cos θ)[n]×²
  (Cayley–Hamilton: [n]×³ = −[n]× for a unit n; derived in :mod:`rotkit.sym.kinematics`).
- :func:`so3_log`: R → v with ‖v‖ = θ ∈ [0, π], the inverse of (11) times θ.
- :func:`vee`: the inverse of :func:`rotkit.skew`, [v]× → v.
- :func:`project_to_so3`: the nearest rotation to any 3×3 matrix (SVD, det forced to +1).
- :func:`quat_normalize`: q/‖q‖, the quaternion's way back to the unit sphere.

Conventions (docs/DESIGN.md): active rotations, right-hand rule, radians; quaternions scalar first.
"""

from __future__ import annotations

import numpy as np

from rotkit._blocks import blockwise, columns
from rotkit._validate import MIN_AXIS_NORM, as_float_array, as_quaternion, as_vectors
from rotkit.axis_angle import axis_angle
from rotkit.quaternions import _matrix_rows

#: Below this angle, sin θ/θ and (1 − cos θ)/θ² are taken from their Taylor series
#: (the first omitted term, θ⁶/5040, is below 1e-28 there).
SERIES_ANGLE = 1e-4


def _exp_coefficients(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A = sin θ/θ, B = (1 − cos θ)/θ² and cos θ, exact to rounding at every θ ≥ 0, even 0.

    From the tangent of the half angle, τ = tan(θ/2), and p = cos²(θ/2) = 1/(1 + τ²):
    sin θ = 2τp, 1 − cos θ = 2τ²p (no cancellation at small θ), cos θ = (1 − τ²)p. One
    transcendental call, not the two of sin and cos: they are most of the time of
    :func:`so3_exp`. No pole is met: θ/2 is never a float exactly at π/2 + kπ, and at θ = π
    itself τ = 1.6e16, p = 4e-33 give sin θ = 1.2e-16, cos θ = −1 (as np.sin, np.cos do).
    """
    tau = np.tan(0.5 * theta)
    tau2 = tau * tau
    p = 1.0 / (1.0 + tau2)
    # Below SERIES_ANGLE the quotients are replaced by the series; the floor keeps them finite.
    safe = np.maximum(theta, SERIES_ANGLE)
    a = 2.0 * tau * p / safe
    b = a * tau / safe
    small = theta < SERIES_ANGLE
    if small.any():
        t2 = theta[small] ** 2
        a[small] = 1.0 - t2 / 6.0 + t2 * t2 / 120.0
        b[small] = 0.5 - t2 / 24.0 + t2 * t2 / 720.0
    return a, b, (1.0 - tau2) * p


def so3_exp(rotvec) -> np.ndarray:
    """R = exp([v]×) for rotation vectors v = θ n, (..., 3) → (..., 3, 3) (beyond the slides).

    Rodrigues (10) with the axis and angle folded into v: R = I + A [v]× + B [v]×², with
    A = sin θ/θ and B = (1 − cos θ)/θ², θ = ‖v‖. The coefficients come from their series near
    θ = 0, so exp(0) = I exactly and a tiny v gives I + [v]× to full relative precision (no
    division by ‖v‖, no undefined axis). Equals ``rodrigues(v/‖v‖, ‖v‖)`` and SciPy's
    ``Rotation.from_rotvec(v).as_matrix()``; checked against ``scipy.linalg.expm`` in the tests.
    """
    return blockwise(_exp_rows, [(as_vectors(rotvec, 3, "rotvec"), 1)], (3, 3))


def _exp_rows(v: np.ndarray, out: np.ndarray) -> None:
    # [v]×² = v vᵀ − θ² I, so R = cos θ I + B v vᵀ + A [v]× entry by entry (no 3×3 products).
    x, y, z = columns(v)
    theta = np.sqrt(x * x + y * y + z * z)
    a, b, c = _exp_coefficients(theta)
    ax, ay, az = a * x, a * y, a * z
    bx, by = b * x, b * y
    bxy, bxz, byz = bx * y, bx * z, by * z
    # The nine entries are made as contiguous rows, then written out in one transposing copy
    # (faster than nine strided writes into the (m, 3, 3) block).
    R = np.empty((9, len(v)))
    np.add(c, bx * x, out=R[0])
    np.subtract(bxy, az, out=R[1])
    np.add(bxz, ay, out=R[2])
    np.add(bxy, az, out=R[3])
    np.add(c, by * y, out=R[4])
    np.subtract(byz, ax, out=R[5])
    np.subtract(bxz, ay, out=R[6])
    np.add(byz, ax, out=R[7])
    np.add(c, b * z * z, out=R[8])
    out.reshape(-1, 9)[:] = R.T


def so3_log(R) -> np.ndarray:
    """The rotation vector v = θ n of rotation matrices, (..., 3, 3) → (..., 3), ‖v‖ ∈ [0, π].

    The principal logarithm: [v]× = log R (beyond the slides; (11) gives n and θ, this is their
    product). Computed from :func:`rotkit.axis_angle` (through the quaternion, robust at every
    angle), so it keeps its digits near θ = 0 (where v → 0 and the axis of (11) is 0/0) and
    near θ = π. At θ = π, v and −v are both logarithms; the one of the canonical quaternion
    is returned. ``so3_exp(so3_log(R)) == R`` for every rotation, and
    ``so3_log(so3_exp(v)) == v`` for ‖v‖ < π. A matrix that is not a rotation is refused.
    """
    axis, angle = axis_angle(R)
    return axis * angle[..., None]


def vee(W) -> np.ndarray:
    """The vector w of a skew matrix [w]×, (..., 3, 3) → (..., 3): the inverse of ``skew``.

    The skew part ½(W − Wᵀ) is read, w = ½(W32 − W23, W13 − W31, W21 − W12), so a matrix with
    a (small) symmetric part, such as a finite-difference Ṙ Rᵀ, gives its nearest skew matrix's
    vector. No check that W is skew.
    """
    W = as_float_array(W, "W")
    if W.ndim < 2 or W.shape[-2:] != (3, 3):
        raise ValueError(f"W: expected a matrix of shape (..., 3, 3), got shape {W.shape}")
    return 0.5 * np.stack(
        [W[..., 2, 1] - W[..., 1, 2], W[..., 0, 2] - W[..., 2, 0], W[..., 1, 0] - W[..., 0, 1]],
        axis=-1,
    )


def project_to_so3(M) -> np.ndarray:
    """The rotation nearest to M (Frobenius norm), (..., 3, 3) → (..., 3, 3) (beyond the slides).

    The rotation R maximising tr(Rᵀ M): with the SVD M = U S Vᵀ, R = U diag(1, 1, d) Vᵀ where
    d = det(U Vᵀ) = ±1: for det M > 0 this is the orthogonal polar factor M (MᵀM)^(−1/2); for
    det M < 0 (a reflection) the direction of the smallest singular value is flipped, which
    makes det R = +1. Idempotent, and the identity (to rounding) on rotations. Used to
    re-orthonormalise a matrix that has drifted off SO(3), e.g. after explicit Euler steps.
    Any finite 3×3 is accepted; for a matrix of rank < 2 the nearest rotation is not unique
    and one of them is returned.

    Computed without the SVD (Horn 1987, Bar-Itzhack 2000): for R = R(q), tr(Rᵀ M) = qᵀ K q
    with the symmetric 4×4 K = [[tr M, kᵀ], [k, M + Mᵀ − tr M I]],
    k = (m32 − m23, m13 − m31, m21 − m12); its eigenvector of largest eigenvalue is the
    quaternion of R. The rotation comes out with det +1 by construction (no determinant to
    compute and correct), and LAPACK's 4×4 symmetric eigensolver is faster than its 3×3 SVD
    (2.7 s against 3.7 s per million, benchmarks/bench_kernels.py).
    """
    M = as_float_array(M, "M")
    if M.ndim < 2 or M.shape[-2:] != (3, 3):
        raise ValueError(f"M: expected a matrix of shape (..., 3, 3), got shape {M.shape}")
    return blockwise(_project_rows, [(M, 2)], (3, 3))


def _project_rows(M: np.ndarray, out: np.ndarray) -> None:
    # The nearest rotation of c·M (c > 0) is that of M: scaled to entries of order 1 first,
    # so that K neither overflows nor underflows whatever the size of M.
    scale = np.abs(M).max(axis=(1, 2))
    M = M / np.where(scale > 0.0, scale, 1.0)[:, None, None]
    (m11, m12, m13), (m21, m22, m23), (m31, m32, m33) = columns(M)
    trace = m11 + m22 + m33
    K = np.empty((len(M), 4, 4))
    K[:, 0, 0] = trace
    K[:, 1, 1], K[:, 2, 2], K[:, 3, 3] = 2.0 * m11 - trace, 2.0 * m22 - trace, 2.0 * m33 - trace
    K[:, 1, 0], K[:, 2, 0], K[:, 3, 0] = m32 - m23, m13 - m31, m21 - m12
    K[:, 2, 1], K[:, 3, 1], K[:, 3, 2] = m12 + m21, m13 + m31, m23 + m32
    _, vectors = np.linalg.eigh(K, UPLO="L")  # eigenvalues ascending: the last is the largest
    _matrix_rows(vectors[:, :, -1], out)


def quat_normalize(q) -> np.ndarray:
    """q/‖q‖, (..., 4) → (..., 4): back onto the unit sphere (11c) after drift.

    Keeps the sign (no canonical form: q and −q stay apart, so a trajectory q(t) stays
    continuous). A quaternion of norm below 1e-12 has no direction and is refused.
    """
    q = as_quaternion(q, unit=False)
    norm = np.sqrt(np.einsum("...i,...i->...", q, q))[..., None]
    if np.any(norm < MIN_AXIS_NORM):
        raise ValueError(
            f"q: expected a nonzero quaternion, got one of norm {float(norm.min()):.3g}"
        )
    return q / norm
