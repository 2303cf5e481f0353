"""Grade a whole class: parallel execution in sandboxed kernels, one gradebook writer.

The work of nbgrader's ``autograde`` is split at its two gradebook steps:

1. **prepare** (:class:`~rotkit.classroom.gradebook.GradebookWriter`, this process): create
   the student and the submission in the gradebook, read the submitted notebook
   (:mod:`rotkit.classroom.submissions`; an unreadable or missing one becomes an empty
   notebook), and sanitize it (``GradingSteps.sanitize_preprocessors``).
2. **execute** (a worker process, one more than the cores, :mod:`rotkit.classroom.jobs`): run
   it in the student's kernel, then recompute the verdicts (``autograde_preprocessors``,
   ``verdict_preprocessors``); no gradebook access. A notebook that timed out is run once
   more before it is saved; the summary lists those submissions (``retried``).
3. **save** (the writer): ``save_preprocessors``, the autograded notebook, ``GetGrades``.
4. **feedback** (a worker): the HTML, by nbgrader's feedback template, sanitized.

Only this process opens the gradebook for writing, so SQLite (which takes one writer) and
PostgreSQL both work; the workers do the slow part, all at once. This module is the run:
what to grade, the pool, the order of the steps, retries; :mod:`rotkit.classroom.progress`
says how it goes.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
import time
import traceback
from collections import deque
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path

from traitlets.config import Config

from rotkit.grading import i18n

from . import canary, course, jobs, runlock, runs, sandbox, submissions
from .gradebook import GradebookUnavailable, GradebookWriter, unreachable
from .judge import feedback_language
from .progress import Progress, format_summary, summary
from .sandbox import fork_server

__all__ = ["Options", "grade", "format_summary", "GradebookWriter", "Writer"]


@dataclass
class Options:
    root: str
    db_url: str | None = None
    workers: int = 0  # 0: one more than the cores (default_workers)
    force: bool = False
    isolate: bool = True
    assignments: list[str] = field(default_factory=list)
    students: list[str] = field(default_factory=list)
    overrides: dict = field(default_factory=dict)  # extra nbgrader/traitlets config
    progress: bool = True
    export_to: str | None = None  # default <root>/grades.csv
    canary: bool = True  # False (--no-canary) only for the tests' speed: never for a real run
    scheduler: str | None = None  # a Dask scheduler's address: its workers grade (dask_pool)

    def config(self) -> Config:
        return course.load_config(self.root, self.db_url, Config(self.overrides))


def default_workers() -> int:
    """One worker more than the cores: a worker and its kernel take turns (the kernel runs a
    cell, the worker reads its messages and judges), and a kernel takes a moment to start, so
    with one worker per core the cores wait now and then; one more keeps them busy (the
    course, 6 students x 3 assignments on 2 cores: 75 s against 82 s with 2 workers)."""
    return (os.cpu_count() or 1) + 1


def Writer(opts: Options) -> GradebookWriter:  # noqa: N802 - the name __main__ uses
    """The gradebook writer of the course of ``opts``."""
    return GradebookWriter(opts.config())


class _Pool:
    """The worker processes, replaced as a whole when one of them crashes."""

    def __init__(self, opts: Options, boxes, n: int, index: bytes | None = None):
        self.ctx = multiprocessing.get_context("spawn")
        self.args = (dict(opts.__dict__), boxes)
        self.index = index  # the run's classmates' index (jobs.classmates_index)
        self.n = n
        self.pool = self._new()
        self.status, self.isolated = sandbox.status()[1], boxes[0].isolated

    @classmethod
    def local(cls, opts: Options, locked, n: int, index: bytes | None = None) -> _Pool:
        """``n`` worker processes on this machine, each on a sandbox slot of its own."""
        boxes = sandbox.sandboxes(n, isolate=opts.isolate)
        forked = fork_server.enabled(opts.config())
        for box in boxes:  # kernels forked from a template per slot (bubblewrap only)
            box.fork_server = forked and bool(box.bwrap)
        leaks = sandbox.probe(boxes[0], locked)
        if leaks:
            print("WARNING: the student user can read: " + ", ".join(leaks), file=sys.stderr)
        return cls(opts, boxes, n, index)

    def _new(self):
        slots = self.ctx.Queue()
        for k in range(self.n):
            slots.put(k)
        return ProcessPoolExecutor(
            self.n, mp_context=self.ctx, initializer=jobs.init_worker,
            initargs=(*self.args, slots, self.index),
        )  # fmt: skip

    def submit(self, job):
        fn = jobs.run_execute if isinstance(job, jobs.ExecuteJob) else jobs.run_feedback
        return self.pool.submit(fn, job)

    def renew(self):
        self.pool.shutdown(wait=False, cancel_futures=True)
        # what the crashed workers' kernels left running as the slots' users (without
        # bubblewrap a kernel outlives its worker): gone before a new worker takes the slot
        for box in self.args[1]:
            if box.isolated:
                sandbox.kill_user_processes(box.uid)
        self.pool = self._new()

    def shutdown(self):
        self.pool.shutdown(wait=True, cancel_futures=True)


class _Run:
    """One ``make grade``: keeps up to two executions per worker in flight, saves each result
    as it comes (the writer), sends its feedback to a worker, retries once after a crash."""

    def __init__(self, writer: GradebookWriter, pool: _Pool, todo, progress: Progress):
        self.writer, self.pool, self.progress = writer, pool, progress
        self.todo = deque(todo)
        self.inflight = {}  # future -> (job, attempts)
        self.errors = []
        self.retried = []  # (assignment, student): a notebook timed out and was run again
        self.run_id = None  # this run in runs.jsonl: each grading record names it

    def _error(self, job_or_pair, tb):
        a, s = job_or_pair
        self.errors.append((a, s, tb))

    def _fill(self):
        running = sum(isinstance(j, jobs.ExecuteJob) for j, _ in self.inflight.values())
        while self.todo and running < 2 * self.pool.n:
            a, s = self.todo.popleft()
            try:
                job = self.writer.prepare(a, s)
            except Exception as exc:  # noqa: BLE001
                if unreachable(exc):
                    raise self.writer.unavailable(exc, f"preparing {s}/{a}") from exc
                self._error((a, s), traceback.format_exc())
                self.progress.step(f"{s}/{a} (ERROR)")
                continue
            self.inflight[self.pool.submit(job)] = (job, 1)
            running += 1

    def _save(self, job: jobs.ExecuteJob, results, tb=None):
        if results is None:
            results = jobs.fallback(job, self.writer.cfg, "grader_failed")
            self._error((job.assignment, job.student), tb)
        if any(r.info.get("retried") for r in results):
            self.retried.append((job.assignment, job.student))
        try:
            fjob = self.writer.save(job, results)
        except Exception as exc:  # noqa: BLE001
            if unreachable(exc):
                raise self.writer.unavailable(exc, f"saving {job.label}") from exc
            self._error((job.assignment, job.student), traceback.format_exc())
            self.progress.step(f"{job.label} (ERROR)")
            return
        self.inflight[self.pool.submit(fjob)] = (fjob, 1)

    def _done(self, job, result, tb):
        if isinstance(job, jobs.ExecuteJob):
            self._save(job, result, tb)
            return
        if result is None:
            self._error((job.assignment, job.student), tb)
        else:
            job.state["run"] = self.run_id
            self.writer.mark_done(job)
        running = [j.student for j, _ in self.inflight.values() if isinstance(j, jobs.ExecuteJob)]
        self.progress.step(job.label, running)

    def _restart(self):
        """A worker crashed: new workers; what was in flight is sent again, once."""
        self.pool.renew()
        pending = list(self.inflight.values())
        self.inflight.clear()
        for job, attempts in pending:
            if attempts < 2:
                self.inflight[self.pool.submit(job)] = (job, attempts + 1)
            elif isinstance(job, jobs.ExecuteJob):
                fjob = self.writer.save(job, jobs.fallback(job, self.writer.cfg, "grader_crashed"))
                self.inflight[self.pool.submit(fjob)] = (fjob, 1)
            else:  # the feedback crashed its worker twice: reported, not retried for ever
                self._error((job.assignment, job.student), "a worker crashed twice on the feedback")
                self.progress.step(f"{job.label} (ERROR)")

    def run(self):
        while self.todo or self.inflight:
            self._fill()
            done, _ = wait(list(self.inflight), timeout=5, return_when=FIRST_COMPLETED)
            broken = False
            for fut in done:
                job, attempts = self.inflight.pop(fut)
                tb = None
                try:
                    result = fut.result()
                except BrokenProcessPool:
                    broken = True
                    self.inflight[fut] = (job, attempts)
                    continue
                except Exception:  # noqa: BLE001
                    result, tb = None, traceback.format_exc()
                self._done(job, result, tb)
            if broken:
                self._restart()


def grade(opts: Options) -> dict:
    """Autograde every submission (of the selected assignments), write feedback, export."""
    writer = GradebookWriter(opts.config())
    # what this process writes for the students (the notes of a stopped run) in the
    # course's language, as the workers' preprocessors do
    with runlock.exclusive(writer.root), i18n.using(feedback_language(writer.cfg)):
        try:
            return _grade(opts, writer)
        except GradebookUnavailable:
            raise
        except Exception as exc:
            if unreachable(exc):
                raise writer.unavailable(exc, "grading") from exc
            raise


def _grade(opts: Options, writer: GradebookWriter) -> dict:
    cd = writer.cd
    assignments = opts.assignments or course.source_assignments(cd)
    locked = sandbox.lock_down(cd) if os.geteuid() == 0 else []

    subs = submissions.find(cd, assignments, opts.students)
    todo = [x for x in subs if submissions.needs_grading(cd, *x, force=opts.force)]
    todo = submissions.largest_first(cd, todo)
    skipped = len(subs) - len(todo)
    n = opts.workers or default_workers()
    n = max(1, min(n, len(todo) or 1))
    # the verdicts' classmates' index, built here once for every worker
    index = jobs.classmates_index(writer.cfg, sorted({a for a, _ in todo})) if todo else None
    if opts.scheduler:  # the workers of a Dask scheduler, on other machines
        from .dask_pool import DaskPool

        pool = DaskPool(opts, writer.cfg, assignments, index=index)
    else:
        pool = _Pool.local(opts, locked, n, index)
    progress = Progress(len(todo), opts.progress)
    if opts.progress:
        print(
            f"grading {len(todo)} submissions ({skipped} unchanged, skipped) of "
            f"{', '.join(assignments)} with {pool.n} workers; {pool.status}",
            file=sys.stderr,
        )
    run = _Run(writer, pool, todo, progress)
    try:
        checked = None
        if opts.canary and todo:  # before the gradebook is written at all
            checked = canary.run(
                pool, writer.cfg, cd, sorted({a for a, _ in todo}), canary.student_for(todo)
            )
            if opts.progress:
                print(
                    f"canary: the solutions got full marks as student {checked['student']} "
                    f"in {checked['seconds']:.1f} s",
                    file=sys.stderr,
                )
        course.register(writer.cfg, assignments)
        if todo:
            run.run_id = runs.record(cd.root, sorted({a for a, _ in todo}), checked)["run"]
        run.run()
    finally:
        pool.shutdown()
        sandbox.release_all()

    to = opts.export_to or str(Path(cd.root) / "grades.csv")
    writer.export(to)
    rows = summary(cd, assignments)
    for row in rows:
        row["retried"] = sorted({s for a, s in run.retried if a == row["assignment"]})
    for a, s, tb in run.errors:
        print(f"ERROR grading {s}/{a}:\n{tb}", file=sys.stderr)
    return {
        "graded": progress.done,
        "skipped": skipped,
        "errors": run.errors,
        "summary": rows,
        "grades_csv": to,
        "seconds": time.monotonic() - progress.start,
        "workers": pool.n,
        "isolated": pool.isolated,
        "canary": checked,
        "run": run.run_id,
    }
