"""Homogeneous transforms (12), rotation about an axis off the origin (13), screws."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rotkit import (
    homogeneous,
    rodrigues,
    rot_z,
    rotation_about_point,
    screw_from_transform,
    screw_to_transform,
)
from tests.strategies import EDGE_ANGLES, axes, half_open_angles

points = st.tuples(*[st.floats(-5, 5)] * 3).map(np.array)


def translation(p):
    return homogeneous(np.eye(3), p)


def test_eq12_homogeneous_maps_points():
    T = homogeneous(rot_z(np.pi / 2), [1.0, 2.0, 3.0])
    assert T.shape == (4, 4) and np.array_equal(T[3], [0, 0, 0, 1])
    assert np.allclose(T @ [1, 0, 0, 1], [1, 3, 3, 1])


@given(axes, half_open_angles, points)
def test_eq13_rotation_about_point(axis, theta, p):
    R = rodrigues(axis, theta)
    T = rotation_about_point(R, p)
    assert np.allclose(T, translation(p) @ homogeneous(R, np.zeros(3)) @ translation(-p))
    assert np.allclose(T[:3, 3], p - R @ p)
    assert np.allclose(T @ np.r_[p, 1], np.r_[p, 1])  # the point on the axis does not move


@given(axes, st.floats(1e-6, np.pi), points, st.floats(-3, 3))
def test_screw_round_trip(axis, theta, point, d):
    T = screw_to_transform(axis, point, theta, d)
    n, c, angle, dd = screw_from_transform(T)
    assert np.allclose(screw_to_transform(n, c, angle, dd), T, atol=1e-7)
    assert abs(np.dot(c, n)) < 1e-6 * max(1, np.linalg.norm(c))  # the point closest to origin


@pytest.mark.parametrize("theta", EDGE_ANGLES)
def test_screw_at_edge_angles(theta):
    T = screw_to_transform([0, 1, 0], [1.0, 0, 0.5], theta, 0.7)
    n, c, angle, d = screw_from_transform(T)
    assert np.allclose(screw_to_transform(n, c, angle, d), T, atol=1e-9)


def test_screw_of_pure_translation_and_identity():
    n, c, angle, d = screw_from_transform(translation([0, 0, 2.0]))
    assert np.allclose(n, [0, 0, 1]) and angle == 0 and np.isclose(d, 2) and np.allclose(c, 0)
    n, c, angle, d = screw_from_transform(np.eye(4))
    assert angle == 0 and d == 0 and np.allclose(n, [1, 0, 0])


def test_screw_vectorised():
    T = screw_to_transform([[0, 0, 1], [1, 0, 0]], [[1, 0, 0], [0, 1, 0]], [0.5, 2.0], [1.0, -1.0])
    n, c, angle, d = screw_from_transform(T)
    assert n.shape == (2, 3) and np.allclose(angle, [0.5, 2.0]) and np.allclose(d, [1, -1])
