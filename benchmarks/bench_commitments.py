"""The self-check without the key (issue 18 §2): the cost of a lookup per kind, as a ratio
against the trusted check (:meth:`Exercise.judge` with the key) in the same run.

For one exercise of each committed kind (the first of the catalog), ``BENCH_COMMIT_STUDENTS``
(default 3) students: the commitment is made once (instructor side, reported too), then the
student's right answer and a wrong one (the right one off by 0.05 in its first number: no
cell matches, the whole ball is hashed, then the coarse grid and the forms) are judged
``BENCH_COMMIT_REPEAT`` (default 3) times by :func:`rotkit.grading.commitments.judge` and by
``ex.judge``. Reported: ms per lookup, right and wrong; lookup / judge; ms per commitment.
Goal: a lookup well under 1 s (the module docstring says why it costs what it costs).
"""

from __future__ import annotations

import os
import time

import numpy as np

from rotkit.grading import catalog
from rotkit.grading import commitments as C
from rotkit.grading.exprtree import to_tree

STUDENTS = int(os.environ.get("BENCH_COMMIT_STUDENTS", 3))
REPEAT = int(os.environ.get("BENCH_COMMIT_REPEAT", 3))
SALT = "bench-salt"


def _data(ex, answer):
    return to_tree(answer) if ex.kind == "symbolic" else ex.rule.serialize(answer, None)


def _wrong(ex, expected):
    if ex.kind == "symbolic":
        return expected + expected.applyfunc(lambda e: e * 0 + 1) / 7
    if ex.kind in ("axis_angle", "screw"):
        parts = list(expected)
        parts[-1] = float(parts[-1]) + 0.05
        return tuple(parts)
    wrong = np.array(expected, dtype=float)
    wrong.flat[0] += 0.05
    return wrong


def _timed(fn) -> float:
    best = float("inf")
    for _ in range(REPEAT):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    picked: dict[str, str] = {}
    for i in catalog.ids():
        kind = catalog.get(i).kind
        if kind in C.KINDS_COMMITTED:
            picked.setdefault(kind, i)
    print(f"{'kind':<11} {'exercise':<24} {'right ms':>9} {'wrong ms':>9} {'judge ms':>9} "
          f"{'ratio':>7} {'commit ms':>10}")  # fmt: skip
    for kind, exercise_id in picked.items():
        ex = catalog.get(exercise_id)
        rows = []
        for k in range(STUDENTS):
            student = f"bench{k}"
            p = ex.params_for(student)
            others = [("the lecture's numbers", dict(ex.params))]
            start = time.perf_counter()
            cm = C.commit(ex, p, salt=SALT, others=others)
            made = time.perf_counter() - start
            expected = ex.expected_for(p)
            right, wrong = _data(ex, expected), _data(ex, _wrong(ex, expected))
            r = _timed(lambda: C.judge(ex, right, p, cm, salt=SALT))  # noqa: B023
            w = _timed(lambda: C.judge(ex, wrong, p, cm, salt=SALT))  # noqa: B023
            j = _timed(lambda: (ex.judge(right, p, others), ex.judge(wrong, p, others)))  # noqa: B023
            rows.append((r, w, j / 2, made))
        r, w, j, made = (float(np.median([row[i] for row in rows])) for i in range(4))
        print(f"{kind:<11} {exercise_id:<24} {1e3 * r:9.1f} {1e3 * w:9.1f} {1e3 * j:9.1f} "
              f"{max(r, w) / j:7.1f} {1e3 * made:10.0f}", flush=True)  # fmt: skip
