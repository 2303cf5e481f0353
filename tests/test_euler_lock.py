"""matrix → Euler at and near gimbal lock, on matrices rounded through a quaternion.

A matrix that has been through a quaternion (angles → matrix → quaternion → matrix) is a
rotation only to rounding, and its entries near the lock are no longer the exact cos θ of
the middle angle: a conversion that reads the lock distance from 1 − |r31| (≈ d²/2) or
snaps to the lock below a threshold loses the outer angles there. The round trip
matrix → angles → matrix must still give the matrix back, at every distance d from the
lock, on both sides, for Tait–Bryan and proper Euler sequences, intrinsic and extrinsic.
"""

import itertools

import numpy as np
import pytest

from rotkit import euler_to_matrix, matrix_to_euler, quat_from_matrix, quat_to_matrix

PI = np.pi
#: The middle angles at which each sequence's first and third axes align.
LOCKS = {
    "ZYX": [PI / 2, -PI / 2],
    "XYZ": [PI / 2, -PI / 2],
    "xyz": [PI / 2, -PI / 2],
    "zxy": [PI / 2, -PI / 2],
    "ZYZ": [0.0, PI],
    "ZXZ": [0.0, PI],
    "zyz": [0.0, PI],
    "yxy": [0.0, PI],
}
#: Distances from the lock named by the issue, exactly 0 included.
DISTANCES = [1e-6, 1e-8, 1e-9, 1e-10, 1e-12, 0.0]
#: The issue asks for 1e-7; the conversion through the quaternion reaches rounding.
ROUND_TRIP = 1e-12


def rounded(angles, convention):
    """The matrix of ``angles``, rounded through its quaternion (matrix → q → matrix)."""
    return quat_to_matrix(quat_from_matrix(euler_to_matrix(angles, convention)))


def near_lock_angles(lock, distance, count=300, seed=0):
    """``count`` triples with random outer angles and the middle one at ``lock ± distance``."""
    rng = np.random.default_rng(seed)
    angles = rng.uniform(-PI, PI, size=(2 * count, 3))
    angles[:count, 1] = lock + distance
    angles[count:, 1] = lock - distance
    return angles


def worst_round_trip(convert, R, convention):
    return float(np.abs(euler_to_matrix(convert(R, convention), convention) - R).max())


@pytest.mark.parametrize("distance", DISTANCES)
@pytest.mark.parametrize("convention", list(LOCKS))
def test_rounded_matrices_round_trip_near_gimbal_lock(convention, distance):
    for lock in LOCKS[convention]:
        R = rounded(near_lock_angles(lock, distance), convention)
        assert worst_round_trip(matrix_to_euler, R, convention) <= ROUND_TRIP


def textbook_zyx(R, convention="ZYX"):
    """θ = −asin(r31), ψ = atan2(r21, r11), φ = atan2(r32, r33), snapped to the lock (φ = 0)
    where 1 − |r31| < 1e-12: the conversion the issue reports, kept here to show the test
    above tells it apart."""
    assert convention == "ZYX"
    r11, r12, r13 = R[..., 0, 0], R[..., 0, 1], R[..., 0, 2]
    r21, r22, r23 = R[..., 1, 0], R[..., 1, 1], R[..., 1, 2]
    r31, r32, r33 = R[..., 2, 0], R[..., 2, 1], R[..., 2, 2]
    theta = -np.arcsin(np.clip(r31, -1.0, 1.0))
    psi, phi = np.arctan2(r21, r11), np.arctan2(r32, r33)
    lock = 1.0 - np.abs(r31) < 1e-12
    up = r31 < 0  # θ = +π/2: ψ − φ = atan2(r23 − r12, r13 + r22)
    psi = np.where(lock & up, np.arctan2(r23 - r12, r13 + r22), psi)
    psi = np.where(lock & ~up, np.arctan2(-r12 - r23, r22 - r13), psi)
    phi = np.where(lock, 0.0, phi)
    return np.stack([psi, theta, phi], axis=-1)


def test_the_round_trip_check_tells_a_textbook_conversion_apart():
    """The check of the test above fails on the conversion the issue measured (so it can fail)."""
    worst = max(
        worst_round_trip(textbook_zyx, rounded(near_lock_angles(PI / 2, d), "ZYX"), "ZYX")
        for d in DISTANCES
    )
    assert worst > 1e-7


def test_rounded_round_trip_is_at_rounding_at_every_distance():
    """Finer than the issue's list: every power of ten from 1e-1 down to 1e-16, and 0."""
    distances = [10.0**-k for k in range(1, 17)] + [0.0]
    for convention, locks in LOCKS.items():
        for lock, d in itertools.product(locks, distances):
            R = rounded(near_lock_angles(lock, d, count=50, seed=3), convention)
            assert worst_round_trip(matrix_to_euler, R, convention) <= ROUND_TRIP, (lock, d)


#: The issue's edge angles, and their negatives.
EDGE = [0.0, 1e-12, -1e-12, PI - 1e-12, -(PI - 1e-12), PI, -PI, 0.5]


def edge_triples(convention):
    """Every pair of edge outer angles, with the middle angle at, near and away from the lock."""
    proper = convention[0].lower() == convention[2].lower()
    if proper:
        middles = [0.0, 1e-12, 1e-8, 0.5, PI / 2, PI - 1e-8, PI - 1e-12, PI]
    else:
        middles = [0.0, 1e-12, -1e-12, 0.5]
        middles += [s * (PI / 2 - d) for s in (1, -1) for d in (0.0, 1e-12, 1e-8)]
    return np.array(list(itertools.product(EDGE, middles, EDGE)))


@pytest.mark.parametrize("convention", list(LOCKS))
def test_edge_angles_round_trip_exact_and_rounded(convention):
    angles = edge_triples(convention)
    for R in (euler_to_matrix(angles, convention), rounded(angles, convention)):
        back = matrix_to_euler(R, convention)
        assert np.abs(euler_to_matrix(back, convention) - R).max() <= ROUND_TRIP
        first, middle, third = np.moveaxis(back, -1, 0)
        assert np.all((-PI < first) & (first <= PI) & (-PI < third) & (third <= PI))
        if convention[0].lower() == convention[2].lower():
            assert np.all((0.0 <= middle) & (middle <= PI))
        else:
            assert np.all((-PI / 2 <= middle) & (middle <= PI / 2))


@pytest.mark.parametrize("convention", list(LOCKS))
def test_edge_angles_come_back_where_they_are_defined(convention):
    """Away from the lock the angles themselves come back (±π as π, the returned range)."""
    angles = edge_triples(convention)
    lock_distance = np.min([np.abs(angles[:, 1] - lock) for lock in LOCKS[convention]], axis=0)
    inside = angles[:, 1] >= 0 if convention[0].lower() == convention[2].lower() else True
    keep = (lock_distance > 0.1) & inside
    expected = np.where(angles[keep] <= -PI, angles[keep] + 2 * PI, angles[keep])
    back = matrix_to_euler(euler_to_matrix(angles[keep], convention), convention)
    wrapped = np.angle(np.exp(1j * (back - expected)))  # difference modulo 2π
    assert np.abs(wrapped).max() < 1e-12


@pytest.mark.parametrize(
    ("convention", "middle"), [("ZYX", PI / 2), ("ZYX", -PI / 2), ("ZYZ", 0.0), ("ZYZ", PI)]
)
def test_at_the_lock_the_third_angle_is_zero_after_rounding(convention, middle):
    """Exactly at the lock, after rounding through the quaternion: third angle 0, the first
    carries the whole turn about the aligned axis, and the matrix comes back."""
    angles = np.array([[0.3, middle, 0.0], [-2.0, middle, 0.0], [PI - 1e-12, middle, 0.0]])
    R = rounded(angles, convention)
    back = matrix_to_euler(R, convention)
    np.testing.assert_allclose(back[:, 1], middle, atol=1e-15)
    assert np.abs(back[:, 2]).max() < 1e-15
    np.testing.assert_allclose(back[:, 0], angles[:, 0], atol=1e-14)
    assert np.abs(euler_to_matrix(back, convention) - R).max() <= ROUND_TRIP
