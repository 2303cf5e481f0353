"""A French course gets its feedback in French, the grader's own words included:
graded with ``c.RotkitCourse.language = "fr"``, no English sentence of rotkit.classroom
(the notes on a stopped run, why no answer reached the grader, the feedback's table)
reaches a student's feedback."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import pipeline  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

#: what the English feedback says in these cases (a check that does not rely on the .pot),
#: nbgrader's feedback template's words ("Test cell", "(Top)", "Grade cell:") included
ENGLISH = (
    "No answer reached the grader", "Grading stopped at cell", "Cells after it were not run",
    "the kernel died", "were put back", "grading metadata was damaged",
    "would not be interrupted", "| cell | points | result |", "was not submitted",
    "graded as empty", "could not be read as a notebook", "not part of this assignment",
    "Test cell", "(Top)", "Grade cell:", "Student's answer", "Score:",
)  # fmt: skip


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.delenv("ROTKIT_LANGUAGE", raising=False)  # tests/conftest.py's English, for the grader
    try:
        root = h.make_course(tmp_path_factory.mktemp("course"))
        with open(root / "nbgrader_config.py", "a") as f:
            f.write('\nc.RotkitCourse.language = "fr"\n')
        h.submit(root, "wrong", h.answered(root, h.WRONG_A, h.WRONG_B))
        h.submit(root, "crash", h.answered(root, b="import os\nos.kill(os.getpid(), 9)"))
        damaged = h.answered(root)
        del damaged.cells[h.index(damaged, "test_a")]
        damaged.cells[0].metadata["nbgrader"] = "garbage"
        h.submit(root, "damaged", damaged)
        h.submit(root, "stuck", h.answered(
            root, b="import signal\nsignal.signal(2, signal.SIG_IGN)\nwhile 1:\n    pass"
        ))  # fmt: skip
        h.submit(root, "missing", None)
        h.submit(root, "unreadable", b"{ not json")
        h.submit(root, "extra", h.answered(root))
        h.submit(root, "extra", h.answered(root), name="brouillon")
        # "stuck" is stopped by its 2 CPU seconds; the wall-clock backstop (300 times as
        # long), which no cell here waits for, only bounds a hang
        result = pipeline.grade(pipeline.Options(
            root=str(root), workers=2, progress=False,
            overrides={"ExecutePreprocessor": {"timeout": 2},
                       "StudentExecute": {"wall_backstop": 300}},
        ))  # fmt: skip
    finally:
        mp.undo()
    return root, result


def _feedback(root, student):
    return (root / "feedback" / student / "rot1" / "rot1.html").read_text()


STUDENTS = ["wrong", "crash", "damaged", "stuck", "missing", "unreadable", "extra"]


@pytest.mark.parametrize("student", STUDENTS)
def test_no_english_sentence_of_the_grader_in_the_feedback(graded, student):
    root, result = graded
    assert not result["errors"]
    html = _feedback(root, student)
    assert h.classroom_english(html) == []
    plain = h._plain(html)
    assert [s for s in ENGLISH if h._plain(s) in plain] == []
    assert "Retour de correction" in plain and "Note : " in plain.replace("\u00a0", " ")


def test_the_grader_says_why_in_french(graded):
    root, _ = graded
    plain = {s: h._plain(_feedback(root, s)).replace("\u00a0", " ") for s in STUDENTS}
    assert "transposée" in plain["wrong"]  # the check's diagnosis (rotkit.grading)
    assert "Aucune réponse n'est parvenue au correcteur" in plain["crash"]
    assert "le noyau s'est arrêté" in plain["crash"]
    assert "La correction s'est arrêtée à la cellule" in plain["crash"]
    assert "métadonnées de notation" in plain["damaged"]
    assert "y ont été remises" in plain["damaged"]
    assert "n'a pas pu être interrompue" in plain["stuck"]
    assert "rot1.ipynb n'a pas été rendu : noté comme vide" in plain["missing"]
    assert "n'a pas pu être lu comme un notebook" in plain["unreadable"]
    assert "Non corrigé (ne fait pas partie de ce devoir) : brouillon.ipynb" in plain["extra"]


def test_the_summary_counts_a_notebook_graded_as_empty_in_any_language(graded):
    """The summary's failures come from the grading record's ``graded_empty`` flag, not from
    matching the English words of a note (which a French course does not write)."""
    _, result = graded
    (row,) = result["summary"]
    assert {"missing", "unreadable", "crash"} <= set(row["failed"]), row
    assert "extra" not in row["failed"] and "wrong" not in row["failed"], row
