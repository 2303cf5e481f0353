"""The tests, their kernels and the Makefile's commands use this repository's rotkit,
whatever the venv has installed (a venv holding rotkit installed from another
checkout made the kernels load that checkout's catalog)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import nbformat

import rotkit
from tests.notebooks import ROOT, execute


def test_the_test_process_imports_the_courses_rotkit():
    assert Path(rotkit.__file__).resolve().is_relative_to(ROOT)


def test_a_kernel_the_tests_start_imports_the_courses_rotkit(tmp_path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("import rotkit\nprint(rotkit.__file__)")]
    path = tmp_path / "where.ipynb"
    nbformat.write(nb, path)
    ran, _seconds = execute(path, student=None)
    printed = "".join(o.get("text", "") for o in ran.cells[0].outputs).strip()
    assert Path(printed).resolve().is_relative_to(ROOT), printed


def test_a_python_started_under_another_rotkit_still_takes_the_courses(tmp_path):
    """An installed rotkit elsewhere on the path (as an editable install of another checkout
    puts it) loses to the course's: the PYTHONPATH the tests and the Makefile set comes
    first."""
    other = tmp_path / "elsewhere" / "rotkit"
    other.mkdir(parents=True)
    (other / "__init__.py").write_text("WHO = 'another checkout'\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([env["PYTHONPATH"], str(other.parent)])
    code = "import rotkit; print(getattr(rotkit, 'WHO', rotkit.__file__))"
    out = subprocess.run(
        [sys.executable, "-c", code],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    assert Path(out).resolve().is_relative_to(ROOT), out
    env["PYTHONPATH"] = str(other.parent)  # without the course first: the other one wins
    out = subprocess.run(
        [sys.executable, "-c", code],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    assert out == "another checkout"


def test_the_makefile_exports_the_course_first():
    out = subprocess.run(
        ["make", "-s", "-n", "-p", "test"], cwd=ROOT, capture_output=True, text=True
    ).stdout
    assert f"PYTHONPATH := {ROOT}" in out or "PYTHONPATH := $(CURDIR)" in out
