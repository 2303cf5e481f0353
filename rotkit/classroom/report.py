"""What the class got wrong: one HTML page (and a CSV) per assignment, for the instructor.

``make report`` (``python -m rotkit.classroom report``) reads, per assignment, the gradebook
(the score of every graded cell of every submission) and the verdicts the grader recorded
(``metadata.rotkit.verdicts`` of each graded cell of the autograded notebook, each with its
``code`` beside its message; the grading record ``.rotkit-grading.json`` when a notebook is
missing), through :mod:`rotkit.classroom.records` (the whole class in a few queries), and
writes

- ``reports/<assignment>.html``, self-contained: per exercise the points distribution, the
  shares of full, zero and blank answers, the count and share of each diagnosis code with a
  message it gave, answers of another variant, crashes and time-outs; a heat map exercises ×
  codes and the histogram of the scores (matplotlib, embedded as PNG); per student a row of
  codes; the codes explained (:data:`rotkit.grading.feedback.CODES`);
- ``reports/<assignment>.csv``: one row per student × exercise (student, exercise, points,
  max, code);
- ``reports/<assignment>-items.csv``: the item statistics (:mod:`rotkit.classroom.items`:
  difficulty, discrimination, per variant family the share right and its flag), also on the
  page.

The page is made from the Jinja2 templates of ``templates/`` (autoescape on).

Everything is computed from those records, never parsed back out of the feedback's prose.
The page is for the instructor (it holds the diagnoses in words, never the expected
answers); it is not handed to students. Re-running writes the same bytes.
"""

from __future__ import annotations

import base64
import csv
import html
import io
import statistics
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from rotkit.grading import release_record
from rotkit.grading.feedback import CODES

from . import course, submissions
from . import items as itemstats
from .records import read as read_records
from .records import recorded_verdicts

#: Codes the grader itself gives beside the checks' :data:`CODES`.
GRADER_CODES = {
    "no_answer": "no answer reached the grader (the check did not run, the cell stopped "
    "before it, or the notebook was not run to that cell)",
    "manual": "a cell graded by nbgrader's own rule or by hand (no rotkit check)",
}
#: The codes of a blank answer (nothing given yet).
BLANK_CODES = ("no_answer", "no_identity")
REPORTS = "reports"
CSV_COLUMNS = ("student", "exercise", "points", "max", "code")


def explain(code: str) -> str:
    return CODES.get(code) or GRADER_CODES.get(code) or ""


def is_blank(code: str, message: str) -> bool:
    """No answer at all: none reached the grader, no student id, or the placeholder None."""
    return code in BLANK_CODES or (
        code == "not_numeric" and message.lower().startswith("no answer yet")
    )


@dataclass
class Result:
    """One student's result on one exercise."""

    student: str
    exercise: str
    points: float
    max: float
    code: str
    message: str = ""
    stopped: str = ""  # "crash" or "time-out" when the notebook stopped before this answer

    @property
    def blank(self) -> bool:
        return is_blank(self.code, self.message)


@dataclass
class ExerciseStats:
    exercise: str
    title: str
    max: float
    students: int
    points: dict[float, int]  # points -> how many students
    mean: float
    full: float  # shares, 0..1
    zero: float
    blank: float
    codes: list[tuple[str, int, float, str]]  # (code, count, share, a message it gave)
    other_variant: int
    crashes: int
    timeouts: int


@dataclass
class Report:
    assignment: str
    max_score: float
    students: list[str]
    scores: dict[str, float]  # student -> score (late penalty applied)
    exercises: list[str]
    results: dict[tuple[str, str], Result]  # (student, exercise) -> Result
    stats: list[ExerciseStats] = field(default_factory=list)
    stopped: dict[str, str] = field(default_factory=dict)  # student -> why the run stopped

    def codes(self) -> list[str]:
        """The codes that occur, in the order of :data:`CODES` (then the grader's)."""
        seen = {r.code for r in self.results.values()}
        order = [*CODES, *GRADER_CODES]
        return [c for c in order if c in seen] + sorted(seen - set(order))


# --- reading ------------------------------------------------------------------------------


def _stop_kind(reason: str) -> str:
    """A time-out or a crash, from the reason the grading record gives for a stopped run
    (the record has no code for it; the reasons are StudentExecute's own few sentences)."""
    reason = reason.lower()
    if "longer than" in reason or "time limit" in reason:
        return "time-out"
    return "crash"


def _catalog_title(exercise: str) -> str:
    from rotkit.grading import catalog

    try:
        return catalog.get(exercise).title or exercise
    except KeyError:
        return exercise


def _catalog_points(exercise: str):
    from rotkit.grading import catalog

    try:
        return float(catalog.get(exercise).points)
    except KeyError:
        return None


def _catalog_order(assignment: str) -> list[str]:
    from rotkit.grading import catalog

    try:
        return list(catalog.assignment_ids(assignment))
    except Exception:  # noqa: BLE001 - an assignment the catalog does not know
        return []


def _split(cell_max, cell_score, verdicts):
    """Per exercise of one graded cell: (points, max). The cell's points are split by the
    catalog's points of its exercises (evenly when unknown); the cell scores only when every
    exercise in it passed, so when it did not, an exercise that passed keeps its code ``ok``
    but gets the points the gradebook gave (its share of a manual score, else zero)."""
    n = len(verdicts)
    if n == 1:
        return [(cell_score, cell_max)]
    weights = [_catalog_points(v["exercise"]) for v in verdicts]
    if None in weights or not sum(weights):
        weights = [1.0] * n
    total = sum(weights)
    maxes = [cell_max * w / total for w in weights]
    if cell_score >= cell_max:
        return list(zip(maxes, maxes, strict=True))
    got = [m if v.get("passed") else 0.0 for m, v in zip(maxes, verdicts, strict=True)]
    k = min(1.0, cell_score / sum(got)) if sum(got) else 0.0
    return [(g * k, m) for g, m in zip(got, maxes, strict=True)]


def collect(cd, assignment: str) -> Report | None:
    """The report's data for one assignment (``None`` if the gradebook does not know it)."""
    records = read_records(cd, assignment)
    if records is None:
        return None
    results: dict[tuple[str, str], Result] = {}
    scores, stopped, first_seen = {}, {}, []
    notebooks = records.notebooks
    for sub in records.submissions:
        s = sub.student
        scores[s] = sub.final
        folder = submissions.autograded_dir(cd, s, assignment)
        state = sub.state or {}
        for name in notebooks:
            nstate = state.get("notebooks", {}).get(name, {})
            aborted = nstate.get("aborted") or None
            if aborted:
                stopped[s] = f"{name}: {aborted.get('reason', 'stopped')}"
            if name not in sub.grades:
                continue  # no such notebook in the gradebook's submission
            recorded = recorded_verdicts(folder / f"{name}.ipynb")
            codes = nstate.get("codes", {})
            where = {gid: i for i, gid in enumerate(recorded)}  # the notebook's order
            for g in sorted(sub.grades[name], key=lambda g: (where.get(g.name, 1 << 30), g.name)):
                cell_max, cell_score = g.max_score, g.score
                index, verdicts = recorded.get(g.name, (-1, None))
                if not verdicts and not recorded and codes:
                    continue  # no readable autograded notebook: the record's codes, below
                if not verdicts:
                    cell = g.name if len(notebooks) == 1 else f"{name}/{g.name}"
                    results[(s, cell)] = Result(s, cell, cell_score, cell_max, "manual")
                    first_seen.append(cell)
                    continue
                split = _split(cell_max, cell_score, verdicts)
                for v, (pts, mx) in zip(verdicts, split, strict=True):
                    ex = str(v["exercise"])
                    code = str(v.get("code") or ("ok" if v.get("passed") else "wrong"))
                    msg = str(v.get("message") or "")
                    r = Result(s, ex, round(pts, 6), round(mx, 6), code, msg)
                    # no answer from a cell at or after the one where the run stopped
                    if aborted and code == "no_answer" and index >= aborted.get("cell_index", -1):
                        r.stopped = _stop_kind(aborted.get("reason", ""))
                    results[(s, ex)] = r
                    first_seen.append(ex)
        # exercises only in the record (the autograded notebook is missing)
        for name in notebooks:
            for ex, code in state.get("notebooks", {}).get(name, {}).get("codes", {}).items():
                if (s, ex) not in results:
                    mx = _catalog_points(ex) or 0.0
                    results[(s, ex)] = Result(s, ex, mx if code == "ok" else 0.0, mx, code)
                    first_seen.append(ex)
    order = _catalog_order(assignment)
    seen = list(dict.fromkeys(first_seen))
    exercises = [e for e in order if e in seen] + [e for e in seen if e not in order]
    rep = Report(
        assignment=assignment,
        max_score=records.max_score,
        students=[sub.student for sub in records.submissions],
        scores=scores,
        exercises=exercises,
        results=results,
        stopped=stopped,
    )
    rep.stats = [exercise_stats(rep, e) for e in exercises]
    return rep


# --- statistics ----------------------------------------------------------------------------


def exercise_stats(rep: Report, exercise: str) -> ExerciseStats:
    rows = [rep.results[(s, exercise)] for s in rep.students if (s, exercise) in rep.results]
    n = len(rows) or 1
    mx = max((r.max for r in rows), default=0.0)
    points = Counter(r.points for r in rows)
    messages: dict[str, Counter] = {}
    for r in rows:
        messages.setdefault(r.code, Counter())[r.message] += 1
    order = {c: i for i, c in enumerate(rep.codes())}
    codes = sorted(messages, key=lambda c: (c == "ok", -sum(messages[c].values()), order[c]))
    return ExerciseStats(
        exercise=exercise,
        title=_catalog_title(exercise),
        max=mx,
        students=len(rows),
        points=dict(sorted(points.items())),
        mean=statistics.fmean(r.points for r in rows) if rows else 0.0,
        full=sum(r.points >= r.max > 0 for r in rows) / n,
        zero=sum(r.points <= 0 for r in rows) / n,
        blank=sum(r.blank for r in rows) / n,
        codes=[
            (
                c,
                sum(messages[c].values()),
                sum(messages[c].values()) / n,
                messages[c].most_common(1)[0][0],
            )
            for c in codes
        ],  # fmt: skip
        other_variant=sum(r.code == "other_variant" for r in rows),
        crashes=sum(r.stopped == "crash" for r in rows),
        timeouts=sum(r.stopped == "time-out" for r in rows),
    )


def headline(st: ExerciseStats) -> str:
    """One line: ``ex3_2a: 40 % wrong_order, 20 % inverse`` (the page explains the codes)."""
    wrong = [(c, share) for c, _, share, _ in st.codes if c != "ok"]
    if not wrong:
        return f"{st.exercise}: every answer right"
    parts = [f"{round(100 * share)} % {c}" for c, share in wrong]
    return f"{st.exercise}: " + ", ".join(parts)


# --- plots ---------------------------------------------------------------------------------


def _png(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, metadata={"Software": None})
    return base64.b64encode(buf.getvalue()).decode("ascii")


def heatmap_png(rep: Report) -> str:
    """Exercises × the codes of the wrong answers: the share of the class with each (the
    share right beside each exercise's name)."""
    from matplotlib.figure import Figure

    codes = [c for c in rep.codes() if c != "ok"] or ["ok"]
    ex = rep.exercises
    n = max(len(rep.students), 1)

    counts = Counter((e, r.code) for (_, e), r in rep.results.items())

    def share(e, c):
        return counts[(e, c)] / n

    grid = [[share(e, c) for c in codes] for e in ex] or [[0.0]]
    labels = [f"{e} ({round(100 * share(e, 'ok'))} % right)" for e in ex]
    fig = Figure(figsize=(max(4.5, 0.9 * len(codes) + 3.5), max(2.5, 0.45 * len(ex) + 1.6)))
    ax = fig.add_subplot()
    im = ax.imshow(grid, cmap="Reds", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(codes)), codes, rotation=40, ha="right")
    ax.set_yticks(range(len(labels)), labels)
    for i, row in enumerate(grid):
        for j, v in enumerate(row):
            if v:
                ax.text(j, i, f"{round(100 * v)} %", ha="center", va="center",
                        color="white" if v > 0.6 else "black", fontsize=8)  # fmt: skip
    ax.set_title(f"{rep.assignment}: share of the class per exercise and mistake")
    fig.colorbar(im, ax=ax, fraction=0.04, label="share of students")
    fig.tight_layout()
    return _png(fig)


def histogram_png(rep: Report) -> str:
    """The assignment's scores (late penalty applied); one bar per point when the maximum
    is a whole number of points."""
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    fig = Figure(figsize=(6, 3))
    ax = fig.add_subplot()
    values = [rep.scores[s] for s in rep.students]
    top = rep.max_score or max(values, default=1.0) or 1.0
    if float(top).is_integer() and top <= 40:
        bins = [k - 0.5 for k in range(int(top) + 2)]
        ax.set_xlim(-0.5, top + 0.5)
    else:
        bins = 20
        ax.set_xlim(0, top)
    ax.hist(values, bins=bins, color="#4c72b0", edgecolor="white")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel(f"score (of {top:g})")
    ax.set_ylabel("students")
    ax.set_title(f"{rep.assignment}: scores of {len(values)} students")
    fig.tight_layout()
    return _png(fig)


# --- writing -------------------------------------------------------------------------------


def _pct(x: float) -> str:
    return f"{round(100 * x)} %"


def _g(x: float) -> str:
    return f"{x:.4g}"


STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em; max-width: 75em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td.num { text-align: right; }
td.ok { color: #1a7f37; }
td.bad { color: #cf222e; }
td.blank { color: #888; }
code { background: #f6f8fa; padding: 0 0.2em; }
"""


def _cell_class(r: Result | None) -> str:
    if r is None or r.blank:
        return "blank"
    return "ok" if r.code == "ok" else "bad"


_ENV = None


def _environment():
    """The templates of ``templates/`` (autoescape on; every value is escaped as
    :func:`html.escape` does, quotes included, so the page's bytes do not depend on the
    template engine's own escaping)."""
    global _ENV
    if _ENV is None:
        import jinja2
        from markupsafe import Markup

        def finalize(value):
            if isinstance(value, Markup):
                return value
            return Markup(html.escape("" if value is None else str(value)))

        env = jinja2.Environment(
            loader=jinja2.FileSystemLoader(str(Path(__file__).parent / "templates")),
            autoescape=True,
            trim_blocks=True,
            lstrip_blocks=True,
            keep_trailing_newline=True,
            undefined=jinja2.StrictUndefined,
            finalize=finalize,
        )
        env.filters.update(
            g=lambda x: "–" if x is None else _g(x),
            pct=_pct,
            explain=explain,
            distribution=lambda points: ", ".join(f"{_g(p)}: {k}" for p, k in points.items()),
        )
        _ENV = env
    return _ENV


def render_html(rep: Report, items=None) -> str:
    """The page (``templates/report.html``); ``items``: the item statistics
    (:func:`rotkit.classroom.items.item_stats`) to show, if any."""
    from markupsafe import Markup

    scores = [rep.scores[s] for s in rep.students]
    students = []
    for s in rep.students:
        cells = []
        for e in rep.exercises:
            r = rep.results.get((s, e))
            text = "–" if r is None else ("✓" if r.code == "ok" else r.code)
            cells.append({"css": _cell_class(r), "tip": None if r is None else r.message,
                          "text": text})  # fmt: skip
        students.append({"student": s, "score": rep.scores[s], "cells": cells,
                         "stopped": rep.stopped.get(s, "")})  # fmt: skip
    wrong = any(st.codes and st.codes[0][0] != "ok" for st in rep.stats)
    return (
        _environment()
        .get_template("report.html")
        .render(
            rep=rep,
            style=Markup(STYLE),
            n=len(rep.students),
            mean=_g(statistics.fmean(scores)) if scores else "–",
            median=_g(statistics.median(scores)) if scores else "–",
            headlines=[headline(st) for st in rep.stats] if wrong else [],
            heatmap=heatmap_png(rep),
            histogram=histogram_png(rep),
            students=students,
            items=items or [],
            alpha=itemstats.ALPHA,
        )
    )


def csv_rows(rep: Report) -> list[dict]:
    return [
        {"student": s, "exercise": e, "points": _g(r.points), "max": _g(r.max), "code": r.code}
        for s in rep.students
        for e in rep.exercises
        if (r := rep.results.get((s, e))) is not None
    ]


def write(rep: Report, folder: Path, items=None) -> tuple[Path, Path]:
    """The page and the CSV of ``rep`` into ``folder``; with ``items`` (the item
    statistics) also ``<assignment>-items.csv``, and the page shows them."""
    folder.mkdir(parents=True, exist_ok=True)
    page = folder / f"{rep.assignment}.html"
    submissions.write_atomic(page, render_html(rep, items))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
    w.writeheader()
    w.writerows(csv_rows(rep))
    table = folder / f"{rep.assignment}.csv"
    submissions.write_atomic(table, buf.getvalue())
    if items is not None:
        submissions.write_atomic(items_csv(folder, rep.assignment), itemstats.csv_text(items))
    return page, table


def items_csv(folder: Path, assignment: str) -> Path:
    return Path(folder) / f"{assignment}-items.csv"


def report(
    cfg, assignments=None, to: str | None = None, params_of=None
) -> list[tuple[str, Path, Path]]:
    """Write the report of each assignment (default: every assignment of the course) into
    ``to`` (default ``<course>/reports``), with its item statistics
    (:mod:`rotkit.classroom.items`, ``<assignment>-items.csv``); returns (assignment, html,
    csv) of each written. ``params_of(student, exercise)``: a student's released parameters
    (``None``: the numbers frozen at release, ``releases/<assignment>.json``, for a roster
    student, else the ones the course's salt draws)."""
    cd = course.coursedir(cfg)
    folder = Path(to) if to else Path(cd.root) / REPORTS
    done = []
    if cd.db_url.startswith("sqlite:///") and not Path(cd.db_url[len("sqlite:///") :]).exists():
        return done  # nothing graded yet (and opening it would create an empty gradebook)
    from .settings import RotkitCourse

    salt = RotkitCourse(config=cfg).salt
    for a in assignments or course.source_assignments(cd):
        rep = collect(cd, a)
        if rep is None or not rep.students:
            continue
        release_record.freeze_release(cd.root, a)  # the graded numbers, as the grader used
        items = itemstats.item_stats(rep, salt, params_of)
        done.append((a, *write(rep, folder, items)))
    return done
