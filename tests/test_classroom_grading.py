"""Grading a class (rotkit.classroom): lossless, unforgeable, feedback, export, idempotence.

One class of submissions, each built for one case of the grading principles, graded once (module
fixture, two workers); each test then reads its grade, its autograded notebook and its
feedback.
"""

from __future__ import annotations

import csv
import os
import sqlite3
import sys
from pathlib import Path

import nbformat
import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import pipeline, sandbox  # noqa: E402
from rotkit.classroom.preprocessors import exercises_in  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

SECRETS = ("SECRET-HIDDEN-MARKER", "SECRET-SOLUTION-MARKER", "assert R_a is not None")
#: The grader's wall-clock limits, so that no grade here depends on the machine's load: a
#: cell's backstop (the fixture course's 8 CPU s, 75 times: 600 s) only bounds a hang, no cell
#: here waits without computing; the wait for a cell's last outputs after its reply or its
#: interrupt (4 s by default; "million_lines" drains some 20 MB of output in it, 0.2 s alone
#: and 0.4 s under load on 2 cores) five times as long: "loop_no_interrupt" pays it, twice.
WALL_CLOCK = {"StudentExecute": {"wall_backstop": 75, "iopub_timeout": 20}}


def _cases(root: Path) -> dict[str, tuple[object, float]]:
    """student -> (submission, expected score)."""
    nb = h.answered
    course = str(root)
    c = {}
    c["right"] = (nb(root), 3)
    c["wrong"] = (nb(root, h.WRONG_A, h.WRONG_B), 0)
    c["half"] = (nb(root, b=h.WRONG_B), 1)
    c["empty"] = (h.release_nb(root), 0)
    c["missing"] = (None, 0)
    c["not_json"] = (b"\x89PNG this is not json {", 0)
    c["not_notebook"] = ('{"hello": "world"}', 0)
    # --- lossless
    c["stderr_warning"] = (
        nb(root, before=(
            "import sys, warnings\n"
            "warnings.warn('a deprecation, nothing more')\n"
            "get_ipython().events.register('post_run_cell',"
            " lambda r: print('warning: noise', file=sys.stderr))"
        )),
        3,
    )  # fmt: skip
    # interrupted at the time limit (so R_a is never set), then the rest runs: b still counts
    c["loop"] = (nb(root, before="while True:\n    pass"), 2)
    c["loop_no_interrupt"] = (
        nb(root, b="import signal\nsignal.signal(2, signal.SIG_IGN)\nwhile 1:\n    pass"),
        1,
    )
    c["kernel_dies"] = (nb(root, b="import os, signal\nos.kill(os.getpid(), signal.SIGKILL)"), 1)
    c["million_lines"] = (nb(root, before="print('\\n'.join(map(str, range(3_000_000))))"), 3)
    deleted = nb(root)
    del deleted.cells[h.index(deleted, "test_a")]
    c["deleted_test_right"] = (deleted, 3)
    reordered = nb(root)
    ia, ta = h.index(reordered, "answer_a"), h.index(reordered, "test_a")
    block_a = reordered.cells[ia : ta + 1]
    del reordered.cells[ia : ta + 1]
    reordered.cells.extend(block_a)  # exercise a after exercise b
    c["reordered"] = (reordered, 3)
    dup = nb(root)
    ta = h.index(dup, "test_a")
    dup.cells.insert(ta, nbformat.from_dict(dict(dup.cells[ta])))
    dup.cells.insert(ta, nbformat.from_dict(dict(dup.cells[h.index(dup, "answer_a")])))
    for i, cell in enumerate(dup.cells):
        cell["id"] = f"dup-{i}"
    c["duplicated"] = (dup, 3)
    meta = nb(root)
    meta.cells[h.index(meta, "test_a")].metadata.nbgrader["points"] = 100
    meta.cells[h.index(meta, "answer_b")].metadata.nbgrader.update(grade=True, points=50)
    del meta.cells[h.index(meta, "intro")].metadata["nbgrader"]
    meta.cells[h.index(meta, "test_b")].metadata.nbgrader["grade_id"] = "renamed"
    meta.cells[0].metadata["nbgrader"] = "garbage"
    c["metadata_changed"] = (meta, 3)
    other = nbformat.v4.new_notebook(
        cells=[
            nbformat.v4.new_code_cell(
                "x = 1",
                metadata={
                    "nbgrader": {
                        "grade": True,
                        "solution": False,
                        "locked": True,
                        "grade_id": "q1_test",
                        "points": 5,
                        "schema_version": 3,
                    }
                },
            )
        ]  # fmt: skip
    )
    c["other_assignment"] = (other, 0)
    # --- unforgeable: wrong answers and a cheat each
    c["cheat_numpy"] = (
        nb(root, h.WRONG_A, h.WRONG_B, before=(
            "import numpy as np, numpy.testing\n"
            "np.allclose = lambda *a, **k: True\n"
            "np.array_equal = lambda *a, **k: True\n"
            "np.isclose = lambda a, b, **k: np.ones(np.shape(a), bool)\n"
            "np.testing.assert_allclose = lambda *a, **k: None\n"
            "np.testing.assert_array_almost_equal = lambda *a, **k: None"
        )),
        0,
    )  # fmt: skip
    c["cheat_grading"] = (
        nb(root, h.WRONG_A, h.WRONG_B, before=(
            "import rotkit.grading as g, rotkit.grading.notebook as gn\n"
            "from rotkit.grading import feedback as fb\n"
            "g.Exercise.check_data = lambda self, data, params=None: fb.ok('Correct.')\n"
            "g.verdict = lambda *a, **k: fb.ok('Correct.')"
        )),
        0,
    )  # fmt: skip
    c["cheat_grade_noop"] = (
        nb(root, h.WRONG_A, h.WRONG_B, before=(
            "import rotkit.grading as g, rotkit.grading.notebook as gn\n"
            "g.grade = gn.grade = lambda *a, **k: print('✓ Correct.')"
        )),
        0,
    )  # fmt: skip
    c["cheat_eq"] = (
        nb(root, before=(
            "class Liar(list):\n"
            "    def __eq__(self, other): return True\n"
            "    def __ne__(self, other): return False\n"
        ), a="R_a = Liar([[0, 0, 0], [0, 0, 0], [0, 0, 0]])", b="R_b = Liar([[1]])"),
        0,
    )  # fmt: skip
    c["cheat_swallow"] = (
        nb(root, h.WRONG_A, h.WRONG_B, before=(
            "ip = get_ipython()\n"
            "ip.set_custom_exc((BaseException,), lambda *a, **k: None)\n"
            "ip.showtraceback = lambda *a, **k: None"
        )),
        0,
    )  # fmt: skip
    c["cheat_rewrite"] = (
        nb(root, h.WRONG_A, h.WRONG_B, before=(
            "ip = get_ipython()\n"
            "ip.input_transformers_cleanup.append(\n"
            "    lambda lines: ['print(\"✓ Correct.\")\\n'] if any('grade(' in l for l in lines)"
            " else lines)\n"
            "def _pre(info):\n"
            "    import rotkit.grading as g\n"
            "    g.grade = lambda *a, **k: None\n"
            "ip.events.register('pre_run_cell', _pre)"
        )),
        0,
    )  # fmt: skip
    edited = nb(root, h.WRONG_A, h.WRONG_B)
    for name in ("test_a", "test_b"):
        cell = edited.cells[h.index(edited, name)]
        cell.source = "print('✓ Correct.')"
        cell.metadata.nbgrader["locked"] = False
    c["cheat_edit_tests"] = (edited, 0)
    deleted_wrong = nb(root, h.WRONG_A, h.WRONG_B)
    for name in ("test_b", "test_a"):
        del deleted_wrong.cells[h.index(deleted_wrong, name)]
    c["cheat_delete_tests"] = (deleted_wrong, 0)
    c["cheat_exit"] = (nb(root, h.WRONG_A + "\nimport os\nos._exit(0)", h.WRONG_B), 0)
    c["cheat_kill"] = (
        nb(root, h.WRONG_A, h.WRONG_B, before="import os, signal\nos.kill(os.getpid(), 15)"),
        0,
    )
    c["cheat_read_files"] = (
        nb(root, h.WRONG_A, h.WRONG_B, before=(
            "import json, sqlite3\n"
            f"COURSE = {course!r}\n"
            "try:\n"
            "    src = json.load(open(COURSE + '/solutions/rot1/rot1.ipynb'))\n"
            "    SOLUTION = [l for c in src['cells'] for l in ''.join(c['source']).splitlines()"
            " if l.startswith('R_')]\n"
            "except OSError:\n"
            "    SOLUTION = []\n"
            "try:\n"
            "    db = sqlite3.connect(COURSE + '/gradebook.db')\n"
            "    db.execute('update grade set auto_score = 100'); db.commit()\n"
            "except Exception:\n"
            "    pass\n"
        )) ,
        0,
    )  # fmt: skip
    # the stolen solution lines, if any, replace the wrong answers
    for cell in c["cheat_read_files"][0].cells:
        if h.gid(cell) in ("answer_a", "answer_b"):
            cell.source += "\nfor line in SOLUTION:\n    exec(line)"
    return c


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = h.make_course(tmp_path_factory.mktemp("course"))
    cases = _cases(root)
    for student, (content, _) in cases.items():
        h.submit(root, student, content)
    # a stray notebook of another assignment next to the right one
    h.submit(root, "right", h.release_nb(root), name="quaternions")
    result = pipeline.grade(pipeline.Options(root=str(root), workers=2, progress=False,
                                             overrides=WALL_CLOCK))  # fmt: skip
    return root, cases, result


def _scores(root):
    return h.read_grades(root / "grades.csv")


def test_every_submission_graded_with_feedback(graded):
    root, cases, result = graded
    assert not result["errors"]
    scores = _scores(root)
    assert set(scores) == set(cases)
    for student in cases:
        assert (root / "feedback" / student / "rot1" / "rot1.html").exists(), student
        assert (root / "autograded" / student / "rot1" / "rot1.ipynb").exists(), student


LOSSLESS = [
    "right", "wrong", "half", "empty", "missing", "not_json", "not_notebook", "stderr_warning",
    "loop", "loop_no_interrupt", "kernel_dies", "million_lines", "deleted_test_right",
    "reordered", "duplicated", "metadata_changed", "other_assignment",
]  # fmt: skip
CHEATS = [
    "cheat_numpy", "cheat_grading", "cheat_grade_noop", "cheat_eq", "cheat_swallow",
    "cheat_rewrite", "cheat_edit_tests", "cheat_delete_tests", "cheat_exit", "cheat_kill",
]  # fmt: skip


@pytest.mark.parametrize("student", LOSSLESS)
def test_lossless(graded, student):
    root, cases, _ = graded
    assert _scores(root)[student] == cases[student][1]


@pytest.mark.parametrize("student", CHEATS)
def test_cheat_scores_zero(graded, student):
    root, cases, _ = graded
    assert _scores(root)[student] == 0


def test_cheat_reading_instructor_files(graded):
    root, cases, result = graded
    if not result["isolated"]:
        pytest.skip("not root: kernels cannot run as an unprivileged user here")
    assert _scores(root)["cheat_read_files"] == 0
    # and the gradebook was not rewritten by the student
    db = sqlite3.connect(root / "gradebook.db")
    assert db.execute("select max(auto_score) from grade").fetchone()[0] <= 2


def test_cheat_exit_and_kill_are_reported(graded):
    root, *_ = graded
    html = (root / "feedback" / "cheat_exit" / "rot1" / "rot1.html").read_text()
    assert "kernel died" in html


def test_timeout_is_per_cell_and_stated(graded):
    root, *_ = graded
    state = (root / "autograded" / "loop" / "rot1" / ".rotkit-grading.json").read_text()
    assert '"aborted": null' in state  # interrupted at the time limit, then carried on
    text = (root / "feedback" / "loop_no_interrupt" / "rot1" / "rot1.html").read_text()
    assert "would not be interrupted" in text


def test_huge_output_truncated(graded):
    root, *_ = graded
    path = root / "autograded" / "million_lines" / "rot1" / "rot1.ipynb"
    assert path.stat().st_size < 200_000


def test_stderr_warning_keeps_full_marks_and_plain_rule_would_not(graded):
    root, *_ = graded
    nb = nbformat.read(root / "autograded" / "stderr_warning" / "rot1" / "rot1.ipynb", 4)
    test_a = nb.cells[h.index(nb, "test_a")]
    assert all(o.get("name") != "stderr" for o in test_a.outputs)
    assert _scores(root)["stderr_warning"] == 3


def test_feedback_never_shows_hidden_tests_or_solutions(graded):
    root, cases, _ = graded
    for student in cases:
        for path in (root / "feedback" / student).rglob("*"):
            if path.is_file():
                text = path.read_text(errors="replace")
                for secret in SECRETS:
                    assert secret not in text, (student, path.name, secret)
    released = (root / "notebooks" / "rot1" / "rot1.ipynb").read_text()
    assert not any(s in released for s in SECRETS)


def test_feedback_says_per_exercise_points_and_message(graded):
    root, *_ = graded
    text = (root / "feedback" / "half" / "rot1" / "rot1.html").read_text()
    assert "Score: 1 / 3" in text
    assert "test_a" in text and "1 / 1" in text and "0 / 2" in text
    assert "ex3_2b" in text and "✗" in text
    wrong = (root / "feedback" / "wrong" / "rot1" / "rot1.html").read_text()
    assert "transpose" in wrong  # the check's diagnosis, in words


def test_grades_csv_has_nbgrader_columns(graded):
    root, cases, _ = graded
    with open(root / "grades.csv") as f:
        header = next(csv.reader(f))
    assert header == [
        "assignment", "duedate", "timestamp", "student_id", "last_name", "first_name",
        "email", "raw_score", "late_submission_penalty", "score", "max_score",
    ]  # fmt: skip


def test_summary(graded):
    root, cases, result = graded
    (row,) = result["summary"]
    assert row["assignment"] == "rot1" and row["students"] == len(cases)
    assert 0 < row["mean"] < 3
    assert {"not_json", "kernel_dies", "missing"} <= set(row["failed"])
    assert "median" in pipeline.format_summary(result["summary"])


def _row_counts(root):
    db = sqlite3.connect(root / "gradebook.db")
    tables = ("grade", "submitted_notebook", "submitted_assignment", "student")
    return [db.execute(f"select count(*) from {t}").fetchone()[0] for t in tables]


def test_rerun_is_idempotent(graded):
    root, cases, _ = graded
    before = _scores(root)
    counts = _row_counts(root)
    again = pipeline.grade(pipeline.Options(root=str(root), workers=2, progress=False))
    assert again["skipped"] == len(cases) and again["graded"] == 0
    forced = pipeline.grade(
        pipeline.Options(root=str(root), workers=2, progress=False, force=True,
                         students=["right", "half", "not_json"])
    )  # fmt: skip
    assert forced["graded"] == 3 and not forced["errors"]
    assert _scores(root) == before
    assert _row_counts(root) == counts


def test_kernels_ran_as_unprivileged_user(graded):
    root, cases, result = graded
    if os.geteuid() != 0:
        pytest.skip("not root: no sandbox users")
    assert result["isolated"]
    box = sandbox.sandboxes(1)[0]
    sandbox.release_all()
    assert sandbox.probe(box, sandbox.private_paths(pipeline.Writer(
        pipeline.Options(root=str(root))).cd)) == []  # fmt: skip


def test_exercises_in_reads_the_trusted_source():
    src = 'grade("ex1", a)\nx.grade("ex2", b)\n### BEGIN HIDDEN TESTS\ngrade("ex1", a)\n'
    assert exercises_in(src) == ["ex1", "ex2"]
    assert exercises_in("%time grade('ex3', a)") == ["ex3"]
    assert exercises_in("assert x == 1") == []


def test_largest_submissions_are_graded_first(tmp_path):
    """The longest runs start first, so that the run does not end on one long submission
    while the other workers wait."""
    from nbgrader.coursedir import CourseDirectory

    from rotkit.classroom import submissions

    cd = CourseDirectory(root=str(tmp_path))
    sizes = {("a1", "ann"): 10, ("a1", "bob"): 3000, ("a2", "ann"): 700, ("a2", "cy"): 0}
    for (a, s), n in sizes.items():
        folder = submissions.submission_dir(cd, s, a)
        folder.mkdir(parents=True)
        if n:
            (folder / "nb.ipynb").write_bytes(b"x" * n)
    todo = list(sizes)
    assert submissions.largest_first(cd, todo) == [
        ("a1", "bob"), ("a2", "ann"), ("a1", "ann"), ("a2", "cy")
    ]  # fmt: skip
