"""Angular velocity, the quaternion rate, and integration: Euler drifts, the exact step does not."""

import numpy as np
import pytest
from hypothesis import given

from rotkit import (
    angular_velocity,
    integrate_step,
    quat_derivative,
    quat_from_matrix,
    quat_multiply,
    quat_to_matrix,
    rodrigues,
    rot_z,
    skew,
    so3_exp,
)
from tests.strategies import angles, axes, unit_quaternions

OMEGA = np.array([0.3, -1.2, 0.7])
DT = 0.01
STEPS = 1000


def defects(R):
    return np.linalg.det(R) - 1, np.abs(R.T @ R - np.eye(3)).max()


def test_angular_velocity_of_a_turn_about_z():
    t, rate = 0.8, 1.7
    R = rot_z(rate * t)
    c, s = np.cos(rate * t), np.sin(rate * t)
    R_dot = rate * np.array([[-s, -c, 0], [c, -s, 0], [0, 0, 0]])
    np.testing.assert_allclose(angular_velocity(R, R_dot), [0, 0, rate], atol=1e-15)
    np.testing.assert_allclose(angular_velocity(R, R_dot, "body"), [0, 0, rate], atol=1e-15)


@given(axes, angles, axes)
def test_space_and_body_omega(axis, theta, w):
    R = rodrigues(axis, theta)
    space = angular_velocity(R, skew(w) @ R)
    body = angular_velocity(R, skew(w) @ R, "body")
    np.testing.assert_allclose(space, w, atol=1e-14)
    np.testing.assert_allclose(R @ body, w, atol=1e-14)
    np.testing.assert_allclose(angular_velocity(R, R @ skew(body), "fixed"), w, atol=1e-14)


@given(unit_quaternions, axes)
def test_quat_derivative_matches_R_dot(q, w):
    """q̇ = ½ ω ⊗ q gives, through R(q), Ṙ = [ω]× R; the body form gives R [ω_b]×."""
    h = 1e-6
    for frame, expected in (("fixed", skew(w) @ quat_to_matrix(q)), ("body", None)):
        q_dot = quat_derivative(q, w, frame)
        assert abs(np.dot(q, q_dot)) < 1e-15  # the flow keeps ‖q‖
        R_dot = (quat_to_matrix(q + h * q_dot) - quat_to_matrix(q - h * q_dot)) / (2 * h)
        if expected is None:
            expected = quat_to_matrix(q) @ skew(w)
        np.testing.assert_allclose(R_dot, expected, atol=1e-8)


def test_quat_derivative_vectorized_and_body_is_conjugated_space():
    rng = np.random.default_rng(2)
    q = rng.normal(size=(5, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    w = rng.normal(size=(5, 3))
    body = quat_derivative(q, w, "body")
    # ω_fixed = R ω_body gives the same q̇
    w_space = np.einsum("nij,nj->ni", quat_to_matrix(q), w)
    np.testing.assert_allclose(quat_derivative(q, w_space, "fixed"), body, atol=1e-15)
    assert body.shape == (5, 4)


def drift(method, state, frame="fixed", normalize=False):
    for _ in range(STEPS):
        state = integrate_step(state, OMEGA, DT, method, frame, normalize)
    return state


def test_explicit_euler_drifts_off_SO3():
    R = drift("euler", np.eye(3))
    det, orthogonality = defects(R)
    # each step multiplies det by 1 + dt²‖ω‖²
    expected = (1 + DT**2 * OMEGA @ OMEGA) ** STEPS - 1
    assert np.isclose(det, expected, rtol=1e-10)
    assert det > 0.2 and orthogonality > 0.1
    # growing with the steps
    R_half = np.eye(3)
    for _ in range(STEPS // 2):
        R_half = integrate_step(R_half, OMEGA, DT, "euler")
    assert 0 < defects(R_half)[0] < det
    q = drift("euler", np.array([1.0, 0, 0, 0]))
    assert np.isclose(q @ q, (1 + DT**2 * OMEGA @ OMEGA / 4) ** STEPS, rtol=1e-10)


@pytest.mark.parametrize("frame", ["fixed", "body"])
def test_exact_step_stays_on_SO3_and_is_exact(frame):
    R = drift("exact", np.eye(3), frame)
    det, orthogonality = defects(R)
    assert abs(det) < 1e-12 and orthogonality < 1e-12
    exact = so3_exp(STEPS * DT * OMEGA)
    assert np.abs(R - exact).max() < 1e-12
    q = drift("exact", np.array([1.0, 0, 0, 0]), frame)
    assert abs(np.linalg.norm(q) - 1) < 1e-12
    assert np.abs(quat_to_matrix(q) - exact).max() < 1e-12


def test_renormalised_euler_stays_on_SO3_but_lags():
    R = drift("euler", np.eye(3), normalize=True)
    assert max(abs(d) for d in defects(R)) < 1e-12
    error = np.abs(R - so3_exp(STEPS * DT * OMEGA)).max()
    assert 1e-6 < error < 0.1  # on the group, still first-order accurate
    q = drift("euler", np.array([1.0, 0, 0, 0]), normalize=True)
    assert abs(np.linalg.norm(q) - 1) < 1e-14


def test_body_step_on_a_rotated_start():
    R0 = rodrigues([1, 2, 3], 0.7)
    step_space = integrate_step(R0, OMEGA, 0.5, "exact", "fixed")
    step_body = integrate_step(R0, R0.T @ OMEGA, 0.5, "exact", "body")
    np.testing.assert_allclose(step_space, step_body, atol=1e-15)
    q0 = quat_from_matrix(R0)
    q1 = integrate_step(q0, OMEGA, 0.5, "exact", "fixed")
    np.testing.assert_allclose(quat_to_matrix(q1), step_space, atol=1e-15)
    q2 = integrate_step(q0, R0.T @ OMEGA, 0.5, "exact", "body")
    np.testing.assert_allclose(q1, q2, atol=1e-15)
    np.testing.assert_allclose(q1, quat_multiply(quat_from_matrix(so3_exp(0.5 * OMEGA)), q0))


def test_integrate_step_vectorized_and_tiny_steps():
    rng = np.random.default_rng(4)
    R = so3_exp(rng.normal(size=(8, 3)))
    w = rng.normal(size=(8, 3))
    dt = np.linspace(0, 1e-9, 8)
    new = integrate_step(R, w, dt)
    assert new.shape == (8, 3, 3)
    np.testing.assert_array_equal(new[0], R[0])
    q = integrate_step(np.tile([1.0, 0, 0, 0], (8, 1)), w, dt, "exact")
    np.testing.assert_allclose(q[:, 1:], 0.5 * dt[:, None] * w, rtol=1e-12)


@pytest.mark.parametrize(
    ("call", "error", "words"),
    [
        (lambda: angular_velocity(2 * np.eye(3), np.zeros((3, 3))), ValueError, "orthogonal"),
        (lambda: angular_velocity(np.eye(3), np.zeros(3)), ValueError, r"\(\.\.\., 3, 3\)"),
        (lambda: angular_velocity(np.eye(3), np.eye(3), "space"), ValueError, "'fixed'"),
        (lambda: quat_derivative([1, 0, 0], [1, 2, 3]), ValueError, r"\(\.\.\., 4\)"),
        (lambda: quat_derivative([1, 0, 0, 0], [1, 2]), ValueError, r"\(\.\.\., 3\)"),
        (lambda: integrate_step(np.eye(3), [1, 2, 3], 0.1, "rk4"), ValueError, "'euler'"),
        (lambda: integrate_step(np.ones((2, 2)), [1, 2, 3], 0.1), ValueError, "state"),
        (lambda: integrate_step(np.eye(3), [1, 2, 3], np.nan), ValueError, "finite"),
        (lambda: integrate_step(np.eye(3), [1, 2, 3], "0.1"), TypeError, "real numbers"),
    ],
)
def test_refusals(call, error, words):
    with pytest.raises(error, match=words):
        call()
