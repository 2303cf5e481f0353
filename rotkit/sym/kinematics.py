"""Angular velocity, the quaternion rate, and Rodrigues as exp/log (beyond the slides).

Conventions (docs/DESIGN.md): R maps body coordinates to fixed ones; ω in the fixed frame
("fixed"): Ṙ = [ω]× R; in the body frame ("body", axes liés au corps): Ṙ = R [ω]×.
Quaternions scalar first, Q_M Q_L applies Q_L first.

- :func:`angular_velocity`: Ṙ Rᵀ (or Rᵀ Ṙ) of a matrix of symbols, reduced modulo
  sin² + cos² = 1; it comes out skew, and ω is read off it. For R = R_z(ψ): ω = ψ̇ z.
- :func:`quat_rate_derivation`: from R(q), Ṙ Rᵀ = [ω]× with ω the vector part of 2 q̇ ⊗ q*,
  whose scalar part 2 q·q̇ is 0 on the unit sphere, so q̇ = ½ {0, ω} ⊗ q (fixed) and
  q̇ = ½ q ⊗ {0, ω_body} (body).
- :func:`exp_derivation`: exp(θ[n]×) = I + sin θ [n]× + (1 − cos θ)[n]×², Rodrigues (10),
  from the series and Cayley–Hamilton ([n]×³ = −[n]× for |n| = 1).
- :func:`log_derivation`: its inverse, log R = θ/(2 sin θ) (R − Rᵀ), which is (11) times θ.
"""

from dataclasses import dataclass

import sympy as sp

from ._coerce import as_column, as_square
from .identities import trig_reduce
from .quaternions import pure, quat_conjugate, quat_product, quat_to_matrix, quaternion
from .rodrigues import rodrigues_slide, skew

FRAMES = ("fixed", "body")


def vee(W):
    """The vector w of a skew 3x3 matrix [w]× (3x1): (W32, W13, W21)."""
    W = as_square(W, 3)
    return sp.Matrix([W[2, 1], W[0, 2], W[1, 0]])


def rate_symbols(variables):
    """The rate symbol of each variable: θ → \\dot{θ} (real), in the same order."""
    return [sp.Symbol(rf"\dot{{{sp.latex(v)}}}", real=True) for v in variables]


def time_derivative(expr, variables, rates):
    """d/dt of an expression or matrix in ``variables`` whose rates are ``rates``
    (chain rule: Σ ∂/∂v · v̇)."""
    return sum(
        (sp.diff(expr, v) * r for v, r in zip(variables, rates, strict=True)),
        sp.zeros(*expr.shape) if isinstance(expr, sp.MatrixBase) else sp.Integer(0),
    )


@dataclass
class AngularVelocity:
    """``R``, ``R_dot``, ``W`` = Ṙ Rᵀ (fixed) or Rᵀ Ṙ (body) reduced, ``is_skew`` (W + Wᵀ
    reduces to 0), ``omega`` = vee(W), ``rates`` (the symbols of the variables' rates)."""

    R: sp.Matrix
    R_dot: sp.Matrix
    W: sp.Matrix
    is_skew: bool
    omega: sp.Matrix
    rates: list


def angular_velocity(R, variables, frame="fixed", rates=None):
    """Derive ω of a rotation matrix R(variables) whose variables move at ``rates``.

    ``frame="fixed"``: W = Ṙ Rᵀ; ``"body"``: W = Rᵀ Ṙ. Both are skew because R Rᵀ = I
    (differentiate it: Ṙ Rᵀ + R Ṙᵀ = 0), which the reduction modulo sin² + cos² = 1 shows
    (``is_skew``). Trigonometric R only (rotations built from R_x, R_y, R_z, Rodrigues).
    """
    if frame not in FRAMES:
        raise ValueError(f"frame must be 'fixed' or 'body', not {frame!r}")
    R = as_square(R, 3)
    variables = list(variables)
    rates = rate_symbols(variables) if rates is None else list(rates)
    R_dot = time_derivative(R, variables, rates)
    W = trig_reduce(R_dot * R.T if frame == "fixed" else R.T * R_dot)
    is_skew = trig_reduce(W + W.T) == sp.zeros(3)
    return AngularVelocity(R, R_dot, W, is_skew, vee(W), rates)


@dataclass
class QuatRate:
    """The derivation of q̇ = ½ ω ⊗ q.

    ``q``, ``q_dot``: symbols; ``constraints``: |q|² − 1 and q·q̇ (the derivative of
    |q|² = 1); ``R`` = R(q), ``W`` = Ṙ Rᵀ (unreduced); ``omega_fixed`` = vector part of
    2 q̇ ⊗ q*, ``omega_body`` = vector part of 2 q* ⊗ q̇; ``scalar_space`` = scalar part of
    2 q̇ ⊗ q* (= 2 q·q̇, zero under the constraints); ``q_dot_space`` = ½ {0, ω} ⊗ q and
    ``q_dot_body`` = ½ q ⊗ {0, ω_body}, both equal to q̇ under the constraints.
    """

    q: sp.Matrix
    q_dot: sp.Matrix
    constraints: list
    R: sp.Matrix
    W: sp.Matrix
    omega_fixed: sp.Matrix
    omega_body: sp.Matrix
    scalar_space: sp.Expr
    q_dot_space: sp.Matrix
    q_dot_body: sp.Matrix


def quat_symbols_dot(name="lambda"):
    """Rate symbols \\dot{λ}_0 … \\dot{λ}_3 (4x1)."""
    return sp.Matrix([sp.Symbol(rf"\dot{{\{name}}}_{k}", real=True) for k in range(4)])


def quat_rate_derivation(q=None, q_dot=None):
    """Derive q̇ = ½ {0, ω} ⊗ q (fixed) and ½ q ⊗ {0, ω} (body) from R(q) and Ṙ Rᵀ = [ω]×.

    Why: differentiate |q|² = 1: q·q̇ = 0, so 2 q̇ ⊗ q* is a pure quaternion {0, ω}; then
    q̇ = ½ {0, ω} ⊗ q (multiply on the right by q, q* ⊗ q = 1). That this ω is the angular
    velocity, [ω]× = Ṙ Rᵀ for R = R(q), is the identity the tests check modulo the two
    constraints (``rotkit.sym.equal_modulo``). Equivalently, q(t + dt) = {1, ½ ω dt} ⊗ q(t)
    to first order: a small turn ω dt applied after q (fixed) or before it (body).
    """
    q = quaternion(sp.Matrix(sp.symbols("lambda_0:4", real=True)) if q is None else q)
    q_dot = quat_symbols_dot() if q_dot is None else quaternion(q_dot)
    constraints = [sum(c**2 for c in q) - 1, sum(a * b for a, b in zip(q, q_dot, strict=True))]
    R = quat_to_matrix(q)
    R_dot = time_derivative(R, list(q), list(q_dot))
    W = (R_dot * R.T).applyfunc(sp.expand)
    space = quat_product(2 * q_dot, quat_conjugate(q))
    body = quat_product(quat_conjugate(q), 2 * q_dot)
    omega_fixed, omega_body = space[1:, 0], body[1:, 0]
    return QuatRate(
        q,
        q_dot,
        constraints,
        R,
        W,
        omega_fixed,
        omega_body,
        space[0],
        quat_derivative(q, omega_fixed, "fixed"),
        quat_derivative(q, omega_body, "body"),
    )


def quat_derivative(q, omega, frame="fixed"):
    """q̇ = ½ {0, ω} ⊗ q (``"fixed"``) or ½ q ⊗ {0, ω} (``"body"``), 4x1, expanded."""
    if frame not in FRAMES:
        raise ValueError(f"frame must be 'fixed' or 'body', not {frame!r}")
    q, w = quaternion(q), pure(omega)
    product = quat_product(w, q) if frame == "fixed" else quat_product(q, w)
    return (product / 2).applyfunc(sp.expand)


@dataclass
class ExpDerivation:
    """exp(θ K), K = [n]×, summed with Cayley–Hamilton.

    ``K``; ``charpoly`` = det(λI − K) = λ³ + |n|² λ (so K³ = −K for |n| = 1);
    ``powers``: {k: (a_k, b_k)} with K^k = a_k K + b_k K² (k ≥ 1), from K³ = −K;
    ``series_K``, ``series_K2``: the coefficients of K and K² in Σ_{k ≤ order} θ^k K^k / k!,
    which are the Taylor polynomials of sin θ and 1 − cos θ (``sin_series``,
    ``versine_series``); ``closed_form`` = I + sin θ K + (1 − cos θ) K², equal to Rodrigues
    (10) as printed (``slide``) once K² = n nᵀ − I (|n| = 1).
    """

    axis: sp.Matrix
    theta: sp.Expr
    K: sp.Matrix
    charpoly: sp.Expr
    powers: dict
    series_K: sp.Expr
    series_K2: sp.Expr
    sin_series: sp.Expr
    versine_series: sp.Expr
    closed_form: sp.Matrix
    slide: sp.Matrix


def exp_derivation(axis=None, theta=None, order=9):
    """Derive exp(θ[n]×) = Rodrigues (10) from the exponential series, to ``order`` terms.

    exp(θK) = Σ θ^k K^k / k!. By Cayley–Hamilton K satisfies its characteristic polynomial
    λ³ + |n|²λ, so K³ = −K for a unit axis, every power is ±K or ±K² (K^(2m+1) = (−1)^m K,
    K^(2m) = (−1)^(m−1) K²), and the series splits into (θ − θ³/3! + …) K + (θ²/2! − θ⁴/4! + …) K²
    = sin θ K + (1 − cos θ) K².
    """
    n = as_column(sp.Matrix(sp.symbols("n_x n_y n_z", real=True)) if axis is None else axis, 3)
    theta = sp.Symbol("theta", real=True) if theta is None else sp.sympify(theta)
    K = skew(n)
    lam = sp.Symbol("lambda")
    charpoly = sp.expand(K.charpoly(lam).as_expr())
    powers = {1: (sp.Integer(1), sp.Integer(0))}
    for k in range(2, order + 1):
        a, b = powers[k - 1]
        powers[k] = (-b, a)  # K·(aK + bK²) = aK² + bK³ = −bK + aK²
    series_K = sum(theta**k / sp.factorial(k) * powers[k][0] for k in range(1, order + 1))
    series_K2 = sum(theta**k / sp.factorial(k) * powers[k][1] for k in range(1, order + 1))
    sin_series = sp.series(sp.sin(theta), theta, 0, order + 1).removeO()
    versine_series = sp.series(1 - sp.cos(theta), theta, 0, order + 1).removeO()
    closed_form = sp.eye(3) + sp.sin(theta) * K + (1 - sp.cos(theta)) * K * K
    return ExpDerivation(
        n,
        theta,
        K,
        charpoly,
        powers,
        sp.expand(series_K),
        sp.expand(series_K2),
        sin_series,
        versine_series,
        closed_form,
        rodrigues_slide(n, theta),
    )


def exp_coefficients(order=6):
    """Taylor polynomials at θ = 0 of A = sin θ/θ and B = (1 − cos θ)/θ², the coefficients
    of exp([v]×) = I + A [v]× + B [v]×² for a rotation vector v of length θ (the form without
    a unit axis, defined at v = 0). Returns (A, B) to O(θ^order)."""
    theta = sp.Symbol("theta", real=True)
    a = sp.series(sp.sin(theta) / theta, theta, 0, order).removeO()
    b = sp.series((1 - sp.cos(theta)) / theta**2, theta, 0, order).removeO()
    return a, b


@dataclass
class LogDerivation:
    """log R for R = Rodrigues(n, θ): ``antisymmetric`` = ½(R − Rᵀ) = sin θ K,
    ``cos_theta`` = ½(tr R − 1) (reduces to cos θ with |n| = 1), ``log`` = θ/(2 sin θ)(R − Rᵀ)
    (= θ K for 0 < θ < π: (11) times θ), ``rotvec`` = vee(log)."""

    R: sp.Matrix
    antisymmetric: sp.Matrix
    cos_theta: sp.Expr
    log: sp.Matrix
    rotvec: sp.Matrix


def so3_log(R):
    """log R = θ/(2 sin θ) (R − Rᵀ), θ = atan2(½‖vee(R − Rᵀ)‖, ½(tr R − 1)), θ ∈ [0, π]
    (3x3): eq. (11) times θ. 0/0 at θ = 0 and θ = π, as (11)."""
    R = as_square(R, 3)
    difference = R - R.T
    sin_theta = sp.sqrt(sum(c**2 for c in vee(difference))) / 2
    theta = sp.atan2(sin_theta, (R.trace() - 1) / 2)
    return theta / (2 * sin_theta) * difference


def log_derivation(axis=None, theta=None):
    """Derive log(exp(θK)) = θK from Rodrigues: its antisymmetric part is sin θ K."""
    n = as_column(sp.Matrix(sp.symbols("n_x n_y n_z", real=True)) if axis is None else axis, 3)
    theta = sp.Symbol("theta", real=True) if theta is None else sp.sympify(theta)
    R = rodrigues_slide(n, theta)
    antisymmetric = ((R - R.T) / 2).applyfunc(sp.expand)
    cos_theta = sp.expand((R.trace() - 1) / 2)
    log = (theta / (2 * sp.sin(theta)) * (R - R.T)).applyfunc(sp.simplify)
    return LogDerivation(R, antisymmetric, cos_theta, log, vee(log))


@dataclass
class QuatExpDerivation:
    """exp of the pure quaternion u = {0, θn/2}, summed from its series.

    ``u``; ``square`` = u ⊗ u = {−θ²|n|²/4, 0} (so u² = −(θ/2)² for |n| = 1, and every power
    of u is ±(θ/2)^k or ±(θ/2)^k {0, n}); ``series`` = Σ_{k ≤ order} u^k / k! (4x1, with
    |n| = 1 substituted in the even powers: the Taylor polynomials of cos(θ/2) and
    sin(θ/2) n); ``closed_form`` = {cos(θ/2), sin(θ/2) n}, the quaternion (11b') of the
    rotation by θ about n: Exp(θn) of :func:`rotkit.quat_exp`."""

    axis: sp.Matrix
    theta: sp.Expr
    u: sp.Matrix
    square: sp.Matrix
    series: sp.Matrix
    closed_form: sp.Matrix


def quat_exp_derivation(axis=None, theta=None, order=9):
    """Derive Exp(θn) = exp({0, θn/2}) = {cos(θ/2), sin(θ/2) n} from the exponential series.

    The pure quaternion {0, n} squares to −|n|² (Hamilton's i² = j² = k² = −1 and the cross
    terms cancel), so for a unit axis it behaves as the imaginary unit: e^{(θ/2){0,n}} =
    cos(θ/2) + sin(θ/2){0, n}, Euler's formula. The series is summed with the derived
    product (11g) to ``order`` terms, each power reduced with |n|² = 1.
    """
    n = as_column(sp.Matrix(sp.symbols("n_x n_y n_z", real=True)) if axis is None else axis, 3)
    theta = sp.Symbol("theta", real=True) if theta is None else sp.sympify(theta)
    u = pure(theta * n / 2)
    square = quat_product(u, u)
    unit = {n[0] ** 2: 1 - n[1] ** 2 - n[2] ** 2}
    power = sp.Matrix([1, 0, 0, 0])
    series = sp.Matrix([1, 0, 0, 0])
    for k in range(1, order + 1):
        power = quat_product(power, u).applyfunc(lambda e: sp.expand(sp.expand(e).subs(unit)))
        series += power / sp.factorial(k)
    closed_form = sp.Matrix([sp.cos(theta / 2), *(sp.sin(theta / 2) * n)])
    return QuatExpDerivation(n, theta, u, square, series.applyfunc(sp.expand), closed_form)
