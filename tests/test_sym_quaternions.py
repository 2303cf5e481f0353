"""Quaternions, eqs. (11a)–(11g) and the conversions to and from matrices."""

import itertools

import pytest
import sympy as sp
from sympy.algebras.quaternion import Quaternion

from rotkit.sym import (
    compose,
    derive_unit_products,
    equal_modulo,
    is_zero_modulo,
    matrix_symbols,
    pure,
    quadratic_products,
    quat_conjugate,
    quat_from_axis_angle,
    quat_from_matrix_branches,
    quat_from_matrix_sgn,
    quat_norm_squared,
    quat_product,
    quat_product_slide,
    quat_rotate,
    quat_symbols,
    quat_to_matrix,
    quat_to_matrix_slide,
    reduce_word,
    rodrigues,
    rot_x,
    rot_z,
    unit_norm,
    unit_table,
)
from rotkit.sym.quaternions import UNITS

LAM = quat_symbols("lambda")
MU = quat_symbols("mu")
N = sp.Matrix([2, 3, 6]) / 7


def word_product(word):
    """Multiply a word of units with the derived table, left to right."""
    table = unit_table()
    sign, unit = 1, "1"
    for letter in word:
        factor, unit = table[unit, letter]
        sign *= factor
    return sign, unit


def test_eq11e_hamilton_rules():
    for word in ("ii", "jj", "kk", "ijk"):
        assert word_product(word) == (-1, "1")


def test_eq11e_slide_consequences():
    """ij = k = −ji, jk = i = −kj, ki = j = −ik, as listed on the slide."""
    table = unit_table()
    for x, y, z in (("i", "j", "k"), ("j", "k", "i"), ("k", "i", "j")):
        assert table[x, y] == (1, z)
        assert table[y, x] == (-1, z)


def test_eq11e_table_is_derived_with_steps():
    products = derive_unit_products()
    assert len(products) == 6
    assert str(products["i", "j"]) == "ij = k"
    assert products["i", "j"].steps[0].startswith("ijk = −1")
    assert all(p.steps and p.steps[0].startswith("ijk = −1") for p in products.values())
    assert reduce_word("ijj") == (-1, "i")


def test_unit_table_is_associative():
    for a, b, c in itertools.product(UNITS, repeat=3):
        left = word_product(a + b + c) if "1" not in a + b + c else None
        if left is None:
            continue
        table = unit_table()
        s1, bc = table[b, c]
        s2, abc = table[a, bc]
        assert left == (s1 * s2, abc)


def test_eq11g_product():
    assert (quat_product(MU, LAM) - quat_product_slide(MU, LAM)).applyfunc(sp.expand) == sp.zeros(
        4, 1
    )


def test_eq11g_product_matches_sympy_quaternion():
    ours = quat_product(MU, LAM)
    theirs = Quaternion(*MU) * Quaternion(*LAM)
    expected = sp.Matrix([theirs.a, theirs.b, theirs.c, theirs.d]).applyfunc(sp.expand)
    assert ours == expected


def test_eq11g_non_commutative():
    difference = (quat_product(MU, LAM) - quat_product(LAM, MU)).applyfunc(sp.expand)
    assert difference == sp.Matrix([0, *(2 * MU[1:, 0].cross(LAM[1:, 0]))]).applyfunc(sp.expand)


def test_eq11a_eq11d_scalar_first():
    assert quat_product([0, 1, 0, 0], [0, 0, 1, 0]) == sp.Matrix([0, 0, 0, 1])  # ij = k


def test_eq11b():
    theta = sp.Symbol("theta", real=True)
    n = sp.Matrix(sp.symbols("x y z", real=True))
    q = quat_from_axis_angle(n, theta)
    assert q == sp.Matrix([sp.cos(theta / 2), *(sp.sin(theta / 2) * n)])


def test_eq11c_unit_norm():
    theta = sp.Symbol("theta", real=True)
    n = sp.Matrix(sp.symbols("x y z", real=True))
    q = quat_from_axis_angle(n, theta)
    assert is_zero_modulo(quat_norm_squared(q) - 1, [unit_norm(n)])


def test_full_turn_is_minus_one():
    q = quat_from_axis_angle(N, 2 * sp.pi)
    assert q == sp.Matrix([-1, 0, 0, 0])
    assert quat_to_matrix(q) == sp.eye(3)
    assert quat_from_axis_angle(N, 4 * sp.pi) == sp.Matrix([1, 0, 0, 0])


def test_conjugate():
    assert quat_conjugate(LAM) == sp.Matrix([LAM[0], -LAM[1], -LAM[2], -LAM[3]])
    assert quat_product(LAM, quat_conjugate(LAM)) == sp.Matrix(
        [sp.expand(quat_norm_squared(LAM)), 0, 0, 0]
    )


def test_rotation_of_pure_quaternion_stays_pure():
    v = sp.Matrix(sp.symbols("v_x v_y v_z", real=True))
    full = quat_product(quat_product(LAM, pure(v)), quat_conjugate(LAM))
    assert full[0] == 0
    assert quat_rotate(LAM, v) == full[1:, 0]
    assert (quat_to_matrix(LAM) * v - quat_rotate(LAM, v)).applyfunc(sp.expand) == sp.zeros(3, 1)


def test_quaternion_to_matrix_slide():
    assert equal_modulo(quat_to_matrix(LAM), quat_to_matrix_slide(LAM), [unit_norm(LAM)])
    assert not equal_modulo(quat_to_matrix(LAM), quat_to_matrix_slide(LAM))  # needs (11c)


def test_quaternion_to_matrix_sign_invariant():
    assert quat_to_matrix(LAM) == quat_to_matrix(-LAM)
    assert quat_to_matrix_slide(LAM) == quat_to_matrix_slide(-LAM)


def test_quaternion_to_matrix_equals_rodrigues():
    """R(Q(n, θ)) is Rodrigues' (10): put θ = 2α to compare half and full angles."""
    alpha = sp.Symbol("alpha", real=True)
    n = sp.Matrix(sp.symbols("x y z", real=True))
    from_quaternion = quat_to_matrix(quat_from_axis_angle(n, 2 * alpha))
    from_rodrigues = rodrigues(n, 2 * alpha).applyfunc(sp.expand_trig)
    assert equal_modulo(from_quaternion, from_rodrigues, [unit_norm(n)])


def test_eq11g_composition_matches_matrices():
    """quat_to_matrix(Q_M Q_L) == R_M R_L: Q_L first, then Q_M."""
    product = quat_to_matrix(quat_product(MU, LAM))
    assert (product - quat_to_matrix(MU) * quat_to_matrix(LAM)).applyfunc(sp.expand) == sp.zeros(3)


def test_eq11g_composition_order_concrete():
    first, then = (
        quat_from_axis_angle([0, 0, 1], sp.pi / 2),
        quat_from_axis_angle([1, 0, 0], sp.pi / 3),
    )
    combined = quat_to_matrix(quat_product(then, first))
    assert (combined - compose(rot_z(sp.pi / 2), rot_x(sp.pi / 3))).applyfunc(
        sp.simplify
    ) == sp.zeros(3)


def test_quadratic_products_from_matrix():
    products = quadratic_products(quat_to_matrix_slide(LAM))
    for (a, b), value in products.items():
        assert is_zero_modulo(value - LAM[a] * LAM[b], [unit_norm(LAM)])


def test_quat_from_matrix_sgn_is_slide_formula():
    r = matrix_symbols()
    (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = r.tolist()
    half = sp.Rational(1, 2)
    slide = sp.Matrix(
        [
            half * sp.sqrt(r11 + r22 + r33 + 1),
            half * sp.sign(r32 - r23) * sp.sqrt(r11 - r22 - r33 + 1),
            half * sp.sign(r13 - r31) * sp.sqrt(r22 - r11 - r33 + 1),
            half * sp.sign(r21 - r12) * sp.sqrt(r33 - r22 - r11 + 1),
        ]
    )
    assert quat_from_matrix_sgn(r) == slide


def test_quat_from_matrix_branches_are_the_usual_formulas():
    r = matrix_symbols()
    (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = r.tolist()
    roots = [
        sp.sqrt(1 + r11 + r22 + r33) / 2,
        sp.sqrt(1 + r11 - r22 - r33) / 2,
        sp.sqrt(1 - r11 + r22 - r33) / 2,
        sp.sqrt(1 - r11 - r22 + r33) / 2,
    ]
    l0, l1, l2, l3 = roots
    expected = {
        0: [l0, (r32 - r23) / (4 * l0), (r13 - r31) / (4 * l0), (r21 - r12) / (4 * l0)],
        1: [(r32 - r23) / (4 * l1), l1, (r12 + r21) / (4 * l1), (r13 + r31) / (4 * l1)],
        2: [(r13 - r31) / (4 * l2), (r12 + r21) / (4 * l2), l2, (r23 + r32) / (4 * l2)],
        3: [(r21 - r12) / (4 * l3), (r13 + r31) / (4 * l3), (r23 + r32) / (4 * l3), l3],
    }
    branches = quat_from_matrix_branches(r)
    for k in range(4):
        assert (branches[k] - sp.Matrix(expected[k])).applyfunc(sp.simplify) == sp.zeros(4, 1)


@pytest.mark.parametrize("theta", [sp.pi / 3, 2 * sp.pi / 3])
def test_matrix_to_quaternion_round_trip(theta):
    q = quat_from_axis_angle(N, theta)
    R = rodrigues(N, theta)
    assert (quat_from_matrix_sgn(R) - q).applyfunc(sp.simplify) == sp.zeros(4, 1)
    for k, branch in quat_from_matrix_branches(R).items():
        sign = sp.sign(q[k])
        assert (branch - sign * q).applyfunc(sp.simplify) == sp.zeros(4, 1)


def test_sgn_formula_fails_at_half_turn():
    """Erratum 6: at θ = π, λ0 = 0 and every sgn(…) is sgn(0) = 0."""
    q = quat_from_matrix_sgn(rodrigues(N, sp.pi))
    assert q == sp.zeros(4, 1)
    robust = quat_from_matrix_branches(rodrigues(N, sp.pi))[3]  # λ3 = 6/7 is the largest
    assert robust.applyfunc(sp.simplify) == sp.Matrix([0, *N])
