"""The worker jobs: what a worker process is sent, what it sends back, and what it does.

A worker never touches the gradebook: it executes the prepared notebooks of one submission
(:meth:`Worker.execute`; a notebook that timed out is run once more, and only then graded as
timed out) and renders the feedback of a saved one (:meth:`Worker.feedback`). The jobs are
small dataclasses, pickled to the worker and back.
"""

from __future__ import annotations

import copy
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import nbformat
from traitlets.config import Config

from rotkit.grading.i18n import _

from . import course, feedback_html, sandbox
from .judge import TIMEOUT_STOPS, stop_reason, stopped
from .steps import GradingSteps


@dataclass
class NotebookJob:
    """One notebook of a submission, sanitized, ready to run."""

    name: str
    nb: dict
    run: bool  # False: unreadable or missing, graded as empty without running
    manifest: dict  # grade cell id -> exercise ids, from the trusted source
    notes: list[str] = field(default_factory=list)


@dataclass
class ExecuteJob:
    """Run the notebooks of one submission (prepared by the gradebook writer)."""

    assignment: str
    student: str
    notebooks: list[NotebookJob]
    support: list[tuple[str, str]] = field(default_factory=list)  # (path, name in the kernel)

    @property
    def label(self) -> str:
        return f"{self.student}/{self.assignment}"


@dataclass
class NotebookResult:
    """One executed notebook, its verdicts written as the graded cells' outputs."""

    name: str
    nb: dict
    notes: list[str]
    info: dict  # resources["rotkit"]: aborted, seconds, timeouts, verdicts, retried, graded_empty


@dataclass
class FeedbackNotebook:
    name: str
    nb: dict  # annotated by nbgrader's GetGrades
    nbgrader: dict  # score, max_score, late_penalty
    notes: list[str]


@dataclass
class FeedbackJob:
    """Render the feedback of one saved submission into ``dest``."""

    assignment: str
    student: str
    notebooks: list[FeedbackNotebook]
    dest: str
    timestamp: str
    state: dict = field(default_factory=dict)  # the grading record, written once this is done

    @property
    def label(self) -> str:
        return f"{self.student}/{self.assignment}"


def aborted_note(aborted) -> list[str]:
    """The feedback's note on a run that stopped (:func:`rotkit.classroom.judge.stopped`), in
    the current language."""
    if not aborted:
        return []
    reason = stop_reason(aborted)
    if aborted["cell_index"] < 0:
        return [_("Your notebook was not run: {reason}.").format(reason=reason)]
    return [
        _("Grading stopped at cell {cell}: {reason}. Cells after it were not run.").format(
            cell=aborted["cell_index"] + 1, reason=reason
        )
    ]


def timed_out(info: dict) -> bool:
    """Whether an executed notebook reached a time limit: a cell's (interrupted, or not
    stopping) or the whole notebook's."""
    aborted = info.get("aborted") or {}
    return bool(info.get("timeouts")) or aborted.get("code") in TIMEOUT_STOPS


def _resources(job: ExecuteJob, item: NotebookJob, aborted=None) -> dict:
    rotkit = {"manifest": item.manifest}
    if aborted:
        rotkit["aborted"] = aborted
    return {
        "unique_key": item.name,
        "nbgrader": {"student": job.student, "assignment": job.assignment,
                     "notebook": item.name, "db_url": None},
        "rotkit": rotkit,
    }  # fmt: skip


def _result(item: NotebookJob, nb, resources) -> NotebookResult:
    info = {k: v for k, v in resources["rotkit"].items() if k != "manifest"}
    info["graded_empty"] = not item.run
    return NotebookResult(name=item.name, nb=nb, notes=item.notes, info=info)


def fallback(job: ExecuteJob, cfg, code: str) -> list[NotebookResult]:
    """The results of a submission the grader could not run: every check scores zero.
    ``code``: why, one of :data:`rotkit.classroom.judge.STOPS`."""
    steps = GradingSteps(config=cfg)
    out = []
    for item in job.notebooks:
        resources = _resources(job, item, stopped(code, -1))
        resources["nbgrader"] = {}
        nb, resources = steps.run("verdict", item.nb, resources, judge=lambda e, p, **context: None)
        out.append(_result(item, nb, resources))
    return out


class Worker:
    """What one worker process holds: the course's config and its sandbox slot."""

    #: this process's worker, set by :func:`init_worker` in a pool process
    current: Worker | None = None

    def __init__(self, cfg, box: sandbox.Sandbox | None = None):
        self.cfg = cfg
        self.box = box or sandbox.Sandbox()
        self.steps = GradingSteps(config=cfg)
        self._exporter = None

    def execute(self, job: ExecuteJob) -> list[NotebookResult]:
        """Run the prepared notebooks of one submission; no gradebook access. A notebook
        that reached a time limit is run once more (in a new kernel) before it is graded as
        timed out: the second run is the one graded, ``info["retried"]`` says so."""
        out = []
        for item in job.notebooks:
            if item.run:
                nb, resources = self._autograde(job, item)
                if timed_out(resources["rotkit"]):
                    first = resources["rotkit"]
                    nb, resources = self._autograde(job, item)
                    resources["rotkit"]["retried"] = {
                        "timeouts": first.get("timeouts", []),
                        "aborted": first.get("aborted"),
                        "seconds": first.get("seconds"),
                    }
            else:
                nb, resources = item.nb, _resources(job, item, stopped("unreadable", -1))
            nb, resources = self.steps.run("verdict", nb, resources)
            out.append(_result(item, nb, resources))
        return out

    def _autograde(self, job: ExecuteJob, item: NotebookJob):
        """One run of the autograde step, on a copy of the prepared notebook."""
        return self.steps.run(
            "autograde", copy.deepcopy(item.nb), _resources(job, item), sandbox=self.box,
            support_files=job.support,
        )  # fmt: skip

    def _feedback_exporter(self):
        """The feedback exporter, with the feedback preprocessors: made once per worker."""
        if self._exporter is None:
            pps = GradingSteps(config=self.cfg).build("feedback", notes=[])
            exporter = feedback_html.feedback_exporter(self.cfg, pps)
            self._exporter = (exporter, [pp for pp in pps if pp.has_trait("notes")])
        return self._exporter

    def render_feedback(self, job: FeedbackJob) -> dict[str, str]:
        """The feedback HTML of each notebook of a submission (nbgrader's feedback template),
        by notebook name, not written anywhere (a Dask worker sends it back)."""
        exporter, with_notes = self._feedback_exporter()
        pages = {}
        for item in job.notebooks:
            for pp in with_notes:
                pp.notes = list(item.notes)
            resources = {"nbgrader": dict(item.nbgrader), "unique_key": item.name}
            body, _ = exporter.from_notebook_node(nbformat.from_dict(item.nb), resources=resources)
            pages[item.name] = body
        return pages

    def feedback(self, job: FeedbackJob) -> str:
        """Render the feedback HTML of one submission and write it (:func:`write_feedback`)."""
        return write_feedback(job, self.render_feedback(job))


def write_feedback(job: FeedbackJob, pages: dict[str, str]) -> str:
    """The pages (notebook name → HTML) into ``job.dest``: written beside it, then swapped in,
    so a killed run leaves no half-written feedback; returns the folder."""
    dest = Path(job.dest)
    dest.parent.mkdir(parents=True, exist_ok=True)
    for stale in dest.parent.glob(f".{dest.name}.*"):
        shutil.rmtree(stale, ignore_errors=True)
    tmp = dest.with_name(f".{dest.name}.partial-{os.getpid()}")
    tmp.mkdir()
    for name, body in pages.items():
        (tmp / f"{name}.html").write_text(body, encoding="utf-8")
    if os.path.exists(job.timestamp):
        shutil.copy(job.timestamp, tmp / "timestamp.txt")
    _swap_in(tmp, dest)
    return str(dest)


def _swap_in(new: Path, dest: Path) -> None:
    """Replace the folder ``dest`` by ``new`` (the old one renamed away first, then dropped)."""
    old = dest.with_name(f".{dest.name}.old-{os.getpid()}")
    if dest.exists():
        os.rename(dest, old)
    os.rename(new, dest)
    shutil.rmtree(old, ignore_errors=True)


# ------------------------------------------------------------------ in a pool process


def classmates_index(cfg, assignments) -> bytes:
    """The classmates' indexes of the verdicts of a run's ``assignments``, built once in the
    instructor's process for every worker (:func:`rotkit.grading.classmates.share`): the
    exercises of the assignment's source notebooks and of the catalog, the course's salt,
    the classmates :func:`~rotkit.classroom.preprocessors.recomputeverdicts.classmates`
    gives, from the numbers frozen at release when the release recorded them (no draw)."""
    from rotkit.grading import catalog, classmates, variants

    from .judge import exercises_in
    from .preprocessors.recomputeverdicts import classmates as ids_of
    from .preprocessors.recomputeverdicts import freeze_release
    from .settings import RotkitCourse

    cd = course.coursedir(cfg)
    salt = RotkitCourse(config=cfg).salt or variants.DEFAULT_SALT
    parts = []
    for a in assignments:
        freeze_release(cfg, a)
        found = list(catalog.assignment_ids(a))
        for path in sorted(Path(cd.root, cd.source_directory, a).glob("*.ipynb")):
            try:
                nb = nbformat.read(str(path), as_version=4)
            except Exception:  # noqa: BLE001 - the canary says what is wrong with it
                continue
            found += [i for c in nb.cells if c.cell_type == "code" for i in exercises_in(c.source)]
        parts.append((found, salt, ids_of(cfg, a)))
    return classmates.share(parts)


def init_worker(opts: dict, boxes, slots, index: bytes | None = None) -> None:
    """Pool initializer: this process's :class:`Worker`, on a sandbox slot of its own;
    ``index``: the run's :func:`classmates_index`, installed before anything is judged."""
    cfg = course.load_config(opts["root"], opts["db_url"], Config(opts["overrides"]))
    Worker.current = Worker(cfg, boxes[slots.get()])
    _install_index(index)
    # the checks are imported once per worker, before any kernel output is judged
    try:
        from .preprocessors import RecomputeVerdicts, load_function

        load_function(RecomputeVerdicts(config=cfg).verdict_function)
    except Exception:  # noqa: BLE001 - reported per cell later
        pass


def _install_index(index: bytes | None) -> None:
    from rotkit.grading import classmates

    classmates.install(index)


def run_execute(job: ExecuteJob) -> list[NotebookResult]:
    return Worker.current.execute(job)


def run_feedback(job: FeedbackJob) -> str:
    return Worker.current.feedback(job)
