"""The kinematics kernels against SciPy (test-only): Rotation.from_euler/as_euler, from_rotvec,
and scipy.linalg.expm/logm for Rodrigues as exp(θ[n]×) and (11) as its logarithm.

SciPy's sequences: upper case = intrinsic, lower case = extrinsic, as rotkit's.
"""

import itertools
import warnings

import numpy as np
import pytest
from scipy.linalg import expm, logm
from scipy.spatial.transform import Rotation

import rotkit
from tests.strategies import EDGE_ANGLES, EDGE_AXES

RNG = np.random.default_rng(20261215)
N = 2000
SEQUENCES = [
    "".join(s) for s in itertools.product("xyz", repeat=3) if s[0] != s[1] and s[1] != s[2]
]
SEQUENCES += [s.upper() for s in SEQUENCES]


def scipy_euler(R, sequence):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "Gimbal lock detected"
        return Rotation.from_matrix(R).as_euler(sequence)


@pytest.mark.parametrize("sequence", SEQUENCES)
def test_euler_to_matrix_is_scipy_from_euler(sequence):
    angles = RNG.uniform(-2 * np.pi, 2 * np.pi, size=(N, 3))
    ours = rotkit.euler_to_matrix(angles, sequence)
    assert np.abs(ours - Rotation.from_euler(sequence, angles).as_matrix()).max() < 1e-14


@pytest.mark.parametrize("sequence", SEQUENCES)
def test_matrix_to_euler_is_scipy_as_euler_away_from_the_lock(sequence):
    angles = RNG.uniform(-np.pi, np.pi, size=(N, 3))
    proper = sequence[0].lower() == sequence[2].lower()
    angles[:, 1] = RNG.uniform(0.1, np.pi - 0.1, N) if proper else RNG.uniform(-1.4, 1.4, N)
    R = rotkit.euler_to_matrix(angles, sequence)
    ours = rotkit.matrix_to_euler(R, sequence)
    assert np.abs(ours - scipy_euler(R, sequence)).max() < 1e-12
    assert np.abs(ours - angles).max() < 1e-12


@pytest.mark.parametrize(("sequence", "lock"), [("ZYX", np.pi / 2), ("ZYZ", 0.0)])
def test_near_gimbal_lock_rotkit_round_trips_where_scipy_loses(sequence, lock):
    """1e-9 from the lock: rotkit's round trip is at rounding, SciPy's (snaps at 1e-7) ~2e-9."""
    angles = RNG.uniform(-np.pi, np.pi, size=(N, 3))
    angles[:, 1] = lock + 1e-9
    R = rotkit.euler_to_matrix(angles, sequence)
    ours = np.abs(rotkit.euler_to_matrix(rotkit.matrix_to_euler(R, sequence), sequence) - R)
    theirs = np.abs(Rotation.from_euler(sequence, scipy_euler(R, sequence)).as_matrix() - R)
    assert ours.max() < 1e-14
    assert theirs.max() > 1e-10  # documents SciPy 1.17's loss; rotkit does not rely on it


def test_so3_exp_is_from_rotvec_and_expm():
    axes = np.array([a / np.linalg.norm(a) for a in EDGE_AXES for _ in EDGE_ANGLES])
    angles = np.array([t for _ in EDGE_AXES for t in EDGE_ANGLES])
    v = np.concatenate([axes * angles[:, None], RNG.normal(size=(200, 3)) * 2])
    ours = rotkit.so3_exp(v)
    assert np.abs(ours - Rotation.from_rotvec(v).as_matrix()).max() < 4e-15
    for vector, R in zip(v, ours, strict=True):
        # expm (Padé, scaling and squaring) is itself off by ~1e-13 at ‖v‖ ≈ 5
        assert np.abs(R - expm(rotkit.skew(vector))).max() < 1e-12 * max(1, vector @ vector)


def test_so3_log_is_as_rotvec_and_logm():
    v = RNG.normal(size=(300, 3))
    v *= (RNG.uniform(0, np.pi - 1e-3, 300) / np.linalg.norm(v, axis=1))[:, None]
    R = Rotation.from_rotvec(v).as_matrix()
    ours = rotkit.so3_log(R)
    assert np.abs(ours - Rotation.from_matrix(R).as_rotvec()).max() < 1e-13
    assert np.abs(ours - v).max() < 1e-13
    for vector, matrix in zip(ours[:50], R[:50], strict=True):
        assert np.abs(rotkit.skew(vector) - np.real(logm(matrix))).max() < 1e-10


def test_exact_step_is_expm():
    R0 = Rotation.from_rotvec([0.2, -0.4, 1.0]).as_matrix()
    omega, dt = np.array([1.0, 2.0, -0.5]), 0.3
    expected = expm(dt * rotkit.skew(omega)) @ R0
    assert np.abs(rotkit.integrate_step(R0, omega, dt) - expected).max() < 1e-14
    q = rotkit.integrate_step(rotkit.quat_from_matrix(R0), omega, dt)
    assert np.abs(rotkit.quat_to_matrix(q) - expected).max() < 1e-14
