"""nbgrader's private region editors, which the feedback relies on (through one adapter):
if nbgrader renames or changes them, this fails, before any hidden test can leak."""

from __future__ import annotations

import nbformat
import pytest
from nbgrader.preprocessors import ClearHiddenTests, ClearSolutions
from traitlets.config import Config

from rotkit.classroom import _nbgrader_regions
from rotkit.classroom._nbgrader_regions import NbgraderChanged, Regions
from rotkit.classroom.steps import GradingSteps


def test_nbgrader_still_has_the_private_methods():
    assert callable(getattr(ClearHiddenTests, "_remove_hidden_test_region", None)), (
        "nbgrader renamed ClearHiddenTests._remove_hidden_test_region: fix _nbgrader_regions"
    )
    assert callable(getattr(ClearSolutions, "_replace_solution_region", None)), (
        "nbgrader renamed ClearSolutions._replace_solution_region: fix _nbgrader_regions"
    )


def test_hidden_tests_removed():
    cell = nbformat.v4.new_code_cell(
        "grade('a', x)\n### BEGIN HIDDEN TESTS\nassert SECRET\n### END HIDDEN TESTS\nok()"
    )
    assert Regions().remove_hidden_tests(cell) is True
    assert "SECRET" not in cell.source and "HIDDEN" not in cell.source
    assert "grade('a', x)" in cell.source and "ok()" in cell.source
    plain = nbformat.v4.new_code_cell("x = 1")
    assert Regions().remove_hidden_tests(plain) is False and plain.source == "x = 1"


def test_solution_region_replaced_by_the_course_stub():
    src = "x = None\n### BEGIN SOLUTION\nx = SECRET\n### END SOLUTION\n"
    cell = nbformat.v4.new_code_cell(src)
    assert Regions().replace_solution(cell, "python") is True
    assert "SECRET" not in cell.source and "x = None" in cell.source
    cfg = Config({"ClearSolutions": {"code_stub": {"python": "# YOUR CODE HERE"}}})
    parent = GradingSteps(config=cfg)
    cell = nbformat.v4.new_code_cell(src)
    Regions(parent=parent).replace_solution(cell, "python")
    assert "# YOUR CODE HERE" in cell.source and "SECRET" not in cell.source
    with pytest.raises(RuntimeError):  # an unclosed region is refused, not half-removed
        Regions().replace_solution(nbformat.v4.new_code_cell("### BEGIN SOLUTION\nx"), "python")


def test_adapter_fails_loudly_when_nbgrader_changes(monkeypatch):
    monkeypatch.delattr(ClearHiddenTests, "_remove_hidden_test_region")
    with pytest.raises(NbgraderChanged, match="_remove_hidden_test_region"):
        _nbgrader_regions.Regions()


def test_steps_are_configurable_traits():
    from nbgrader.preprocessors import ClearOutput

    cfg = Config(
        {"GradingSteps": {"sanitize_preprocessors": ["nbgrader.preprocessors.ClearOutput"]}}
    )
    (pp,) = GradingSteps(config=cfg).build("sanitize", add_missing_cells=True)
    assert isinstance(pp, ClearOutput)
    names = [type(p).__name__ for p in GradingSteps(config=Config()).build("save")]
    assert names == ["SaveAutoGrades", "AssignLatePenalties", "CheckMetadata"]


def _cell_with(**meta):
    from nbformat.v4 import new_code_cell

    base = {"grade": True, "solution": False, "locked": True, "grade_id": "t1", "points": 1,
            "schema_version": 3}  # fmt: skip
    base.update(meta)
    cell = new_code_cell("assert True")
    cell.metadata["nbgrader"] = {k: v for k, v in base.items() if v is not None}
    return cell


@pytest.mark.parametrize(
    "meta",
    [{}, {"points": None}, {"points": "one"}, {"grade_id": ""}, {"grade_id": None},
     {"schema_version": 2}, {"schema_version": 4}, {"locked": "yes"}, {"extra": 1},
     {"task": True}],
)  # fmt: skip
def test_check_metadata_says_what_nbgraders_check_says(meta):
    """CheckMetadata (the schema compiled once) accepts and refuses what nbgrader's
    CheckCellMetadata does, with the same exception and message; repeated, as it is used."""
    from nbformat.v4 import new_notebook
    from nbgrader.nbgraderformat import MetadataValidator as Theirs
    from nbgrader.preprocessors import CheckCellMetadata

    from rotkit.classroom.preprocessors import CheckMetadata
    from rotkit.classroom.preprocessors.checkmetadata import MetadataValidator as Ours

    def outcome(validator, cell):
        try:
            validator().validate_cell(cell)
        except Exception as exc:  # noqa: BLE001 - compared
            return type(exc).__name__, str(exc)
        return None

    cell = _cell_with(**meta)
    for _ in range(2):
        assert outcome(Ours, cell) == outcome(Theirs, cell)
    nb = new_notebook(cells=[cell, _cell_with(grade_id="t2")])

    def preprocessed(pp):
        try:
            pp.preprocess(nb, {})
        except Exception as exc:  # noqa: BLE001 - compared
            return type(exc).__name__, str(exc)
        return None

    assert preprocessed(CheckMetadata()) == preprocessed(CheckCellMetadata())
