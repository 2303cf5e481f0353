"""Elementary rotations from the angles between axes (slide "Calcul de la matrice de rotation
autour de l'axe Z", Exercice 3.1)."""

import pytest
import sympy as sp

from rotkit.sym import angle_table, is_zero_modulo, rodrigues, rot, rot_x, rot_y, rot_z

phi = sp.Symbol("phi", real=True)
c, s = sp.cos(phi), sp.sin(phi)

SLIDE = {
    "x": sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]]),
    "y": sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
    "z": sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
}
FUNCTIONS = {"x": rot_x, "y": rot_y, "z": rot_z}


@pytest.mark.parametrize("axis", "xyz")
def test_elementary_rotation_equals_slide_exactly(axis):
    assert FUNCTIONS[axis](phi) == SLIDE[axis]
    assert rot(axis, phi) == SLIDE[axis]


def test_rz_angle_table():
    table = angle_table("z", phi)
    half_pi = sp.pi / 2
    assert table == sp.Matrix(
        [[phi, half_pi + phi, half_pi], [half_pi - phi, phi, half_pi], [half_pi, half_pi, 0]]
    )
    assert sp.cos(table[0, 1]) == -sp.sin(phi)  # cos(π/2 + θ) = −sin θ


@pytest.mark.parametrize("axis", "xyz")
def test_elementary_rotation_is_rotation(axis):
    R = FUNCTIONS[axis](phi)
    assert is_zero_modulo(R.T * R - sp.eye(3))
    assert is_zero_modulo(R.det() - 1)


@pytest.mark.parametrize("axis", "xyz")
def test_elementary_rotation_agrees_with_rodrigues(axis):
    """Two independent derivations: angles between axes, and Rodrigues (10)."""
    unit = sp.eye(3)[:, "xyz".index(axis)]
    assert (FUNCTIONS[axis](phi) - rodrigues(unit, phi)).applyfunc(sp.expand) == sp.zeros(3)


def test_numbers_accepted():
    assert rot_z(sp.pi / 2) == sp.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    assert rot_x(sp.pi) == sp.diag(1, -1, -1)
    assert rot_y(0) == sp.eye(3)
    numeric = rot_y(0.5)
    assert abs(numeric[0, 2] - sp.sin(0.5)) < 1e-15


def test_right_hand_rule():
    """A positive quarter turn about z takes x onto y."""
    assert rot_z(sp.pi / 2) * sp.Matrix([1, 0, 0]) == sp.Matrix([0, 1, 0])
    assert rot_x(sp.pi / 2) * sp.Matrix([0, 1, 0]) == sp.Matrix([0, 0, 1])
    assert rot_y(sp.pi / 2) * sp.Matrix([0, 0, 1]) == sp.Matrix([1, 0, 0])
