"""The grading records of one assignment, read once: the one reader behind ``make grade``'s
summary (:mod:`rotkit.classroom.progress`), ``make report`` (:mod:`rotkit.classroom.report`)
and the LMS grade files (:func:`rotkit.classroom.lms.read_grades`).

What it reads, per submission: from the gradebook, the scores nbgrader computes (the
submission's score, late penalty and maximum, each notebook's, each graded cell's), in a few
queries for the whole class instead of a few per submission (nbgrader's ORM loads a
submission's notebooks, grades and cells one by one); and from the course folder, the grading
record ``autograded/<student>/<assignment>/.rotkit-grading.json`` (the codes, the notes, where
a run stopped) and, when asked, the verdicts recorded in each autograded notebook's graded
cells (``metadata.rotkit.verdicts``).
"""

from __future__ import annotations

import json
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

from nbgrader.api import MissingEntry

from . import course, submissions

#: Two scores are the same score when within this many points: a partial score is a float
#: product and sum (a share times the points, the cells added up), whose last bit depends on
#: the order it was added in, and no grade is decided by that bit.
POINTS_TOL = 1e-9


def same_points(a: float, b: float) -> bool:
    """Whether two scores are the same within :data:`POINTS_TOL`."""
    return abs(float(a) - float(b)) <= POINTS_TOL


@dataclass
class CellGrade:
    """One graded cell of a submitted notebook, as the gradebook scores it."""

    name: str
    score: float
    max_score: float


@dataclass
class Submission:
    """One student's submission of the assignment."""

    student: str
    score: float  # raw, before the late penalty
    penalty: float
    max_score: float
    notebooks: dict[str, tuple[float, float]]  # notebook -> (score, max_score)
    grades: dict[str, list[CellGrade]] = field(default_factory=dict)  # notebook -> cells
    state: dict | None = None  # the grading record (None: not graded to the end)

    @property
    def final(self) -> float:
        """The score with the late penalty taken off (never below zero)."""
        return max(0.0, self.score - self.penalty)


@dataclass
class Assignment:
    name: str
    max_score: float
    notebooks: list[str]  # the assignment's notebooks, by name
    submissions: list[Submission]  # by student id


def read(cd, assignment: str, grades: bool = True, states: bool = True) -> Assignment | None:
    """The records of ``assignment`` (``None`` if the gradebook does not know it);
    ``grades``: also every graded cell's score (the report needs them, the summary not);
    ``states``: also each submission's grading record (the LMS files need neither)."""
    from nbgrader.api import BaseCell, Grade, Notebook, SubmittedNotebook
    from nbgrader.api import SubmittedAssignment as Sub

    from .gradebook import ensure_indexes

    with course.gradebook(cd) as gb:
        ensure_indexes(cd.db_url)
        try:
            a = gb.find_assignment(assignment)
        except MissingEntry:
            return None
        names = sorted(nb.name for nb in a.notebooks)
        rows = gb.db.query(
            Sub.id, Sub.student_id, Sub.score, Sub.late_submission_penalty, Sub.max_score
        ).filter(Sub.assignment_id == a.id)
        subs = {
            sid: Submission(student, float(score), float(penalty or 0), float(mx or 0), {})
            for sid, student, score, penalty, mx in rows
        }
        per_notebook = (
            gb.db.query(SubmittedNotebook.assignment_id, Notebook.name, SubmittedNotebook.score,
                        SubmittedNotebook.max_score)
            .join(Notebook, Notebook.id == SubmittedNotebook.notebook_id)
            .filter(Notebook.assignment_id == a.id)
        )  # fmt: skip
        for sid, name, score, mx in per_notebook:
            if sid in subs:
                subs[sid].notebooks[name] = (float(score), float(mx or 0))
        if grades:
            cells = (
                gb.db.query(SubmittedNotebook.assignment_id, Notebook.name, BaseCell.name,
                            Grade.score, Grade.max_score)
                .join(SubmittedNotebook, SubmittedNotebook.id == Grade.notebook_id)
                .join(Notebook, Notebook.id == SubmittedNotebook.notebook_id)
                .join(BaseCell, BaseCell.id == Grade.cell_id)
                .filter(Notebook.assignment_id == a.id)
            )  # fmt: skip
            found = defaultdict(lambda: defaultdict(list))
            for sid, name, cell, score, mx in cells:
                found[sid][name].append(CellGrade(cell, float(score or 0), float(mx or 0)))
            for sid, sub in subs.items():
                sub.grades = {name: found[sid][name] for name in sub.notebooks}
        max_score = float(a.max_score)
    out = sorted(subs.values(), key=lambda s: s.student)
    for sub in out if states else ():
        sub.state = read_state(cd, sub.student, assignment)
    return Assignment(assignment, max_score, names, out)


def read_state(cd, student: str, assignment: str) -> dict | None:
    """The grading record of a submission, or None when there is none (or it is unreadable)."""
    path = submissions.autograded_dir(cd, student, assignment) / submissions.STATE
    try:
        state = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return state if isinstance(state, dict) else None


def recorded_verdicts(path: Path) -> dict[str, tuple[int, list[dict]]]:
    """grade id -> (the cell's index, the verdicts recorded in it), for an autograded
    notebook's graded cells, in the notebook's order ({} when it is missing or unreadable).

    Read as JSON, not validated: the grader wrote it (nbformat 4), and only the graded cells'
    metadata is read."""
    try:
        nb = json.loads(path.read_text(encoding="utf-8"))
        cells = nb["cells"]
    except (OSError, ValueError, KeyError, TypeError):
        return {}
    found = {}
    for index, cell in enumerate(cells if isinstance(cells, list) else []):
        md = cell.get("metadata") if isinstance(cell, dict) else None
        if not isinstance(md, dict):
            continue
        nbg, rk = md.get("nbgrader"), md.get("rotkit")
        gid = nbg.get("grade_id") if isinstance(nbg, dict) else None
        verdicts = rk.get("verdicts") if isinstance(rk, dict) else None
        if gid and isinstance(verdicts, list):
            found[gid] = (index, [v for v in verdicts if isinstance(v, dict) and "exercise" in v])
    return found
