"""The course with variants on: every solution scores full marks for any student, and no
output of a release shows an exercise's answer (for that student's numbers) above its
answer cell."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from rotkit.grading import catalog
from rotkit.grading.exercises import to_numbers
from rotkit.grading.identity import course_settings
from rotkit.grading.tools import answer_cells, answer_names
from tests.notebooks import ROOT, errors, execute, is_graded_test, nbgrader_meta, notebooks

SOLUTION_NOTEBOOKS = notebooks(ROOT / "solutions")
RELEASED_NOTEBOOKS = notebooks(ROOT / "notebooks")
SALT = course_settings(ROOT).get("salt", "rotkit")
#: Students other than the notebook tests' default one (any ids of the course's form).
STUDENTS = ("314159", "271828")
MORE = ("141421", "173205", "223606", "244948")
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def ids(paths):
    return [f"{p.parent.name}/{p.name}" for p in paths]


def graded_exercises(nb):
    """(cell index, exercise id) of every grade("id", …) call in the graded cells."""
    for k, cell in enumerate(nb.cells):
        if is_graded_test(cell):
            for exercise_id in answer_names(cell.source, ("grade",)):
                yield k, exercise_id


def flat(value) -> list[float]:
    data = to_numbers(value)
    out = []

    def walk(x):
        if isinstance(x, list):
            for y in x:
                walk(y)
        else:
            out.append(float(x))

    walk(data)
    return out


def answer_forms(exercise_id: str, student: str) -> list[np.ndarray]:
    """The expected answer of ``student``'s variant as runs of numbers that would give it
    away if printed (±q for a quaternion; the axis of an axis/angle)."""
    ex = catalog.get(exercise_id)
    if ex.kind in ("function", "choice", "symbolic", "number"):
        return []
    expected = ex.expected_for(ex.params_for(student, SALT))
    if ex.kind == "axis_angle":
        return [np.asarray(flat(expected[0]))]
    if ex.kind == "screw":
        return [np.asarray(flat(expected[0])), np.asarray(flat(expected[1]))]
    values = np.asarray(flat(expected))
    return [values, -values] if ex.kind == "quaternion" else [values]


def contains_run(numbers: list[float], run: np.ndarray, atol: float = 1e-4) -> bool:
    n = len(run)
    if n < 3 or len(numbers) < n:
        return False
    if n == 3 and np.all(np.isin(np.round(run, 12), (-1.0, 0.0, 1.0))):
        return False  # a coordinate axis is printed everywhere: it gives nothing away
    arr = np.asarray(numbers)
    windows = np.lib.stride_tricks.sliding_window_view(arr, n)
    return bool(np.any(np.all(np.abs(windows - run) <= atol, axis=1)))


def shown_numbers(cell) -> list[float]:
    parts = []
    for out in cell.get("outputs", []):
        if "text" in out:
            parts.append(out["text"])
        for mime in ("text/plain", "text/markdown", "text/latex"):
            if mime in out.get("data", {}):
                parts.append(out["data"][mime])
    return [float(x) for x in NUMBER.findall("\n".join(parts))]


def test_contains_run_sees_a_printed_matrix():
    R = np.array([[0.1234, -0.5, 0.8571], [0.3, 0.2, 0.1], [0.0, 1.0, 0.0]])
    printed = "[[ 0.1234 -0.5     0.8571]\n [ 0.3     0.2     0.1   ]\n [ 0.      1.      0.    ]]"
    assert contains_run([float(x) for x in NUMBER.findall(printed)], R.ravel())
    assert not contains_run([float(x) for x in NUMBER.findall(printed)], R.T.ravel())


@pytest.mark.parametrize("path", SOLUTION_NOTEBOOKS, ids=ids(SOLUTION_NOTEBOOKS))
@pytest.mark.parametrize("student", STUDENTS)
def test_solutions_score_full_marks_for_any_student(path, student):
    nb, _ = execute(path, student=student)
    for cell in nb.cells:
        assert not errors(cell), f"{student}, {nbgrader_meta(cell).get('grade_id')}: {errors(cell)}"


@pytest.mark.parametrize("path", SOLUTION_NOTEBOOKS, ids=ids(SOLUTION_NOTEBOOKS))
def test_solutions_hold_no_hard_coded_answer(path):
    """Two students' expected answers differ for every drawn exercise, so a solution that
    passes for both (the test above) computes from the student's own numbers."""
    import nbformat

    nb = nbformat.read(path, as_version=4)
    for _, exercise_id in graded_exercises(nb):
        ex = catalog.get(exercise_id)
        if ex.draw is None:
            continue
        if ex.kind not in ("matrix", "quaternion", "vector", "transform", "number"):
            continue
        # a few students: an exercise with a small space of variants may give two the same
        answers = [flat(ex.expected_for(ex.params_for(s, SALT))) for s in (*STUDENTS, *MORE)]
        assert any(not np.allclose(answers[0], other) for other in answers[1:]), (
            f"{exercise_id}: the same answer for every student"
        )


@pytest.mark.parametrize("path", RELEASED_NOTEBOOKS, ids=ids(RELEASED_NOTEBOOKS))
def test_no_output_above_an_answer_cell_shows_its_answer(path):
    student = STUDENTS[0]
    nb, _ = execute(path, allow_errors=True, student=student)
    sources = [c.source if c.cell_type == "code" else "" for c in nb.cells]
    found = []
    for graded, exercise_id in graded_exercises(nb):
        made = answer_cells(sources, graded, exercise_id) or [graded]
        first = min(made)
        forms = answer_forms(exercise_id, student)
        for k in range(first):
            numbers = shown_numbers(nb.cells[k])
            if any(contains_run(numbers, form) for form in forms):
                found.append(f"{exercise_id}: its answer is shown by cell {nb.cells[k].id!r}")
    assert not found, "; ".join(found)


@pytest.mark.parametrize("path", SOLUTION_NOTEBOOKS, ids=ids(SOLUTION_NOTEBOOKS))
def test_solutions_use_only_the_tools_their_exercises_allow(path):
    """What the grader reads on a submission (the cells that made each answer) passes every
    exercise's tools rule in the solutions, and the grader's own rule."""
    import nbformat

    nb = nbformat.read(path, as_version=4)
    sources = [c.source if c.cell_type == "code" else "" for c in nb.cells]
    refused = [
        f"{exercise_id}: {feedback.message}"
        for k, exercise_id in graded_exercises(nb)
        if (feedback := catalog.get(exercise_id).forbidden(sources, k)) is not None
    ]
    assert not refused, "; ".join(refused)


#: Appended to a release run blank: every numeric value the kernel holds, by name.
_NAMESPACE_DUMP = """
import json as _json
import warnings as _warnings
import numpy as _np
_held = {}
for _name, _value in list(globals().items()):
    if _name.startswith("_") or callable(_value):
        continue
    try:
        with _warnings.catch_warnings():
            _warnings.simplefilter("ignore")
            _array = _np.asarray(_value, dtype=float)
    except Exception:
        continue
    if 3 <= _array.size <= 64 and _np.all(_np.isfinite(_array)):
        _held[_name] = _array.ravel().tolist()
print("NAMESPACE " + _json.dumps(_held))
"""


def assignment_forms(assignment: str, student: str) -> dict[str, list[np.ndarray]]:
    return {i: answer_forms(i, student) for i in catalog.assignment_ids(assignment)}


@pytest.mark.parametrize("path", RELEASED_NOTEBOOKS, ids=ids(RELEASED_NOTEBOOKS))
def test_a_blank_release_gives_no_answer_of_its_assignment_away(path, tmp_path):
    """Run as a student who answers nothing, the release shows none of that student's
    answers of the whole assignment: in no output, in no cell's source, and in no value
    the kernel holds at the end (a course cell that computes another exercise's answer)."""
    import nbformat

    student = STUDENTS[0]
    nb = nbformat.read(path, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(_NAMESPACE_DUMP))
    copy = path.parent / f".giveaway-{path.name}"
    nbformat.write(nb, copy)
    try:
        ran, _ = execute(copy, allow_errors=True, student=student)
    finally:
        copy.unlink()
    forms = assignment_forms(path.parent.name, student)
    found = []
    for cell in ran.cells[:-1]:
        numbers = shown_numbers(cell)
        if cell.cell_type == "code":
            numbers += [float(x) for x in NUMBER.findall(cell.source)]
        for exercise_id, runs in forms.items():
            if any(contains_run(numbers, run) for run in runs):
                found.append(f"{exercise_id}: shown by cell {cell.id!r}")
    dump = "".join(o.get("text", "") for o in ran.cells[-1].outputs if o.get("name") == "stdout")
    held = json.loads(dump.split("NAMESPACE ", 1)[1])
    for name, values in held.items():
        for exercise_id, runs in forms.items():
            if any(contains_run(values, run) for run in runs):
                found.append(f"{exercise_id}: held by the course in {name!r}")
    assert not found, "; ".join(found)
