"""exp and log on SO(3), the projection back onto it, quaternion renormalisation."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rotkit import (
    axis_angle,
    project_to_so3,
    quat_normalize,
    rodrigues,
    skew,
    so3_exp,
    so3_log,
    vee,
)
from tests.strategies import EDGE_ANGLES, EDGE_AXES, axes, finite, half_open_angles, unit

PI = np.pi


def is_rotation(R, tol=1e-12):
    return (
        np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max() < tol
        and np.abs(np.linalg.det(R) - 1).max() < tol
    )


@given(axes, half_open_angles)
def test_exp_is_rodrigues(axis, theta):
    R = so3_exp(axis * theta)
    assert is_rotation(R)
    assert np.abs(R - rodrigues(axis, theta)).max() < 1e-15


@given(axes, half_open_angles)
def test_exp_of_log_and_log_of_exp(axis, theta):
    R = rodrigues(axis, theta)
    assert np.abs(so3_exp(so3_log(R)) - R).max() < 1e-14
    if theta < PI - 1e-6:  # below π the logarithm is unique
        assert np.abs(so3_log(so3_exp(axis * theta)) - axis * theta).max() < 1e-14


def test_exp_near_zero():
    assert np.array_equal(so3_exp([0.0, 0.0, 0.0]), np.eye(3))
    v = np.array([1e-12, -2e-12, 3e-12])
    R = so3_exp(v)
    # full relative precision in the first-order (skew) part, no rounding of 1 + 1e-12 in it
    np.testing.assert_allclose((R - R.T) / 2, skew(v), rtol=1e-15, atol=0)
    np.testing.assert_allclose(R - np.eye(3), skew(v) + skew(v) @ skew(v) / 2, atol=1e-22)
    np.testing.assert_allclose(so3_log(R), v, rtol=1e-10, atol=0)


@pytest.mark.parametrize("theta", EDGE_ANGLES)
@pytest.mark.parametrize("axis", EDGE_AXES)
def test_log_at_edges(axis, theta):
    n = unit(axis)
    v = so3_log(rodrigues(n, theta))
    if theta == PI or theta > PI - 1e-9:  # ±v both right at π
        assert min(np.abs(v - n * theta).max(), np.abs(v + n * theta).max()) < 1e-15 * 8
    else:
        assert np.abs(v - n * theta).max() < 1e-15 * 8
    assert np.linalg.norm(v) <= PI * (1 + 4e-16)


def test_log_norm_in_0_pi_and_vectorized():
    rng = np.random.default_rng(3)
    v = rng.normal(size=(6, 7, 3)) * 3
    R = so3_exp(v)
    assert R.shape == (6, 7, 3, 3)
    w = so3_log(R)
    assert w.shape == (6, 7, 3) and np.all(np.linalg.norm(w, axis=-1) <= PI + 1e-15)
    assert np.abs(so3_exp(w) - R).max() < 1e-14
    n, theta = axis_angle(R)
    np.testing.assert_allclose(w, n * theta[..., None])


@given(st.tuples(*[finite] * 9))
def test_project_to_so3_gives_a_rotation_and_is_idempotent(entries):
    M = np.array(entries).reshape(3, 3)
    R = project_to_so3(M)
    assert is_rotation(R, 1e-12)
    assert np.abs(project_to_so3(R) - R).max() < 1e-14


@given(axes, half_open_angles)
def test_project_to_so3_is_the_identity_on_rotations(axis, theta):
    R = rodrigues(axis, theta)
    assert np.abs(project_to_so3(R) - R).max() < 1e-14


def test_project_to_so3_is_the_nearest_rotation():
    rng = np.random.default_rng(5)
    R = rodrigues([1, 2, 3], 0.9)
    M = R + 1e-3 * rng.normal(size=(3, 3))
    P = project_to_so3(M)
    # nearer than any other rotation nearby
    for v in rng.normal(size=(200, 3)) * 1e-2:
        assert np.linalg.norm(M - P) <= np.linalg.norm(M - so3_exp(v) @ P) + 1e-15
    # a reflection goes to a rotation (det +1), not to itself
    reflection = np.diag([1.0, 1.0, -1.0])
    assert np.isclose(np.linalg.det(project_to_so3(reflection)), 1.0)
    # polar factor: symmetric positive stretch removed
    S = np.diag([1.5, 0.7, 1.1])
    assert np.abs(project_to_so3(R @ S) - R).max() < 1e-14


def test_vee_is_the_inverse_of_skew():
    v = np.array([[1.0, -2.0, 3.0], [0.0, 1e-300, -5.0]])
    np.testing.assert_array_equal(vee(skew(v)), v)
    # the skew part is read
    np.testing.assert_array_equal(vee(skew(v[0]) + np.eye(3)), v[0])


def test_quat_normalize():
    q = np.array([[2.0, 0.0, 0.0, 0.0], [-1.0, 1.0, 1.0, 1.0]])
    np.testing.assert_allclose(quat_normalize(q), [[1, 0, 0, 0], [-0.5, 0.5, 0.5, 0.5]])


@pytest.mark.parametrize(
    ("call", "error", "words"),
    [
        (lambda: so3_exp([1.0, 2.0]), ValueError, r"shape \(\.\.\., 3\)"),
        (lambda: so3_exp([1.0, 2.0, np.inf]), ValueError, "finite"),
        (lambda: so3_exp("x"), TypeError, "real numbers"),
        (lambda: so3_log(np.ones((3, 3))), ValueError, "orthogonal"),
        (lambda: so3_log(-np.eye(3)), ValueError, "det"),
        (lambda: project_to_so3(np.eye(2)), ValueError, r"\(\.\.\., 3, 3\)"),
        (lambda: project_to_so3([[np.nan] * 3] * 3), ValueError, "finite"),
        (lambda: quat_normalize([0.0, 0.0, 0.0, 0.0]), ValueError, "nonzero"),
        (lambda: quat_normalize([1.0, 0.0, 0.0]), ValueError, r"\(\.\.\., 4\)"),
        (lambda: vee(np.zeros(3)), ValueError, r"\(\.\.\., 3, 3\)"),
    ],
)
def test_refusals(call, error, words):
    with pytest.raises(error, match=words):
        call()


def svd_projection(M):
    """The SVD formula of the docstring, U diag(1, 1, det(U Vᵀ)) Vᵀ: the oracle."""
    U, _, Vt = np.linalg.svd(M)
    d = np.sign(np.linalg.det(U @ Vt))
    U = np.concatenate([U[..., :2], U[..., 2:] * d[..., None, None]], axis=-1)
    return U @ Vt


def test_project_to_so3_is_the_svd_projection():
    """Horn's eigenvector method gives the SVD's rotation wherever the nearest one is unique
    (rank ≥ 2): drifted rotations, any matrix of either determinant sign, rank 2, any scale."""
    rng = np.random.default_rng(11)
    n = 3000
    R = so3_exp(rng.normal(size=(n, 3)) * 2)
    cases = [
        R + 1e-3 * rng.normal(size=(n, 3, 3)),  # drifted
        rng.normal(size=(n, 3, 3)),  # anything, half of them with det < 0
        R @ np.diag([2.0, 1.0, -0.5]) @ so3_exp(rng.normal(size=(n, 3))),  # reflections
        R @ np.diag([2.0, 0.5, 0.0]) @ so3_exp(rng.normal(size=(n, 3))),  # rank 2
    ]
    for M in cases:
        expected = svd_projection(M)
        # ill-conditioned only where the two smallest singular values nearly tie (for det < 0)
        assert np.quantile(np.abs(project_to_so3(M) - expected).max(axis=(1, 2)), 0.99) < 1e-12
        assert np.abs(project_to_so3(M) - expected).max() < 1e-6
    M = cases[0]
    for factor in (1e-300, 1e300):
        assert np.abs(project_to_so3(factor * M) - project_to_so3(M)).max() < 1e-14
    assert is_rotation(project_to_so3(np.zeros((3, 3))))
