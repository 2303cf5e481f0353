"""Verdicts with classmates (issue 19 §1): the cost per answer at 10, 100, 300 and 1,000
classmates, right and wrong answers, the old path beside the new one in the same run.

``verdict(..., others=classmates)`` tells ``other_variant`` when a wrong answer is right for a
classmate's numbers. The old path (:func:`old_verdict`, kept here to be measured) drew every
classmate's parameters for every answer, then :meth:`Exercise.judge` checked a wrong answer
against each of them; the new one (``rotkit.grading.verdict``) checks a right answer once and
looks a wrong one up in an index of the classmates' expected answers
(:mod:`rotkit.grading.classmates`), built on the exercise's first wrong answer.

The drawn matrix and quaternion exercises of the catalog (22 today); for each class size a fresh
salt, then, as a grader worker meets them:

- *first wrong answer*: one per exercise, the new path; it draws the class (once per worker
  and exercise: it builds the index, and the exercises' caches keep the draws);
- *right* / *wrong* answers of ``BENCH_VERDICT_STUDENTS`` (default 4) students of the
  class, each exercise: their own right answer, and a wrong one (a known mistake, off by
  0.05: the full diagnosis runs), judged by the new path and by the old one (whose draws
  are then cached too: the old algorithm at its best; as shipped, its cache emptied itself
  at 256 entries and it drew the class again for every answer).

Then the index of a grading run (issue 19 §1, last cost): ``make grade`` builds it once in the
instructor's process (:func:`rotkit.grading.classmates.share`) from the numbers frozen at
release, and each worker installs the bytes instead of drawing the class:

- *shared build*: ``share`` of those exercises from the class's frozen numbers (recorded as
  ``releases/<a>.json`` would, every draw and expected answer forgotten first), once per run;
- *install*: ``install`` of those bytes in a worker (the rest of the answers above are judged
  with the installed index, as a worker does);
- beside them the *first wrong answer* above: the build each worker paid before, by drawing.

Reported: ms per answer; new(N) / new(10) (goal ≤ 1.5); old / new; the index's memory; the
build per worker (drawn) beside the shared build per run and its install per worker.
``BENCH_VERDICT_SIZES=10,100`` for other sizes. Goal: ≤ 2 ms per answer at 1,000.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np

from rotkit.grading import catalog, verdict
from rotkit.grading.catalog import get
from rotkit.grading.exercises import to_numbers
from rotkit.grading.i18n import _

try:
    from rotkit.grading import classmates
except ImportError:  # a checkout from before the index: only the old path exists
    classmates = None

SIZES = tuple(int(n) for n in os.environ.get("BENCH_VERDICT_SIZES", "10,100,300,1000").split(","))
STUDENTS = int(os.environ.get("BENCH_VERDICT_STUDENTS", 4))
REPEAT = int(os.environ.get("BENCH_VERDICT_REPEAT", 3))


def old_verdict(exercise_id, payload, *, student, salt, others):
    """The verdict as it was: every alternative drawn before the answer is checked."""
    exercise = get(exercise_id)
    params = exercise.params_for(student, salt)
    alternatives = []
    if exercise.draw is not None:
        alternatives.append((_("the lecture's numbers"), dict(exercise.params)))
        alternatives += [
            (_("another student's numbers"), exercise.params_for(other, salt))
            for other in others
            if other != student
        ]
    return exercise.judge(payload["answer"], params, alternatives).with_points(exercise.points)


def exercises() -> list[str]:
    return [i for i in catalog.ids() if get(i).kind in ("matrix", "quaternion") and get(i).draw]


def answers(exercise_id, student, salt):
    """(right, wrong) payloads: the student's own answer, and the transpose or the quaternion
    scalar last (known mistakes) with its first number off by 0.05 (no classmate's answer)."""
    exercise = get(exercise_id)
    right = np.asarray(to_numbers(exercise.expected_for(exercise.params_for(student, salt))))
    wrong = right.T.copy() if exercise.kind == "matrix" else np.roll(right, -1)
    wrong.flat[0] += 0.05
    return tuple(
        {"exercise": exercise_id, "kind": exercise.kind, "answer": a.tolist()}
        for a in (right, wrong)
    )


def timed(judge, exercise_id, payload, repeat=1, **kwargs) -> tuple[float, str]:
    """The best of ``repeat`` runs (the machine is shared: the best is the cost), and the code."""
    best = math.inf
    for _run in range(repeat):
        start = time.perf_counter()
        fb = judge(exercise_id, payload, **kwargs)
        best = min(best, time.perf_counter() - start)
    return best, fb.code


def one_size(n: int) -> dict:
    ids = exercises()
    salt = f"bench-verdicts-{n}"
    others = [f"{100000 + 37 * k:06d}" for k in range(n)]
    graded = others[1 : 1 + STUDENTS]
    # the answers are made first: their draws are not what is measured
    made = {(s, e): answers(e, s, salt) for s in [others[0], *graded] for e in ids}
    out = {"n": n, "first": 0.0, "new": {"right": [], "wrong": []}}
    for e in ids:
        seconds, code = timed(verdict, e, made[others[0], e][1], student=others[0], salt=salt,
                              others=others)  # fmt: skip
        assert code not in ("ok", "other_variant"), (e, code)
        out["first"] += seconds
    if hasattr(classmates, "share"):
        out.update(shared_build(ids, salt, others))
    paths = [("new", verdict, graded, REPEAT)]
    if classmates is not None:  # the old path, on fewer answers where it takes seconds each
        out["old"] = {"right": [], "wrong": []}
        paths.append(("old", old_verdict, graded if n < 100 else graded[:1], 1))
    for path, judge, students, repeat in paths:
        for s in students:
            for e in ids:
                for which, payload in zip(("right", "wrong"), made[s, e], strict=True):
                    seconds, code = timed(judge, e, payload, repeat, student=s, salt=salt,
                                          others=others)  # fmt: skip
                    if which == "right":
                        assert code == "ok", (path, e, code)
                    else:
                        assert code not in ("ok", "other_variant"), (path, e, code)
                    out[path][which].append(seconds)
    if classmates is not None:
        indexes = {**classmates._INDEXES, **getattr(classmates, "_SHARED", {})}
        out["index bytes"] = sum(index.nbytes for key, index in indexes.items() if key[1] == salt)
    return out


def shared_build(ids, salt, others) -> dict:
    """The run's index from the class's frozen numbers: ``share`` once (nothing drawn, every
    expected answer computed), then ``install`` in this process as a worker does."""
    from rotkit.grading import release_record

    recorded = {s: {e: get(e).params_for(s, salt) for e in ids} for s in others}
    for e in ids:  # a fresh instructor's process: only the record knows the numbers
        get(e).scenario._drawn.clear()
        get(e)._cache.clear()
    for student, params in recorded.items():
        release_record.freeze(params, student, salt)
    start = time.perf_counter()
    data = classmates.share([(ids, salt, others)])
    built = time.perf_counter() - start
    classmates.forget()
    start = time.perf_counter()
    classmates.install(data)
    return {"shared": built, "install": time.perf_counter() - start, "bytes": len(data)}


def main():
    ids = exercises()
    print(
        f"{len(ids)} exercises; ms per answer: the mean over {STUDENTS} students × each "
        f"exercise of the best of {REPEAT} (old: 1 run, 1 student from 100 classmates)"
    )
    if classmates is None:
        print("(no rotkit.grading.classmates here: `new` is this checkout's verdict)")
    at = f"new/@{SIZES[0]}"
    print(
        f"{'classmates':>10} | {'first wrong: s':>14} {'ms/classmate':>12} | "
        + " | ".join(
            f"{which + ': new':>10} {'old':>8} {'old/new':>7} {at:>8}"
            for which in ("right", "wrong")
        )
        + " | index",
        flush=True,
    )
    rows = []
    for n in SIZES:
        row = one_size(n)
        rows.append(row)
        base = {w: np.mean(rows[0]["new"][w]) for w in ("right", "wrong")}
        cells = []
        for which in ("right", "wrong"):
            new = np.mean(row["new"][which])
            old = np.mean(row["old"][which]) if "old" in row else math.nan
            cells.append(
                f"{1e3 * new:10.2f} {1e3 * old:8.2f} {old / new:7.1f} {new / base[which]:8.2f}"
            )
        memory = f"{row['index bytes'] / 1024:.1f} KiB" if "index bytes" in row else "-"
        per_classmate = 1e3 * row["first"] / (len(ids) * row["n"])
        print(
            f"{row['n']:>10} | {row['first']:14.2f} {per_classmate:12.2f} | "
            + " | ".join(cells)
            + f" | {memory}",
            flush=True,
        )
    worst = max(1e3 * np.mean(rows[-1]["new"][w]) for w in ("right", "wrong"))
    print(f"goal: ≤ 2 ms per answer at {SIZES[-1]} classmates: {worst:.2f} ms")
    if "shared" in rows[0]:
        print(
            f"\nthe index of {len(ids)} exercises: built by each worker (drawn) before, once "
            "per run now (from the frozen numbers) and installed by each worker"
        )
        print(f"{'classmates':>10} | {'per worker, drawn':>17} | {'per run, frozen':>15} "
              f"{'drawn/frozen':>12} | {'install':>9} {'bytes':>10}")  # fmt: skip
        for row in rows:
            print(
                f"{row['n']:>10} | {row['first']:15.2f} s | {row['shared']:13.2f} s "
                f"{row['first'] / row['shared']:12.1f} | {1e3 * row['install']:6.1f} ms "
                f"{row['bytes'] / 1024:6.1f} KiB",
                flush=True,
            )


if __name__ == "__main__":
    main()
