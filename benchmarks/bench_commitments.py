"""The self-check without the key (issue 18 §2): the cost of a lookup per kind, as a ratio
against the trusted check (:meth:`Exercise.judge` with the key) in the same run.

For one exercise of each committed kind (the first of the catalog), ``BENCH_COMMIT_STUDENTS``
(default 3) students: the commitment is made once (instructor side, reported too), then the
student's right answer and a wrong one (the right one off by 0.05 in its first number: no
cell matches, the whole ball is hashed, then the coarse grid and the forms) are judged
``BENCH_COMMIT_REPEAT`` (default 3) times by :func:`rotkit.grading.commitments.judge` and by
``ex.judge``. Reported: ms per lookup, right and wrong; lookup / judge; ms per commitment.
Goal: a lookup well under 1 s (the module docstring says why it costs what it costs).

Then **the build** (``make student-dist``): CPU seconds of :func:`commit` over the whole
course catalog per student, the plain path of ``BENCH_COMMIT_BASE`` (default ``e1b29f5``, the
commit before the memoized path: its ``commitments.py`` read from git and run on this rotkit)
against today's, the same students in the same run, and the commitments compared byte for
byte (the function exercises, which the old path left to the grader, apart); extrapolated to
1,000 students (today's commits everyone's-numbers exercises once per salt).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import types
from dataclasses import replace

import numpy as np

from rotkit.grading import catalog
from rotkit.grading import commitments as C
from rotkit.grading.exprtree import to_tree

STUDENTS = int(os.environ.get("BENCH_COMMIT_STUDENTS", 3))
REPEAT = int(os.environ.get("BENCH_COMMIT_REPEAT", 3))
BASE = os.environ.get("BENCH_COMMIT_BASE", "e1b29f5")
SALT = "bench-salt"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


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


def _function_data(ex, wrong: bool):
    """A function exercise's answer as the key-less kernel records it: the reference run on
    the fixed inputs (the right one), or its output off by 0.05 (the wrong one)."""
    import rotkit as rk

    cm = C.commit(ex, ex.params, salt=SALT)
    reference = getattr(rk, cm["reference"])
    cases = []
    for case in cm["cases"]:
        out = reference(*[np.asarray(a, dtype=float) for a in case["args"]])
        if wrong and isinstance(out, tuple):
            out = (out[0], float(out[1]) + 0.05)
        elif wrong:
            out = np.asarray(out) + 0.05
        cases.append({"label": case["label"], "args": case["args"],
                      "output": json.loads(json.dumps(_plain(out)))})  # fmt: skip
    return {"cases": cases, "forbidden_calls": []}


def _plain(value):
    from rotkit.grading.student_objects import to_plain

    return to_plain(value)


def _old_commitments():
    """``commitments.py`` of :data:`BASE`, run on this rotkit (None without git)."""
    try:
        source = subprocess.run(
            ["git", "show", f"{BASE}:rotkit/grading/commitments.py"],
            cwd=ROOT, capture_output=True, text=True, check=True,
        ).stdout  # fmt: skip
    except (OSError, subprocess.CalledProcessError):
        return None
    module = types.ModuleType("commitments_before")
    sys.modules[module.__name__] = module
    exec(compile(source, f"{BASE}:commitments.py", "exec"), module.__dict__)
    return module


def _build(module, students, course) -> tuple[list[float], dict]:
    """CPU seconds of ``module.commit`` over ``course`` per student, and the commitments."""
    from rotkit.grading.release_record import _others

    seconds, made = [], {}
    for student in students:
        start = time.process_time()
        for i in course:
            ex = catalog.get(i)
            p = ex.params_for(student, SALT)
            made[(student, i)] = module.commit(ex, p, salt=SALT, others=_others(ex))
        seconds.append(time.process_time() - start)
    return seconds, made


def build() -> None:
    old = _old_commitments()
    course = [i for a in catalog.MODULES for i in catalog.assignment_ids(a)]
    functions = [i for i in course if catalog.get(i).kind == "function"]
    students = [f"build{k:03d}" for k in range(STUDENTS)]
    C._SAME.clear()
    new_s, new = _build(C, students, course)
    print(f"\ncommit() over the catalog ({len(course)} exercises, {len(functions)} function "
          f"exercises), CPU s per student, {STUDENTS} students:")  # fmt: skip
    print(f"{'path':<34} {'1st student':>12} {'next ones':>10} {'1,000 students':>15}")
    rows = []
    if old is not None:
        old_s, before = _build(old, students, course)
        same = all(json.dumps(before[k], sort_keys=True) == json.dumps(new[k], sort_keys=True)
                   for k in before if k[1] not in functions)  # fmt: skip
        rows.append((f"before ({BASE})", old_s))
    rows.append(("today (memoized; functions once)", new_s))
    for name, sec in rows:
        first, rest = sec[0], float(np.median(sec[1:] if len(sec) > 1 else sec))
        total = first + 999 * rest
        print(f"{name:<34} {first:12.2f} {rest:10.2f} {total / 3600:13.2f} h", flush=True)
    if old is not None:
        ratio = float(np.median(old_s[1:] or old_s)) / float(np.median(new_s[1:] or new_s))
        print(f"per student, before / today: {ratio:.1f}×; the same commitments: {same}")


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
            C._SAME.clear()
            cm = C.commit(ex, p, salt=SALT, others=others)
            made = time.perf_counter() - start
            if kind == "function":
                right, wrong = _function_data(ex, False), _function_data(ex, True)
            else:
                expected = ex.expected_for(p)
                right, wrong = _data(ex, expected), _data(ex, _wrong(ex, expected))
            r = _timed(lambda: C.judge(ex, right, p, cm, salt=SALT))  # noqa: B023
            w = _timed(lambda: C.judge(ex, wrong, p, cm, salt=SALT))  # noqa: B023
            if kind == "function":  # the trusted comparison of the same fixed inputs
                from rotkit.grading.function_answers import check_function_data

                fixed = replace(ex.key.function, fresh=None)
                j = _timed(lambda: (check_function_data(fixed, right),  # noqa: B023
                                    check_function_data(fixed, wrong)))  # noqa: B023  # fmt: skip
            else:
                j = _timed(lambda: (ex.judge(right, p, others), ex.judge(wrong, p, others)))  # noqa: B023
            rows.append((r, w, j / 2, made))
        r, w, j, made = (float(np.median([row[i] for row in rows])) for i in range(4))
        print(f"{kind:<11} {exercise_id:<24} {1e3 * r:9.1f} {1e3 * w:9.1f} {1e3 * j:9.1f} "
              f"{max(r, w) / j:7.1f} {1e3 * made:10.0f}", flush=True)  # fmt: skip
    build()
