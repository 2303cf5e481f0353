"""Euler angles and roll–pitch–yaw: conventions, round trips robust at gimbal lock, Jacobian."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rotkit import (
    compose,
    euler_rates_matrix,
    euler_to_matrix,
    matrix_to_euler,
    rodrigues,
    rot_x,
    rot_y,
    rot_z,
)
from tests.strategies import EDGE_ANGLES, EDGE_AXES, angles, axes

PI = np.pi
CONVENTIONS = ["ZYX", "ZYZ", "xyz", "zyz", "XYZ", "ZXZ"]
LOCKS = {"ZYX": [PI / 2, -PI / 2], "ZYZ": [0.0, PI], "xyz": [PI / 2, -PI / 2], "zyz": [0.0, PI]}
#: The issue's near-singular offsets: exactly at the lock, ± 1e-9, ± 1e-12.
OFFSETS = [0.0, 1e-9, -1e-9, 1e-12, -1e-12]
ROUND_TRIP = 1e-12


def test_zyx_is_yaw_pitch_roll_about_body_axes():
    psi, theta, phi = 0.3, -0.7, 1.1
    R = euler_to_matrix([psi, theta, phi], "ZYX")
    assert np.allclose(R, rot_z(psi) @ rot_y(theta) @ rot_x(phi), atol=1e-15)
    # body axes (intrinsic) = the same turns about fixed axes in reversed order
    assert np.allclose(R, compose(rot_z(psi), rot_y(theta), rot_x(phi), frame="body"))
    assert np.allclose(R, compose(rot_x(phi), rot_y(theta), rot_z(psi), frame="fixed"))
    assert np.allclose(R, euler_to_matrix([phi, theta, psi], "xyz"))


def test_zyz():
    a, b, g = 0.3, 2.0, -2.5
    assert np.allclose(euler_to_matrix([a, b, g], "ZYZ"), rot_z(a) @ rot_y(b) @ rot_z(g))


def test_vectorized_over_leading_axes():
    rng = np.random.default_rng(1)
    a = rng.uniform(-PI, PI, size=(4, 5, 3))
    R = euler_to_matrix(a, "ZYX")
    assert R.shape == (4, 5, 3, 3)
    assert np.allclose(R[2, 3], euler_to_matrix(a[2, 3], "ZYX"))
    back = matrix_to_euler(R, "ZYX")
    assert back.shape == (4, 5, 3)
    assert euler_rates_matrix(a, "ZYX", "body").shape == (4, 5, 3, 3)


@pytest.mark.parametrize("convention", CONVENTIONS)
@given(st.tuples(angles, angles, angles))
def test_round_trip_angles_matrix_angles(convention, triple):
    R = euler_to_matrix(np.array(triple), convention)
    back = matrix_to_euler(R, convention)
    assert np.abs(euler_to_matrix(back, convention) - R).max() < ROUND_TRIP
    first, middle, third = back
    assert -PI < first <= PI and -PI < third <= PI
    if convention[0].lower() == convention[2].lower():
        assert 0.0 <= middle <= PI
    else:
        assert -PI / 2 <= middle <= PI / 2


@pytest.mark.parametrize("convention", ["ZYX", "ZYZ"])
@given(axes, angles)
def test_round_trip_matrix_angles_matrix(convention, axis, theta):
    R = rodrigues(axis, theta)
    assert np.abs(euler_to_matrix(matrix_to_euler(R, convention), convention) - R).max() < 1e-14


@pytest.mark.parametrize("convention", ["ZYX", "ZYZ", "xyz", "zyz"])
def test_round_trip_at_and_near_gimbal_lock(convention):
    """Within 1e-9 (and 1e-12, and exactly) of the lock, the matrix comes back to 1e-12.

    SciPy 1.17 snaps to the lock from 1e-7 on and loses ~2e-9 here (test_kinematics_scipy).
    """
    rng = np.random.default_rng(7)
    for lock in LOCKS[convention]:
        for offset in OFFSETS:
            a = rng.uniform(-PI, PI, size=(200, 3))
            a[:, 1] = lock + offset
            R = euler_to_matrix(a, convention)
            back = matrix_to_euler(R, convention)
            assert np.abs(euler_to_matrix(back, convention) - R).max() < ROUND_TRIP


def test_angles_near_lock_are_recovered_with_their_combination():
    """At 1e-9 from the lock the separate angles are ill-conditioned, ψ − φ is not."""
    psi, phi = 0.7, -0.4
    R = euler_to_matrix([psi, PI / 2 - 1e-9, phi], "ZYX")
    back = matrix_to_euler(R, "ZYX")
    assert abs((back[0] - back[2]) - (psi - phi)) < 1e-14
    assert abs(back[1] - (PI / 2 - 1e-9)) < 1e-15


@pytest.mark.parametrize(
    ("convention", "R", "expected"),
    [
        ("ZYX", rot_z(0.3) @ rot_y(PI / 2), [0.3, PI / 2, 0.0]),
        ("ZYX", rot_z(0.3) @ rot_y(-PI / 2), [0.3, -PI / 2, 0.0]),
        ("ZYX", rot_y(PI / 2) @ rot_x(0.3), [-0.3, PI / 2, 0.0]),  # only ψ − φ is defined
        ("ZYZ", rot_z(0.3), [0.3, 0.0, 0.0]),
        ("ZYZ", rot_z(0.3) @ rot_y(PI), [0.3, PI, 0.0]),
        ("ZYX", np.eye(3), [0.0, 0.0, 0.0]),
    ],
)
def test_at_the_lock_the_third_angle_is_zero(convention, R, expected):
    np.testing.assert_allclose(matrix_to_euler(R, convention), expected, atol=1e-15)


@pytest.mark.parametrize("theta", EDGE_ANGLES)
@pytest.mark.parametrize("axis", EDGE_AXES)
def test_edge_rotations_round_trip(axis, theta):
    R = rodrigues(axis, theta)
    for convention in ("ZYX", "ZYZ"):
        back = euler_to_matrix(matrix_to_euler(R, convention), convention)
        assert np.abs(back - R).max() < 1e-14


def test_rates_jacobian_is_singular_at_gimbal_lock():
    a = np.array([[0.4, PI / 2, -0.2], [0.4, -PI / 2, 1.0], [0.4, 0.3, 1.0]])
    J = euler_rates_matrix(a, "ZYX")
    assert np.linalg.matrix_rank(J[0]) == 2 and np.linalg.matrix_rank(J[1]) == 2
    assert np.linalg.matrix_rank(J[2]) == 3
    np.testing.assert_allclose(np.linalg.det(J), -np.cos(a[:, 1]), atol=1e-15)
    # ψ̇ = φ̇ turns about the same axis, in opposite senses: no ω at +π/2
    assert np.abs(J[0] @ [1.0, 0.0, 1.0]).max() < 1e-15
    Jb = euler_rates_matrix(a, "ZYZ", frame="body")
    np.testing.assert_allclose(np.linalg.det(Jb), -np.sin(a[:, 1]), atol=1e-15)


@given(st.tuples(angles, angles, angles), st.tuples(angles, angles, angles))
def test_rates_jacobian_matches_finite_differences(triple, rates):
    a, r = np.array(triple), np.array(rates) / 10
    h = 1e-6
    for convention in ("ZYX", "ZYZ", "zyx"):
        R = euler_to_matrix(a, convention)
        R_dot = euler_to_matrix(a + h * r, convention) - euler_to_matrix(a - h * r, convention)
        R_dot /= 2 * h
        W = R_dot @ R.T
        omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
        assert np.allclose(euler_rates_matrix(a, convention) @ r, omega, atol=1e-8)
        assert np.allclose(euler_rates_matrix(a, convention, "body") @ r, R.T @ omega, atol=1e-8)


@pytest.mark.parametrize(
    ("call", "error", "words"),
    [
        (lambda: euler_to_matrix([1, 2], "ZYX"), ValueError, r"shape \(\.\.\., 3\)"),
        (lambda: euler_to_matrix([1, 2, 3], "ZZX"), ValueError, "consecutive"),
        (lambda: euler_to_matrix([1, 2, 3], "Zyx"), ValueError, "upper case"),
        (lambda: euler_to_matrix([1, 2, 3], "ZYXZ"), ValueError, "three axis letters"),
        (lambda: euler_to_matrix([1, 2, 3], 123), TypeError, "string"),
        (lambda: euler_to_matrix([1, 2, "x"]), TypeError, "real numbers"),
        (lambda: euler_to_matrix([1, 2, np.nan]), ValueError, "finite"),
        (lambda: matrix_to_euler(2 * np.eye(3)), ValueError, "orthogonal"),
        (lambda: matrix_to_euler(np.diag([1.0, 1, -1])), ValueError, "det"),
        (lambda: matrix_to_euler(np.eye(4)), ValueError, r"\(\.\.\., 3, 3\)"),
        (lambda: euler_rates_matrix([1, 2, 3], frame="space"), ValueError, "'fixed' or 'body'"),
    ],
)
def test_refusals(call, error, words):
    with pytest.raises(error, match=words):
        call()
