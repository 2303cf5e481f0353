"""make new-exercise: the stub of one exercise (scenario module, key, six cells) that the
catalog loads at once, in a copy of the course."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

from rotkit.classroom.new_exercise import new_exercise
from tests.notebooks import ROOT


@pytest.fixture
def course(tmp_path):
    shutil.copytree(ROOT / "rotkit", tmp_path / "rotkit", ignore=shutil.ignore_patterns("*.pyc"))
    shutil.copytree(ROOT / "solutions", tmp_path / "solutions")
    return tmp_path


def test_the_stub_is_an_exercise_of_its_notebook_with_six_cells(course):
    written = new_exercise(
        "rotations", "01-direction-cosines", "ex_stub_turn", "A stub", root=course
    )
    assert [p.name for p in written] == [
        "stub_turn.py",
        "stub_turn_key.py",
        "__init__.py",
        "01-direction-cosines.ipynb",
    ]
    nb = json.loads((course / "solutions/rotations/01-direction-cosines.ipynb").read_text())
    six = nb["cells"][-6:]
    assert [c["id"] for c in six] == [
        f"stub-turn-{part}"
        for part in ("prompt", "statement", "answer", "check", "grade", "practice")
    ]
    assert six[2]["metadata"]["nbgrader"]["solution"] is True
    graded = six[4]["metadata"]["nbgrader"]
    assert graded["grade"] and graded["points"] == 1 and graded["grade_id"] == "stub-turn-grade"
    assert six[4]["metadata"]["tags"] == ["raises-exception"]
    code = (
        "from rotkit.grading import catalog\n"
        "ex = catalog.get('ex_stub_turn')\n"
        "print(ex.notebook, ex.points, ex.id in catalog.assignment_ids('rotations'))\n"
        "try:\n    ex.expected_for()\nexcept NotImplementedError as e:\n    print('key:', e)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=course,
        env={"PYTHONPATH": str(course), "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert out.splitlines()[0] == "01-direction-cosines 1 True"
    assert "key: ex_stub_turn: write the expected answer" in out
    lint = subprocess.run(
        [sys.executable, "-m", "ruff", "check", "--select", "E,F,W,I", "--line-length", "100",
         str(written[0]), str(written[1])],
        capture_output=True, text=True,
    )  # fmt: skip
    assert lint.returncode == 0, lint.stdout


def test_nothing_existing_is_overwritten(course):
    with pytest.raises(ValueError, match="already an exercise"):
        new_exercise("rotations", "01-direction-cosines", "ex_passive", root=course)
    new_exercise("rotations", "01-direction-cosines", "ex_once", root=course)
    with pytest.raises(ValueError, match="already an exercise"):
        new_exercise("rotations", "01-direction-cosines", "ex_once", root=course)
    (course / "rotkit/grading/catalog/rotations/twice.py").write_text("")
    with pytest.raises(ValueError, match="twice.py exists already"):
        new_exercise("rotations", "01-direction-cosines", "ex_twice", root=course)
    nb = course / "solutions/rotations/01-direction-cosines.ipynb"
    data = json.loads(nb.read_text())
    data["cells"][-1]["id"] = "thrice-practice"
    nb.write_text(json.dumps(data))
    with pytest.raises(ValueError, match="has cells .'thrice-practice'. already"):
        new_exercise("rotations", "01-direction-cosines", "ex_thrice", root=course)
    with pytest.raises(ValueError, match="NOTEBOOK: expected one of"):
        new_exercise("rotations", "09-nothing", "ex_other", root=course)
    with pytest.raises(ValueError, match="ID: expected ex_"):
        new_exercise("rotations", "01-direction-cosines", "Bad-Id", root=course)
