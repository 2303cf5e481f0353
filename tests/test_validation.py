"""Bad input is refused with a message that says what was expected and what came."""

import numpy as np
import pytest

import rotkit
from rotkit._blocks import BLOCK


@pytest.mark.parametrize(
    ("call", "error", "words"),
    [
        (lambda: rotkit.rot_x("ninety"), TypeError, "expected real numbers"),
        (lambda: rotkit.rot_x(None), TypeError, "expected real numbers"),
        (lambda: rotkit.rot_x(np.nan), ValueError, "finite"),
        (lambda: rotkit.rodrigues([0, 0, 0], 1.0), ValueError, "nonzero direction"),
        (
            lambda: rotkit.rodrigues([1, 0], 1.0),
            ValueError,
            r"shape \(\.\.\., 3\), got shape \(2,\)",
        ),
        (lambda: rotkit.axis_angle(np.eye(4)), ValueError, r"\(\.\.\., 3, 3\), got shape \(4, 4\)"),
        (lambda: rotkit.axis_angle(2 * np.eye(3)), ValueError, "orthogonal"),
        (lambda: rotkit.axis_angle(np.diag([1.0, 1, -1])), ValueError, "det = -1"),
        (lambda: rotkit.quat_to_matrix([1, 1, 0, 0]), ValueError, "unit quaternion"),
        (lambda: rotkit.quat_to_matrix([1, 0, 0]), ValueError, r"\(\.\.\., 4\)"),
        (lambda: rotkit.compose(np.ones((3, 3))), ValueError, "orthogonal"),
        (lambda: rotkit.homogeneous(np.eye(3), [1, 2]), ValueError, "shape"),
        (lambda: rotkit.screw_from_transform(np.ones((4, 4))), ValueError, "last row"),
        (lambda: rotkit.quat_multiply([1, 0, 0, "i"], [1, 0, 0, 0]), TypeError, "real numbers"),
    ],
)
def test_refusals(call, error, words):
    with pytest.raises(error, match=words):
        call()


def test_tolerance_admits_rounded_hand_values():
    """A matrix copied to 7 decimals is still a rotation; a quaternion too."""
    R = np.round(rotkit.rodrigues([1, 2, 3], 0.4), 7)
    rotkit.axis_angle(R)
    rotkit.quat_to_matrix(np.round(rotkit.quat_from_axis_angle([1, 2, 3], 0.4), 7))


def test_sympy_numbers_are_accepted():
    import sympy as sp

    assert np.allclose(rotkit.rot_z(sp.pi / 2), rotkit.rot_z(np.pi / 2))
    assert np.allclose(rotkit.rodrigues(sp.Matrix([0, 0, 1]).T, sp.pi), rotkit.rot_z(np.pi))


BIG = 3 * BLOCK + 17  # several blocks of the kernels that check their blocks themselves


def unit_batch(n=BIG, seed=5):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


@pytest.mark.parametrize(
    "call",
    [
        lambda q: rotkit.quat_to_matrix(q),
        lambda q: rotkit.quat_rotate(q, np.ones(3)),
        lambda q: rotkit.quat_to_axis_angle(q),
        lambda q: rotkit.slerp(q, q, 0.5),
    ],
)
def test_a_bad_quaternion_in_a_late_block_is_refused_with_the_batch_worst(call):
    """The error names the worst of the whole batch, not of the first block found wrong."""
    q = unit_batch()
    q[5] *= 1 + 2e-6  # first block
    q[2 * BLOCK + 3] *= 1 + 7e-6  # third block: the worst
    with pytest.raises(ValueError, match=r"unit quaternion .* off by 7e-06"):
        call(q)
    q = unit_batch()
    q[BIG - 1, 2] = np.nan
    with pytest.raises(ValueError, match="finite"):
        call(q)
    q[BIG - 1, 2] = np.inf
    with pytest.raises(ValueError, match="finite"):
        call(q)


def test_a_bad_vector_is_refused_by_quat_rotate():
    v = np.ones((BIG, 3))
    v[BLOCK + 1, 0] = np.nan
    with pytest.raises(ValueError, match="v: expected finite"):
        rotkit.quat_rotate(unit_batch(), v)


def test_quaternions_within_the_tolerance_give_rotations():
    """A quaternion off the unit sphere by up to 1e-6 is renormalised inside the kernels."""
    q = unit_batch()
    scale = np.random.default_rng(6).uniform(1 - 9e-7, 1 + 9e-7, size=(BIG, 1))
    R = rotkit.quat_to_matrix(q * scale)
    assert np.abs(R - rotkit.quat_to_matrix(q)).max() < 2e-15  # not renormalised: 1.8e-6
    v = np.random.default_rng(7).normal(size=(BIG, 3))
    rotated = rotkit.quat_rotate(q * scale, v)
    assert np.abs(rotated - np.einsum("nij,nj->ni", R, v)).max() < 1e-14


@pytest.mark.parametrize(
    ("bad", "words"),
    [
        (np.diag([1.0, 1.0, -1.0]), "det = -1"),
        (np.diag([1.0, 1.0, 1.0 + 3e-6]), r"max \|RᵀR − I\| = 6e-06"),
        (np.full((3, 3), np.nan), "finite"),
    ],
)
def test_a_bad_matrix_in_a_late_block_is_refused(bad, words):
    R = np.broadcast_to(np.eye(3), (BIG, 3, 3)).copy()
    R[2 * BLOCK + 5] = bad
    for call in (rotkit.quat_from_matrix, rotkit.matrix_to_euler, rotkit.axis_angle):
        with pytest.raises(ValueError, match=words):
            call(R)
