"""What the instructor sees: progress lines while grading, the summary table at the end
(read from the grading records by :mod:`rotkit.classroom.records`, as ``make report`` is)."""

from __future__ import annotations

import statistics
import sys
import time

from .judge import DREW_OTHERWISE
from .records import read as read_records


class Progress:
    def __init__(self, total, enabled=True, stream=sys.stderr):
        self.total, self.done, self.enabled, self.stream = total, 0, enabled, stream
        self.start = time.monotonic()

    def step(self, label, running=()):
        self.done += 1
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.start
        left = elapsed / self.done * (self.total - self.done)
        now = ", ".join(running[:3]) + (" …" if len(running) > 3 else "")
        print(
            f"[{self.done}/{self.total}] {label} done · {_hms(elapsed)} elapsed, "
            f"~{_hms(left)} left" + (f" · grading {now}" if now else ""),
            file=self.stream,
            flush=True,
        )


def _hms(t):
    t = int(round(t))
    return f"{t // 60}:{t % 60:02d}"


def _failed(state: dict) -> bool:
    return any(
        n.get("aborted")
        # records written before "graded_empty" existed said it only in their (English) notes
        or n.get("graded_empty", any("graded as empty" in x for x in n["notes"]))
        for n in state["notebooks"].values()
    )


def summary(cd, assignments) -> list[dict]:
    """Per assignment: students, mean, median, max, and the submissions that could not be
    run to the end (the gradebook's scores and the grading records, through
    :func:`rotkit.classroom.records.read`)."""
    rows = []
    for a in assignments:
        records = read_records(cd, a, grades=False)
        if records is None:
            continue
        scores, problems, copied, identity, drew = [], [], [], [], []
        for sub in records.submissions:
            scores.append(sub.final)
            state = sub.state
            if state is None:
                continue
            if _failed(state):
                problems.append(sub.student)
            notebooks = state["notebooks"].values()
            if any("other_variant" in n.get("codes", {}).values() for n in notebooks):
                copied.append(sub.student)
            notes = [note for n in notebooks for note in n.get("identity", [])]
            if DREW_OTHERWISE in notes:
                drew.append(sub.student)
            identity += [f"{sub.student}: {note}" for note in notes if note != DREW_OTHERWISE]
        rows.append(
            {
                "assignment": a,
                "students": len(scores),
                "max_score": records.max_score,
                "mean": statistics.fmean(scores) if scores else 0.0,
                "median": statistics.median(scores) if scores else 0.0,
                "failures": len(problems),
                "failed": sorted(problems),
                "other_variant": sorted(copied),
                "identity": sorted(set(identity)),
                "drew_otherwise": sorted(set(drew)),
            }
        )
    return rows


def format_summary(rows) -> str:
    head = (
        f"{'assignment':<16} {'students':>8} {'mean':>8} {'median':>8} {'max':>6} {'failures':>8}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r['assignment']:<16} {r['students']:>8} {r['mean']:>8.2f} {r['median']:>8.2f} "
            f"{r['max_score']:>6g} {r['failures']:>8}"
        )
        if r["failed"]:
            lines.append(f"  failures (not fully run or unreadable): {', '.join(r['failed'])}")
        if r.get("other_variant"):
            n = len(r["other_variant"])
            lines.append(
                f"  answer of another variant: {n} submission{'s' * (n != 1)} "
                f"({', '.join(r['other_variant'])})"
            )
        if r.get("retried"):
            lines.append(f"  timed out, run once more (retried): {', '.join(r['retried'])}")
        if r.get("drew_otherwise"):
            n = len(r["drew_otherwise"])
            lines.append(
                f"  course problem: {n} submission{'s' * (n != 1)} whose kernel's rotkit drew "
                f"other numbers than the release (graded with the release's numbers; have "
                f"them update rotkit): {', '.join(r['drew_otherwise'])}"
            )
        for note in r.get("identity", []):
            lines.append(f"  identity: {note} (graded as the folder's student)")
        if r["students"]:
            lines.append(f"  misconceptions: make report → reports/{r['assignment']}.html")
    return "\n".join(lines)
