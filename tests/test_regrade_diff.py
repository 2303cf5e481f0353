"""make regrade-diff (rotkit.classroom.regrade) and the record of which run graded each
submission (rotkit.classroom.runs).

A class of the fixture course is graded once; the tests then change one exercise's key in
this process (its known mistakes, then its tolerance) and check that the diff lists exactly
the students whose verdict the change moves, and that it changes nothing of the course.
"""

from __future__ import annotations

import csv
import dataclasses
import hashlib
import json
import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

import rotkit as rk  # noqa: E402
from rotkit.classroom import course, pipeline, regrade, runs  # noqa: E402
from rotkit.grading import get  # noqa: E402
from rotkit.grading.exercises import Mistake  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

#: a's answer off by 0.01 in every entry: wrong at the default tolerance, right within 0.05
NEAR_A = h.PRELUDE + f"R_a = {h.A} + 0.01"
#: a's answer: one turn about x by 0.1234 rad, a mistake nobody's key names
ODD_A = h.PRELUDE + "R_a = rk.rot_x(0.1234)"

STUDENTS = {
    "alice": (h.RIGHT_A, h.RIGHT_B),
    "bob": (h.WRONG_A, h.WRONG_B),
    "carol": (NEAR_A, h.RIGHT_B),
    "dave": (ODD_A, h.RIGHT_B),
}


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = h.make_course(tmp_path_factory.mktemp("course"))
    for student, (a, b) in STUDENTS.items():
        h.submit(root, student, h.answered(root, a, b))
    result = pipeline.grade(
        pipeline.Options(root=str(root), workers=2, progress=False, canary=False)
    )
    assert not result["errors"]
    return root, result


def _course_files(root: Path) -> dict:
    return {
        str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in root.rglob("*")
        if p.is_file() and "reports" not in p.parts
    }


@pytest.fixture
def changed_key():
    """Change ex3_2a's key for the test (restored after): ``change(mistakes=, atol=)``."""
    ex = get("ex3_2a")
    key, options = ex._key, ex.options

    def change(mistakes=None, atol=None):
        if mistakes is not None:
            object.__setattr__(ex, "_key", dataclasses.replace(key, mistakes=mistakes))
        if atol is not None:
            object.__setattr__(ex, "options", dataclasses.replace(options, atol=atol))
        ex._cache.clear()

    yield change
    object.__setattr__(ex, "_key", key)
    object.__setattr__(ex, "options", options)
    ex._cache.clear()


def _diff(root):
    before = _course_files(root)
    result = regrade.diff(course.load_config(root))
    assert _course_files(root) == before  # nothing of the course changed
    with open(result["csv"], newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows == result["rows"]
    return result, rows


def test_each_grade_names_its_run(graded):
    root, result = graded
    recorded = runs.read(root)
    assert list(recorded) == [result["run"]]
    run = recorded[result["run"]]
    assert run["rotkit"] == rk.__version__ and run["assignments"] == [h.ASSIGNMENT]
    assert (
        len(run["catalog"]) == 64
        and "rotkit.grading.catalog.rotations.two_turns_key" in (run["modules"])
    )
    for student in STUDENTS:
        state = json.loads((root / "autograded" / student / h.ASSIGNMENT /
                            ".rotkit-grading.json").read_text())  # fmt: skip
        assert state["run"] == result["run"]


def test_unchanged_rotkit_changes_nothing(graded):
    root, _ = graded
    result, rows = _diff(root)
    assert result["replayed"] == len(STUDENTS) and not result["not_replayable"]
    assert rows == []


def test_a_new_known_mistake_lists_its_student(graded, changed_key):
    root, _ = graded
    changed_key(mistakes=lambda **p: [Mistake(rk.rot_x(0.1234), "half_angle", "planted")])
    result, rows = _diff(root)
    assert result["students"] == ["dave"]
    (row,) = rows
    assert (row["exercise"], row["old_points"], row["new_points"]) == ("ex3_2a", "0", "0")
    assert row["old_code"] != row["new_code"] == "half_angle"


def test_a_wider_tolerance_lists_its_student(graded, changed_key):
    root, _ = graded
    changed_key(atol=0.05)
    result, rows = _diff(root)
    assert result["students"] == ["carol"]
    (row,) = rows
    assert (row["exercise"], row["old_points"], row["new_points"]) == ("ex3_2a", "0", "1")
    assert row["new_code"] == "ok"
    assert result["delta"] == {("carol", h.ASSIGNMENT): 1.0}
    assert "carol/rot1: +1 points" in regrade.format_summary(result)


def test_a_submission_graded_before_the_answers_were_kept(graded, tmp_path):
    root, _ = graded
    copy = tmp_path / "course"
    shutil.copytree(root, copy)
    path = copy / "autograded" / "alice" / h.ASSIGNMENT / f"{h.ASSIGNMENT}.ipynb"
    nb = json.loads(path.read_text())
    for cell in nb["cells"]:
        cell.get("metadata", {}).get("rotkit", {}).pop("payloads", None)
    path.chmod(0o644)
    path.write_text(json.dumps(nb))
    cfg = course.load_config(copy)
    result = regrade.diff(cfg)
    assert result["not_replayable"] == [("alice", h.ASSIGNMENT, h.ASSIGNMENT)]
