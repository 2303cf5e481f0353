"""Homogeneous transforms (slide "Matrices homogènes 3D"), eqs. (12) and (13), and the screw
(slide "Rappel: Mouvement général 3D: Vis").

T = [[R, t], [0 0 0, 1]] (4x4) maps a point p to R p + t (12). A rotation about an axis that
does not pass through the origin but through the point p is T(p) [R 0; 0 1] T(−p) =
[[R, p − R p], [0, 1]] (13; the slide prints it as two broken lines, docs/DESIGN.md erratum 7).

The most general rigid motion is a screw: a rotation by θ about an axis (unit direction n,
through the point c) followed by a translation d along that same axis. For T = [R t; 0 1]
with 0 < θ < π:

    d = n · t                                (the part of t along the axis)
    (I − R) c = t − d n                      (the part of t across the axis)
    c = ½ (t − d n + cot(θ/2) n × t)         (the solution with c ⟂ n)

The closed form holds because, in the plane ⟂ n, R acts as cos θ + sin θ J with J = [n]×
and J² = −1, so (I − R)⁻¹ = ((1 − cos θ) + sin θ J) / (2 (1 − cos θ)) = ½ (1 + cot(θ/2) J).
"""

from dataclasses import dataclass

import sympy as sp

from ._coerce import as_column, as_square
from .axis_angle import axis_angle_eq11
from .rodrigues import rodrigues


def homogeneous(R, t):
    """(12): the 4x4 matrix [[R, t], [0 0 0, 1]] of the 3x3 R and the 3-vector t."""
    R = as_square(R, 3)
    t = as_column(t, 3)
    return sp.Matrix(sp.BlockMatrix([[R, t], [sp.zeros(1, 3), sp.ones(1, 1)]]))


def translation(p):
    """The pure translation by p: [[I, p], [0, 1]] (4x4)."""
    return homogeneous(sp.eye(3), p)


def rotation_about_point(R, p):
    """(13), derived: T(p) · [R 0; 0 1] · T(−p) (4x4), which equals [[R, p − R p], [0, 1]].

    The rotation R about an axis through the point p (the vector from the origin to any point
    of the axis): move p to the origin, rotate, move back.
    """
    p = as_column(p, 3)
    product = translation(p) * homogeneous(R, sp.zeros(3, 1)) * translation(-p)
    return product.applyfunc(sp.expand)


@dataclass
class Screw:
    """A screw: unit ``axis`` n (3x1), a ``point`` c on it (3x1), ``angle`` θ and
    ``translation`` d along n."""

    axis: sp.Matrix
    point: sp.Matrix
    angle: sp.Expr
    translation: sp.Expr


def screw_to_transform(n, point, theta, d):
    """The 4x4 transform of the screw: rotate by θ about the axis (n through ``point``), then
    translate by d along n. The two commute: a translation along the axis and a rotation
    about it.
    """
    n = as_column(n, 3)
    R = rodrigues(n, theta)
    along = translation(sp.sympify(d) * n)
    return (along * rotation_about_point(R, point)).applyfunc(sp.expand)


def screw_axis_point(R, t, n, theta):
    """c = ½ (t − d n + cot(θ/2) n × t), the point of the axis closest to the origin (c ⟂ n),
    solving (I − R) c = t − d n; valid for sin θ ≠ 0 (0 < θ < π)."""
    t = as_column(t, 3)
    n = as_column(n, 3)
    d = n.dot(t)
    return (t - d * n + sp.cot(sp.sympify(theta) / 2) * n.cross(t)) / 2


def screw_from_transform(T):
    """Screw parameters of T = [[R, t], [0, 1]] (4x4): a :class:`Screw`.

    The axis and the angle come from (11) with the + root (0 < θ < π assumed: the axis is
    undefined at θ = 0 and the closed form for c fails at θ = π), d = n·t and c from
    :func:`screw_axis_point`.
    """
    T = as_square(T, 4)
    R, t = T[:3, :3], T[:3, 3]
    solution = axis_angle_eq11(R)[0]
    n, theta = solution.axis, solution.theta
    d = n.dot(t)
    c = screw_axis_point(R, t, n, theta)
    return Screw(n, c, theta, d)
