"""Axis/angle to rotation matrix: Rodrigues' formula, eq. (10) (slide "Passage Axe/Angle =>
Matrice de cos. dir.").

A rotation by θ about the unit axis n = [x, y, z]ᵀ (right-hand rule, active) is

    R = (1 − cos θ) n nᵀ + cos θ I + sin θ [n]×                                  (10)

with [n]× = [[0, −z, y], [z, 0, −x], [−y, x, 0]] the cross-product matrix ([n]× v = n × v).

``rodrigues_derivation`` derives (10) from first principles; ``rodrigues_slide`` types it as
printed; the tests check that the two agree.
"""

from dataclasses import dataclass

import sympy as sp

from ._coerce import as_column


def skew(n):
    """Cross-product matrix [n]× (3x3) of the 3-vector n: skew(n) * v == n × v."""
    x, y, z = as_column(n, 3)
    return sp.Matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])


def rodrigues_slide(axis, theta):
    """Eq. (10) as printed: (1 − cos θ) n nᵀ + cos θ I + sin θ [n]× (3x3); |n| = 1 assumed."""
    n = as_column(axis, 3)
    theta = sp.sympify(theta)
    return (1 - sp.cos(theta)) * n * n.T + sp.cos(theta) * sp.eye(3) + sp.sin(theta) * skew(n)


@dataclass
class RodriguesDerivation:
    """The steps of the derivation of (10), as SymPy column vectors and matrices.

    ``v``: a general vector (symbols v_x, v_y, v_z).
    ``v_par`` = (n·v) n: the component along the axis, unchanged by the rotation.
    ``v_perp`` = v − v_par: the component in the plane ⟂ n.
    ``w`` = n × v_perp: v_perp turned by +90° about n (same length, in the same plane), so
    (v_perp, w) is an orthogonal basis of that plane with |v_perp| = |w|.
    ``v_rotated`` = v_par + cos θ v_perp + sin θ w: v_perp turned by θ in the plane.
    ``matrix`` = ∂v_rotated/∂v (3x3): v_rotated is linear in v, so this is R.
    """

    axis: sp.Matrix
    theta: sp.Expr
    v: sp.Matrix
    v_par: sp.Matrix
    v_perp: sp.Matrix
    w: sp.Matrix
    v_rotated: sp.Matrix
    matrix: sp.Matrix


def rodrigues_derivation(axis, theta):
    """Derive (10): split v along and across n, turn the across part by θ, read off R.

    ``axis`` must be a unit vector (the split v_par = (n·v) n uses |n| = 1); it may be
    symbolic. Returns a :class:`RodriguesDerivation`.
    """
    n = as_column(axis, 3)
    theta = sp.sympify(theta)
    v = sp.Matrix(sp.symbols("v_x v_y v_z", real=True))
    v_par = n.dot(v) * n
    v_perp = v - v_par
    w = n.cross(v_perp)
    v_rotated = v_par + sp.cos(theta) * v_perp + sp.sin(theta) * w
    # n × (n·v) n = (n·v) (n × n) = 0 only once expanded; expand keeps the entries tidy.
    matrix = v_rotated.jacobian(v).applyfunc(sp.expand)
    return RodriguesDerivation(n, theta, v, v_par, v_perp, w, v_rotated, matrix)


def rodrigues(axis, theta):
    """Rotation matrix (3x3) by ``theta`` about the unit ``axis``, derived (see module doc)."""
    return rodrigues_derivation(axis, theta).matrix
