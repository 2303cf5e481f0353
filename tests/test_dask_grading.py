"""Grading through Dask distributed (rotkit.classroom.dask_pool): a scheduler and two worker
processes on this machine grade a small class of the fixture course.

The same class is graded by the local pool and through Dask: same scores, same verdicts (codes,
points, messages), same feedback bytes. A worker killed while it runs a kernel has its job run
again, and the gradebook writer saves each submission once. A worker whose rotkit is not the
course's refuses the job, and the run stops before anything is written.
"""

from __future__ import annotations

import collections
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import __main__ as cli  # noqa: E402
from rotkit.classroom import dask_pool, jobs, pipeline  # noqa: E402
from rotkit.classroom.gradebook import GradebookWriter  # noqa: E402
from rotkit.classroom.records import recorded_verdicts  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")


def _submit_class(root: Path) -> list[str]:
    """Four students: right, half right, wrong, and one without a notebook."""
    h.submit(root, "right", h.answered(root))
    h.submit(root, "half", h.answered(root, b=h.WRONG_B))
    h.submit(root, "wrong", h.answered(root, h.WRONG_A, h.WRONG_B))
    h.submit(root, "missing", None)
    return ["half", "missing", "right", "wrong"]


@pytest.fixture(scope="module")
def course_src(tmp_path_factory):
    root = h.make_course(tmp_path_factory.mktemp("course"))
    return root, _submit_class(root)


def _copy(course_src, tmp_path, name) -> Path:
    root = tmp_path / name
    shutil.copytree(course_src[0], root)
    return root


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
        scheduler_port=0,
    ) as c, Client(c) as client:  # fmt: skip
        yield c.scheduler_address, client


@pytest.fixture(scope="module")
def local(course_src, tmp_path_factory):
    root = _copy(course_src, tmp_path_factory.mktemp("local"), "course")
    result = pipeline.grade(pipeline.Options(root=str(root), workers=2, progress=False))
    assert not result["errors"]
    return root, result


def _outcome(root: Path, students) -> dict:
    """Per student: the score, the verdicts recorded in the autograded notebook, the grading
    record (codes, notes, where a run stopped), the feedback page's bytes."""
    out = {}
    scores = h.read_grades(root / "grades.csv")
    for s in students:
        auto = root / "autograded" / s / h.ASSIGNMENT
        state = json.loads((auto / ".rotkit-grading.json").read_text())
        for nb in state["notebooks"].values():
            nb.pop("seconds")  # how long the kernel took: this run's
        state.pop("run")  # which run graded it (runs.jsonl): this run's
        out[s] = {
            "score": scores[s],
            "verdicts": recorded_verdicts(auto / f"{h.ASSIGNMENT}.ipynb"),
            "state": state,
            "feedback": (
                root / "feedback" / s / h.ASSIGNMENT / f"{h.ASSIGNMENT}.html"
            ).read_bytes(),
        }
    return out


class _Count:
    """Counts the gradebook writer's saves and finished feedback, by submission."""

    def __init__(self, monkeypatch):
        self.saves, self.done = collections.Counter(), collections.Counter()
        save, mark_done = GradebookWriter.save, GradebookWriter.mark_done

        def counted_save(writer, job, results):
            self.saves[job.label] += 1
            return save(writer, job, results)

        def counted_done(writer, job):
            self.done[job.label] += 1
            return mark_done(writer, job)

        monkeypatch.setattr(GradebookWriter, "save", counted_save)
        monkeypatch.setattr(GradebookWriter, "mark_done", counted_done)


def test_same_grades_codes_and_feedback_as_the_local_pool(
    course_src, local, cluster, tmp_path, monkeypatch
):
    students = course_src[1]
    root = _copy(course_src, tmp_path, "course")
    count = _Count(monkeypatch)
    result = pipeline.grade(pipeline.Options(root=str(root), scheduler=cluster[0], progress=False))
    assert not result["errors"]
    assert result["graded"] == len(students)
    assert result["isolated"] == local[1]["isolated"]
    want = _outcome(local[0], students)
    got = _outcome(root, students)
    # a class that tells graders apart: full marks, some, none
    assert got["right"]["score"] == h.MAX_SCORE
    assert 0 < got["half"]["score"] < h.MAX_SCORE
    assert got["wrong"]["score"] == got["missing"]["score"] == 0
    for s in students:
        for what in ("score", "verdicts", "state", "feedback"):
            assert got[s][what] == want[s][what], (s, what)
    labels = {f"{s}/{h.ASSIGNMENT}" for s in students}
    assert count.saves == dict.fromkeys(labels, 1)
    assert count.done == dict.fromkeys(labels, 1)


def test_worker_killed_mid_run(course_src, local, cluster, tmp_path, monkeypatch):
    """A worker killed while its kernel runs: its job runs again, no submission is lost or
    saved twice, the grades are the local pool's."""
    address, client = cluster
    students = course_src[1]
    root = _copy(course_src, tmp_path, "course")
    count = _Count(monkeypatch)
    pools = []
    start = dask_pool.DaskPool.__init__

    def kept(pool, *args, **kwargs):
        pools.append(pool)
        start(pool, *args, **kwargs)

    monkeypatch.setattr(dask_pool.DaskPool, "__init__", kept)
    killed = {}

    def kill_one():
        first = {}
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not killed:
            for addr, keys in client.processing().items():
                for key in keys:
                    key = str(key)
                    if not key.startswith("rotkit-execute-"):
                        continue
                    # once its kernel has had time to start
                    if time.monotonic() - first.setdefault(key, time.monotonic()) > 1.5:
                        pid = client.run(os.getpid, workers=[addr])[addr]
                        os.kill(pid, signal.SIGKILL)
                        killed.update(key=key, worker=addr, pid=pid)
                        return
            time.sleep(0.1)

    killer = threading.Thread(target=kill_one)
    killer.start()
    result = pipeline.grade(pipeline.Options(root=str(root), scheduler=address, progress=False))
    killer.join()
    assert killed, "no worker was running a kernel to kill"
    assert not result["errors"]
    labels = {f"{s}/{h.ASSIGNMENT}" for s in students}
    assert count.saves == dict.fromkeys(labels, 1)
    assert count.done == dict.fromkeys(labels, 1)
    want = _outcome(local[0], students)
    got = _outcome(root, students)
    for s in students:
        assert got[s]["score"] == want[s]["score"], s
        assert got[s]["verdicts"] == want[s]["verdicts"], s
    # the killed job ran again, on a worker alive now, and was answered once
    assert pools[0].answered_by[killed["key"]] != killed["worker"]
    student = killed["key"].split("-")[3]
    assert got[student]["state"] == want[student]["state"]


def test_a_worker_with_another_rotkit_refuses(course_src, cluster, tmp_path, monkeypatch):
    address, client = cluster
    # the worker's own check: a job that expects another rotkit is refused on the worker
    job = jobs.FeedbackJob("rot1", "right", [], str(tmp_path / "fb"), str(tmp_path / "ts"))
    other = {"rotkit": "0.0.0", "fingerprint": "0" * 64}
    fut = client.submit(dask_pool.run_remote, dask_pool.RemoteJob("none", job, other), pure=False)
    with pytest.raises(dask_pool.RefusedJob, match="refuses to grade"):
        fut.result(timeout=60)
    # the run: the course's rotkit is not the workers' -> it stops before writing anything
    root = _copy(course_src, tmp_path, "course")
    monkeypatch.setattr(dask_pool, "identity", lambda: other)
    count = _Count(monkeypatch)
    with pytest.raises(dask_pool.WorkerMismatch, match="runs rotkit 0.1.0 .*course's rotkit 0.0.0"):
        cli.main(["--root", str(root), "grade", "--scheduler", address, "--quiet"])
    assert not count.saves
    assert not (root / "autograded").exists()
    assert not (root / "feedback").exists()


def test_make_grade_passes_the_scheduler():
    root = Path(__file__).resolve().parent.parent
    out = subprocess.run(
        ["make", "-n", "grade", "SCHEDULER=tcp://host:8786"],
        cwd=root, capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    grade = [line for line in out.splitlines() if "rotkit.classroom grade" in line]
    assert grade and grade[-1].endswith('--scheduler "tcp://host:8786"')


def test_the_fingerprint_follows_the_sources(tmp_path):
    import rotkit

    pkg = tmp_path / "rotkit"
    shutil.copytree(Path(rotkit.__file__).parent, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    before = dask_pool._fingerprint(str(pkg))
    assert before == dask_pool.catalog_fingerprint()
    key = next(pkg.glob("grading/catalog/*/*.py"))
    key.write_text(key.read_text() + "\n# another key\n")
    dask_pool._fingerprint.cache_clear()
    assert dask_pool._fingerprint(str(pkg)) != before


def _where(job):
    return threading.current_thread() is threading.main_thread(), os.getpid()


def _in_slot(name, dask_worker=None):
    return dask_worker.plugins[name].run(_where, None), os.getpid()


def test_jobs_run_in_a_slot_process_main_thread(course_src, cluster):
    """As in the local pool, so that the verdict's time limit (SIGALRM) holds."""
    _, client = cluster
    name = dask_pool.PLUGIN_PREFIX + "test"
    cfg = pipeline.Options(root=str(course_src[0])).config()
    client.register_plugin(dask_pool.GradingPlugin(name, cfg, True, {}), name=name)
    try:
        answers = client.run(_in_slot, name)
    finally:
        client.unregister_worker_plugin(name)
    assert answers  # each worker alive now (the killed one restarts when it can)
    for (main, slot_pid), worker_pid in answers.values():
        assert main and slot_pid != worker_pid


def _received(_job):
    from rotkit.grading import classmates

    return len(classmates._SHARED)


def _index_in_slot(name, dask_worker=None):
    return dask_worker.plugins[name].run(_received, None)


def test_the_slot_processes_receive_the_runs_classmates_index(course_src, cluster):
    """The index the instructor built once (jobs.classmates_index) is installed in every slot
    process before it judges: no worker draws the class."""
    from rotkit.grading import classmates

    _, client = cluster
    name = dask_pool.PLUGIN_PREFIX + "index"
    cfg = pipeline.Options(root=str(course_src[0])).config()
    index = classmates.share([(["ex3_2a", "ex3_5"], "dask-index", ["000001", "000002"])])
    plugin = dask_pool.GradingPlugin(name, cfg, True, {}, index=index)
    client.register_plugin(plugin, name=name)
    try:
        answers = client.run(_index_in_slot, name)
    finally:
        client.unregister_worker_plugin(name)
    assert answers and all(n == 2 for n in answers.values()), answers


def _frozen_in_worker(name, assignment, student, dask_worker=None):
    from rotkit.grading import release_record

    plugin = dask_worker.plugins[name]
    return release_record.frozen_env(plugin.folder, assignment, student, "s")


def test_the_workers_grade_the_numbers_frozen_at_release(course_src, cluster, tmp_path):
    """The instructor's releases/<assignment>.json reaches every worker's course folder, so a
    Dask worker gives the kernels the release's numbers, as the local pool does, not today's
    draw."""
    import json as _json

    from rotkit.grading import release_record

    _, client = cluster
    root = _copy(course_src, tmp_path, "course")
    record = {"salt": "s", "students": {"100001": {"ex3_2a": release_record.encode({"a": 1.5})}}}
    (root / "releases").mkdir()
    (root / "releases" / f"{h.ASSIGNMENT}.json").write_text(_json.dumps(record))
    cfg = pipeline.Options(root=str(root)).config()
    sent = dask_pool.releases(cfg, [h.ASSIGNMENT, "not-released"])
    assert list(sent) == [h.ASSIGNMENT]
    want = release_record.frozen_env(root, h.ASSIGNMENT, "100001", "s")
    # the local pool's kernels get the record's numbers, not the grader's own draw
    assert want == {release_record.FROZEN_ENV: _json.dumps(record["students"]["100001"])}
    name = dask_pool.PLUGIN_PREFIX + "releases"
    client.register_plugin(dask_pool.GradingPlugin(name, cfg, True, {}, releases=sent), name=name)
    try:
        got = client.run(_frozen_in_worker, name, h.ASSIGNMENT, "100001")
    finally:
        client.unregister_worker_plugin(name)
    assert got and all(env == want for env in got.values()), got


def _forks(_job):
    box = jobs.Worker.current.box
    return box.fork_server, bool(box.bwrap)


def _forks_in_slot(name, dask_worker=None):
    return dask_worker.plugins[name].run(_forks, None)


def test_the_slot_processes_fork_their_kernels_as_the_local_pool_does(course_src, cluster):
    """A Dask worker's slots fork their kernels from a template (the fork server) whenever
    the local pool's would: as root with bubblewrap, the course's setting unless the worker's
    ROTKIT_FORK_SERVER says otherwise."""
    from rotkit.classroom.sandbox import fork_server

    _, client = cluster
    name = dask_pool.PLUGIN_PREFIX + "forks"
    cfg = pipeline.Options(root=str(course_src[0])).config()
    want = fork_server.enabled(cfg)
    client.register_plugin(dask_pool.GradingPlugin(name, cfg, True, {}), name=name)
    try:
        answers = client.run(_forks_in_slot, name)
    finally:
        client.unregister_worker_plugin(name)
    assert answers
    for forked, bwrap in answers.values():
        assert forked == (want and bwrap)
    if os.geteuid() == 0 and shutil.which("bwrap") and os.environ.get("CI") == "true":
        assert all(forked for forked, _ in answers.values())  # CI: root with bubblewrap
