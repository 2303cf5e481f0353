"""An answer the grader cannot read, or typed in as digits, is refused with a message that
says why, in the self-check and at grading (both go through ``Exercise.forbidden``)."""

from __future__ import annotations

import pytest

from rotkit.grading import catalog

SETUP = "import numpy as np\nimport rotkit as rk\nfrom rotkit.grading import check, params"
ANSWER = "p = params('ex3_2a')\nR_a = rk.rot_y(p['beta']) @ rk.rot_z(p['alpha'])"


def refused(cells, exercise_id="ex3_2a"):
    feedback = catalog.get(exercise_id).forbidden(
        [*cells, f"check({exercise_id!r}, R_a)"], len(cells)
    )
    return None if feedback is None else (feedback.code, feedback.message)


def test_an_honest_answer_passes():
    assert refused([SETUP, ANSWER]) is None


@pytest.mark.parametrize(
    "cells, shown",
    [
        ([SETUP, "exec('R_a = rk.compose(1, 2)')"], "R_a made at run time"),
        ([SETUP, "exec(compile('R_a = rk.rot_x(1)', 'x', 'exec'))"], "R_a made at run time"),
        ([SETUP, "globals()['R_a'] = rk.rot_x(1)"], "R_a made at run time"),
        ([SETUP, "import sys\nsetattr(sys.modules['__main__'], 'R_a', rk.rot_x(1))"], "R_a"),
        ([SETUP, "R_a = eval('rk.rot_x(1)')"], "eval"),
        ([SETUP, "R_a = vars()['rk'].rot_x(1)"], "vars"),
        ([SETUP, "name = 'com' + 'pose'\nR_a = getattr(rk, name)(1, 2)"], "getattr on rotkit"),
        ([SETUP, "R_a = __import__('rot' + 'kit').compose(1, 2)"], "__import__"),
        (["from rotkit import *", "R_a = compose(rot_z(1), rot_y(2))"], "import * from rotkit"),
    ],
)
def test_code_the_reader_cannot_follow_is_refused(cells, shown):
    code, message = refused(cells)
    assert code == "forbidden" and shown in message and "cannot read" in message, message


def test_digits_typed_in_are_refused_with_why():
    typed = "R_a = np.array([[0.7071068, 0, 0.7071068], [0, 1, 0], [-0.7071068, 0, 0.7071068]])"
    code, message = refused([SETUP, typed])
    assert code == "forbidden" and "`0.7071068`" in message and "compute it in the cell" in message
    as_text = "R_a = np.array(np.fromstring('0.7071068 0 0.7071068', sep=' '))"
    assert "`0.7071068`" in refused([SETUP, as_text])[1]
    as_integers = "R_a = np.array([[4045733439, 0, 9084821982]]) / 10**10"
    assert "`4045733439`" in refused([SETUP, as_integers])[1]
    round_integers = "R_a = rk.rot_x(params('ex3_2a')['alpha']) * 1000000 / 1000000"
    assert refused([SETUP, round_integers]) is None  # 1000000 is one significant digit
    short = "R_a = np.array([[0.5, 0, 0.866], [0, 1, 0], [-0.866, 0, 0.5]])"
    assert refused([SETUP, short]) is None  # too few digits to be a copied answer


def test_the_digits_of_earlier_statements_count_through_the_names_they_bind():
    cells = [SETUP, "c = 0.70710678", "R_a = np.array([[c, 0, c], [0, 1, 0], [-c, 0, c]])"]
    assert "`0.70710678`" in refused(cells)[1]
    cells = [SETUP, "unrelated = 0.70710678", ANSWER]
    assert refused(cells) is None


def test_an_exercise_may_allow_a_typed_answer(monkeypatch):
    ex = catalog.get("ex3_2a")
    monkeypatch.setattr(type(ex), "typed", True, raising=False)
    object.__setattr__(ex, "typed", True)
    try:
        assert refused([SETUP, "R_a = np.eye(3) * 0.70710678"]) is None
    finally:
        object.__setattr__(ex, "typed", False)
