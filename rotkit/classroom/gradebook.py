"""The gradebook writer: the only code that writes nbgrader's gradebook during a run.

SQLite takes one writer, so the main process does every gradebook step and the workers
none: :meth:`GradebookWriter.prepare` (student, submission, the trusted manifests, the
sanitized notebooks) before a submission runs, :meth:`GradebookWriter.save` (the scores,
the autograded notebook, nbgrader's ``GetGrades`` for the feedback) after, and
:meth:`GradebookWriter.export` (nbgrader's CSV export, its bytes, in one query).

At class size two things of nbgrader's make a submission cost more than it
must, and the writer goes around both:

- every ``Gradebook(url)``, and nbgrader's preprocessors open one each (about twelve per
  submission of three notebooks), makes a new SQLAlchemy engine: a new connection (on
  PostgreSQL a new server process), the tables inspected again, and every query compiled
  again, its compiled cache being the engine's. :func:`shared_engines` gives them one
  engine per database for the writer's life;
- nbgrader's scores (``SubmittedAssignment.score``, ``late_submission_penalty``, …) are
  subqueries on foreign keys that nbgrader does not index, so each reads the whole grade
  table: the cost per submission grew with the class. :func:`ensure_indexes` adds the four
  missing indexes (``CREATE INDEX IF NOT EXISTS``; nbgrader's schema is otherwise untouched).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import warnings
from pathlib import Path

import nbformat
from nbformat.v4 import new_notebook
from nbgrader.api import MissingEntry
from nbgrader.preprocessors import GetGrades

from rotkit.grading.i18n import _

from . import course, submissions
from .jobs import ExecuteJob, FeedbackJob, FeedbackNotebook, NotebookJob, aborted_note
from .preprocessors import exercises_in
from .steps import GradingSteps

#: The secret nbgrader's exchange ``submit`` puts in each submission (feedback is named by it).
SECRET = "submission_secret.txt"

# nbgrader's update_or_create_submission trips a harmless SQLAlchemy autoflush warning
warnings.filterwarnings("ignore", message=".*not in session.*")


#: The indexes nbgrader's score subqueries need: (name, table, columns).
INDEXES = (
    ("ix_rotkit_grade_notebook_id", "grade", ("notebook_id",)),
    ("ix_rotkit_comment_notebook_id", "comment", ("notebook_id",)),
    ("ix_rotkit_submitted_notebook_assignment_id", "submitted_notebook", ("assignment_id",)),
    ("ix_rotkit_submitted_assignment_student_id", "submitted_assignment", ("student_id",)),
)


def ensure_indexes(db_url: str) -> bool:
    """Create the :data:`INDEXES` the gradebook at ``db_url`` lacks; False (and nothing
    done) when it has no nbgrader tables yet."""
    from sqlalchemy import create_engine, inspect, text

    if db_url.startswith("sqlite:///") and not Path(db_url[len("sqlite:///") :]).exists():
        return False  # (connecting would create an empty file)
    engine = create_engine(db_url)
    try:
        if "grade" not in inspect(engine).get_table_names():
            return False
        with engine.begin() as con:
            for name, table, columns in INDEXES:
                # plain DDL: an Index object would join nbgrader's own metadata
                con.execute(text(f"CREATE INDEX IF NOT EXISTS {name} ON {table} "
                                 f"({', '.join(columns)})"))  # fmt: skip
    finally:
        engine.dispose()
    return True


@contextlib.contextmanager
def shared_engines(engines: dict):
    """While inside, every ``nbgrader.api.Gradebook`` of this process takes its engine from
    ``engines`` (one per URL, made on first use) instead of making a new one, and closing
    it leaves the engine's pool and compiled queries for the next. ``engines`` outlives the
    block: :func:`dispose` them when done."""
    import nbgrader.api as nbapi
    from sqlalchemy import create_engine

    def shared(url, **kwargs):
        key = (str(url), tuple(sorted(kwargs.items())))
        engine = engines.get(key)
        if engine is None:
            engine = engines[key] = create_engine(url, **kwargs)
            engine.dispose = lambda *args, **kw: None  # Gradebook.close disposes its engine
        return engine

    before = nbapi.create_engine
    nbapi.create_engine = shared
    try:
        yield
    finally:
        nbapi.create_engine = before


def dispose(engines: dict) -> None:
    """Close the connections of engines made by :func:`shared_engines`."""
    from sqlalchemy.engine import Engine

    for engine in engines.values():
        Engine.dispose(engine)
    engines.clear()


class GradebookUnavailable(SystemExit):
    """The gradebook's database went away: the run stops (exits ``make grade`` with this)."""


def unreachable(exc: BaseException) -> bool:
    """Whether ``exc`` (or what caused it) is the database being unreachable or gone."""
    from sqlalchemy import exc as sa

    while exc is not None:
        if isinstance(exc, (sa.OperationalError, sa.InterfaceError)):
            return True
        if isinstance(exc, sa.DBAPIError) and exc.connection_invalidated:
            return True
        exc = exc.__cause__ or exc.__context__
    return False


def _shown(url: str) -> str:
    try:
        from sqlalchemy.engine import make_url

        return make_url(url).render_as_string(hide_password=True)
    except Exception:  # noqa: BLE001
        return "the configured database"


class GradebookWriter:
    """Everything that writes the gradebook, in one process."""

    def __init__(self, cfg):
        self.cfg = cfg
        self.cd = course.coursedir(cfg)
        self.root = Path(self.cd.root)
        self.steps = GradingSteps(config=cfg)
        self._engines = {}  # shared_engines: one per database for this writer's life
        self._indexed = False

    @contextlib.contextmanager
    def _gradebook(self):
        with shared_engines(self._engines), course.gradebook(self.cd) as gb:
            if not self._indexed:
                self._indexed = ensure_indexes(self.cd.db_url)
            yield gb

    def close(self) -> None:
        """Close the writer's connections to the gradebook."""
        dispose(self._engines)

    def unavailable(self, exc: BaseException, where: str) -> GradebookUnavailable:
        """The error that stops the run when the gradebook is unreachable."""
        first = str(getattr(exc, "orig", None) or exc).strip().splitlines()
        return GradebookUnavailable(
            f"make grade: the gradebook ({_shown(self.cd.db_url)}) could not be reached "
            f"while {where}: {first[0] if first else type(exc).__name__}\n"
            "Grading stopped. The submissions already done are kept; run make grade again "
            "once the database is back: it grades the rest."
        )

    def _resources(self, a, s, name):
        return {
            "unique_key": name,
            "output_files_dir": f"{name}_files",
            "nbgrader": {"student": s, "assignment": a, "notebook": name,
                         "db_url": self.cd.db_url},
        }  # fmt: skip

    def sanitize(self, nb, a, s, name, notes):
        nb, resources = self.steps.run(
            "sanitize", nb, self._resources(a, s, name), add_missing_cells=True
        )
        notes.extend(resources.get("rotkit", {}).get("notes", []))
        return nb

    def _manifests(self, a, s, timestamp) -> dict:
        """Create the student and the submission; per notebook, the exercises each graded
        test cell checks, read from the instructor's source."""
        with self._gradebook() as gb:
            gb.update_or_create_student(s)
            if timestamp:
                gb.update_or_create_submission(a, s, timestamp=timestamp)
            else:
                gb.update_or_create_submission(a, s)
            manifests = {}
            for notebook in gb.find_assignment(a).notebooks:
                solution = {c.name for c in notebook.solution_cells}
                m = {}
                for gc in notebook.grade_cells:
                    if gc.cell_type == "code" and gc.name not in solution:
                        src = gb.find_source_cell(gc.name, notebook.name, a).source
                        m[gc.name] = exercises_in(src)
                manifests[notebook.name] = m
        return manifests

    def prepare(self, a, s) -> ExecuteJob:
        """Student, submission and the sanitized notebooks of ``s``'s ``a``, to execute."""
        with shared_engines(self._engines):
            return self._prepare(a, s)

    def _prepare(self, a, s) -> ExecuteJob:
        cd = self.cd
        sub = submissions.submission_dir(cd, s, a)
        dest = submissions.autograded_dir(cd, s, a)
        if dest.exists():
            for p in dest.rglob("*"):
                if p.is_file():
                    p.chmod(0o644)
            shutil.rmtree(dest)
        dest.mkdir(parents=True)
        manifests = self._manifests(a, s, cd.get_existing_timestamp(str(sub)))
        if (sub / "timestamp.txt").exists():
            shutil.copy(sub / "timestamp.txt", dest / "timestamp.txt")
        support = submissions.support_files(self.cfg, cd, a, sub)

        expected = set(manifests)
        notebooks = []
        extra = sorted(p.stem for p in sub.glob("*.ipynb") if p.stem not in expected)
        for name in sorted(expected):
            notes = []
            if extra:
                notes.append(
                    _("Not graded (not part of this assignment): {notebooks}").format(
                        notebooks=", ".join(f"{x}.ipynb" for x in extra)
                    )
                )
            nb, run = submissions.read_submission(sub / f"{name}.ipynb", notes)
            try:
                nb = self.sanitize(nb, a, s, name, notes)
            except Exception as exc:  # noqa: BLE001
                if unreachable(exc):
                    raise
                notes.append(
                    _(
                        "{notebook} could not be prepared for grading ({error}): graded as empty."
                    ).format(notebook=f"{name}.ipynb", error=type(exc).__name__)
                )
                nb, run = self.sanitize(new_notebook(), a, s, name, []), False
            notebooks.append(NotebookJob(name, nb, run, manifests[name], notes))
        return ExecuteJob(a, s, notebooks, support)

    def _zero_missing_cells(self, a, s, name):
        """An autograded cell absent from the notebook still gets its zero."""
        with self._gradebook() as gb:
            snb = gb.find_submission_notebook(name, a, s)
            for grade in snb.grades:
                if grade.auto_score is None and grade.cell.cell_type == "code":
                    try:
                        gb.find_solution_cell(grade.cell.name, name, a)
                    except MissingEntry:
                        grade.auto_score = 0
                        grade.needs_manual_grade = False
            gb.db.commit()

    def save(self, job: ExecuteJob, results) -> FeedbackJob:
        """The scores and the autograded notebooks of an executed submission; its feedback
        job (nbgrader's ``GetGrades`` annotations) for a worker."""
        with shared_engines(self._engines):
            return self._save(job, results)

    def _save(self, job: ExecuteJob, results) -> FeedbackJob:
        a, s = job.assignment, job.student
        dest = submissions.autograded_dir(self.cd, s, a)
        fb = []
        state = {"assignment": a, "student": s, "notebooks": {}}
        perms = int(str(664 if self.cd.groupshared else 444), 8)
        for item in results:
            name = item.name
            nb, resources = self.steps.run("save", item.nb, self._resources(a, s, name))
            self._zero_missing_cells(a, s, name)
            path = dest / f"{name}.ipynb"
            nbformat.write(nb, str(path))
            os.chmod(path, perms)
            annotated, res = GetGrades(config=self.cfg)(nbformat.from_dict(nb), resources)
            state["notebooks"][name] = {
                "score": res["nbgrader"]["score"],
                "max_score": res["nbgrader"]["max_score"],
                "notes": item.notes,
                "aborted": item.info.get("aborted"),
                "graded_empty": item.info.get("graded_empty", False),
                "seconds": item.info.get("seconds"),
                "codes": {
                    v["exercise"]: v["code"]
                    for cell in (item.info.get("verdicts") or {}).values()
                    for v in cell
                },
                "identity": item.info.get("identity", []),
            }
            fb.append(
                FeedbackNotebook(
                    name=name,
                    nb=annotated,
                    nbgrader={
                        k: res["nbgrader"][k] for k in ("score", "max_score", "late_penalty")
                    },
                    notes=item.notes + aborted_note(item.info.get("aborted")),
                )
            )
        return FeedbackJob(
            assignment=a,
            student=s,
            notebooks=fb,
            dest=str(submissions.feedback_dir(self.cd, s, a)),
            timestamp=str(dest / "timestamp.txt"),
            state=state,
        )

    def mark_done(self, job: FeedbackJob) -> None:
        """Record the submission as graded, once its grades and its feedback are written
        (atomically: a run killed here leaves either no record or the whole one)."""
        dest = submissions.autograded_dir(self.cd, job.student, job.assignment)
        # nbgrader's release_feedback names each file by the secret that the exchange's
        # submit put in the submission, and reads it beside the feedback (as nbgrader's own
        # generate_feedback leaves it)
        secret = submissions.submission_dir(self.cd, job.student, job.assignment) / SECRET
        if secret.is_file() and Path(job.dest).is_dir():
            shutil.copy(secret, Path(job.dest) / SECRET)
        submissions.write_atomic(
            dest / submissions.STATE, json.dumps(job.state, indent=1, default=str)
        )

    def export(self, to: str) -> str:
        """``grades.csv``: nbgrader's ``CsvExportPlugin`` file, byte for byte, read in one
        query per table instead of three per student and assignment."""
        with self._gradebook() as gb:
            export_csv(gb, to)
        return to


#: The columns of nbgrader's CSV export, in its order.
CSV_KEYS = ("assignment", "duedate", "timestamp", "student_id", "last_name", "first_name",
            "email", "raw_score", "late_submission_penalty", "score", "max_score")  # fmt: skip


def export_csv(gb, to: str) -> None:
    """What ``CsvExportPlugin(to=to).export(gb)`` writes (every assignment × every student,
    in nbgrader's order, a row of zeros without a submission), from the submissions' scores
    read at once."""
    from nbgrader.api import SubmittedAssignment as Sub

    found = {
        (a, s): (ts, score, penalty)
        for a, s, ts, score, penalty in gb.db.query(
            Sub.assignment_id, Sub.student_id, Sub.timestamp, Sub.score,
            Sub.late_submission_penalty,
        )
    }  # fmt: skip
    students = gb.students
    fmt = ",".join("{" + k + "}" for k in CSV_KEYS) + "\n"
    with open(to, "w") as fh:
        fh.write(",".join(CSV_KEYS) + "\n")
        for assignment in gb.assignments:
            max_score = assignment.max_score
            for student in students:
                row = {
                    "assignment": assignment.name, "duedate": assignment.duedate,
                    "student_id": student.id, "last_name": student.last_name,
                    "first_name": student.first_name, "email": student.email,
                    "max_score": max_score,
                }  # fmt: skip
                sub = found.get((assignment.id, student.id))
                if sub is None:
                    row.update(timestamp="", raw_score=0.0, late_submission_penalty=0.0,
                               score=0.0)  # fmt: skip
                else:
                    ts, score, penalty = sub
                    row.update(timestamp=ts, raw_score=score, late_submission_penalty=penalty,
                               score=max(0.0, score - penalty))  # fmt: skip
                fh.write(fmt.format(**{k: "" if v is None else str(v) for k, v in row.items()}))
