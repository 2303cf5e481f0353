"""Euler angles and roll–pitch–yaw: angles ↔ matrix, robust at gimbal lock, and the rate Jacobian.

Beyond the slides (they stop at successive rotations, "Rotations successives" and "Rotation
autour d'axes liés au corps"); built on that rule, :func:`rotkit.rotation_from_factors`.

Conventions (docs/DESIGN.md; the same strings as SciPy's ``Rotation.from_euler``):

- ``convention`` is three axis letters, consecutive ones different. **Upper case** ("ZYX",
  "ZYZ") is *intrinsic*: each turn is about an axis of the body as moved by the turns before
  it (axes liés au corps), so R = R_1 R_2 R_3 (body rule). **Lower case** ("xyz", "zyz") is
  *extrinsic*: each turn is about an axis of the fixed frame, so R = R_3 R_2 R_1 (fixed rule).
  The same turns about body axes equal them about fixed axes in reversed order: "ZYX" with
  angles (ψ, θ, φ) is "xyz" with (φ, θ, ψ).
- ``angles`` (..., 3) are in radians and in the order of the letters (the order performed).
- "ZYX", roll–pitch–yaw (Tait–Bryan, aeronautics): angles (ψ, θ, φ) = (yaw, pitch, roll),
  R = R_z(ψ) R_y(θ) R_x(φ): yaw about z, then pitch about the new y, then roll about the
  newest x. Returned ranges ψ, φ ∈ (−π, π], θ ∈ [−π/2, π/2]. Gimbal lock at θ = ±π/2.
- "ZYZ" (proper Euler angles): (α, β, γ), R = R_z(α) R_y(β) R_z(γ); α, γ ∈ (−π, π],
  β ∈ [0, π]. Gimbal lock at β = 0 and β = π.
- Every other sequence of x, y, z works the same way (Tait–Bryan: three different letters,
  middle angle in [−π/2, π/2]; proper Euler: first = last, middle angle in [0, π]).

Gimbal lock (docs/DESIGN.md erratum 4: the slide's « Blocage de Cardan » names the axis/angle
singularity; gimbal lock proper is this one). At the singular middle angle the first and
third axes coincide and only the sum (or difference) of the outer angles is defined: at
θ = +π/2, R_z(ψ) R_y(π/2) R_x(φ) depends only on ψ − φ. There :func:`matrix_to_euler` sets
the **third** angle (φ, roll, for "ZYX"; γ for "ZYZ") to 0 and gives the whole turn about the
aligned axis to the first: the first turn is the one about a fixed axis (z for "ZYX"), which
is what a yaw-first reading expects. Near the singularity no angle is set to zero: see
:func:`matrix_to_euler` for how the conversion stays accurate there.
"""

from __future__ import annotations

import numpy as np

from rotkit._validate import as_vectors
from rotkit.elementary import AXIS_NAMES, FRAMES, rotation_from_factors, successive_frames
from rotkit.quaternions import quat_from_matrix

#: A conversion is treated as exactly at gimbal lock when the middle angle is within this of
#: the singular value: the matrix then determines the outer angles' split only to rounding,
#: and setting the third to 0 changes the matrix by less than ~3e-15 (a lock computed in
#: floating point, e.g. with cos(π/2) = 6e-17, is within it).
LOCK_ANGLE = 1e-15


def _parse(convention) -> tuple[list[int], bool]:
    """Axis indices (in the order performed) and intrinsic?, refusing a malformed sequence."""
    if not isinstance(convention, str):
        raise TypeError(
            f"convention: expected a string such as 'ZYX' or 'ZYZ', got {type(convention).__name__}"
        )
    intrinsic = convention.isupper()
    letters = convention.lower()
    if (
        len(letters) != 3
        or any(c not in AXIS_NAMES for c in letters)
        or not (convention.isupper() or convention.islower())
        or letters[0] == letters[1]
        or letters[1] == letters[2]
    ):
        raise ValueError(
            "convention: expected three axis letters, all upper case (intrinsic, body axes) or "
            f"all lower case (extrinsic, fixed axes), consecutive ones different "
            f"(e.g. 'ZYX', 'ZYZ', 'xyz'), got {convention!r}"
        )
    return [AXIS_NAMES.index(c) for c in letters], intrinsic


def _factors(angles: np.ndarray, axes: list[int]) -> list:
    return [(AXIS_NAMES[k], angles[..., n]) for n, k in enumerate(axes)]


def euler_to_matrix(angles, convention: str = "ZYX") -> np.ndarray:
    """Rotation matrix of Euler angles, (..., 3) → (..., 3, 3).

    ``convention`` upper case (intrinsic, body axes): R = R_a(α1) R_b(α2) R_c(α3), e.g. "ZYX"
    R = R_z(ψ) R_y(θ) R_x(φ) (yaw, pitch, roll) or "ZYZ" R = R_z(α) R_y(β) R_z(γ); lower case
    (extrinsic, fixed axes): R = R_c(α3) R_b(α2) R_a(α1). The product is the course's rule of
    successive rotations, :func:`rotkit.rotation_from_factors` with ``frame="body"`` or
    ``"fixed"``. Any angle is accepted (not only the ranges :func:`matrix_to_euler` returns).
    Same as SciPy's ``Rotation.from_euler(convention, angles).as_matrix()``.
    """
    axes, intrinsic = _parse(convention)
    angles = as_vectors(angles, 3, "angles")
    return rotation_from_factors(_factors(angles, axes), "body" if intrinsic else "fixed")


def matrix_to_euler(R, convention: str = "ZYX") -> np.ndarray:
    """Euler angles of rotation matrices, (..., 3, 3) → (..., 3), robust at gimbal lock.

    Ranges: first and third angles in (−π, π]; middle angle in [−π/2, π/2] for three different
    letters ("ZYX": pitch θ), in [0, π] for first = last ("ZYZ": β). Conventions as in
    :func:`euler_to_matrix`, of which this is the inverse: ``euler_to_matrix(matrix_to_euler(R))``
    gives R back to ~1e-15 everywhere, including within 1e-9 of gimbal lock.

    How (beyond the slides): the textbook θ = −asin(r31), ψ = atan2(r21, r11),
    φ = atan2(r32, r33) divides small entries by each other near θ = ±π/2, so ψ and φ each
    lose their digits *and* so does ψ − φ, the combination the matrix still fixes. Here R goes
    to its quaternion (robust, largest-component branch) and the angles come from
    half-angle sums and differences, each an atan2 of two quaternion combinations of order
    1 where it matters (Bernardes & Viollet 2022, the method SciPy uses): the middle angle
    from 2·atan2(‖(c, d)‖, ‖(a, b)‖), the outer ones from atan2(b, a) ± atan2(d, c). Near the
    lock one of the two atan2 loses digits, but only in the combination the matrix no longer
    depends on. Only within ``LOCK_ANGLE`` = 1e-15 of the lock is the third angle set to 0
    (see the module docstring); SciPy snaps from 1e-7 on, which costs it ~1e-9 in the round
    trip there.
    """
    axes, intrinsic = _parse(convention)
    q = quat_from_matrix(R)  # checks that R is a rotation
    # The algorithm is stated for extrinsic sequences: an intrinsic one is the reversed
    # extrinsic one with reversed angles.
    i, j, k = axes[::-1] if intrinsic else axes
    proper = i == k
    if proper:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) // 2  # +1 for an even permutation of (x, y, z)
    w, v = q[..., 0], q[..., 1:]
    if proper:
        a, b, c, d = w, v[..., i], v[..., j], v[..., k] * sign
    else:
        a, b = w - v[..., j], v[..., i] + v[..., k] * sign
        c, d = v[..., j] + w, v[..., k] * sign - v[..., i]
    ab, cd = np.hypot(a, b), np.hypot(c, d)
    middle = 2.0 * np.arctan2(cd, ab)
    half_sum = np.arctan2(b, a)
    half_diff = np.arctan2(d, c)
    # At the lock one half angle is undefined; choose it so that the *third* angle of the
    # sequence as given is 0 (extrinsic order: the first computed angle is the first turn).
    scale = np.hypot(ab, cd)
    near_zero = cd <= 0.5 * LOCK_ANGLE * scale
    near_pi = ab <= 0.5 * LOCK_ANGLE * scale
    if intrinsic:
        # The intrinsic third angle is the extrinsic first one, half_sum − half_diff.
        half_diff = np.where(near_zero, half_sum, half_diff)
        half_sum = np.where(near_pi, half_diff, half_sum)
    else:
        # The extrinsic third angle is sign·(half_sum + half_diff) (sign for Tait–Bryan).
        half_diff = np.where(near_zero, -half_sum, half_diff)
        half_sum = np.where(near_pi, -half_diff, half_sum)
    first = half_sum - half_diff
    third = half_sum + half_diff
    if not proper:
        third = third * sign
        middle = middle - 0.5 * np.pi
    out = np.stack([first, middle, third], axis=-1)
    if intrinsic:
        out = out[..., ::-1]
    return _wrap(out)


def _wrap(angles: np.ndarray) -> np.ndarray:
    """Angles in (−2π, 2π] brought to (−π, π] (the middle angle is already in range)."""
    two_pi = 2.0 * np.pi
    angles = np.where(angles > np.pi, angles - two_pi, angles)
    return np.where(angles <= -np.pi, angles + two_pi, angles)


def euler_rates_matrix(angles, convention: str = "ZYX", frame: str = "fixed") -> np.ndarray:
    """The Jacobian J(angles) with ω = J · (α̇1, α̇2, α̇3), (..., 3) → (..., 3, 3) (beyond the slides).

    ``frame="fixed"``: ω in the fixed frame (repère fixe), [ω]× = Ṙ Rᵀ; ``frame="body"``:
    ω in the body frame (axes liés au corps), [ω]× = Rᵀ Ṙ, so J_body = Rᵀ J_fixed. The rates
    are in the order of the angles. Each column is the axis of one turn, in the position the
    turns before it (intrinsic) or after it (extrinsic) have put it: for "ZYX" (ψ, θ, φ),
    ω_fixed = ψ̇ z + θ̇ R_z(ψ) y + φ̇ R_z(ψ) R_y(θ) x. det J = −cos θ for "ZYX" and
    det J = −sin β for "ZYZ" (derived in :mod:`rotkit.sym.euler`): J drops to rank 2 at
    gimbal lock, where no angle rates give an ω along the missing direction and two rates
    give the same ω (the first and third axes are aligned).
    """
    if frame not in FRAMES:
        raise ValueError(f"frame: expected 'fixed' or 'body', got {frame!r}")
    axes, intrinsic = _parse(convention)
    angles = as_vectors(angles, 3, "angles")
    # The columns of the intrinsic order: turn n is about axis a_n of the frame after the
    # turns before it. An extrinsic sequence is the reversed intrinsic one.
    order = [0, 1, 2] if intrinsic else [2, 1, 0]
    ordered_axes = [axes[n] for n in order]
    frames = successive_frames(_factors(angles[..., order], ordered_axes), "body")
    lead = angles.shape[:-1] + (3,)
    columns = [np.broadcast_to(frames[n][..., :, ordered_axes[n]], lead) for n in range(3)]
    J = np.stack([columns[order.index(n)] for n in range(3)], axis=-1)
    if frame == "body":
        J = np.swapaxes(frames[3], -1, -2) @ J
    return J
