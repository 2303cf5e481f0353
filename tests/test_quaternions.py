"""Quaternions: (11b), (11c), (11e), (11g), quaternion ↔ matrix, rotation of vectors, slerp."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rotkit import (
    canonical,
    compose,
    quat_conjugate,
    quat_from_axis_angle,
    quat_from_matrix,
    quat_multiply,
    quat_rotate,
    quat_to_axis_angle,
    quat_to_matrix,
    rodrigues,
    rot_x,
    rot_y,
    rot_z,
    slerp,
)
from tests.strategies import EDGE_ANGLES, EDGE_AXES, angles, axes, unit_quaternions

PI = np.pi
ONE, I, J, K = np.eye(4)


def same_rotation(p, q, atol=1e-12):
    return min(np.abs(p - q).max(), np.abs(p + q).max()) < atol


def test_eq11e_hamilton_rules():
    for unit_ in (I, J, K):
        assert np.allclose(quat_multiply(unit_, unit_), -ONE)
    assert np.allclose(quat_multiply(quat_multiply(I, J), K), -ONE)
    assert np.allclose(quat_multiply(I, J), K) and np.allclose(quat_multiply(J, I), -K)
    assert np.allclose(quat_multiply(J, K), I) and np.allclose(quat_multiply(K, J), -I)
    assert np.allclose(quat_multiply(K, I), J) and np.allclose(quat_multiply(I, K), -J)


def test_eq11b_axis_and_angle():
    q = quat_from_axis_angle([0, 0, 2], PI / 3)  # axis normalised
    assert np.allclose(q, [np.cos(PI / 6), 0, 0, np.sin(PI / 6)])
    # 360° gives −1: the same rotation, the other sign.
    assert np.allclose(quat_from_axis_angle([1, 0, 0], 2 * PI), -ONE)


@given(axes, angles)
def test_eq11c_rotation_quaternions_are_unit(axis, theta):
    assert np.isclose(np.linalg.norm(quat_from_axis_angle(axis, theta)), 1.0)


@given(unit_quaternions, unit_quaternions)
def test_eq11g_product_composes_like_matrices(q_m, q_l):
    """Q_M Q_L applies Q_L first, as R_M R_L."""
    product = quat_to_matrix(quat_multiply(q_m, q_l))
    assert np.allclose(product, quat_to_matrix(q_m) @ quat_to_matrix(q_l), atol=1e-12)


@given(unit_quaternions, unit_quaternions, unit_quaternions)
def test_product_is_associative_not_commutative(a, b, c):
    left = quat_multiply(quat_multiply(a, b), c)
    assert np.allclose(left, quat_multiply(a, quat_multiply(b, c)), atol=1e-12)


def test_product_vector_form_of_eq11g():
    mu = np.array([0.3, -0.2, 0.5, 0.1])
    la = np.array([-0.7, 0.4, 0.2, 0.9])
    scalar = mu[0] * la[0] - mu[1:] @ la[1:]
    vector = mu[0] * la[1:] + la[0] * mu[1:] + np.cross(mu[1:], la[1:])
    assert np.allclose(quat_multiply(mu, la), np.r_[scalar, vector])


@given(unit_quaternions)
def test_conjugate_is_the_inverse(q):
    assert np.allclose(quat_multiply(q, quat_conjugate(q)), ONE, atol=1e-12)


@given(unit_quaternions)
def test_q_and_minus_q_are_the_same_rotation(q):
    assert np.allclose(quat_to_matrix(q), quat_to_matrix(-q))
    back = quat_from_matrix(quat_to_matrix(-q))
    assert back[0] >= 0 and same_rotation(back, q)
    assert np.array_equal(canonical(-q), canonical(q))


@given(unit_quaternions)
def test_quaternion_matrix_round_trip(q):
    R = quat_to_matrix(q)
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.isclose(np.linalg.det(R), 1.0)
    back = quat_from_matrix(R)
    assert back[0] >= 0
    assert same_rotation(back, q)


@given(axes, angles)
def test_quaternion_to_matrix_equals_rodrigues(axis, theta):
    assert np.allclose(quat_to_matrix(quat_from_axis_angle(axis, theta)), rodrigues(axis, theta))


@pytest.mark.parametrize("theta", EDGE_ANGLES)
@pytest.mark.parametrize("axis", EDGE_AXES)
def test_matrix_to_quaternion_robust_at_edges(axis, theta):
    q = quat_from_axis_angle(axis, theta)
    back = quat_from_matrix(rodrigues(axis, theta))
    assert same_rotation(back, q, atol=4e-16 * 8)
    assert back[0] >= 0


@pytest.mark.parametrize("theta", EDGE_ANGLES)
@pytest.mark.parametrize("axis", EDGE_AXES)
def test_quat_to_axis_angle_at_edges(axis, theta):
    n, angle = quat_to_axis_angle(quat_from_axis_angle(axis, theta))
    assert abs(angle - theta) < 1e-15
    if theta > 0:
        expected = np.asarray(axis) / np.linalg.norm(axis)
        # At θ = π, n and −n are the same rotation.
        assert np.abs(n - expected).max() < 1e-15 or (
            theta == PI and np.abs(n + expected).max() < 1e-15
        )


def test_quat_to_axis_angle_at_zero_returns_the_documented_axis():
    n, angle = quat_to_axis_angle([1.0, 0, 0, 0])
    assert angle == 0 and np.array_equal(n, [1.0, 0, 0])


def test_canonical_form_at_180_degrees():
    assert np.array_equal(canonical([0.0, 0.0, -1.0, 0.0]), [0.0, 0.0, 1.0, 0.0])
    exact_half_turn_about_y = np.diag([-1.0, 1.0, -1.0])
    assert np.array_equal(quat_from_matrix(exact_half_turn_about_y), [0.0, 0.0, 1.0, 0.0])
    assert np.allclose(quat_from_matrix(rot_y(PI)), [0.0, 0.0, 1.0, 0.0], atol=1e-16)


@given(unit_quaternions, st.tuples(*[st.floats(-10, 10)] * 3).map(np.array))
def test_rotating_a_vector_matches_the_matrix_and_q_v_qstar(q, v):
    assert np.allclose(quat_rotate(q, v), quat_to_matrix(q) @ v, atol=1e-10)
    pure = np.r_[0.0, v]
    qvq = quat_multiply(quat_multiply(q, pure), quat_conjugate(q))
    assert np.allclose(quat_rotate(q, v), qvq[1:], atol=1e-10)


def test_exercise_3_5_quaternions_compose_like_exercise_3_2():
    qz = quat_from_axis_angle([0, 0, 1], PI / 2)
    qy = quat_from_axis_angle([0, 1, 0], PI / 2)
    assert np.allclose(quat_to_matrix(quat_multiply(qy, qz)), compose(rot_z(PI / 2), rot_y(PI / 2)))


@given(unit_quaternions, unit_quaternions, st.floats(0, 1))
def test_slerp_endpoints_unit_and_constant_speed(q0, q1, t):
    assert same_rotation(slerp(q0, q1, 0.0), q0, 1e-9)
    assert same_rotation(slerp(q0, q1, 1.0), q1, 1e-9)
    q = slerp(q0, q1, t)
    assert np.isclose(np.linalg.norm(q), 1.0)
    # Angle travelled is t times the whole (shorter) rotation.
    whole = quat_to_axis_angle(quat_multiply(q1, quat_conjugate(q0)))[1]
    part = quat_to_axis_angle(quat_multiply(q, quat_conjugate(q0)))[1]
    assert np.isclose(part, t * whole, atol=1e-6)


def test_slerp_vectorised_and_identical_inputs():
    q = quat_from_axis_angle([1, 0, 0], 0.5)
    ts = np.linspace(0, 1, 5)
    out = slerp(q, q, ts)
    assert out.shape == (5, 4) and np.allclose(out, q)
    halfway = slerp(ONE, quat_from_axis_angle([0, 0, 1], 1.0), 0.5)
    assert np.allclose(halfway, quat_from_axis_angle([0, 0, 1], 0.5))


def test_rotation_of_x_about_z():
    q = quat_from_axis_angle([0, 0, 1], PI / 2)
    assert np.allclose(quat_rotate(q, [1, 0, 0]), [0, 1, 0])
    assert np.allclose(quat_to_matrix(q), rot_z(PI / 2))
    assert np.allclose(quat_to_matrix(quat_from_axis_angle([1, 0, 0], 0.3)), rot_x(0.3))
