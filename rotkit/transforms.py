"""Homogeneous transforms (12), rotation about an axis off the origin (13), screw motion.

T = [[R, t], [0 0 0, 1]] maps a point p to R p + t. Shapes: R (..., 3, 3), t and points
(..., 3), T (..., 4, 4); leading axes broadcast.
"""

from __future__ import annotations

import numpy as np

from rotkit._validate import as_axis, as_float_array, as_rotation_matrix, as_transform, as_vectors
from rotkit.axis_angle import axis_angle, rodrigues

#: Below this angle (rad) a rigid motion is treated as a pure translation by screw_from_transform.
PURE_TRANSLATION_ANGLE = 1e-12


def homogeneous(R, t) -> np.ndarray:
    """Eq. (12): [[R, t], [0 0 0, 1]] from R (..., 3, 3) and t (..., 3) → (..., 4, 4)."""
    R = as_rotation_matrix(R)
    t = as_vectors(t, 3, "t")
    shape = np.broadcast_shapes(R.shape[:-2], t.shape[:-1])
    T = np.zeros(shape + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = t
    T[..., 3, 3] = 1.0
    return T


def rotation_about_point(R, p) -> np.ndarray:
    """Eq. (13): rotation R about an axis through the point p, [[R, p − R p], [0, 1]].

    It is T(p) · [[R, 0], [0, 1]] · T(−p): move p to the origin, rotate, move back (the
    slide's two broken lines, erratum 7). R (..., 3, 3), p (..., 3) → (..., 4, 4).
    """
    R = as_rotation_matrix(R)
    p = as_vectors(p, 3, "p")
    return homogeneous(R, p - (R @ p[..., None])[..., 0])


def screw_to_transform(axis, point, angle, translation) -> np.ndarray:
    """The screw motion: rotation by ``angle`` about the line through ``point`` along ``axis``,
    then ``translation`` along ``axis`` (they commute). → (..., 4, 4)."""
    n = as_axis(axis)
    d = as_float_array(translation, "translation")
    T = rotation_about_point(rodrigues(n, angle), point)
    T[..., :3, 3] += d[..., None] * n
    return T


def screw_from_transform(T):
    """Screw parameters of a rigid motion T (..., 4, 4) (Chasles; "Mouvement général 3D: Vis").

    Returns ``(axis, point, angle, translation)``: unit axis n (..., 3), the point of the
    screw axis closest to the origin (..., 3), angle θ ∈ [0, π] (...) and the translation d
    along n (...), with T = screw_to_transform(n, point, θ, d).

    With t = d n + u (u ⟂ n), d = n·t and the point is c = ½ (u + cot(θ/2) n × u), the
    solution of (I − R) c = u across the axis. Where θ < ``PURE_TRANSLATION_ANGLE`` the motion
    is a translation: n = t/‖t‖, the point is the origin and d = ‖t‖ (for T = I, n = x, d = 0).
    At θ = π, n and −n describe the same motion with d and −d.
    """
    T = as_transform(T)
    R = T[..., :3, :3]
    t = T[..., :3, 3]
    n, theta = axis_angle(R)
    rotating = theta >= PURE_TRANSLATION_ANGLE
    t_norm = np.linalg.norm(t, axis=-1)
    translation_axis = np.where(
        (t_norm > 0.0)[..., None], t / np.where(t_norm > 0, t_norm, 1.0)[..., None], n
    )
    n = np.where(rotating[..., None], n, translation_axis)
    d = np.sum(n * t, axis=-1)
    u = t - d[..., None] * n
    half = np.where(rotating, 0.5 * theta, 1.0)
    cot = np.cos(half) / np.sin(half)
    point = 0.5 * (u + cot[..., None] * np.cross(n, u))
    point = np.where(rotating[..., None], point, 0.0)
    angle = np.where(rotating, theta, 0.0)
    return n, point, angle, d
