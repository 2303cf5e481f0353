"""The rotations solutions score full marks for students other than the notebook tests' default
one (their answers are computed from ``params``, never from the lecture's numbers), and a
solution's answer is right for its own student only."""

from __future__ import annotations

import pytest

from tests.notebooks import SOLUTIONS, errors, execute, is_graded_test, nbgrader_meta

PATHS = sorted((SOLUTIONS / "rotations").glob("*.ipynb"))


@pytest.mark.parametrize("path", PATHS, ids=[p.name for p in PATHS])
def test_solutions_pass_for_another_student(path):
    nb, _ = execute(path, allow_errors=True, student="271828")
    failed = [
        (nbgrader_meta(c).get("grade_id"), errors(c)[0]["evalue"][:120])
        for c in nb.cells
        if errors(c)
    ]
    assert not failed, failed
    assert any(is_graded_test(c) for c in nb.cells)
