"""What a student waits for, as ratios against a baseline measured in the same run: the
symbolic derivations (``rotkit.sym.derive_all``, cold in a fresh interpreter and warm), a
self-check checked again (matrix, function, symbolic and a wrong quaternion), and the
symbolic check of a big expression. The tests check what keeps these fast (cheap
simplifications only, nothing recomputed by a repeated check, simplify never called); this
file measures how fast, which a clock in a test cannot do on a shared machine.

The baseline is a fixed piece of SymPy and NumPy work, the kind every measured step does:
the product of R_z(a) R_y(b) R_x(c) expanded entry by entry, then 2,000 NumPy SVDs of a 3×3
matrix. Ratio = the step's time / the baseline's (below 1: faster than the baseline).
Reported beside the ratio: the time itself (ms), against the course's targets (docs/DESIGN.md
"Performance that users feel": a self-check under 0.1 s; derive_all well under the 5 s of a
notebook cell). Measured on two shared cores under load (December 2026): baseline 53 ms;
derive_all cold 62× (3.3 s), warm 21× (1.1 s); a repeated self-check ≤ 0.55× (29 ms for
ex_rodrigues, which runs the student's function on every input; 0.2–1 ms for the others);
the big symbolic check 2.5×.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import numpy as np

REPEAT = int(os.environ.get("BENCH_LATENCY_REPEAT", 5))


def best(fn, repeat: int = REPEAT) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def baseline() -> None:
    import sympy as sp

    a, b, c = sp.symbols("a b c", real=True)
    ca, sa, cb, sb, cc, sc = sp.cos(a), sp.sin(a), sp.cos(b), sp.sin(b), sp.cos(c), sp.sin(c)
    Rz = sp.Matrix([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    Ry = sp.Matrix([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    Rx = sp.Matrix([[1, 0, 0], [0, cc, -sc], [0, sc, cc]])
    (Rz * Ry * Rx * (Rz * Ry * Rx).T).applyfunc(sp.expand)
    M = np.random.default_rng(0).normal(size=(3, 3))
    for _ in range(2000):
        np.linalg.svd(M)


def _cold_derive_all() -> float:
    code = (
        "import time, rotkit.sym as s; t = time.perf_counter(); s.derive_all();"
        " print(time.perf_counter() - t)"
    )
    return min(
        float(
            subprocess.run(
                [sys.executable, "-c", code], capture_output=True, text=True, check=True
            ).stdout
        )  # fmt: skip
        for _ in range(max(1, REPEAT // 2))
    )


def _self_checks():
    import sympy as sp

    import rotkit as rk
    from rotkit.grading import check, identity

    identity.preview()  # the lecture's numbers, as the notebooks' preview

    def rodrigues(axis, angle):
        n = np.asarray(axis, dtype=float)
        K = rk.skew(n)
        return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K

    phi = sp.Symbol("phi")
    cases = {
        "ex3_2a (matrix)": ("ex3_2a", [[0, 0, 1], [1, 0, 0], [0, 1, 0]]),
        "ex_rodrigues (function)": ("ex_rodrigues", rodrigues),
        "ex3_1 (symbolic)": ("ex3_1", rk.sym.rot_y(phi)),
        "ex3_5 (quaternion, wrong)": ("ex3_5", [0.1, 0.2, 0.3, 0.4]),
    }
    for name, (exercise_id, answer) in cases.items():
        check(exercise_id, answer)  # the first call imports and caches
        yield name, best(lambda e=exercise_id, a=answer: check(e, a))


def _big_symbolic() -> float:
    import sympy as sp

    from rotkit.grading.symbolic import check_symbolic

    x, phi = sp.symbols("x phi")
    huge = sp.expand((x + phi + 1) ** 12)
    return best(lambda: check_symbolic(huge + 1, (x + phi + 1) ** 12), repeat=max(1, REPEAT // 2))


def main() -> None:
    import rotkit.sym

    baseline()  # imports
    base = best(baseline)
    print(f"baseline (SymPy product expanded, 2,000 SVDs): {base * 1e3:.1f} ms")
    rows = [("derive_all, cold (fresh interpreter)", _cold_derive_all(), 5.0)]
    rotkit.sym.derive_all()
    rows.append(("derive_all, warm", best(rotkit.sym.derive_all, repeat=max(1, REPEAT // 2)), 5.0))
    rows += [(f"self-check again: {name}", t, 0.1) for name, t in _self_checks()]
    rows.append(("symbolic check of a 376-op expression", _big_symbolic(), 5.0))
    width = max(len(name) for name, _t, _goal in rows)
    for name, t, goal in rows:
        flag = "" if t <= goal else f"  (over the {goal:g} s target)"
        print(f"{name:<{width}}  {t * 1e3:9.1f} ms  {t / base:7.2f} × baseline{flag}")


if __name__ == "__main__":
    main()
