"""Matrix → axis/angle, eq. (11), and its two defects (slide "Utilisation de la relation (11)")."""

import sympy as sp

from rotkit.sym import (
    axis_angle_eq11,
    rodrigues,
    rot_x,
    sign_ambiguity,
    singularity_examples,
    slide_matrix,
)

N = sp.Matrix([2, 3, 6]) / 7


def test_eq11_axis_angle_formula_as_printed():
    a, b, c, d, e, f, g, h, i = sp.symbols("a b c d e f g h i", real=True)
    plus, minus = axis_angle_eq11(slide_matrix())
    root = sp.sqrt((f - h) ** 2 + (g - c) ** 2 + (b - d) ** 2) / 2
    assert plus.cos_theta == minus.cos_theta == ((a + e + i) - 1) / 2
    assert plus.sin_theta == root and minus.sin_theta == -root
    assert plus.numerator == sp.Matrix([f - h, g - c, b - d])
    expected = sp.Matrix([f - h, g - c, b - d]) / (2 * root)
    assert (plus.axis - expected).applyfunc(sp.simplify) == sp.zeros(3, 1)
    assert (minus.axis + expected).applyfunc(sp.simplify) == sp.zeros(3, 1)


def test_eq11_numerator_is_2_sin_theta_axis():
    """For R = Rodrigues(n, θ) the differences are exactly 2 sin θ n, for any θ."""
    theta = sp.Symbol("theta", real=True)
    n = sp.Matrix(sp.symbols("x y z", real=True))
    solution = axis_angle_eq11(rodrigues(n, theta))[0]
    assert (solution.numerator - 2 * sp.sin(theta) * n).applyfunc(sp.expand) == sp.zeros(3, 1)


def test_eq11_inverts_rodrigues():
    for theta in (sp.pi / 3, sp.pi / 7, 2 * sp.pi / 3):
        plus, minus = axis_angle_eq11(rodrigues(N, theta))
        assert plus.axis.applyfunc(sp.simplify) == N
        assert sp.simplify(plus.theta - theta) == 0
        assert minus.axis.applyfunc(sp.simplify) == -N
        assert sp.simplify(minus.theta + theta) == 0


def test_eq11_defect_1_sign_ambiguity():
    theta = sp.Symbol("theta", real=True)
    n = sp.Matrix(sp.symbols("x y z", real=True))
    shown = sign_ambiguity(n, theta)
    assert shown.difference == sp.zeros(3)
    # and both roots of (11) describe the one matrix
    R = rodrigues(N, sp.pi / 3)
    for solution in axis_angle_eq11(R):
        rebuilt = rodrigues(solution.axis, solution.theta)
        assert (rebuilt - R).applyfunc(sp.simplify) == sp.zeros(3)


def test_eq11_defect_2_singular_at_sin_zero():
    examples = singularity_examples()
    identity, half_turn = examples["identity"], examples["half_turn_x"]
    for example in (identity, half_turn):
        assert example.numerator == sp.zeros(3, 1)
        assert example.denominator == 0
        assert all(entry is sp.nan for entry in example.axis)
    assert identity.cos_theta == 1 and identity.theta == 0
    assert half_turn.cos_theta == -1 and half_turn.theta == sp.pi
    # the axis of R_x(π) exists (it is x) although (11) cannot find it
    assert rodrigues([1, 0, 0], sp.pi) == rot_x(sp.pi)
