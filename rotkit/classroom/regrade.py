"""``make regrade-diff``: what a regrade would change, before it is made.

Every graded cell of an autograded notebook keeps the answers its kernel published
(``metadata.rotkit.payloads``, beside the ``verdicts``, written by
:class:`~rotkit.classroom.preprocessors.RecomputeVerdicts`). :func:`diff` judges them again
with :func:`~rotkit.classroom.judge.judge_cell` under the rotkit imported now (its keys, known
mistakes and tolerances), as the grader would, for the same student, salt and classmates, and
compares each exercise's points and code with the recorded ones. No kernel runs and nothing
of the course changes: the differences go to ``reports/regrade-diff.csv`` (student,
assignment, exercise, old points, new points, old code, new code: only the exercises that
change) and a summary. ``make grade GRADE_ARGS=--force`` then makes the regrade (it runs the
notebooks again, so an answer that depends on the kernel's rotkit can change too).

A submission graded before the answers were kept (no ``payloads``) cannot be replayed: the
summary lists it (``not_replayable``).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

from rotkit.grading.payload import MIME

from . import course, records, runs, submissions
from .judge import Context, feedback_language, judge_cell
from .preprocessors.recomputeverdicts import classmates

COLUMNS = ("student", "assignment", "exercise", "old_points", "new_points", "old_code",
           "new_code", "graded_by")  # fmt: skip


def _points(verdict: dict) -> float:
    return float(verdict.get("partial") or 0.0)


def diff(cfg, assignments=None, to=None) -> dict:
    """Replay every graded submission of ``assignments`` (default: all) under the current
    rotkit; write the changes to ``to`` (default ``<course>/reports/regrade-diff.csv``).
    Returns ``{"csv", "rows", "replayed", "students", "not_replayable", "delta"}``
    (``delta``: (student, assignment) -> the change of the points)."""
    from rotkit.grading import verdict as trusted_verdict

    from .settings import RotkitCourse

    cd = course.coursedir(cfg)
    salt = RotkitCourse(config=cfg).salt
    language = feedback_language(cfg)
    known_runs = runs.read(cd.root)
    rows, not_replayable, replayed = [], [], 0
    delta = {}
    for a in assignments or course.source_assignments(cd):
        mates = tuple(classmates(cfg, a))
        for student in sorted(p.name for p in Path(cd.root, cd.autograded_directory).glob("*")):
            state = records.read_state(cd, student, a)
            if state is None:
                continue
            run = state.get("run")
            graded_by = (known_runs.get(run) or {}).get("commit") or run or ""
            folder = submissions.autograded_dir(cd, student, a)
            replayed += 1
            for name, info in sorted((state.get("notebooks") or {}).items()):
                try:
                    nb = json.loads((folder / f"{name}.ipynb").read_text(encoding="utf-8"))
                except (OSError, ValueError):
                    not_replayable.append((student, a, name))
                    continue
                cells = nb.get("cells", [])
                sources = tuple(
                    "".join(c.get("source", "")) if c.get("cell_type") == "code" else ""
                    for c in cells
                )
                context = Context(
                    student=student, salt=salt, classmates=mates, cells=sources,
                    aborted=(info or {}).get("aborted"), language=language,
                    verdict=trusted_verdict,
                )  # fmt: skip
                for index, cell in enumerate(cells):
                    md = (cell.get("metadata") or {}).get("rotkit") or {}
                    old = md.get("verdicts")
                    if not isinstance(old, list) or not old:
                        continue
                    payloads = md.get("payloads")
                    if not isinstance(payloads, list):
                        if (student, a, name) not in not_replayable:
                            not_replayable.append((student, a, name))
                        continue
                    outputs = [
                        {"output_type": "display_data", "metadata": {}, "data": {MIME: p}}
                        for p in payloads
                    ]
                    points = float(((cell.get("metadata") or {}).get("nbgrader") or {}).get(
                        "points", 0))  # fmt: skip
                    new = judge_cell(
                        sources[index], outputs, index=index, points=points, context=context,
                        expected=[v["exercise"] for v in old],
                    ).verdicts  # fmt: skip
                    for was, now in zip(old, new or [], strict=False):
                        before, after = _points(was), _points(now)
                        same = records.same_points(before, after)
                        if same and was.get("code") == now.get("code"):
                            continue
                        rows.append({
                            "student": student, "assignment": a, "exercise": was["exercise"],
                            "old_points": f"{before:g}", "new_points": f"{after:g}",
                            "old_code": was.get("code", ""), "new_code": now.get("code", ""),
                            "graded_by": graded_by,
                        })  # fmt: skip
                        key = (student, a)
                        delta[key] = delta.get(key, 0.0) + after - before
    path = Path(to) if to else Path(cd.root) / "reports" / "regrade-diff.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    return {
        "csv": str(path),
        "rows": rows,
        "replayed": replayed,
        "students": sorted({r["student"] for r in rows}),
        "not_replayable": not_replayable,
        "delta": delta,
    }


def format_summary(result: dict) -> str:
    """The printed summary of :func:`diff`."""
    lines = [
        f"{result['replayed']} graded submissions replayed under the current rotkit: "
        f"{len(result['rows'])} exercises of {len(result['students'])} students would change"
    ]
    for (student, a), change in sorted(result["delta"].items()):
        n = sum(1 for r in result["rows"] if (r["student"], r["assignment"]) == (student, a))
        lines.append(f"  {student}/{a}: {change:+g} points ({n} exercises)")
    if result["not_replayable"]:
        shown = ", ".join(f"{s}/{a}/{n}.ipynb" for s, a, n in result["not_replayable"][:20])
        lines.append(
            f"  not replayable (graded before the answers were kept): {shown}"
            + (" …" if len(result["not_replayable"]) > 20 else "")
        )
    lines.append(
        f"details: {result['csv']}; nothing was changed. To apply: make grade GRADE_ARGS=--force"
    )
    return "\n".join(lines)
