"""Grading benchmark: N synthetic submissions, `make grade` vs serial `nbgrader autograde`.

The class (a mix of right, half right, wrong and broken submissions: an infinite loop, a
kernel that dies, a file that is not JSON) is built from the fixture assignment of the tests
and graded twice in the same run, each on its own copy of the course and its own gradebook:

- rotkit.classroom (every core, sandboxed kernels, verdicts recomputed, feedback HTML and
  grades.csv included);
- plain ``nbgrader autograde`` (one notebook at a time, autograde only: no feedback).

N defaults to 24; ``ROTKIT_BENCH_N=200 python -m benchmarks`` or
``python benchmarks/bench_grading.py 200`` for a class of 200.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "fixtures" / "classroom"))


def _build(root: Path, n: int) -> list[str]:
    import classroom_helpers as h

    h.make_course(root)
    return h.synthetic_class(root, n)


def run_ours(root: Path) -> float:
    from rotkit.classroom import pipeline

    t = time.perf_counter()
    result = pipeline.grade(pipeline.Options(root=str(root), progress=False))
    elapsed = time.perf_counter() - t
    if result["errors"]:
        print(f"  (rotkit.classroom: {len(result['errors'])} grader errors)", file=sys.stderr)
    return elapsed, result


def run_nbgrader(root: Path) -> float:
    nbgrader = str(Path(sys.executable).with_name("nbgrader"))
    env = dict(os.environ, PATH=str(Path(sys.executable).parent) + os.pathsep + os.environ["PATH"])
    subprocess.run([nbgrader, "generate_assignment", "rot1", "--force"], cwd=root, env=env,
                   check=True, capture_output=True)  # fmt: skip
    t = time.perf_counter()
    subprocess.run(
        [nbgrader, "autograde", "rot1", "--force"], cwd=root, env=env, capture_output=True
    )  # fmt: skip  (non-zero: some submissions failed)
    return time.perf_counter() - t


def main(n: int | None = None) -> dict:
    if n is None:
        n = int(sys.argv[1]) if len(sys.argv) > 1 else int(os.environ.get("ROTKIT_BENCH_N", 24))
    base = Path(tempfile.mkdtemp(prefix="rotkit-bench-grading-"))
    try:
        ours_root, plain_root = base / "ours", base / "plain"
        _build(ours_root, n)
        shutil.copytree(ours_root, plain_root)
        for db in plain_root.glob("gradebook.db"):
            db.unlink()
        ours, result = run_ours(ours_root)
        plain = run_nbgrader(plain_root)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    rows = [
        ("rotkit.classroom (make grade)", ours, f"{result['workers']} workers, feedback + csv"),
        ("nbgrader autograde (serial)", plain, "1 notebook at a time, no feedback"),
    ]
    print(f"\nGrading {n} synthetic submissions on {os.cpu_count()} cores")
    print(f"{'pipeline':<32} {'total s':>9} {'s/submission':>13}  notes")
    for name, total, notes in rows:
        print(f"{name:<32} {total:>9.1f} {total / n:>13.2f}  {notes}")
    print(f"ratio rotkit.classroom / nbgrader serial: {ours / plain:.2f} "
          f"({plain / ours:.1f}x faster)")  # fmt: skip
    return {"n": n, "ours_s": ours, "nbgrader_s": plain, "ratio": ours / plain}


if __name__ == "__main__":
    main()
