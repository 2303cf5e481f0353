"""rotkit's NumPy kernels side by side with SciPy's Rotation, in the same run, as ratios.

Batches of N = 1,000,000 (set BENCH_N to change). Each operation starts from plain arrays
and ends with plain arrays on both sides, so SciPy's conversions are counted as a user
would pay them; quaternions are scalar first for rotkit, converted at the edge for SciPy.
Ratio = SciPy's time / rotkit's time (above 1: rotkit is faster).
Targets: quaternion composition ≥ 5×; every other kernel at least as fast as SciPy (≥ 1×).
"""

import os
import subprocess
import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation

import rotkit

N = int(os.environ.get("BENCH_N", 1_000_000))
REPEAT = 3


def best_time(fn):
    times = []
    for _ in range(REPEAT):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def inputs():
    rng = np.random.default_rng(0)
    q = rng.normal(size=(2, N, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    v = rng.normal(size=(N, 3))
    R = rotkit.quat_to_matrix(q[0])
    return q[0], q[1], np.roll(q[0], -1, -1), np.roll(q[1], -1, -1), v, R


def cases():
    qa, qb, sa, sb, v, R = inputs()
    ra = Rotation.from_quat(sa)
    rng = np.random.default_rng(1)
    e = rng.uniform(-np.pi, np.pi, size=(N, 3))
    rv = rng.normal(size=(N, 3))
    M = R + 1e-3 * rng.normal(size=(N, 3, 3))  # drifted off SO(3)
    return [
        (
            "compose quaternions",
            lambda: rotkit.quat_multiply(qa, qb),
            lambda: (Rotation.from_quat(sa) * Rotation.from_quat(sb)).as_quat(),
            5.0,
        ),
        (
            "quaternion → matrix",
            lambda: rotkit.quat_to_matrix(qa),
            lambda: Rotation.from_quat(sa).as_matrix(),
            1.0,
        ),
        (
            "matrix → quaternion",
            lambda: rotkit.quat_from_matrix(R),
            lambda: Rotation.from_matrix(R).as_quat(),
            1.0,
        ),
        (
            "rotate vectors (quaternion)",
            lambda: rotkit.quat_rotate(qa, v),
            lambda: ra.apply(v),
            1.0,
        ),
        (
            "rotate vectors (matrix)",
            lambda: np.einsum("nij,nj->ni", R, v),
            lambda: ra.apply(v),
            1.0,
        ),
        (
            "axis_angle",
            lambda: rotkit.axis_angle(R),
            lambda: Rotation.from_matrix(R).as_rotvec(),
            1.0,
        ),
        (
            "euler ZYX → matrix",
            lambda: rotkit.euler_to_matrix(e, "ZYX"),
            lambda: Rotation.from_euler("ZYX", e).as_matrix(),
            1.0,
        ),
        (
            "matrix → euler ZYX",
            lambda: rotkit.matrix_to_euler(R, "ZYX"),
            lambda: Rotation.from_matrix(R).as_euler("ZYX"),
            1.0,
        ),
        (
            "so3_exp (rotvec → matrix)",
            lambda: rotkit.so3_exp(rv),
            lambda: Rotation.from_rotvec(rv).as_matrix(),
            1.0,
        ),
        (
            "so3_log (matrix → rotvec)",
            lambda: rotkit.so3_log(R),
            lambda: Rotation.from_matrix(R).as_rotvec(),
            1.0,
        ),
        (
            "quat_exp (rotvec → quaternion)",
            lambda: rotkit.quat_exp(rv),
            lambda: Rotation.from_rotvec(rv).as_quat(),
            1.0,
        ),
        (
            "quat_log (quaternion → rotvec)",
            lambda: rotkit.quat_log(qa),
            lambda: Rotation.from_quat(sa).as_rotvec(),
            1.0,
        ),
        (
            "quat_distance (SciPy: magnitude)",
            lambda: rotkit.quat_distance(qa, qb),
            lambda: (Rotation.from_quat(sa).inv() * Rotation.from_quat(sb)).magnitude(),
            1.0,
        ),
        (
            "project_to_so3 (SciPy: from_matrix)",
            lambda: rotkit.project_to_so3(M),
            lambda: Rotation.from_matrix(M).as_matrix(),
            1.0,
        ),
        (
            "quat_derivative (SciPy: ω ⊗ q)",
            lambda: rotkit.quat_derivative(qa, v),
            lambda: pure_times(v, sa),
            1.0,
        ),
        (
            "exact step, quaternion",
            lambda: rotkit.integrate_step(qa, v, 0.01, "exact"),
            lambda: (Rotation.from_rotvec(0.01 * v) * Rotation.from_quat(sa)).as_quat(),
            1.0,
        ),
        (
            "exact step, matrix",
            lambda: rotkit.integrate_step(R, v, 0.01, "exact"),
            lambda: (Rotation.from_rotvec(0.01 * v) * Rotation.from_matrix(R)).as_matrix(),
            1.0,
        ),
    ]


def pure_times(omega, q_scalar_last):
    """½ {0, ω} ⊗ q with SciPy's quaternion product (its nearest operation to q̇)."""
    pure = np.concatenate([omega, np.zeros((len(omega), 1))], axis=-1)
    product = Rotation.from_quat(pure) * Rotation.from_quat(q_scalar_last)
    return 0.5 * product.as_quat(canonical=False)


def import_time():
    code = "import time; t = time.perf_counter(); import rotkit; print(time.perf_counter() - t)"
    runs = [
        float(subprocess.check_output([sys.executable, "-c", code], text=True)) for _ in range(3)
    ]
    return min(runs)


def derive_time():
    code = (
        "import time, rotkit.sym as s; t = time.perf_counter(); s.derive_all(); "
        "print(time.perf_counter() - t)"
    )
    return float(subprocess.check_output([sys.executable, "-c", code], text=True))


def main():
    print(f"N = {N:,}; best of {REPEAT}; ratio = SciPy / rotkit")
    print(f"{'operation':30s} {'rotkit s':>10s} {'SciPy s':>10s} {'ratio':>7s}  target")
    for name, ours, theirs, target in cases():
        t_ours, t_theirs = best_time(ours), best_time(theirs)
        ratio = t_theirs / t_ours
        verdict = "ok" if ratio >= target else "MISSED"
        print(f"{name:30s} {t_ours:10.4f} {t_theirs:10.4f} {ratio:7.2f}  ≥ {target:g} {verdict}")
    print(f"\nimport rotkit: {import_time():.3f} s (target < 1 s)")
    try:
        print(f"rotkit.sym.derive_all(): {derive_time():.2f} s (target < 5 s)")
    except subprocess.CalledProcessError:
        print("rotkit.sym.derive_all(): failed (see the error above)")


if __name__ == "__main__":
    main()
