"""The real course graded end to end, as ``make grade`` grades it: every assignment, the
instructor's solutions (their solution markers removed, as a student hands them in) and the
blank release, each as two students, and one submission with one answer wrong.

The path is the command's own (``python -m rotkit.classroom grade``, a process of its own):
the sandbox (bubblewrap when root), the fork server, the canary, the gradebook, the feedback,
``grades.csv``. The kernels compute on another floating-point path than the grader (another
OpenBLAS core type, NumPy's dispatch turned down to its baseline): nothing a kernel computes is
compared with the grader's numbers to the last bit, so the solutions still get every point.
The same class is then graded through Dask (``--scheduler``), with a ``dask scheduler`` and a
``dask worker`` started as their own processes, the paths the other way round: the same grades.
"""

from __future__ import annotations

import csv
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from rotkit.grading import catalog, get
from tests import fp_paths
from tests.notebooks import RELEASE, ROOT, SOLUTIONS, nbgrader_meta

ASSIGNMENTS = sorted(p.name for p in SOLUTIONS.iterdir() if p.is_dir())
#: One answer of the rotations assignment, answered with the transposed matrix.
TRANSPOSED = ("rotations", "02-successive-rotations.ipynb", "ex3_2a")
SOLVED = ("solved1", "solved2")
BLANK = ("blank1", "blank2")
STUDENTS = (*SOLVED, *BLANK, "one_wrong")
#: Seconds a whole grading run may take before the test gives up on it (a hang, not a speed:
#: on 2 cores it takes a few minutes).
RUN_TIMEOUT = 1800


def _without_markers(path: Path) -> None:
    """The solution notebook as a student hands it in: the ``### BEGIN/END SOLUTION`` lines
    gone, the answers kept."""
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        lines = cell.source.splitlines()
        cell.source = "\n".join(ln for ln in lines if "### BEGIN SOLUTION" not in ln
                                and "### END SOLUTION" not in ln)  # fmt: skip
    nbformat.write(nb, path)


def _submit(course, student, assignment, folder, markers: bool = True):
    target = course / "submitted" / student / assignment
    target.mkdir(parents=True)
    for path in sorted((folder / assignment).glob("*.ipynb")):
        shutil.copy(path, target)
        if not markers:
            _without_markers(target / path.name)


def _transpose_answer(path, exercise_id):
    """Append `R = R.T` to the answer cell that the graded cell of ``exercise_id`` reads."""
    nb = nbformat.read(path, as_version=4)
    cells = nb.cells
    graded = next(i for i, c in enumerate(cells) if f'grade("{exercise_id}"' in c.source)
    name = cells[graded].source.split(f'grade("{exercise_id}",')[1].split(")")[0].strip()
    answer = max(
        i
        for i, c in enumerate(cells[:graded])
        if nbgrader_meta(c).get("solution") and f"{name} =" in c.source
    )
    cells[answer].source += f"\n{name} = np.asarray({name}, dtype=float).T"
    nbformat.write(nb, path)


def _course(parent: Path, kernel_coretype: str) -> Path:
    """The course folder with the class's submissions; its kernels on ``kernel_coretype``."""
    course = parent / "course"
    course.mkdir()
    config = (ROOT / "nbgrader_config.py").read_text()
    kernel_env = {"OPENBLAS_CORETYPE": kernel_coretype, **fp_paths.NUMPY_BASELINE}
    (course / "nbgrader_config.py").write_text(
        f"{config}\n# the kernels on another floating-point path than the grader\n"
        f"c.RotkitCourse.kernel_env = {kernel_env!r}\n"
    )
    shutil.copytree(SOLUTIONS, course / "solutions")
    shutil.copytree(RELEASE, course / "notebooks")
    for assignment in ASSIGNMENTS:
        for student in SOLVED:
            _submit(course, student, assignment, SOLUTIONS, markers=False)
        for student in BLANK:
            _submit(course, student, assignment, RELEASE)
        _submit(course, "one_wrong", assignment, SOLUTIONS, markers=False)
    assignment, notebook, exercise_id = TRANSPOSED
    _transpose_answer(course / "submitted" / "one_wrong" / assignment / notebook, exercise_id)
    # one student's notebook also prints which floating-point path its kernel took
    path = course / "submitted" / SOLVED[1] / assignment / notebook
    nb = nbformat.read(path, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(fp_paths.PROBE))
    nbformat.write(nb, path)
    return course


def _kernels_probe(course: Path) -> str | None:
    """The probe the kernel printed in the graded notebook (see :func:`_course`)."""
    assignment, notebook, _ = TRANSPOSED
    nb = nbformat.read(course / "autograded" / SOLVED[1] / assignment / notebook, as_version=4)
    text = "".join(o.get("text", "") for o in nb.cells[-1].get("outputs", []))
    return fp_paths.probe_of(text)


def _grade(course: Path, coretype: str, *extra: str) -> str:
    """``make grade``'s command, in a process on the OpenBLAS core type ``coretype``; its
    output (it must succeed)."""
    argv = [sys.executable, "-m", "rotkit.classroom", "--root", str(course), "grade", *extra]
    env = fp_paths.environment(OPENBLAS_CORETYPE=coretype)
    run = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=RUN_TIMEOUT)
    assert run.returncode == 0, f"make grade failed:\n{run.stdout[-4000:]}\n{run.stderr[-4000:]}"
    return run.stdout + run.stderr


def _grades(course: Path) -> dict:
    with open(course / "grades.csv", newline="") as f:
        return {(r["student_id"], r["assignment"]): r for r in csv.DictReader(f)}


@pytest.fixture(scope="module")
def graded_course(tmp_path_factory):
    """Graded by the local pool: the grader on one core type, the kernels on the other."""
    grader, kernel = fp_paths.differing_pair()
    course = _course(tmp_path_factory.mktemp("local"), kernel)
    output = _grade(course, grader, "-j", "2")
    return course, _grades(course), output


class _Cluster:
    """A ``dask scheduler`` and a ``dask worker`` (two threads: two slots), each a process."""

    def __init__(self, folder: Path, coretype: str):
        self.file = folder / "scheduler.json"
        dask = str(Path(sys.executable).with_name("dask"))
        env = fp_paths.environment(OPENBLAS_CORETYPE=coretype)
        log = open(folder / "cluster.log", "w")  # noqa: SIM115 - closed in stop()
        self.log = log
        common = dict(env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.scheduler = subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", str(self.file)], **common)  # fmt: skip
        deadline = time.monotonic() + 120
        while not self.file.exists():
            assert self.scheduler.poll() is None and time.monotonic() < deadline, "no scheduler"
            time.sleep(0.1)
        self.worker = subprocess.Popen(
            [dask, "worker", "--scheduler-file", str(self.file), "--nthreads", "2",
             "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1"], **common)  # fmt: skip

    @property
    def address(self) -> str:
        import json

        return json.loads(self.file.read_text())["address"]

    def stop(self):
        for process in (self.worker, self.scheduler):
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGTERM)
        for process in (self.worker, self.scheduler):
            try:
                process.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
        self.log.close()


@pytest.fixture(scope="module")
def dask_graded_course(tmp_path_factory, graded_course):
    """The same class graded through Dask: the worker (which judges) on the kernels' core
    type of the local run, the kernels on the grader's."""
    grader, kernel = fp_paths.differing_pair()
    folder = tmp_path_factory.mktemp("dask")
    course = _course(folder, grader)
    cluster = _Cluster(folder, kernel)
    try:
        output = _grade(course, grader, "--scheduler", cluster.address)
    finally:
        cluster.stop()
    return course, _grades(course), output


RUNS = ("graded_course", "dask_graded_course")


@pytest.mark.parametrize("run", RUNS)
@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_solutions_get_every_point_and_blank_none(request, run, assignment):
    _, grades, output = request.getfixturevalue(run)
    assert "canary: the solutions got full marks" in output, output[-2000:]
    for student in SOLVED:
        full = grades[(student, assignment)]
        assert float(full["score"]) == float(full["max_score"]) == catalog.total(assignment), full
    for student in BLANK:
        assert float(grades[(student, assignment)]["score"]) == 0.0


def test_one_wrong_answer_costs_its_points_and_is_diagnosed(graded_course):
    course, grades, _ = graded_course
    assignment, notebook, exercise_id = TRANSPOSED
    row = grades[("one_wrong", assignment)]
    assert float(row["score"]) == catalog.total(assignment) - get(exercise_id).points, row
    other = next(a for a in ASSIGNMENTS if a != assignment)
    assert float(grades[("one_wrong", other)]["score"]) == catalog.total(other)
    html = (course / "feedback" / "one_wrong" / assignment / notebook).with_suffix(".html")
    assert "inverse rotation" in html.read_text()


@pytest.mark.parametrize("run", RUNS)
def test_every_submission_has_feedback_and_no_failures(request, run):
    course, grades, output = request.getfixturevalue(run)
    for student in STUDENTS:
        for assignment in ASSIGNMENTS:
            assert (student, assignment) in grades
            for path in (SOLUTIONS / assignment).glob("*.ipynb"):
                feedback = course / "feedback" / student / assignment / path.name
                assert feedback.with_suffix(".html").exists(), feedback
    assert "failed" not in output.lower().replace("0 failed", ""), output[-2000:]


def test_dask_grades_the_class_as_the_local_pool(graded_course, dask_graded_course):
    _, local, _ = graded_course
    _, remote, _ = dask_graded_course
    assert local.keys() == remote.keys()
    for key in local:
        assert float(remote[key]["score"]) == float(local[key]["score"]), key


@pytest.mark.parametrize("run", RUNS)
def test_the_kernels_computed_on_another_path_than_the_grader(request, run):
    """What makes the two runs above a test: the kernels' norms had other last bits than the
    process that judged them (the local run's grader, the Dask worker)."""
    grader, kernel = fp_paths.differing_pair()
    if run == "dask_graded_course":
        grader, kernel = kernel, grader
    course, _, _ = request.getfixturevalue(run)
    assert _kernels_probe(course) == fp_paths.probe(kernel) != fp_paths.probe(grader)
