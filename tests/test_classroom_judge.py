"""judge_cell (rotkit.classroom.judge): the grader's judgement of one graded cell, a pure
function tested without nbgrader, a kernel or a gradebook; and its messages in French."""

from __future__ import annotations

import copy
import sys
import time
from pathlib import Path

import pytest
from nbformat.notebooknode import NotebookNode

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom.judge import Context, judge_cell, stopped  # noqa: E402
from rotkit.grading.feedback import Feedback  # noqa: E402
from rotkit.grading.payload import MIME  # noqa: E402

SOURCE = 'grade("ex3_2a", R_a)\ngrade("ex3_2b", R_b)'


def payload(exercise, answer=1, **extra):
    return NotebookNode(
        output_type="display_data", metadata={},
        data={MIME: {"exercise": exercise, "kind": "matrix", "answer": answer, **extra}},
    )  # fmt: skip


def error(name="NameError"):
    return NotebookNode(output_type="error", ename=name, evalue="x", traceback=[])


def judge_by_answer(exercise, payload, **context):
    """A fake trusted judge: the answer 1 is right, any other wrong."""
    if payload["answer"] == 1:
        return Feedback(True, "ok", "Correct.")
    return Feedback(False, "inverse", "The transpose of the right matrix.")


def judged(outputs, points=2.0, index=3, source=SOURCE, **context):
    context.setdefault("verdict", judge_by_answer)
    context.setdefault("forbidden", lambda exercise, cells, index: None)
    return judge_cell(source, outputs, index=index, points=points, context=Context(**context))


def test_every_exercise_right_full_marks_and_no_error():
    j = judged([payload("ex3_2a"), payload("ex3_2b")])
    assert [v["passed"] for v in j.verdicts] == [True, True]
    assert [o["output_type"] for o in j.outputs] == ["stream"]
    assert j.outputs[0]["text"] == "✓ ex3_2a: Correct.\n✓ ex3_2b: Correct.\n"


def test_a_wrong_payload_beside_a_right_one_fails_the_exercise():
    j = judged([payload("ex3_2a"), payload("ex3_2a", 2), payload("ex3_2b")])
    a, b = j.verdicts
    assert not a["passed"] and a["code"] == "inverse" and b["passed"]
    assert j.outputs[-1]["output_type"] == "error"
    assert "ex3_2a: The transpose" in j.outputs[-1]["evalue"]


def test_no_answer_says_why():
    j = judged([payload("ex3_2b"), error("ZeroDivisionError")])
    a = j.verdicts[0]
    assert a["code"] == "no_answer" and not a["passed"]
    assert a["message"] == (
        "No answer reached the grader: the cell stopped with ZeroDivisionError before the check."
    )
    j = judged([])
    assert j.verdicts[0]["message"] == "No answer reached the grader: the check did not run."


def test_a_stopped_run_is_the_reason():
    dead = stopped("dead", 2)
    j = judged([], aborted=dead, index=3)
    assert "this cell was not run: the kernel died" in j.verdicts[0]["message"]
    assert "(at an earlier cell)" in j.verdicts[0]["message"]
    j = judged([], aborted=stopped("notebook_timeout", 3, seconds=900), index=3)
    assert j.verdicts[0]["message"] == (
        "No answer reached the grader: this cell did not finish: the notebook ran longer "
        "than 900 s."
    )
    # a cell before the stop ran: its own outputs count
    j = judged([payload("ex3_2a"), payload("ex3_2b")], aborted=dead, index=1)
    assert all(v["passed"] for v in j.verdicts)


def test_the_exercises_come_from_the_manifest_before_the_source():
    j = judge_cell(
        "print('no grade call')", [payload("ex9")], index=0, points=1,
        context=Context(verdict=judge_by_answer, forbidden=lambda *a: None), expected=["ex9"],
    )  # fmt: skip
    assert [v["exercise"] for v in j.verdicts] == ["ex9"] and j.verdicts[0]["passed"]


def test_partial_credit_is_a_number_nbgrader_scores():
    def partly(exercise, payload, **context):
        return Feedback(False, "wrong", "Right except near 180°.", fraction=0.75).with_points(4)

    j = judged([payload("ex3_2a")], points=4, source='grade("ex3_2a", f)', verdict=partly)
    assert j.verdicts[0]["partial"] == 3.0
    assert j.outputs[-1]["output_type"] == "execute_result"
    assert j.outputs[-1]["data"]["text/plain"] == "3"


def test_the_tools_rule_takes_the_points_away():
    refused = Feedback(False, "forbidden", "compose is not allowed here.")
    j = judged([payload("ex3_2a"), payload("ex3_2b")],
               forbidden=lambda ex, cells, index: refused if ex == "ex3_2a" else None)  # fmt: skip
    a, b = j.verdicts
    assert (a["passed"], a["code"], a["partial"]) == (False, "forbidden", 0.0) and b["passed"]


def test_the_real_tools_rule_reads_the_cells_that_made_the_answer():
    cells = ("import rotkit as rk", "R_a = rk.compose(rk.rot_x(1), rk.rot_y(2))", "", SOURCE)
    j = judged([payload("ex3_2a"), payload("ex3_2b")], cells=cells, forbidden=None)
    assert j.verdicts[0]["code"] == "forbidden" and j.verdicts[1]["passed"]


def test_payloads_that_cannot_be_judged():
    big = payload("ex3_2a", [0.5] * 200)
    j = judged([big, payload("ex3_2b", object())], max_payload_bytes=100)
    a, b = j.verdicts
    assert (a["code"], a["message"]) == (
        "wrong_shape",
        "The answer is far too large to be checked.",
    )
    assert (b["code"], b["message"]) == ("error", "The answer could not be read as plain data.")


def test_a_checker_that_fails_is_not_the_students_fault():
    def broken(exercise, payload, **context):
        if exercise == "ex3_2a":
            raise KeyError("bug")
        return judge_by_answer(exercise, payload)

    a, b = judged([payload("ex3_2a"), payload("ex3_2b")], verdict=broken).verdicts
    assert a["message"] == "The checker failed on this answer (KeyError): tell the teacher."
    assert b["passed"]


def test_a_checker_that_hangs_is_not_the_students_fault():
    def hangs(exercise, payload, **context):
        while True:  # never returns: only the verdict's time limit ends it
            time.sleep(0.05)

    j = judged([payload("ex3_2a"), payload("ex3_2b")], verdict=hangs, verdict_timeout=0.3)
    for v in j.verdicts:
        assert not v["passed"] and v["message"] == "The answer took too long to check."


def test_the_judge_is_given_who_is_graded():
    seen = []

    def spy(exercise, payload, **context):
        seen.append(context)
        return Feedback(True, "ok", "Correct.")

    judged([payload("ex3_2a"), payload("ex3_2b")], verdict=spy, student="123456",
           salt="s", classmates=("123456", "654321"))  # fmt: skip
    assert seen[0] == {"student": "123456", "salt": "s", "others": ["123456", "654321"]}


def test_a_notebook_naming_someone_else_is_noted_for_the_instructor():
    outs = [payload("ex3_2a", typed_student="999999"), payload("ex3_2b")]
    j = judged(outs, student="123456")
    assert j.identity == ["the notebook names student '999999'"]
    assert judged(outs, student="999999").identity == []


def test_a_cell_without_a_rotkit_check_keeps_nbgraders_rule_but_not_stderr():
    warning = NotebookNode(output_type="stream", name="stderr", text="a warning\n")
    outs = [warning, error("AssertionError")]
    before = copy.deepcopy(outs)
    j = judged(outs, source="assert x == 1")
    assert j.verdicts is None
    assert [o.get("name") for o in j.outputs] == ["stdout", None]
    assert outs == before  # nothing given is changed


def test_nothing_given_is_changed():
    outs = [payload("ex3_2a", [[1, 0], [0, 1]]), error()]
    context = {"aborted": stopped("dead", 1), "cells": ("x = 1",)}
    before = copy.deepcopy((outs, context))
    judged(outs, **context)
    assert (outs, context) == before


@pytest.mark.parametrize(
    "outputs, context",
    [
        ([payload("ex3_2a", 2), error()], {}),
        ([], {"aborted": stopped("dead", 1)}),
        ([], {"aborted": stopped("cell_timeout", 3)}),
        ([], {"aborted": stopped("notebook_timeout", 3, seconds=900)}),
        ([], {"aborted": stopped("unreadable", -1)}),
        ([], {"aborted": stopped("grader_failed", -1)}),
        ([payload("ex3_2a", [1] * 50), payload("ex3_2b", object())], {"max_payload_bytes": 10}),
    ],
)
def test_in_french_no_english_sentence_of_the_grader(outputs, context):
    j = judged(outputs, language="fr", **context)
    text = "\n".join(o.get("text", "") + o.get("evalue", "") for o in j.outputs)
    assert "✗" in text
    assert h.classroom_english(text) == [], text
    assert any(w in text for w in ("correcteur", "réponse", "cellule")), text


def test_the_language_is_the_one_asked_for_and_only_inside():
    from rotkit.grading import i18n

    j = judged([], language="fr")
    assert j.verdicts[0]["message"].startswith("Aucune réponse n'est parvenue au correcteur")
    assert i18n.current() == "en"  # tests/conftest.py's, back after the cell
