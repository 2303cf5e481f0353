"""rotkit against an independent implementation: SciPy's Rotation (test-only dependency).

SciPy's quaternions are scalar-last; they are converted at the edge here, explicitly.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rotkit
from tests.strategies import EDGE_ANGLES, EDGE_AXES

RNG = np.random.default_rng(20261213)
N = 2000


def to_scipy(q):
    return Rotation.from_quat(np.roll(q, -1, axis=-1))  # (λ0, λ) → (λ, λ0)


def from_scipy(r):
    return np.roll(r.as_quat(canonical=True), 1, axis=-1)


def edge_rotations():
    axes = np.array([a / np.linalg.norm(a) for a in EDGE_AXES for _ in EDGE_ANGLES])
    angles = np.array([t for _ in EDGE_AXES for t in EDGE_ANGLES])
    return axes, angles


@pytest.fixture(scope="module")
def random_quaternions():
    q = RNG.normal(size=(N, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def test_quaternion_to_matrix(random_quaternions):
    q = random_quaternions
    assert np.allclose(rotkit.quat_to_matrix(q), to_scipy(q).as_matrix(), atol=1e-14)


def test_matrix_to_quaternion(random_quaternions):
    R = to_scipy(random_quaternions).as_matrix()
    assert np.allclose(rotkit.quat_from_matrix(R), from_scipy(Rotation.from_matrix(R)), atol=1e-14)


def test_composition(random_quaternions):
    q_m, q_l = random_quaternions[: N // 2], random_quaternions[N // 2 :]
    ours = rotkit.canonical(rotkit.quat_multiply(q_m, q_l))
    theirs = from_scipy(to_scipy(q_m) * to_scipy(q_l))  # SciPy: p * q applies q first, too
    assert np.allclose(ours, theirs, atol=1e-14)


def test_rotating_vectors(random_quaternions):
    v = RNG.normal(size=(N, 3))
    q = random_quaternions
    assert np.allclose(rotkit.quat_rotate(q, v), to_scipy(q).apply(v), atol=1e-13)


def test_rodrigues_is_scipy_rotvec():
    axes, angles = edge_rotations()
    R = rotkit.rodrigues(axes, angles)
    assert np.allclose(R, Rotation.from_rotvec(axes * angles[:, None]).as_matrix(), atol=1e-15)


def angle_error(axis_a, angle_a, axis_b, angle_b):
    """Angle of the rotation between two axis/angle pairs (their relative rotation)."""
    ra = Rotation.from_rotvec(axis_a * angle_a[:, None])
    rb = Rotation.from_rotvec(axis_b * angle_b[:, None])
    return (ra.inv() * rb).magnitude()


def test_axis_angle_at_edges_at_least_as_accurate_as_scipy():
    """Against the exact (n, θ) that built each matrix, rotkit's error ≤ SciPy's (or ~1 ulp)."""
    axes, angles = edge_rotations()
    R = rotkit.rodrigues(axes, angles)
    n, theta = rotkit.axis_angle(R)
    rotvec = Rotation.from_matrix(R).as_rotvec()
    scipy_angle = np.linalg.norm(rotvec, axis=-1)
    ours = np.abs(theta - angles)
    theirs = np.abs(scipy_angle - angles)
    assert np.all(ours <= np.maximum(theirs, 4.5e-16))
    # The axis: compare directions where the angle defines one.
    defined = angles > 1e-14
    safe = np.where(scipy_angle > 0, scipy_angle, 1)[:, None]
    scipy_axis = rotvec / safe
    at_pi = np.isclose(angles, np.pi, atol=1e-9)

    def axis_error(a):
        plain = np.abs(a - axes).max(axis=-1)
        flipped = np.abs(a + axes).max(axis=-1)
        return np.where(at_pi, np.minimum(plain, flipped), plain)

    assert np.all(axis_error(n)[defined] <= np.maximum(axis_error(scipy_axis)[defined], 1e-15))
    assert np.all(axis_error(n)[defined] < 2e-15)


def test_screw_of_pure_rotation_about_offset_axis_matches_scipy_rotation():
    R = Rotation.from_rotvec([0.0, 0.0, 1.2]).as_matrix()
    axis, point, angle, d = rotkit.screw_from_transform(rotkit.rotation_about_point(R, [1, 2, 0]))
    assert np.allclose(axis, [0, 0, 1]) and np.isclose(angle, 1.2) and np.isclose(d, 0)
    assert np.allclose(point, [1, 2, 0])
