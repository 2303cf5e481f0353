"""Successive rotations (slides "Rotations successives", Exercices 3.2–3.4)."""

import pytest
import sympy as sp

from rotkit.sym import compose, is_zero_modulo, rodrigues, rot_x, rot_y, rot_z

a, b, g = sp.symbols("a b g", real=True)


def test_fixed_axes_last_rotation_on_the_left():
    assert compose(rot_x(a), rot_y(b), rot_z(g)) == rot_z(g) * rot_y(b) * rot_x(a)


def test_body_axes_first_rotation_on_the_left():
    assert compose(rot_x(a), rot_y(b), rot_z(g), frame="body") == rot_x(a) * rot_y(b) * rot_z(g)


def test_single_rotation():
    assert compose(rot_x(a)) == rot_x(a)
    assert compose(rot_x(a), frame="body") == rot_x(a)


def test_unknown_frame_raises():
    with pytest.raises(ValueError):
        compose(rot_x(a), frame="world")


def test_no_rotation_raises():
    with pytest.raises(TypeError):
        compose()


def test_exercise_3_2():
    half = sp.pi / 2
    # a) 90° about z, then 90° about y (fixed axes)
    assert compose(rot_z(half), rot_y(half)) == sp.Matrix([[0, 0, 1], [1, 0, 0], [0, 1, 0]])
    # b) 90° about y, then 90° about z
    assert compose(rot_y(half), rot_z(half)) == sp.Matrix([[0, -1, 0], [0, 0, 1], [-1, 0, 0]])
    # about body axes, a) equals b) about fixed axes
    assert compose(rot_z(half), rot_y(half), frame="body") == compose(rot_y(half), rot_z(half))


def test_exercise_3_4_bring_axis_onto_x():
    """R = A R_x(θ) Aᵀ with A x̂ = w is the rotation about w (erratum 3)."""
    phi, theta = sp.symbols("phi theta", real=True)
    w = sp.Matrix([sp.cos(phi), sp.sin(phi), 0])
    A = rot_z(phi)
    assert A * sp.Matrix([1, 0, 0]) == w
    R = compose(rot_z(-phi), rot_x(theta), rot_z(phi))
    assert is_zero_modulo(R - rodrigues(w, theta))
