"""What every registered exercise must do, found by the test itself (no table of ids): an
exercise added to the catalog is covered here without a row added anywhere.

For a few students' numbers and the lecture's: the statement renders in full; each known
mistake gets its code (and its own message when it has one); the right answer passes; each
tools rule refuses a use of each name it forbids; an answer right for the lecture's numbers is
told ``other_variant`` where the exercise tells other variants."""

from __future__ import annotations

import re

import pytest

from rotkit.grading import catalog
from rotkit.grading.i18n import _

STUDENTS = ["100001", "234567", "987654"]
ALL = [i for a in catalog.MODULES for i in catalog.assignment_ids(a)]
DRAWN = [i for i in ALL if catalog.get(i).draw is not None]
HAS_MISTAKES = [i for i in ALL if catalog.get(i).key.mistakes is not None]
HAS_TOOLS = [i for i in ALL if catalog.get(i).tools is not None]


def _variants(ex, lecture: bool = True):
    """The students' numbers (and the lecture's, which everyone has when nothing is drawn)."""
    if lecture or ex.draw is None:
        yield dict(ex.params)
    if ex.draw is not None:
        for student in STUDENTS:
            yield ex.params_for(student)


@pytest.mark.parametrize("exercise_id", ALL)
def test_the_statement_renders_in_full(exercise_id):
    ex = catalog.get(exercise_id)
    for p in _variants(ex):
        text = ex.statement_for(p)
        assert text and not re.search(r"(?<![\\\w{])\{[A-Za-z_]\w*\}", text), text


@pytest.mark.parametrize("exercise_id", [i for i in ALL if catalog.get(i).kind != "function"])
def test_the_right_answer_passes(exercise_id):
    ex = catalog.get(exercise_id)
    for p in _variants(ex):
        expected = ex.expected_for(p)
        answer = sorted(expected) if isinstance(expected, set) else expected
        assert ex.check(answer, p).passed, (exercise_id, p)


@pytest.mark.parametrize("exercise_id", HAS_MISTAKES)
def test_each_known_mistake_gets_its_code_and_message(exercise_id):
    ex = catalog.get(exercise_id)
    # the lecture's numbers are the worked example, not a draw: only the draws are well posed
    for p in _variants(ex, lecture=False):
        for mistake in ex.mistakes_for(p):
            answer = mistake.answer
            answer = sorted(answer) if isinstance(answer, set) else answer
            feedback = ex.check(answer, p)
            assert (feedback.passed, feedback.code) == (False, mistake.code), (mistake, p)
            if mistake.message is not None:
                assert feedback.message == _(mistake.message), (mistake, p)


def _use_of(name: str) -> list[str]:
    top = name.split(".")[0]
    return [f"import {top}", f"x = {name}"]


@pytest.mark.parametrize("exercise_id", HAS_TOOLS)
def test_each_tools_rule_refuses_each_name_it_forbids(exercise_id):
    ex = catalog.get(exercise_id)
    for name in ex.tools.forbid:
        if any(name == a or name.startswith(a + ".") for a in ex.tools.allow):
            continue
        cells = [*_use_of(name), f"check({exercise_id!r}, x)"]
        refused = ex.forbidden(cells, 2)
        assert refused is not None and refused.code == "forbidden", name
    honest = ["import numpy as np", "x = np.eye(3)", f"check({exercise_id!r}, x)"]
    assert ex.forbidden(honest, 2) is None


@pytest.mark.parametrize("exercise_id", [i for i in DRAWN if catalog.get(i).tells_other_variants()])
def test_the_lectures_answer_is_told_another_variant(exercise_id):
    ex = catalog.get(exercise_id)
    lecture = dict(ex.params)
    others = [("the lecture's numbers", lecture)]
    told = 0
    for student in STUDENTS:
        p = ex.params_for(student)
        answer = ex.expected_for(lecture)
        answer = sorted(answer) if isinstance(answer, set) else answer
        data = ex.serialize(answer)
        if ex.check_data(data, p).passed:
            continue  # this student's numbers give the lecture's answer too
        assert ex.judge(data, p, others).code == "other_variant", (exercise_id, student)
        told += 1
    assert told, f"{exercise_id}: every student's answer is the lecture's"
