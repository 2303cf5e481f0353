"""Rodrigues' formula (10) (slide "Passage Axe/Angle => Matrice de cos. dir.")."""

import sympy as sp

from rotkit.sym import (
    is_zero_modulo,
    rodrigues,
    rodrigues_derivation,
    rodrigues_slide,
    skew,
    unit_norm,
)

x, y, z, theta = sp.symbols("x y z theta", real=True)
N = sp.Matrix([x, y, z])


def test_eq10_rodrigues_derived_equals_slide():
    derived = rodrigues(N, theta)
    assert (derived - rodrigues_slide(N, theta)).applyfunc(sp.expand) == sp.zeros(3)


def test_eq10_slide_form_typed():
    c, s = sp.cos(theta), sp.sin(theta)
    slide = (
        (1 - c) * sp.Matrix([[x * x, x * y, x * z], [x * y, y * y, y * z], [x * z, y * z, z * z]])
        + c * sp.eye(3)
        + s * sp.Matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    )
    assert rodrigues_slide(N, theta) == slide


def test_skew_is_cross_product():
    v = sp.Matrix(sp.symbols("a b c", real=True))
    assert skew(N) * v == N.cross(v)


def test_derivation_steps():
    steps = rodrigues_derivation(N, theta)
    unit = [unit_norm(N)]
    assert steps.v_par + steps.v_perp == steps.v
    assert is_zero_modulo(steps.v_perp.dot(N), unit)  # v_perp ⟂ n
    assert is_zero_modulo(steps.w.dot(steps.v_perp))  # w ⟂ v_perp
    assert is_zero_modulo(steps.w.dot(steps.w) - steps.v_perp.dot(steps.v_perp), unit)
    assert steps.v_rotated.jacobian(steps.v).applyfunc(sp.expand) == steps.matrix


def test_eq10_is_a_rotation_for_unit_axis():
    R = rodrigues(N, theta)
    unit = [unit_norm(N)]
    assert is_zero_modulo(R.T * R - sp.eye(3), unit)
    assert is_zero_modulo(R.det() - 1, unit)
    assert is_zero_modulo(R * N - N, unit)  # the axis is fixed


def test_eq10_special_angles():
    n = sp.Matrix([2, 3, 6]) / 7
    assert rodrigues(n, 0) == sp.eye(3)
    assert rodrigues(n, sp.pi) == 2 * n * n.T - sp.eye(3)
    assert rodrigues(n, 2 * sp.pi) == sp.eye(3)
