"""Run All on a fresh release goes through: a student sees the whole notebook.

- Every released notebook, executed as a student with the answers blank and errors *not*
  allowed (JupyterLab's Run All, which like nbclient lets a cell tagged ``raises-exception``
  fail and goes on), runs every code cell, the last one included.
- A failed graded cell shows one red line, ``AssertionError: <the self-check's message>``
  (IPython's ``_render_traceback_``), not a traceback through rotkit's frames; the error is
  still an ``AssertionError``, so nbgrader still scores the cell zero: plain ``nbgrader
  autograde`` of a blank release gives 0 points.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import nbformat
import pytest
from nbclient import NotebookClient

from tests.notebooks import (
    DEFAULT_STUDENT,
    RELEASE,
    errors,
    execute,
    is_graded_test,
    nbgrader_meta,
    notebooks,
)

RELEASED_NOTEBOOKS = notebooks(RELEASE)
#: What JupyterLab and nbclient read to let a cell fail without stopping Run All.
TAG = "raises-exception"
#: Wall-clock seconds that only bound a hang (the kernel's start, a cell): never reached
HANG = 600


def ids(paths):
    return [f"{p.parent.name}/{p.name}" for p in paths]


def _one_red_line(grade_id: str, error: dict) -> None:
    assert error["ename"] == "AssertionError", (grade_id, error["ename"])
    lines = error["traceback"]
    assert len(lines) == 1 and "\n" not in lines[0], (
        f"{grade_id}: a traceback of {len(lines)} lines instead of one:\n" + "\n".join(lines)
    )
    (line,) = lines
    assert line.startswith("\x1b[") and "31m" in line.split("AssertionError")[0], (
        f"{grade_id}: the line is not red: {line!r}"
    )
    assert f"AssertionError: {error['evalue']}" in line, (grade_id, line)
    assert "rotkit" not in line.replace(error["evalue"], ""), (grade_id, line)


@pytest.mark.parametrize("path", RELEASED_NOTEBOOKS, ids=ids(RELEASED_NOTEBOOKS))
def test_run_all_on_a_blank_release_runs_every_cell(path):
    nb, _ = execute(path, allow_errors=False, student=DEFAULT_STUDENT)
    code = [c for c in nb.cells if c.cell_type == "code"]
    not_run = [
        nbgrader_meta(c).get("grade_id") or c.get("id") for c in code if c.execution_count is None
    ]
    assert not not_run, f"{path.name}: Run All never ran {not_run}"
    assert code[-1].execution_count is not None, f"{path.name}: the last cell did not run"
    graded = [c for c in code if is_graded_test(c)]
    assert graded, f"{path.name} has no graded cells"
    for cell in graded:
        grade_id = nbgrader_meta(cell)["grade_id"]
        assert TAG in cell.metadata.get("tags", []), f"{grade_id}: not tagged {TAG!r}"
        failures = errors(cell)
        assert len(failures) == 1, f"{grade_id}: a blank graded cell should fail once"
        _one_red_line(grade_id, failures[0])


def test_a_failed_grade_is_one_red_line_in_a_real_kernel():
    """The unit behind the release test, on a notebook of four cells: the failed graded cell
    shows one line; a plain failing assert keeps IPython's usual traceback."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell(
            "import numpy as np, rotkit as rk\nfrom rotkit.grading import grade, preview\n"
            "preview()  # the lecture's numbers\n"
            "R = rk.rot_z(np.pi / 2) @ rk.rot_y(np.pi / 2)"
        ),
        nbformat.v4.new_code_cell("grade('ex3_2a', R)"),
        nbformat.v4.new_code_cell("assert 1 == 2, 'an ordinary assert'"),
        nbformat.v4.new_code_cell("ran = True"),
    ]
    for cell in nb.cells[1:3]:
        cell.metadata["tags"] = [TAG]
    NotebookClient(nb, kernel_name="python3", allow_errors=False, timeout=HANG,
                   startup_timeout=HANG).execute()  # fmt: skip
    assert nb.cells[-1].execution_count is not None
    (failed,) = errors(nb.cells[1])
    assert "order" in failed["evalue"]
    _one_red_line("ex3_2a", failed)
    (plain,) = errors(nb.cells[2])
    assert plain["ename"] == "AssertionError" and len(plain["traceback"]) > 1


def test_nbgrader_autograde_scores_a_blank_release_zero(tmp_path):
    """Plain nbgrader (not rotkit.classroom, which recomputes every verdict itself): the
    blank release of one assignment, handed in as it is, scores 0, every graded cell failed
    by its AssertionError."""
    from nbgrader.api import Gradebook

    from tests.release import generate_release

    assignment = "kinematics"
    course = generate_release(tmp_path).parent
    submitted = course / "submitted" / DEFAULT_STUDENT / assignment
    shutil.copytree(course / "notebooks" / assignment, submitted)
    bin_dir = os.path.dirname(sys.executable)
    env = dict(
        os.environ,
        MPLBACKEND="Agg",
        ROTKIT_STUDENT=DEFAULT_STUDENT,
        PATH=f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}",
    )
    run = subprocess.run(
        [os.path.join(bin_dir, "nbgrader"), "autograde", assignment, "--force"],
        cwd=course,
        env=env,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gb:
        submission = gb.find_submission(assignment, DEFAULT_STUDENT)
        assert submission.max_score > 0
        assert submission.score == 0, f"a blank release scored {submission.score}"
        graded = [g for nb in submission.notebooks for g in nb.grades if g.cell.max_score]
        assert graded and all(g.auto_score == 0 for g in graded)
    for path in sorted((course / "autograded" / DEFAULT_STUDENT / assignment).glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        for cell in filter(is_graded_test, nb.cells):
            assert [e["ename"] for e in errors(cell)] == ["AssertionError"], (
                path.name,
                nbgrader_meta(cell)["grade_id"],
            )
