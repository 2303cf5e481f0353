"""The quaternions release, run as a student: no output above an answer cell shows that
exercise's answer for this student (±q for quaternions; transposes excluded), and the
solutions score full marks for other students than the default one."""

from __future__ import annotations

import re

import numpy as np
import pytest

from rotkit.grading import catalog
from tests.notebooks import (
    RELEASE,
    SOLUTIONS,
    errors,
    execute,
    is_graded_test,
    nbgrader_meta,
    text_of,
)

STUDENT = "314159"
RELEASED = sorted((RELEASE / "quaternions").glob("*.ipynb"))
SOLVED = sorted((SOLUTIONS / "quaternions").glob("*.ipynb"))


def _numbers(exercise_id: str, params: dict) -> list[float]:
    """The numbers of the student's expected answer, as a notebook would print them."""
    ex = catalog.get(exercise_id)
    e = ex.expected_for(params)
    if ex.kind in ("function", "choice"):
        return []
    if ex.kind == "axis_angle":
        values = [*e[0], e[1]]
    elif ex.kind == "screw":
        values = [*e[1], e[3]]
    elif ex.kind == "transform":
        values = list(np.asarray(e, dtype=float)[:3, 3])
    else:
        values = list(np.ravel(np.asarray(e, dtype=float)))
    return [
        x for x in values if abs(x) > 0.05 and abs(abs(x) - 1) > 1e-9 and abs(x - round(x)) > 1e-9
    ]


def _forms(x: float) -> set[str]:
    return {f"{abs(x):.4f}".rstrip("0"), f"{abs(x):.3f}", f"{abs(x):.6f}"}


def _answer_cells(nb):
    """(index, exercise id) of each answer cell, the id read from the check cell after it."""
    for k, cell in enumerate(nb.cells):
        if nbgrader_meta(cell).get("solution"):
            for later in nb.cells[k + 1 : k + 3]:
                found = re.findall(r'check\("([^"]+)"', later.source)
                if found:
                    yield k, found
                    break


@pytest.mark.parametrize("path", RELEASED, ids=[p.name for p in RELEASED])
def test_nothing_above_an_answer_cell_gives_its_answer_away(path):
    nb, _ = execute(path, allow_errors=True, student=STUDENT)
    for k, exercise_ids in _answer_cells(nb):
        above = "\n".join(text_of(c) for c in nb.cells[:k])
        tokens = set(re.findall(r"\d+\.\d+", above))
        for exercise_id in exercise_ids:
            ex = catalog.get(exercise_id)
            params = ex.params_for(STUDENT)
            numbers = _numbers(exercise_id, params)
            shown = [x for x in numbers if _forms(x) & tokens]
            assert len(shown) < max(2, len(numbers) / 2 + 0.5), (path.name, exercise_id, shown)
            if exercise_id.startswith("ex_ops"):
                a, b = (int(n) for n in ex.expected_for(params))
                assert not re.search(rf"\b{a}\b\D{{1,8}}\b{b}\b", above), (exercise_id, a, b)


@pytest.mark.parametrize("student", ["271828", "161803"])
@pytest.mark.parametrize("path", SOLVED, ids=[p.name for p in SOLVED])
def test_solutions_pass_for_other_students(path, student):
    nb, _ = execute(path, allow_errors=True, student=student)
    for cell in nb.cells:
        assert not errors(cell), (student, nbgrader_meta(cell).get("grade_id"), errors(cell))
    assert any(is_graded_test(c) for c in nb.cells)
