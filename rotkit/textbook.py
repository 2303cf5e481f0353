"""The slides' own formulas, as printed, kept to show where they fail.

Use :func:`rotkit.axis_angle` and :func:`rotkit.quat_from_matrix` for real work; these two
exist so the notebooks can plot the textbook formulas' error against the robust ones near
θ = 0 and θ = π ("Utilisation de la relation (11) — Limitations", erratum 6).
"""

from __future__ import annotations

import numpy as np

from rotkit._validate import as_rotation_matrix


def axis_angle_eq11(R) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (11) as on the slide, with the positive root for sin θ: (axis (..., 3), angle (...)).

    R = [[a, d, g], [b, e, h], [c, f, i]]: cos θ = ½(tr R − 1), θ = arccos(cos θ),
    sin θ = +½ √((f − h)² + (g − c)² + (b − d)²), axis = [f − h, g − c, b − d] / (2 sin θ).
    At θ = 0 the axis is 0/0 = NaN; near θ = π it is noise (sin θ ≈ 0 and the differences
    have lost their digits). NumPy's division warnings are silenced: NaN is the answer shown.
    """
    R = as_rotation_matrix(R)
    difference = np.stack(
        [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]],
        axis=-1,
    )
    cos_theta = 0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0)
    sin_theta = 0.5 * np.linalg.norm(difference, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        axis = difference / (2.0 * sin_theta[..., None])
    return axis, np.arccos(np.clip(cos_theta, -1.0, 1.0))


def quat_from_matrix_sgn(R) -> np.ndarray:
    """The slide's matrix → quaternion: λ0 = ½√(r11 + r22 + r33 + 1),
    λ1 = ½ sgn(r32 − r23) √(r11 − r22 − r33 + 1), and likewise λ2, λ3. (..., 3, 3) → (..., 4).

    Radicands that round below zero are clipped to 0 (so the failure shown is the slide's,
    not a NaN of rounding): near θ = π, r32 − r23 ≈ 0 and sgn picks signs at random, giving
    a quaternion of another rotation; at θ = π exactly sgn(0) = 0 drops the axis.
    """
    R = as_rotation_matrix(R)
    r11, r22, r33 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    root = lambda x: 0.5 * np.sqrt(np.maximum(x, 0.0))  # noqa: E731
    return np.stack(
        [
            root(r11 + r22 + r33 + 1.0),
            np.sign(R[..., 2, 1] - R[..., 1, 2]) * root(r11 - r22 - r33 + 1.0),
            np.sign(R[..., 0, 2] - R[..., 2, 0]) * root(r22 - r11 - r33 + 1.0),
            np.sign(R[..., 1, 0] - R[..., 0, 1]) * root(r33 - r22 - r11 + 1.0),
        ],
        axis=-1,
    )
