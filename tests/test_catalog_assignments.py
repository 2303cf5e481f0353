"""Each catalog module is one assignment: its ids, in order, and its total are those of the
assignment's notebooks (computed from the registry, compared with the nbgrader metadata)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from rotkit.classroom.points import paragraph, sync_notebook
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
    assert catalog.total(assignment) == sum(p for _, p in cells)


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_the_points_written_in_the_notebooks_are_the_catalogs(assignment):
    """make release writes them (rotkit.classroom.points): a notebook that disagrees was
    edited by hand or not released."""
    for path in sorted((SOLUTIONS / assignment).glob("*.ipynb")):
        nb = json.loads(path.read_text())
        made = json.loads(path.read_text())
        sync_notebook(made, assignment, path.stem)
        assert made == nb, f"{path.name}: run make release (the points come from the catalog)"
        intro = "".join(next(c for c in nb["cells"] if c["cell_type"] == "markdown")["source"])
        assert intro.endswith(paragraph(assignment, path.stem))


def test_a_notebook_with_other_points_is_told_to_be_released(tmp_path):
    path = next((SOLUTIONS / "rotations").glob("*.ipynb"))
    nb = json.loads(path.read_text())
    cell = next(c for c in nb["cells"] if c.get("metadata", {}).get("nbgrader", {}).get("points"))
    cell["metadata"]["nbgrader"]["points"] += 1
    made = json.loads(json.dumps(nb))
    sync_notebook(made, "rotations", path.stem)
    assert made != nb
