"""The canary (rotkit.classroom.canary): before grading anyone, ``make grade`` grades the
instructor's solutions in the students' sandbox and kernel; a fault of the environment stops the
run with what failed, and the gradebook is left as it was.

Each test plants one fault in a copy of the fixture course (one assignment, ``rot1``) with two
submissions, and checks the refusal and that nothing was written: the gradebook's bytes, no
autograded notebook, no feedback, no grades.csv.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass, fields
from pathlib import Path

import nbformat
import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import canary, course, pipeline, sandbox  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

ROOT = Path(__file__).resolve().parent.parent
SITE = Path(sys.prefix) / "lib" / f"python{sys.version_info[0]}.{sys.version_info[1]}"
BWRAP = os.geteuid() == 0 and sandbox.bwrap_path(required=False) is not None
needs_bwrap = pytest.mark.skipif(
    not BWRAP, reason="the sandbox's own faults exist only under bubblewrap (as root)"
)


@dataclass
class PlantedSandbox(sandbox.Sandbox):
    """A sandbox slot whose bubblewrap command line ends with ``extra`` (a fault)."""

    extra: tuple = ()

    def spec(self, workdir):
        out = super().spec(workdir)
        if out["bwrap"]:
            out["bwrap"] = [*out["bwrap"], *self.extra]
        return out


def _plant_sandbox(monkeypatch, *extra):
    made = sandbox.sandboxes

    def planted(n, isolate=True):
        return [
            PlantedSandbox(**{f.name: getattr(b, f.name) for f in fields(b)}, extra=extra)
            for b in made(n, isolate)
        ]

    monkeypatch.setattr(pipeline.sandbox, "sandboxes", planted)


def _course(tmp_path, identity=False) -> Path:
    """The fixture course, released, with a right and a wrong submission. ``identity``: its
    notebook has the identity cell (``me(STUDENT_ID)``), which the release stamps."""
    root = tmp_path / "course"
    root.mkdir()
    shutil.copy(h.FIXTURE / "nbgrader_config.py", root / "nbgrader_config.py")
    shutil.copytree(h.FIXTURE / "source", root / "solutions")
    if identity:
        path = root / "solutions" / h.ASSIGNMENT / f"{h.ASSIGNMENT}.ipynb"
        nb = nbformat.read(path, as_version=4)
        nb.cells.insert(
            2,
            nbformat.v4.new_code_cell(
                'from rotkit.grading import me\n\nSTUDENT_ID = ""\nme(STUDENT_ID)'
            ),
        )
        nbformat.write(nb, path)
    course.release(course.load_config(root))
    h.submit(root, "alice", h.answered(root))
    h.submit(root, "bob", h.answered(root, h.WRONG_A, h.WRONG_B))
    return root


def _written(root: Path) -> dict:
    """What a run may write: the gradebook's bytes, the autograded, feedback and grades."""
    db = root / "gradebook.db"
    return {
        "gradebook": hashlib.sha256(db.read_bytes()).hexdigest() if db.exists() else None,
        "autograded": sorted(str(p) for p in (root / "autograded").rglob("*")),
        "feedback": sorted(str(p) for p in (root / "feedback").rglob("*")),
        "grades.csv": (root / "grades.csv").exists(),
    }


def _refused(root: Path, **opts) -> str:
    before = _written(root)
    with pytest.raises(canary.CanaryFailed) as info:
        pipeline.grade(pipeline.Options(root=str(root), workers=1, progress=False, **opts))
    assert _written(root) == before
    message = str(info.value)
    assert "the canary failed" in message and "Nothing was graded" in message
    return message


def test_canary_passes_and_leaves_no_trace(tmp_path):
    root = _course(tmp_path)
    result = pipeline.grade(pipeline.Options(root=str(root), workers=1, progress=False))
    assert result["canary"]["scores"] == {h.ASSIGNMENT: (h.MAX_SCORE, h.MAX_SCORE)}
    assert result["canary"]["student"] == "alice"  # a student of the class
    assert h.read_grades(root / "grades.csv") == {"alice": h.MAX_SCORE, "bob": 0.0}
    assert sorted(p.name for p in (root / "autograded").iterdir()) == ["alice", "bob"]
    # a run with nothing to grade runs no canary
    again = pipeline.grade(pipeline.Options(root=str(root), workers=1, progress=False))
    assert again["graded"] == 0 and again["canary"] is None


def test_canary_id_without_students():
    assert canary.student_for([]) == canary.CANARY_ID
    assert canary.student_for([("rot1", "bob"), ("rot1", "alice")]) == "alice"


@needs_bwrap
def test_kernel_imports_the_graders_rotkit_not_the_venvs(tmp_path):
    """The issue's course: the grader imports a rotkit from another folder than the one the
    venv has installed. Before, the kernel resolved the venv's (a folder the sandbox does not
    show) and every notebook scored zero, "0 failures"; now its path is the grader's."""
    root = _course(tmp_path)
    other = tmp_path / "other"
    shutil.copytree(ROOT / "rotkit", other / "rotkit", ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(other)}
    out = subprocess.run(
        [sys.executable, "-m", "rotkit.classroom", "--root", str(root), "grade", "-j", "1"],
        env=env, cwd=tmp_path, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert out.returncode == 0, out.stdout + out.stderr
    assert h.read_grades(root / "grades.csv") == {"alice": h.MAX_SCORE, "bob": 0.0}, out.stdout
    assert "canary: the solutions got full marks as student alice" in out.stderr


def _other_rotkit(tmp_path, monkeypatch):
    """Plant another rotkit first on the kernel's path: the sandbox shows a folder with a
    ``rotkit`` package of its own and the kernel's environment puts it first."""
    other = tmp_path / "elsewhere"
    (other / "rotkit").mkdir(parents=True)
    (other / "rotkit" / "__init__.py").write_text("rot_x = rot_y = rot_z = None\n")
    _plant_sandbox(
        monkeypatch, "--ro-bind", str(other), "/elsewhere", "--setenv", "PYTHONPATH", "/elsewhere"
    )


@needs_bwrap
def test_another_rotkit_on_the_kernels_path_is_refused(tmp_path, monkeypatch):
    root = _course(tmp_path)
    _other_rotkit(tmp_path, monkeypatch)
    message = _refused(root)
    assert "the kernel imported rotkit from /elsewhere/rotkit" in message
    assert "the grader runs " + sandbox.grader_path_env()["ROTKIT_GRADER_ROTKIT"] in message
    assert "rot1: 0/3" in message and "rot1.ipynb, cell" in message


@needs_bwrap
def test_a_package_missing_in_the_kernel_is_refused(tmp_path, monkeypatch):
    import sympy

    root = _course(tmp_path)
    _plant_sandbox(monkeypatch, "--tmpfs", os.path.dirname(os.path.realpath(sympy.__file__)))
    message = _refused(root)
    assert "rot1: 0/3" in message
    assert "sympy" in message


@needs_bwrap
def test_a_sandbox_that_cannot_read_the_venv_is_refused(tmp_path, monkeypatch):
    root = _course(tmp_path)
    _plant_sandbox(monkeypatch, "--tmpfs", str(SITE.resolve()))
    message = _refused(root)
    assert "rot1: 0/3" in message
    assert "the run stopped before any cell: the kernel could not be started" in message


def test_a_wrong_salt_is_refused(tmp_path):
    root = _course(tmp_path, identity=True)
    released = json.dumps(nbformat.read(root / "notebooks/rot1/rot1.ipynb", as_version=4))
    assert "salt=" in released  # the release stamped the course's salt
    config = root / "nbgrader_config.py"
    config.write_text(config.read_text() + '\nc.RotkitCourse.salt = "another-term"\n')
    message = _refused(root)
    assert "rot1/rot1.ipynb was released with the salt" in message
    assert "'another-term'" in message


@needs_bwrap
def test_no_canary_grades_anyway(tmp_path, monkeypatch):
    """``--no-canary`` (the tests' speed only): the same fault is not caught, and every
    notebook scores zero, as every run did before the canary."""
    from rotkit.classroom.__main__ import main

    root = _course(tmp_path)
    _other_rotkit(tmp_path, monkeypatch)
    assert main(["--root", str(root), "grade", "-j", "1", "--quiet", "--no-canary"]) == 0
    assert h.read_grades(root / "grades.csv") == {"alice": 0.0, "bob": 0.0}
