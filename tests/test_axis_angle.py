"""Rodrigues (10) and matrix → axis/angle (11), robust over all of SO(3)."""

import numpy as np
import pytest
from hypothesis import given

from rotkit import axis_angle, rodrigues, rot_x, rot_y, skew
from rotkit.textbook import axis_angle_eq11, quat_from_matrix_sgn
from tests.strategies import EDGE_ANGLES, EDGE_AXES, angles, axes, half_open_angles

PI = np.pi


def test_eq10_rodrigues_slide_form():
    n = np.array([2.0, -1.0, 2.0]) / 3.0
    theta = 0.8
    x, y, z = n
    slide = (
        (1 - np.cos(theta)) * np.outer(n, n)
        + np.cos(theta) * np.eye(3)
        + np.sin(theta) * np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    )
    assert np.allclose(rodrigues(n, theta), slide)


@given(axes, angles)
def test_rodrigues_is_a_rotation_about_its_axis(axis, theta):
    R = rodrigues(axis, theta)
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.isclose(np.linalg.det(R), 1.0)
    assert np.allclose(R @ axis, axis)
    assert np.isclose(np.trace(R), 1 + 2 * np.cos(theta))


@given(axes, angles)
def test_axis_angle_equivalences(axis, theta):
    """(n, θ) ≡ (−n, −θ) ≡ (n, θ + 2π)."""
    R = rodrigues(axis, theta)
    assert np.allclose(rodrigues(-axis, -theta), R)
    assert np.allclose(rodrigues(axis, theta + 2 * PI), R)


@given(axes, half_open_angles)
def test_eq11_round_trip(axis, theta):
    n, angle = axis_angle(rodrigues(axis, theta))
    assert 0 <= angle <= PI
    assert np.allclose(rodrigues(n, angle), rodrigues(axis, theta), atol=1e-12)


@pytest.mark.parametrize("theta", EDGE_ANGLES)
@pytest.mark.parametrize("axis", EDGE_AXES)
def test_eq11_robust_to_machine_precision_at_edges(axis, theta):
    expected = np.asarray(axis) / np.linalg.norm(axis)
    n, angle = axis_angle(rodrigues(axis, theta))
    assert abs(angle - theta) < 4e-16 * 4
    if theta > 1e-14:
        error = min(np.abs(n - expected).max(), np.abs(n + expected).max() if theta == PI else 1)
        assert error < 1e-15 * 4


@pytest.mark.parametrize("theta", [1e-100, 1e-161, 1e-200, 1e-300])
def test_axis_is_unit_at_angles_whose_squares_underflow(theta):
    n, angle = axis_angle(rodrigues([0.0, 0.6, 0.8], theta))
    assert np.isclose(np.linalg.norm(n), 1.0, atol=1e-15) and np.isclose(angle, theta, rtol=1e-12)
    assert np.allclose(n, [0.0, 0.6, 0.8], atol=1e-15)


def test_axis_angle_of_identity_returns_the_documented_axis():
    n, angle = axis_angle(np.eye(3))
    assert angle == 0 and np.array_equal(n, [1.0, 0, 0])


def test_axis_angle_vectorised():
    R = rodrigues([[1, 0, 0], [0, 1, 0]], [0.1, 3.0])
    n, angle = axis_angle(R)
    assert n.shape == (2, 3) and angle.shape == (2,)
    assert np.allclose(angle, [0.1, 3.0])


def test_skew_is_the_cross_product():
    a, b = np.array([1.0, 2, 3]), np.array([-0.5, 4, 1])
    assert np.allclose(skew(a) @ b, np.cross(a, b))


def test_textbook_eq11_fails_where_the_slide_says():
    axis, angle = axis_angle_eq11(np.eye(3))
    assert angle == 0 and np.all(np.isnan(axis))  # sin θ = 0: the axis is 0/0
    n = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    near, at = rodrigues(n, PI - 1e-12), rodrigues(n, PI)
    assert np.abs(axis_angle_eq11(near)[0] - n).max() > 1e-6  # digits lost
    assert np.abs(axis_angle_eq11(at)[0] - n).max() > 0.1  # noise over 0
    for R in (near, at):
        assert np.abs(axis_angle(R)[0] - n).max() < 1e-15


def test_textbook_sgn_quaternion_fails_near_180_degrees():
    n = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    q = quat_from_matrix_sgn(rodrigues(n, PI))
    # sgn(r32 − r23) of a difference that is 0 up to rounding: a component is lost.
    assert np.abs(q[1:] - n).max() > 0.1
    assert np.allclose(quat_from_matrix_sgn(rot_x(0.5)), [np.cos(0.25), np.sin(0.25), 0, 0])
    assert np.allclose(quat_from_matrix_sgn(rot_y(-0.5)), [np.cos(0.25), 0, -np.sin(0.25), 0])
