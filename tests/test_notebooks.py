"""The course's notebooks: solutions run clean, releases fail only their graded cells, every
slide has its section, and notebooks/ is exactly nbgrader's release of solutions/."""

from __future__ import annotations

import json

import nbformat
import pytest

from tests.lecture_slides import ASSIGNMENTS
from tests.notebooks import (
    RELEASE,
    SOLUTIONS,
    errors,
    execute,
    is_graded_test,
    nbgrader_meta,
    notebooks,
    text_of,
)

SOLUTION_NOTEBOOKS = notebooks(SOLUTIONS)
RELEASED_NOTEBOOKS = notebooks(RELEASE)
LANDED = [a for a in ASSIGNMENTS if (SOLUTIONS / a).is_dir()]


def ids(paths):
    return [f"{p.parent.name}/{p.name}" for p in paths]


@pytest.mark.parametrize("path", SOLUTION_NOTEBOOKS, ids=ids(SOLUTION_NOTEBOOKS))
def test_solution_notebook_runs_clean_and_passes_its_graded_cells(path):
    nb, seconds = execute(path)
    graded = [c for c in nb.cells if is_graded_test(c)]
    assert graded, f"{path.name} has no graded cells"
    for cell in nb.cells:
        assert not errors(cell), f"{nbgrader_meta(cell).get('grade_id')}: {errors(cell)}"
        for out in cell.get("outputs", []):
            # A warning or traceback printed on stderr is a bug in the notebook itself.
            assert out.get("name") != "stderr", f"stderr in {path.name}: {out.get('text')!r:.300}"
    print(f"{path.parent.name}/{path.name}: {seconds:.1f} s")


@pytest.mark.parametrize("path", RELEASED_NOTEBOOKS, ids=ids(RELEASED_NOTEBOOKS))
def test_blank_release_fails_only_graded_cells_with_the_self_check_message(path):
    nb, _ = execute(path, allow_errors=True)
    shown = "\n".join(text_of(c) for c in nb.cells if not is_graded_test(c))
    for cell in nb.cells:
        grade_id = nbgrader_meta(cell).get("grade_id", "?")
        if not is_graded_test(cell):
            assert not errors(cell), f"non-graded cell {grade_id} crashed: {errors(cell)}"
            continue
        failures = errors(cell)
        assert failures, f"graded cell {grade_id} passes on a blank notebook"
        assert [e["ename"] for e in failures] == ["AssertionError"], (grade_id, failures)
        message = failures[0]["evalue"].strip()
        assert message, f"graded cell {grade_id} fails without a message"
        assert message in shown, f"{grade_id}: {message!r} is not what the self-check said"


@pytest.mark.parametrize("assignment", LANDED)
def test_every_slide_has_its_section(assignment):
    headings = []
    for path in sorted((SOLUTIONS / assignment).glob("*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type == "markdown":
                headings += [ln for ln in cell.source.splitlines() if ln.lstrip().startswith("#")]
    missing = [t for t in ASSIGNMENTS[assignment] if not any(t in h for h in headings)]
    assert not missing, f"slides without a section in {assignment}: {missing}"


@pytest.mark.parametrize(
    "path",
    SOLUTION_NOTEBOOKS + RELEASED_NOTEBOOKS,
    ids=ids(SOLUTION_NOTEBOOKS + RELEASED_NOTEBOOKS),
)
def test_committed_clean_with_stable_ids(path):
    nb = json.loads(path.read_text())
    assert nb["nbformat"] == 4 and nb["nbformat_minor"] >= 5
    for cell in nb["cells"]:
        assert cell.get("id"), f"{path.name}: a cell has no id"
        if cell["cell_type"] == "code":
            assert not cell["outputs"] and cell["execution_count"] is None, path.name


def test_release_is_exactly_what_nbgrader_generates(tmp_path):
    from tests.release import generate_release

    assert LANDED, "no assignment in solutions/"
    generated = generate_release(tmp_path)
    for assignment in LANDED:
        expected = sorted(p.name for p in (generated / assignment).glob("*.ipynb"))
        committed = sorted(p.name for p in (RELEASE / assignment).glob("*.ipynb"))
        assert committed == expected, (
            f"{assignment}: notebooks/ holds {committed}, nbgrader makes {expected}"
        )
        for name in expected:
            made = (generated / assignment / name).read_text()
            assert (RELEASE / assignment / name).read_text() == made, (
                f"notebooks/{assignment}/{name} differs from nbgrader's release: run `make release`"
            )
