"""Quaternions (slides "Partie réelle, parties imaginaires" to "Passage entre quaternions et
matrice des cosinus directeurs"), eqs. (11a)–(11g).

Convention: scalar first. A quaternion is the 4x1 SymPy column
Q = {λ0, λ1, λ2, λ3} = {λ0, λ} = λ0 + iλ1 + jλ2 + kλ3 (11a, 11d); any sequence of four
components is accepted as input. A rotation by θ about the unit axis n is
λ0 = cos(θ/2), λ = sin(θ/2) n (11b'), a unit quaternion (11c). Q and −Q are the same
rotation. The product Q_M Q_L applies Q_L first, then Q_M (11g), like R_M R_L.

Everything is derived, not typed: the product from the unit table that
:mod:`rotkit.sym.hamilton` derives from (11e); the rotation matrix from v ↦ Q v Q*; the
matrix → quaternion formulas by solving the matrix entries for the products λ_a λ_b. The
``*_slide`` functions type the slide's formulas, for the tests to compare with.
"""

from functools import cache

import sympy as sp

from ._coerce import as_column, as_square
from .hamilton import unit_table

UNITS = ("1", "i", "j", "k")


def quaternion(values):
    """The 4x1 column {λ0, λ1, λ2, λ3} from any sequence of four components (scalar first)."""
    return as_column(values, 4)


def quat_symbols(name="lambda"):
    """A general quaternion with real symbols ``name_0`` … ``name_3`` (4x1)."""
    return sp.Matrix(sp.symbols(f"{name}_0:4", real=True))


def pure(v):
    """The pure quaternion {0, v} of a 3-vector v (4x1)."""
    return sp.Matrix([0, *as_column(v, 3)])


def product_terms(q_m, q_l):
    """The 16 terms of the expansion of Q_M Q_L, for display: a list of tuples
    (μ_a λ_b, unit a, unit b, sign, unit c) with (unit a)(unit b) = sign · (unit c)."""
    q_m, q_l = quaternion(q_m), quaternion(q_l)
    table = unit_table()
    terms = []
    for a, unit_a in enumerate(UNITS):
        for b, unit_b in enumerate(UNITS):
            sign, unit_c = table[unit_a, unit_b]
            terms.append((q_m[a] * q_l[b], unit_a, unit_b, sign, unit_c))
    return terms


def quat_product(q_m, q_l):
    """Q_M Q_L (4x1), expanded term by term with the derived unit table (11g).

    (μ0 + iμ1 + jμ2 + kμ3)(λ0 + iλ1 + jλ2 + kλ3) = Σ_a Σ_b μ_a λ_b e_a e_b, and each e_a e_b
    is ± one unit. Equal to :func:`quat_product_slide`; applies Q_L first, then Q_M.
    """
    result = sp.zeros(4, 1)
    for coefficient, _, _, sign, unit in product_terms(q_m, q_l):
        result[UNITS.index(unit)] += sign * coefficient
    return result.applyfunc(sp.expand)


def quat_product_slide(q_m, q_l):
    """(11g) as printed: {μ0λ0 − μᵀλ, μ0λ + λ0μ + μ × λ} (4x1)."""
    q_m, q_l = quaternion(q_m), quaternion(q_l)
    mu0, mu = q_m[0], q_m[1:, 0]
    lambda0, lam = q_l[0], q_l[1:, 0]
    scalar = mu0 * lambda0 - (mu.T * lam)[0]
    vector = mu0 * lam + lambda0 * mu + mu.cross(lam)
    return sp.Matrix([scalar, *vector])


def quat_conjugate(q):
    """Q* = {λ0, −λ} (4x1)."""
    q = quaternion(q)
    return sp.Matrix([q[0], -q[1], -q[2], -q[3]])


def quat_norm_squared(q):
    """λ0² + λ1² + λ2² + λ3², equal to 1 for a rotation quaternion (11c)."""
    q = quaternion(q)
    return sum(component**2 for component in q)


def quat_from_axis_angle(axis, theta):
    """(11b'): λ0 = cos(θ/2), λ = sin(θ/2) n, for the unit axis n and the angle θ (4x1)."""
    n = as_column(axis, 3)
    half = sp.sympify(theta) / 2
    return sp.Matrix([sp.cos(half), *(sp.sin(half) * n)])


def quat_rotate(q, v):
    """The vector part of Q {0, v} Q* (3x1): v rotated by the unit quaternion Q.

    The scalar part of Q {0, v} Q* is zero for every Q (it is checked in the tests), so only
    the vector part is returned, expanded.
    """
    rotated = quat_product(quat_product(q, pure(v)), quat_conjugate(q))
    return rotated[1:, 0]


def quat_to_matrix(q):
    """Rotation matrix of Q (3x3), derived: the jacobian of v ↦ Q v Q* with respect to v.

    The entries are quadratic forms, e.g. R[0, 0] = λ0² + λ1² − λ2² − λ3². For a unit Q
    (11c) this is the slide's matrix :func:`quat_to_matrix_slide`; for any Q it equals
    |Q|² times a rotation, and quat_to_matrix(Q) == quat_to_matrix(−Q).
    """
    v = sp.Matrix(sp.symbols("v_x v_y v_z", real=True))
    return quat_rotate(q, v).jacobian(v)


def quat_to_matrix_slide(q):
    """The slide's matrix, typed as printed (3x3); valid for unit Q (11c)."""
    l0, l1, l2, l3 = quaternion(q)
    return sp.Matrix(
        [
            [2 * (l0**2 + l1**2) - 1, 2 * (l1 * l2 - l0 * l3), 2 * (l1 * l3 + l0 * l2)],
            [2 * (l1 * l2 + l0 * l3), 2 * (l0**2 + l2**2) - 1, 2 * (l2 * l3 - l0 * l1)],
            [2 * (l1 * l3 - l0 * l2), 2 * (l2 * l3 + l0 * l1), 2 * (l0**2 + l3**2) - 1],
        ]
    )


def matrix_symbols(name="r"):
    """A general 3x3 matrix [[r11, r12, r13], …] with real symbols, 1-based as on the slide."""
    return sp.Matrix(3, 3, lambda i, j: sp.Symbol(f"{name}{i + 1}{j + 1}", real=True))


@cache
def _monomials_in_r():
    """Solve r_ij = R(Q)_ij and 1 = |Q|² for the ten products λ_a λ_b (a ≤ b).

    Returns ({(a, b): expression in the symbols r11 … r33}, the matrix of those symbols).
    """
    lam = quat_symbols()
    products = {(a, b): sp.Symbol(f"m{a}{b}") for a in range(4) for b in range(a, 4)}
    r = matrix_symbols()
    derived = quat_to_matrix(lam)

    def in_products(quadratic_form):
        poly = sp.Poly(quadratic_form, *lam)
        total = sp.Integer(0)
        for powers, coefficient in poly.terms():
            a, b = [index for index, power in enumerate(powers) for _ in range(power)]
            total += coefficient * products[a, b]
        return total

    equations = [sp.Eq(r[i, j], in_products(derived[i, j])) for i in range(3) for j in range(3)]
    equations.append(sp.Eq(1, sum(products[a, a] for a in range(4))))
    (solution,) = sp.linsolve(equations, list(products.values()))
    return dict(zip(products, solution, strict=True)), r


def quadratic_products(R):
    """The ten products λ_a λ_b (a ≤ b) in terms of the entries of the rotation matrix R.

    A dict {(a, b): expression}, e.g. (1, 1): (1 + r11 − r22 − r33)/4 and
    (0, 1): (r32 − r23)/4; derived by solving the linear system of :func:`quat_to_matrix`
    entries together with the unit norm (11c).
    """
    products, r = _monomials_in_r()
    R = as_square(R, 3)
    substitution = {r[i, j]: R[i, j] for i in range(3) for j in range(3)}
    return {key: value.xreplace(substitution) for key, value in products.items()}


def _half_root(square):
    """√(square) written as ½√(4·square), the slide's form."""
    return sp.sqrt(sp.expand(4 * square)) / 2


def _product(products, a, b):
    return products[min(a, b), max(a, b)]


def quat_from_matrix_sgn(R):
    """The slide's matrix → quaternion formula (4x1), obtained from :func:`quadratic_products`.

    λ0 = ½√(r11 + r22 + r33 + 1) ≥ 0 and λ_m = sgn(4 λ0 λ_m) √(λ_m²), i.e.
    λ1 = ½ sgn(r32 − r23) √(r11 − r22 − r33 + 1), and so on. Fails near θ = π, where λ0 → 0
    and the signs become sgn(≈ 0) (docs/DESIGN.md erratum 6).
    """
    products = quadratic_products(R)
    lambda0 = _half_root(products[0, 0])
    rest = [sp.sign(4 * products[0, m]) * _half_root(products[m, m]) for m in (1, 2, 3)]
    return sp.Matrix([lambda0, *rest])


def quat_from_matrix_branches(R):
    """The four candidate conversions of the robust matrix → quaternion algorithm.

    A dict {k: Q (4x1)} for k = 0 … 3: branch k takes λ_k = ½√(4 λ_k²) ≥ 0 and every other
    component from an off-diagonal combination, λ_m = (4 λ_k λ_m) / (4 λ_k). Branch 1, e.g.:
    λ1 = ½√(1 + r11 − r22 − r33), λ0 = (r32 − r23)/(4λ1), λ2 = (r12 + r21)/(4λ1),
    λ3 = (r13 + r31)/(4λ1). A robust algorithm uses the branch with the largest λ_k²
    (never below ¼), then flips the sign of Q if it wants λ0 ≥ 0.
    """
    products = quadratic_products(R)
    branches = {}
    for k in range(4):
        lambda_k = _half_root(products[k, k])
        branches[k] = sp.Matrix(
            [
                lambda_k if m == k else 4 * _product(products, k, m) / (4 * lambda_k)
                for m in range(4)
            ]
        )
    return branches
