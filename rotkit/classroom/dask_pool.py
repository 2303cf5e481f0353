"""Grading on Dask distributed: :mod:`rotkit.classroom.pipeline`'s worker pool on other machines.

``make grade SCHEDULER=tcp://host:8786`` (``--scheduler``) replaces the local worker
processes by the workers of a Dask scheduler, each started with ``dask worker`` as root (with
bubblewrap) on a machine that has the same rotkit. The run is otherwise the same
(:class:`~rotkit.classroom.pipeline._Run`): this process prepares each submission, sends its
job, saves what comes back; it stays the one gradebook writer.

What a job carries (:class:`RemoteJob`): the prepared submission (its sanitized notebooks, the
manifest of the trusted source), the bytes of its support files, the assignment, and what the
worker must match: the course's rotkit version and :func:`catalog_fingerprint`. A worker whose
rotkit differs refuses the job (:class:`RefusedJob`); the run then stops with
:class:`WorkerMismatch` before anything more is written. Once per run the workers receive the
course's config without the gradebook's URL and the ids of the classmates
(:class:`GradingPlugin`); no worker ever sees the gradebook, the solutions or the course folder.

A feedback job is rendered on a worker and written here
(:func:`rotkit.classroom.jobs.write_feedback`), so
a job that Dask runs twice (its worker died after it had started) still writes once, and the
worker needs no shared file system. A worker killed mid-job has its jobs run again on another
by Dask's scheduler; a job that killed ``distributed.scheduler.allowed-failures`` workers is
graded as ``grader_crashed``, as the local pool does for a job that crashed it twice.
"""

from __future__ import annotations

import concurrent.futures
import copy
import functools
import hashlib
import multiprocessing
import os
import shutil
import tempfile
import threading
import uuid
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path

from distributed.diagnostics.plugin import WorkerPlugin

from . import jobs, sandbox
from .preprocessors.recomputeverdicts import classmates
from .sandbox import fork_server

__all__ = [
    "DaskPool",
    "GradingPlugin",
    "RefusedJob",
    "RemoteJob",
    "SchedulerLost",
    "SlotCrashed",
    "WorkerMismatch",
    "catalog_fingerprint",
    "identity",
]

#: the prefix of the name under which a run's :class:`GradingPlugin` is registered
PLUGIN_PREFIX = "rotkit-grading-"
#: files of the rotkit package that are not part of its fingerprint
_NOT_SOURCE = ("__pycache__", ".pyc", ".pyo")


class RefusedJob(RuntimeError):
    """Raised on a worker that cannot grade the job: another rotkit, or no sandbox."""


class SchedulerLost(SystemExit):
    """The run stops: its Dask jobs were cancelled (the scheduler is gone). What was saved
    stays saved; ``make grade`` again grades the rest."""


class WorkerMismatch(SystemExit):
    """The run stops: a worker refused its job (:class:`RefusedJob`). A SystemExit, as
    :class:`~rotkit.classroom.sandbox.SandboxUnavailable`: the grading run cannot go on,
    so no submission is graded as failed because of it."""


def catalog_fingerprint() -> str:
    """A hash of the rotkit package's files (the catalog of exercises and their keys, the
    judge, the grader and its messages): two machines that grade alike have the same one.
    Hex SHA-256 over each file's path (relative to the package) and bytes, in path order."""
    import rotkit

    return _fingerprint(os.path.dirname(rotkit.__file__))


@functools.cache
def _fingerprint(package: str) -> str:
    h = hashlib.sha256()
    base = Path(package)
    for p in sorted(base.rglob("*")):
        if p.is_file() and not any(x in p.parts or p.name.endswith(x) for x in _NOT_SOURCE):
            h.update(str(p.relative_to(base)).encode() + b"\0")
            h.update(p.read_bytes() + b"\0")
    return h.hexdigest()


def identity() -> dict:
    """What a worker must share with the course: rotkit's version and its fingerprint."""
    import rotkit

    return {"rotkit": rotkit.__version__, "fingerprint": catalog_fingerprint()}


def _worker_identity() -> dict:
    return identity()  # on the worker, its own


def _mismatch(where: str, theirs: dict, ours: dict) -> str:
    return (
        f"the Dask worker {where} runs rotkit {theirs.get('rotkit')} (fingerprint "
        f"{str(theirs.get('fingerprint'))[:12]}), the course's rotkit {ours['rotkit']} "
        f"(fingerprint {ours['fingerprint'][:12]}): it refuses to grade. Install the course's "
        "rotkit on that machine (the same commit) and restart its dask worker, or stop it."
    )


# ------------------------------------------------------------------ what is sent


@dataclass
class RemoteJob:
    """One job sent to a Dask worker: the job, the name of its run's :class:`GradingPlugin`,
    the :func:`identity` the worker must have, and for an execute job the (name in the
    kernel, bytes) of its support files (the job's own paths are this machine's)."""

    plugin: str
    job: jobs.ExecuteJob | jobs.FeedbackJob
    expect: dict
    support: list[tuple[str, bytes]] = field(default_factory=list)


def _remote(plugin: str, job) -> RemoteJob:
    if isinstance(job, jobs.ExecuteJob):
        support = [(name, Path(path).read_bytes()) for path, name in job.support]
        sent = copy.copy(job)
        sent.support = []
        return RemoteJob(plugin, sent, identity(), support=support)
    return RemoteJob(plugin, job, identity())


# ------------------------------------------------------------------ on a worker


class GradingPlugin(WorkerPlugin):
    """One run's state on each Dask worker: the course's config, pointed at a skeleton course
    folder that holds only ``submitted/<id>/<assignment>/`` for each classmate (what
    :func:`~rotkit.classroom.preprocessors.recomputeverdicts.classmates` reads, so verdicts
    know the other variants) and the instructor's ``releases/<assignment>.json`` (the numbers
    frozen at release, which the kernels are given: without them a worker would grade today's
    draw, the local pool the release's), and, made on the first job, one slot process per
    Dask thread (:meth:`slots`).

    The jobs run in those processes, not in the Dask worker's threads, as in the local pool:
    in a process's main thread the verdict's time limit (SIGALRM,
    :func:`~rotkit.classroom.judge.time_limit`) holds and the feedback's language is the
    process's own; each holds its :class:`~rotkit.classroom.jobs.Worker` on a sandbox slot
    (:func:`_init_slot`, what :func:`~rotkit.classroom.jobs.init_worker` does locally)."""

    def __init__(
        self, name: str, cfg, isolate: bool, classmates_of: dict[str, list[str]],
        index: bytes | None = None, releases: dict[str, bytes] | None = None,
    ):  # fmt: skip
        self.name = name
        self.releases = dict(releases or {})  # assignment -> its releases/<a>.json bytes
        self.cfg = cfg
        self.isolate = isolate
        self.classmates_of = classmates_of
        self.index = index  # the run's classmates' index (jobs.classmates_index), once
        self.folder = None
        self.n = 1
        self.pool = None
        self.isolated = False
        self.lock = None  # made on the worker (a lock is not sent)

    def setup(self, worker=None):
        self.lock = threading.Lock()
        self.n = max(1, worker.state.nthreads) if worker is not None else 1
        self.folder = tempfile.mkdtemp(prefix="rotkit-dask-course-")
        for a, ids in self.classmates_of.items():
            for s in ids:
                Path(self.folder, "submitted", s, a).mkdir(parents=True, exist_ok=True)
        for a, data in self.releases.items():
            Path(self.folder, "releases").mkdir(exist_ok=True)
            Path(self.folder, "releases", f"{a}.json").write_bytes(data)
        self.cfg = copy.deepcopy(self.cfg)
        self.cfg.CourseDirectory.root = self.folder
        self.cfg.CourseDirectory.submitted_directory = "submitted"

    def teardown(self, worker=None):
        if self.pool is not None:
            self.pool.shutdown(wait=False, cancel_futures=True)
        if self.folder:
            shutil.rmtree(self.folder, ignore_errors=True)

    def slots(self, renew: bool = False) -> ProcessPoolExecutor:
        """The slot processes (made on first use; ``renew``: replaced, one of them died)."""
        with self.lock:
            if renew and self.pool is not None:
                self.pool.shutdown(wait=False, cancel_futures=True)
                self.pool = None
            if self.pool is None:
                boxes = _boxes(self.n, self.isolate)
                self.isolated = boxes[0].isolated
                forked = fork_server.enabled(self.cfg)  # this worker's ROTKIT_FORK_SERVER wins
                for box in boxes:  # as the local pool's (pipeline._Pool.local)
                    box.fork_server = forked and bool(box.bwrap)
                ctx = multiprocessing.get_context("spawn")
                free = ctx.Queue()
                for k in range(self.n):
                    free.put(k)
                # a Dask worker under its nanny is a daemonic process, which multiprocessing
                # lets have no children; the slot processes end with it (their pipe closes)
                multiprocessing.current_process().daemon = False
                self.pool = ProcessPoolExecutor(
                    self.n, mp_context=ctx, initializer=_init_slot,
                    initargs=(self.cfg, boxes, free, os.getpid(), self.index),
                )  # fmt: skip
            return self.pool

    def run(self, fn, job):
        """``fn(job)`` in a slot process; once more in new ones if a slot process died."""
        try:
            return self.slots().submit(fn, job).result()
        except BrokenProcessPool:
            pass
        try:
            return self.slots(renew=True).submit(fn, job).result()
        except BrokenProcessPool:
            raise SlotCrashed(f"{job.label} crashed its grading process twice") from None


class SlotCrashed(RuntimeError):
    """A job crashed the slot process of a Dask worker twice (graded ``grader_crashed``)."""


_BOXES: dict[bool, list] = {}
_BOXES_LOCK = threading.Lock()


def _boxes(n: int, isolate: bool) -> list:
    """This worker process's sandbox slots, claimed once and shared by every run (a
    long-lived worker holds the same sandbox users from run to run); checked on the way."""
    with _BOXES_LOCK:
        if isolate not in _BOXES:
            boxes = sandbox.sandboxes(n, isolate=isolate)
            if isolate and not boxes[0].isolated:
                raise RefusedJob(
                    "this Dask worker cannot run student kernels in the sandbox "
                    f"({sandbox.status()[1]}): start dask worker as root, with bubblewrap"
                )
            for box in boxes:
                if box.isolated:  # what a worker process killed on this slot left running
                    sandbox.kill_user_processes(box.uid)
            leaks = sandbox.probe(boxes[0], [])
            if leaks:
                raise RefusedJob("the sandbox of this Dask worker leaks: " + ", ".join(leaks))
            _BOXES[isolate] = boxes
        return _BOXES[isolate][:n]


def _init_slot(cfg, boxes, free, parent: int, index: bytes | None = None) -> None:
    """A slot process's initializer: its :class:`~rotkit.classroom.jobs.Worker`, on a sandbox
    slot of its own, the checks imported before any kernel output is judged. It dies with
    the Dask worker (PR_SET_PDEATHSIG): a worker killed mid-job leaves no process that would
    go on using its sandbox user after another worker process has claimed it (nor one that
    waits for ever: it holds both ends of its job queue)."""
    _die_with_parent()
    if os.getppid() != parent:  # the worker died before the signal was asked for
        os._exit(1)
    jobs.Worker.current = jobs.Worker(cfg, boxes[free.get()])
    jobs._install_index(index)
    try:
        from .preprocessors import RecomputeVerdicts, load_function

        load_function(RecomputeVerdicts(config=cfg).verdict_function)
    except Exception:  # noqa: BLE001 - reported per cell later
        pass


def _die_with_parent() -> None:
    import ctypes
    import signal

    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the slot outlives a killed worker
        pass


def _render_here(job: jobs.FeedbackJob) -> dict[str, str]:
    return jobs.Worker.current.render_feedback(job)


def run_remote(remote: RemoteJob):
    """The task a Dask worker runs: check the worker's rotkit, then the job, in a slot
    process. Returns the execute job's results, or the feedback's HTML pages by notebook
    name; with (worker address, whether its kernels ran isolated)."""
    from distributed import get_worker

    w = get_worker()
    ours = identity()
    if ours != remote.expect:
        raise RefusedJob(_mismatch(w.address, ours, remote.expect))
    plugin = w.plugins.get(remote.plugin)
    if plugin is None:
        raise RefusedJob(f"the Dask worker {w.address} has no {remote.plugin} (not registered)")
    try:
        plugin.slots()
    except (SystemExit, RefusedJob) as exc:  # SandboxUnavailable: a thread must not exit
        raise RefusedJob(f"the Dask worker {w.address}: {exc}") from None
    if isinstance(remote.job, jobs.FeedbackJob):
        out = plugin.run(_render_here, remote.job)
    else:
        out = _execute(plugin, remote)
    return out, (w.address, plugin.isolated)


def _execute(plugin: GradingPlugin, remote: RemoteJob):
    job = copy.copy(remote.job)
    folder = tempfile.mkdtemp(prefix="rotkit-dask-support-")
    try:
        job.support = []
        for name, data in remote.support:
            path = Path(folder, f"{len(job.support)}")
            path.write_bytes(data)
            job.support.append((str(path), name))
        return plugin.run(jobs.run_execute, job)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


# ------------------------------------------------------------------ in the grader


def releases(cfg, assignments) -> dict[str, bytes]:
    """The instructor's ``releases/<assignment>.json`` of the graded assignments that have one,
    as bytes (sent to the workers once per run)."""
    from rotkit.classroom.course import coursedir

    root = Path(coursedir(cfg).root)
    found = {a: Path(root, "releases", f"{a}.json") for a in assignments}
    return {a: p.read_bytes() for a, p in found.items() if p.is_file()}


class DaskPool:
    """The pool of :class:`~rotkit.classroom.pipeline._Run` on a Dask scheduler: ``submit``
    gives a :class:`concurrent.futures.Future`, resolved once the worker's answer is here
    (a feedback's pages written); ``n`` is the workers' thread count, read at each fill."""

    def __init__(self, opts, cfg, assignments, wait_for: float = 60.0, index=None):
        from distributed import Client

        self.cfg = cfg
        self._n = 1
        self.name = PLUGIN_PREFIX + uuid.uuid4().hex[:12]
        self.futures = {}  # key -> Dask future, held until done (a released one is dropped)
        self.lock = threading.Lock()
        self.ran_on = set()  # (worker address, isolated)
        self.answered_by = {}  # job key -> the address of the worker whose answer it is
        self.client = Client(opts.scheduler, set_as_default=False)
        try:
            self._start(opts, cfg, assignments, wait_for, index)
        except BaseException:
            self.client.close()
            raise
        self.status = f"Dask workers of {opts.scheduler} (their sandbox: root, bubblewrap)"

    def _start(self, opts, cfg, assignments, wait_for, index=None):
        try:
            self.client.wait_for_workers(1, timeout=wait_for)
        except Exception as exc:  # noqa: BLE001 - TimeoutError, by version
            raise SystemExit(
                f"no Dask worker joined the scheduler {opts.scheduler} in {wait_for:.0f} s: "
                "start dask worker on the grading machines (rotkit/classroom/README.md)"
            ) from exc
        self._check_workers()
        sent = copy.deepcopy(cfg)
        sent.CourseDirectory.pop("db_url", None)  # never sent: the gradebook's URL
        mates = {a: classmates(cfg, a) for a in assignments}
        plugin = GradingPlugin(
            self.name, sent, opts.isolate, mates, index=index, releases=releases(cfg, assignments)
        )
        self.client.register_plugin(plugin, name=self.name)

    @property
    def n(self) -> int:
        if self.client.status == "running":
            self._n = max(1, sum(self.client.nthreads().values()))
        return self._n

    @property
    def isolated(self) -> bool:
        return all(isolated for _, isolated in self.ran_on)

    def _check_workers(self):
        ours = identity()
        try:
            theirs = self.client.run(_worker_identity)
        except Exception as exc:  # noqa: BLE001 - a worker without this module, ...
            raise WorkerMismatch(
                f"the Dask workers could not tell their rotkit ({exc}): install the course's "
                "rotkit on each grading machine"
            ) from exc
        bad = [_mismatch(addr, i, ours) for addr, i in sorted(theirs.items()) if i != ours]
        if bad:
            raise WorkerMismatch("\n".join(bad))

    def submit(self, job) -> concurrent.futures.Future:
        done = concurrent.futures.Future()
        kind = "execute" if isinstance(job, jobs.ExecuteJob) else "feedback"
        key = f"rotkit-{kind}-{job.assignment}-{job.student}-{uuid.uuid4().hex[:8]}"
        fut = self.client.submit(run_remote, _remote(self.name, job), key=key, pure=False)
        with self.lock:
            self.futures[key] = fut
        fut.add_done_callback(lambda f: self._finish(f, job, done))
        return done

    def _finish(self, fut, job, done: concurrent.futures.Future):
        """In the client's callback thread: the worker's answer into ``done``."""
        try:
            self._answer(fut, job, done)
        except BaseException as exc:  # noqa: BLE001 - e.g. the fallback failed: reported
            if not done.done():
                done.set_exception(exc)

    def _answer(self, fut, job, done: concurrent.futures.Future):
        from distributed import KilledWorker
        from distributed.utils import CancelledError

        try:
            out, meta = fut.result()
            with self.lock:
                self.ran_on.add(meta)
                self.answered_by[fut.key] = meta[0]
            if isinstance(job, jobs.FeedbackJob):
                out = jobs.write_feedback(job, out)
            done.set_result(out)
        except RefusedJob as exc:
            done.set_exception(WorkerMismatch(str(exc)))
        except CancelledError as exc:
            done.set_exception(
                SchedulerLost(
                    f"the Dask job {fut.key} was cancelled ({exc or 'the scheduler is gone'}): "
                    "the run stopped; what was saved stays saved, make grade grades the rest"
                )
            )
        except (KilledWorker, SlotCrashed):
            if isinstance(job, jobs.ExecuteJob):
                done.set_result(jobs.fallback(job, self.cfg, "grader_crashed"))
            else:
                done.set_exception(RuntimeError("the feedback killed its Dask workers"))
        except BaseException as exc:  # noqa: BLE001 - the run's to report
            done.set_exception(exc)
        finally:
            with self.lock:
                self.futures.pop(fut.key, None)

    def renew(self):
        """Nothing to replace: Dask's scheduler reruns the jobs of a worker that died."""

    def shutdown(self):
        with self.lock:
            pending = list(self.futures.values())
            self.futures.clear()
        try:
            if pending:
                self.client.cancel(pending)
            self.client.unregister_worker_plugin(self.name)
        except Exception:  # noqa: BLE001 - the scheduler may be gone already
            pass
        self.client.close()
