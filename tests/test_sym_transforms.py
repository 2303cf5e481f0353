"""Homogeneous transforms (12), (13) and the screw (slide "Mouvement général 3D: Vis")."""

import sympy as sp

from rotkit.sym import (
    homogeneous,
    is_zero_modulo,
    matrix_symbols,
    rodrigues,
    rotation_about_point,
    screw_axis_point,
    screw_from_transform,
    screw_to_transform,
    translation,
    unit_norm,
)

R = matrix_symbols()
P = sp.Matrix(sp.symbols("p_x p_y p_z", real=True))
T_VEC = sp.Matrix(sp.symbols("t_x t_y t_z", real=True))
N = sp.Matrix([2, 3, 6]) / 7


def test_eq12_homogeneous():
    T = homogeneous(R, T_VEC)
    assert T.shape == (4, 4)
    assert T[:3, :3] == R and T[:3, 3] == T_VEC
    assert T[3, :] == sp.Matrix([[0, 0, 0, 1]])
    point = sp.Matrix(sp.symbols("a b c", real=True))
    assert (T * sp.Matrix([*point, 1]))[:3, 0] == R * point + T_VEC


def test_translation():
    assert translation(P) == homogeneous(sp.eye(3), P)
    assert translation(P) * translation(-P) == sp.eye(4)


def test_eq13_rotation_about_point():
    derived = rotation_about_point(R, P)
    expected = homogeneous(R, P - R * P)
    assert (derived - expected).applyfunc(sp.expand) == sp.zeros(4)


def test_eq13_points_of_the_axis_are_fixed():
    theta, s = sp.symbols("theta s", real=True)
    n = sp.Matrix(sp.symbols("x y z", real=True))
    T = rotation_about_point(rodrigues(n, theta), P)
    on_axis = P + s * n
    image = T * sp.Matrix([*on_axis, 1])
    assert is_zero_modulo(image[:3, 0] - on_axis, [unit_norm(n)])


def test_screw_axis_point_solves_the_equation():
    """(I − R) c = t − d n, c ⟂ n, for a generic angle (θ = 2α to relate cot(θ/2) and θ)."""
    alpha = sp.Symbol("alpha", positive=True)
    Rn = rodrigues(N, 2 * alpha)
    c = screw_axis_point(Rn, T_VEC, N, 2 * alpha)
    d = N.dot(T_VEC)
    residual = (sp.eye(3) - Rn) * c - (T_VEC - d * N)
    # cos 2α, sin 2α in terms of α; then multiply by sin α to clear cot α = cos α / sin α
    cot_free = residual.applyfunc(
        lambda e: sp.expand_trig(e).xreplace({sp.cot(alpha): sp.cos(alpha) / sp.sin(alpha)})
    )
    assert is_zero_modulo(cot_free * sp.sin(alpha))
    assert sp.simplify(N.dot(c)) == 0


def test_screw_round_trip():
    a, d = sp.symbols("a d", real=True)
    point = a * sp.Matrix([3, -2, 0])  # ⟂ N: the point of the axis closest to the origin
    for theta in (sp.pi / 3, sp.pi / 2, 5 * sp.pi / 6):
        T = screw_to_transform(N, point, theta, d)
        screw = screw_from_transform(T)
        assert screw.axis.applyfunc(sp.simplify) == N
        assert sp.simplify(screw.angle - theta) == 0
        assert sp.simplify(screw.translation - d) == 0
        assert (screw.point - point).applyfunc(sp.simplify) == sp.zeros(3, 1)
        rebuilt = screw_to_transform(screw.axis, screw.point, screw.angle, screw.translation)
        assert (rebuilt - T).applyfunc(sp.simplify) == sp.zeros(4)


def test_screw_is_rotation_about_axis_plus_translation_along_it():
    theta, d = sp.symbols("theta d", real=True)
    T = screw_to_transform(N, P, theta, d)
    expected = translation(d * N) * rotation_about_point(rodrigues(N, theta), P)
    assert (T - expected).applyfunc(sp.expand) == sp.zeros(4)
    # the translation along the axis commutes with the rotation about it
    other = rotation_about_point(rodrigues(N, theta), P) * translation(d * N)
    assert is_zero_modulo(T - other)
