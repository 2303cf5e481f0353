"""Axis/angle ↔ rotation matrix: the Rodrigues formula (10) and its inverse (11), made robust.

Conventions (docs/DESIGN.md): unit axis n, angle θ in radians; (n, θ) ≡ (−n, −θ) ≡ (n, θ + 2πk);
the inverse returns θ ∈ [0, π]. Shapes: axes (..., 3), angles (...), matrices (..., 3, 3).
"""

from __future__ import annotations

import numpy as np

from rotkit._validate import as_angle, as_axis, as_vectors
from rotkit.quaternions import quat_from_matrix, quat_to_axis_angle


def skew(v) -> np.ndarray:
    """The cross-product matrix [v]× with [v]× w = v × w: [[0, −z, y], [z, 0, −x], [−y, x, 0]].

    (..., 3) → (..., 3, 3).
    """
    v = as_vectors(v, 3, "v")
    x, y, z = np.moveaxis(v, -1, 0)
    zero = np.zeros_like(x)
    return np.stack(
        [np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1), np.stack([-y, x, zero], -1)],
        axis=-2,
    )


def rodrigues(axis, angle) -> np.ndarray:
    """Rotation by ``angle`` about ``axis``, eq. (10): R = (1 − cos θ) n nᵀ + cos θ I + sin θ [n]×.

    ``axis`` (..., 3) is normalised (a zero axis is refused); ``angle`` (...) in radians;
    the two broadcast; → (..., 3, 3). 1 − cos θ is computed as 2 sin²(θ/2), which keeps its
    digits at small angles.
    """
    n = as_axis(axis)
    theta = as_angle(angle)
    theta, _ = np.broadcast_arrays(theta, n[..., 0])
    n = np.broadcast_to(n, theta.shape + (3,))
    c = np.cos(theta)[..., None, None]
    s = np.sin(theta)[..., None, None]
    versine = (2.0 * np.sin(0.5 * theta) ** 2)[..., None, None]
    outer = n[..., :, None] * n[..., None, :]
    return versine * outer + c * np.eye(3) + s * skew(n)


def axis_angle(R) -> tuple[np.ndarray, np.ndarray]:
    """Axis (..., 3) and angle (...) ∈ [0, π] of rotation matrices (..., 3, 3): eq. (11), robust.

    The slide's (11) divides by 2 sin θ and so has no answer at θ = 0 or π and loses digits
    near them (kept as :func:`rotkit.textbook.axis_angle_eq11` for the notebooks). Here the
    matrix goes through its quaternion (largest-component branch) and θ = 2·atan2(‖λ‖, λ0):
    accurate to machine precision at every angle. At θ = 0 the axis is undefined and x is
    returned; at θ = π, n and −n are the same rotation and the one with λ canonical is returned.
    """
    return quat_to_axis_angle(quat_from_matrix(R))
