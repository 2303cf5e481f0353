"""Each catalog module is one assignment: its ids, in order, and its total are those of the
assignment's notebooks (computed from the registry, compared with the nbgrader metadata)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from rotkit.grading import catalog

SOLUTIONS = Path(__file__).resolve().parents[1] / "solutions"
ASSIGNMENTS = sorted(p.name for p in SOLUTIONS.iterdir() if p.is_dir() and any(p.glob("*.ipynb")))


def graded(assignment):
    for path in sorted((SOLUTIONS / assignment).glob("*.ipynb")):
        for cell in json.loads(path.read_text())["cells"]:
            meta = cell.get("metadata", {}).get("nbgrader", {})
            if meta.get("grade") and not meta.get("solution"):
                (exercise_id,) = set(re.findall(r'grade\("([^"]+)"', "".join(cell["source"])))
                yield exercise_id, meta["points"]


def test_every_assignment_has_a_catalog_module_and_back():
    assert sorted(catalog.MODULES) == ASSIGNMENTS


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_catalog_module_matches_the_notebooks(assignment):
    cells = list(graded(assignment))
    assert tuple(i for i, _ in cells) == catalog.assignment_ids(assignment)
    for exercise_id, points in cells:
        assert catalog.get(exercise_id).points == points, exercise_id
    assert catalog.total(assignment) == sum(p for _, p in cells) == 20
