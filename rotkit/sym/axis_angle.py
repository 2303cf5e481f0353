"""Rotation matrix to axis/angle, eq. (11) (slide "Passage Matrice de cos. dir. => Axe/Angle"),
and its two defects (slide "Utilisation de la relation (11) — Limitations").

With the slide's letters R = [[a, d, g], [b, e, h], [c, f, i]]:

    [x, y, z]ᵀ = 1 / (2 sin θ) [f − h, g − c, b − d]ᵀ
    cos θ = (tr R − 1) / 2
    sin θ = ± ½ √((f − h)² + (g − c)² + (b − d)²)                                (11)

Defects: (1) the root's sign is free, and (n, θ) and (−n, −θ) are the same rotation;
(2) at sin θ = 0 (θ = 0 or π) the axis is 0/0: undefined ("Blocage de Cardan" on the slide;
docs/DESIGN.md erratum 4: gimbal lock proper belongs to Euler angles).
"""

from dataclasses import dataclass

import sympy as sp

from ._coerce import as_square
from .rodrigues import rodrigues


def slide_matrix():
    """R = [[a, d, g], [b, e, h], [c, f, i]] with the slide's letters as real symbols."""
    a, b, c, d, e, f, g, h, i = sp.symbols("a b c d e f g h i", real=True)
    return sp.Matrix([[a, d, g], [b, e, h], [c, f, i]])


@dataclass
class AxisAngle:
    """One solution of (11): ``axis`` (3x1), ``cos_theta``, ``sin_theta``, ``theta``.

    ``theta`` = atan2(sin θ, cos θ); ``numerator`` = [f − h, g − c, b − d]ᵀ and
    ``denominator`` = 2 sin θ show the indeterminate form 0/0 when sin θ = 0 (then ``axis``
    holds SymPy ``nan`` entries).
    """

    axis: sp.Matrix
    cos_theta: sp.Expr
    sin_theta: sp.Expr
    theta: sp.Expr
    numerator: sp.Matrix
    denominator: sp.Expr


def axis_angle_eq11(R):
    """Both solutions of (11) for the 3x3 matrix R: ``[AxisAngle(+ root), AxisAngle(− root)]``.

    The solution with the + root has sin θ ≥ 0, i.e. θ ∈ [0, π]; the − root gives (−n, −θ).
    """
    R = as_square(R, 3)
    numerator = sp.Matrix([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    cos_theta = (R.trace() - 1) / 2
    root = sp.sqrt(sum(entry**2 for entry in numerator)) / 2
    solutions = []
    for sin_theta in (root, -root):
        denominator = 2 * sin_theta
        # entry by entry: a Matrix divided by a zero scalar gives zeros, not 0/0 = nan
        axis = sp.Matrix([entry / denominator for entry in numerator])
        theta = sp.atan2(sin_theta, cos_theta)
        solutions.append(AxisAngle(axis, cos_theta, sin_theta, theta, numerator, denominator))
    return solutions


@dataclass
class SignAmbiguity:
    """Defect 1: R(n, θ) and R(−n, −θ) are the same matrix; ``difference`` is their
    difference, simplified (the zero matrix)."""

    matrix: sp.Matrix
    matrix_opposite: sp.Matrix
    difference: sp.Matrix


def sign_ambiguity(axis, theta):
    """Show defect 1 of (11) with Rodrigues: R(n, θ) == R(−n, −θ)."""
    n = sp.Matrix(axis)
    matrix = rodrigues(n, theta)
    matrix_opposite = rodrigues(-n, -sp.sympify(theta))
    difference = (matrix - matrix_opposite).applyfunc(sp.expand)
    return SignAmbiguity(matrix, matrix_opposite, difference)


def singularity_examples():
    """Defect 2 of (11): the + solution for R = I (θ = 0) and for R = R_x(π) (θ = π).

    Returns ``{"identity": AxisAngle, "half_turn_x": AxisAngle}``; in both, the numerator
    and the denominator are zero and the axis is ``nan`` although, for R_x(π), the axis
    x is perfectly defined.
    """
    from .elementary import rot_x

    return {
        "identity": axis_angle_eq11(sp.eye(3))[0],
        "half_turn_x": axis_angle_eq11(rot_x(sp.pi))[0],
    }
