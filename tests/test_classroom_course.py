"""The real course through the class-grading pipeline: the instructor's solutions get every
point, the blank release none, and a one-answer-wrong submission loses exactly that answer's
points with the diagnosis in its feedback."""

from __future__ import annotations

import csv
import shutil

import nbformat
import pytest

from rotkit.classroom import pipeline
from rotkit.grading import catalog, get
from tests.notebooks import RELEASE, ROOT, SOLUTIONS, nbgrader_meta

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

ASSIGNMENTS = sorted(p.name for p in SOLUTIONS.iterdir() if p.is_dir())
#: One answer of the rotations assignment, answered with the transposed matrix.
TRANSPOSED = ("rotations", "02-successive-rotations.ipynb", "ex3_2a")


def _submit(course, student, assignment, folder):
    target = course / "submitted" / student / assignment
    target.mkdir(parents=True)
    for path in sorted((folder / assignment).glob("*.ipynb")):
        shutil.copy(path, target)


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


@pytest.fixture(scope="module")
def graded_course(tmp_path_factory):
    course = tmp_path_factory.mktemp("course")
    shutil.copy(ROOT / "nbgrader_config.py", course)
    shutil.copytree(SOLUTIONS, course / "solutions")
    shutil.copytree(RELEASE, course / "notebooks")
    for assignment in ASSIGNMENTS:
        _submit(course, "instructor", assignment, SOLUTIONS)
        _submit(course, "blank", assignment, RELEASE)
        _submit(course, "one_wrong", assignment, SOLUTIONS)
    assignment, notebook, exercise_id = TRANSPOSED
    _transpose_answer(course / "submitted" / "one_wrong" / assignment / notebook, exercise_id)
    result = pipeline.grade(pipeline.Options(root=str(course), workers=2, progress=False))
    with open(course / "grades.csv", newline="") as f:
        grades = {(r["student_id"], r["assignment"]): r for r in csv.DictReader(f)}
    return course, grades, result


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_solutions_get_every_point_and_blank_none(graded_course, assignment):
    _, grades, _ = graded_course
    full = grades[("instructor", assignment)]
    assert float(full["score"]) == float(full["max_score"]) == catalog.total(assignment), full
    assert float(grades[("blank", assignment)]["score"]) == 0.0


def test_one_wrong_answer_costs_its_points_and_is_diagnosed(graded_course):
    course, grades, _ = graded_course
    assignment, notebook, exercise_id = TRANSPOSED
    row = grades[("one_wrong", assignment)]
    assert float(row["score"]) == catalog.total(assignment) - get(exercise_id).points, row
    other = next(a for a in ASSIGNMENTS if a != assignment)
    assert float(grades[("one_wrong", other)]["score"]) == catalog.total(other)
    html = (course / "feedback" / "one_wrong" / assignment / notebook).with_suffix(".html")
    assert "inverse rotation" in html.read_text()


def test_every_submission_has_feedback_and_no_failures(graded_course):
    course, _, result = graded_course
    for student in ("instructor", "blank", "one_wrong"):
        for assignment in ASSIGNMENTS:
            for path in (SOLUTIONS / assignment).glob("*.ipynb"):
                assert (
                    (course / "feedback" / student / assignment / path.name)
                    .with_suffix(".html")
                    .exists()
                )
    assert all(not row["failed"] for row in result["summary"]), result["summary"]
