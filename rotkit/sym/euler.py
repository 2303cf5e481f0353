"""Euler angles and roll–pitch–yaw, their rate Jacobian, and gimbal lock (beyond the slides).

Conventions: as :mod:`rotkit.euler`. Upper case ("ZYX", "ZYZ") is intrinsic (body axes, axes
liés au corps): R = R_1 R_2 R_3; lower case is extrinsic (fixed axes): R = R_3 R_2 R_1; the
angles are in the order of the letters. "ZYX" is yaw–pitch–roll (ψ, θ, φ),
R = R_z(ψ) R_y(θ) R_x(φ); "ZYZ" is (α, β, γ), R = R_z(α) R_y(β) R_z(γ).

- :func:`euler_to_matrix`: the product of the elementary rotations of :mod:`rotkit.sym.elementary`
  by the rule of successive rotations (:func:`rotkit.sym.compose`).
- :func:`euler_rates_jacobian`: J with ω = J · (angle rates), derived from Ṙ Rᵀ = [ω]×
  (:func:`rotkit.sym.kinematics.angular_velocity`), and its determinant: −cos θ for "ZYX",
  −sin β for "ZYZ", which vanishes at gimbal lock.
- :func:`gimbal_lock`: at the singular middle angle the first and third axes align; the
  matrix depends on one combination of the outer angles only, J drops to rank 2, and its
  null space is the pair of rates that cancel. (docs/DESIGN.md erratum 4: the slide's « Blocage
  de Cardan » names the axis/angle singularity sin θ = 0; gimbal lock proper is this one.)
"""

from dataclasses import dataclass

import sympy as sp

from .composition import compose
from .elementary import rot
from .identities import trig_reduce
from .kinematics import angular_velocity

#: The course's names for the angles of its two conventions.
ANGLE_NAMES = {"ZYX": ("psi", "theta", "phi"), "ZYZ": ("alpha", "beta", "gamma")}


def _parse(convention):
    letters = convention.lower()
    if (
        len(letters) != 3
        or any(c not in "xyz" for c in letters)
        or not (convention.isupper() or convention.islower())
        or letters[0] == letters[1]
        or letters[1] == letters[2]
    ):
        raise ValueError(
            f"convention must be three axis letters, all upper or all lower case, consecutive "
            f"ones different (e.g. 'ZYX', 'ZYZ'), not {convention!r}"
        )
    return letters, convention.isupper()


def euler_symbols(convention="ZYX"):
    """Real symbols for the three angles: (ψ, θ, φ) for "ZYX", (α, β, γ) for "ZYZ",
    (a_1, a_2, a_3) otherwise."""
    names = ANGLE_NAMES.get(convention, ("a_1", "a_2", "a_3"))
    return sp.symbols(names, real=True)


def euler_to_matrix(angles=None, convention="ZYX"):
    """R (3x3) of the Euler angles (in the order of the letters): R_1 R_2 R_3 for an
    intrinsic (upper-case) convention, R_3 R_2 R_1 for an extrinsic one."""
    letters, intrinsic = _parse(convention)
    angles = euler_symbols(convention) if angles is None else [sp.sympify(a) for a in angles]
    turns = [rot(axis, angle) for axis, angle in zip(letters, angles, strict=True)]
    return compose(*turns, frame="body" if intrinsic else "fixed")


@dataclass
class EulerRates:
    """``angles``, ``rates`` (symbols), ``omega`` (3x1, linear in the rates), ``jacobian``
    J = ∂ω/∂rates (3x3), ``det`` (reduced: −cos θ for "ZYX" and −sin β for "ZYZ", either
    frame)."""

    angles: tuple
    rates: list
    omega: sp.Matrix
    jacobian: sp.Matrix
    det: sp.Expr


def euler_rates_jacobian(angles=None, convention="ZYX", frame="fixed"):
    """Derive ω = J(angles) · (angle rates) from [ω]× = Ṙ Rᵀ (``"fixed"``) or Rᵀ Ṙ (``"body"``).

    For "ZYX", space: ω = ψ̇ z + θ̇ R_z(ψ) y + φ̇ R_z(ψ) R_y(θ) x =
    (−sψ θ̇ + cψ cθ φ̇, cψ θ̇ + sψ cθ φ̇, ψ̇ − sθ φ̇); det J = −cos θ.
    """
    angles = euler_symbols(convention) if angles is None else tuple(angles)
    velocity = angular_velocity(euler_to_matrix(angles, convention), angles, frame)
    jacobian = velocity.omega.jacobian(velocity.rates)
    det = sp.factor(trig_reduce(jacobian.det()))
    return EulerRates(tuple(angles), velocity.rates, velocity.omega, jacobian, det)


@dataclass
class GimbalLock:
    """The singularity of one convention at one middle angle.

    ``middle``: the singular value (±π/2 for Tait–Bryan, 0 or π for proper Euler angles);
    ``matrix``: R at the lock; ``combination``: the one combination of the outer angles it
    depends on (ψ − φ for "ZYX" at +π/2, ψ + φ at −π/2); ``same_matrix``: True when
    R(first, middle, third) == R(combination, middle, 0) exactly, i.e. only the combination
    is defined, and setting the third angle to 0 (as :func:`rotkit.matrix_to_euler` does)
    loses nothing; ``jacobian``: J at the lock, ``rank`` (2), ``null_space``: the rates that
    give ω = 0 (e.g. ψ̇ = φ̇ for "ZYX" at +π/2: the two turns cancel about the same axis).
    """

    convention: str
    middle: sp.Expr
    matrix: sp.Matrix
    combination: sp.Expr
    same_matrix: bool
    jacobian: sp.Matrix
    rank: int
    null_space: list


def gimbal_lock(convention="ZYX", middle=None, frame="fixed"):
    """Show gimbal lock for ``convention`` at the singular ``middle`` angle (default: +π/2
    for Tait–Bryan, 0 for proper Euler angles)."""
    letters, _ = _parse(convention)
    proper = letters[0] == letters[2]
    middle = (sp.Integer(0) if proper else sp.pi / 2) if middle is None else sp.sympify(middle)
    first, mid, third = euler_symbols(convention)
    matrix = euler_to_matrix((first, middle, third), convention)
    combination, same = None, False
    for sign in (1, -1):
        candidate = first + sign * third
        reduced = euler_to_matrix((candidate, middle, 0), convention).applyfunc(sp.expand_trig)
        if trig_reduce(matrix - reduced) == sp.zeros(3):
            combination, same = candidate, True
            break
    rates = euler_rates_jacobian((first, mid, third), convention, frame)
    jacobian = rates.jacobian.subs(mid, middle)
    return GimbalLock(
        convention,
        middle,
        matrix,
        combination,
        same,
        jacobian,
        jacobian.rank(simplify=True),
        jacobian.nullspace(simplify=True),
    )
