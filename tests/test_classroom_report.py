"""``make report`` (rotkit.classroom.report): what the class got wrong, checked on classes with
known mistakes.

One class runs through the real pipeline (a transposed matrix, a degrees mistake, the wrong
order, a blank notebook, a kernel that dies); a second class is written straight into a
gradebook and autograded records, for the cases the fixture notebook cannot produce (another
variant, the placeholder None, no student id, two exercises in one cell, a time-out, a lost
autograded notebook).
"""

from __future__ import annotations

import base64
import csv
import html
import json
import re
import sys
from pathlib import Path

import nbformat
import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import __main__ as cli  # noqa: E402
from rotkit.classroom import course, pipeline, report, submissions  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

TRANSPOSED_A = h.WRONG_A
DEGREES_A = h.DEGREES_A
CRASH = "import os, signal\nos.kill(os.getpid(), signal.SIGKILL)"


def _pct(k, n):
    return f"{round(100 * k / n)} %"


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = h.make_course(tmp_path_factory.mktemp("report-course"))
    h.submit(root, "ann", h.answered(root))  # right
    h.submit(root, "bob", h.answered(root, TRANSPOSED_A, h.WRONG_B))  # inverse, wrong order
    h.submit(root, "cat", h.answered(root, DEGREES_A))  # degrees, right
    h.submit(root, "dan", h.release_nb(root))  # blank
    h.submit(root, "eve", h.answered(root, b=CRASH))  # right, then the kernel dies
    h.submit(root, "fay", h.answered(root, TRANSPOSED_A))  # inverse, right
    # the wall-clock limits only bound a hang (no cell here waits, none ignores an interrupt):
    # no cell of this class is timed out, however loaded the machine
    wall_clock = {"StudentExecute": {"wall_backstop": 75, "iopub_timeout": 600}}
    result = pipeline.grade(pipeline.Options(root=str(root), workers=2, progress=False,
                                             overrides=wall_clock))  # fmt: skip
    assert not result["errors"]
    cfg = course.load_config(root)
    done = report.report(cfg)
    return root, cfg, result, done


def test_pipeline_class_counts(graded):
    root, cfg, _, done = graded
    assert [(a, p.name, c.name) for a, p, c in done] == [("rot1", "rot1.html", "rot1.csv")]
    rep = report.collect(course.coursedir(cfg), "rot1")
    assert rep.students == ["ann", "bob", "cat", "dan", "eve", "fay"]
    assert rep.exercises == ["ex3_2a", "ex3_2b"]
    assert rep.scores == {"ann": 3, "bob": 0, "cat": 2, "dan": 0, "eve": 1, "fay": 2}
    a, b = rep.stats
    assert {c: k for c, k, _, _ in a.codes} == {"ok": 2, "inverse": 2, "degrees": 1, "no_answer": 1}
    assert {c: k for c, k, _, _ in b.codes} == {"ok": 3, "wrong_order": 1, "no_answer": 2}
    # most frequent mistake first, right answers last; shares of the whole class
    assert [c for c, *_ in a.codes] == ["inverse", "degrees", "no_answer", "ok"]
    assert dict((c, share) for c, _, share, _ in a.codes)["inverse"] == pytest.approx(2 / 6)
    assert report.headline(a) == "ex3_2a: 33 % inverse, 17 % degrees, 17 % no_answer"
    assert (a.max, b.max) == (1, 2)
    assert a.points == {0: 4, 1: 2} and b.points == {0: 3, 2: 3}
    assert (a.full, a.zero, a.blank) == pytest.approx((2 / 6, 4 / 6, 1 / 6))
    assert (b.full, b.zero, b.blank) == pytest.approx((3 / 6, 3 / 6, 2 / 6))
    assert (a.crashes, b.crashes, b.timeouts, b.other_variant) == (0, 1, 0, 0)
    messages = {c: m for c, _, _, m in a.codes}
    assert "transpose" in messages["inverse"] and "degrees" in messages["degrees"]
    # per student, a row of codes
    row = {s: [rep.results[(s, e)].code for e in rep.exercises] for s in rep.students}
    assert row == {
        "ann": ["ok", "ok"],
        "bob": ["inverse", "wrong_order"],
        "cat": ["degrees", "ok"],
        "dan": ["no_answer", "no_answer"],
        "eve": ["ok", "no_answer"],
        "fay": ["inverse", "ok"],
    }
    assert rep.results[("eve", "ex3_2b")].stopped == "crash"
    assert "kernel died" in rep.stopped["eve"]


def test_html_page(graded):
    root, *_ = graded
    page = (root / "reports" / "rot1.html").read_text()
    images = re.findall(r'<img alt="([^"]+)" src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    assert [alt for alt, _ in images] == [
        "heat map of exercises and codes",
        "histogram of the scores",
    ]
    for _, data in images:
        assert base64.b64decode(data).startswith(b"\x89PNG\r\n\x1a\n")
    assert 'src="http' not in page and "<script" not in page  # self-contained, no scripts
    assert "ex3_2a: 33 % inverse, 17 % degrees, 17 % no_answer" in page
    # the codes explained with rotkit.grading.feedback.CODES
    assert html.escape(report.CODES["wrong_order"]) in page
    assert html.escape(report.CODES["degrees"]) in page
    # the per-student table: bob's row
    bob = re.search(r"<tr><td>bob</td>.*?</tr>", page).group(0)
    assert ">inverse<" in bob and ">wrong_order<" in bob
    # the diagnosis in words (an instructor's page), never the expected matrix or the tests
    assert "SECRET" not in page


def test_csv_rows(graded):
    root, *_ = graded
    with open(root / "reports" / "rot1.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["student", "exercise", "points", "max", "code"]
    assert len(rows) == 12
    by = {(r["student"], r["exercise"]): (r["points"], r["max"], r["code"]) for r in rows}
    assert by[("bob", "ex3_2a")] == ("0", "1", "inverse")
    assert by[("bob", "ex3_2b")] == ("0", "2", "wrong_order")
    assert by[("cat", "ex3_2a")] == ("0", "1", "degrees")
    assert by[("cat", "ex3_2b")] == ("2", "2", "ok")
    assert by[("eve", "ex3_2b")] == ("0", "2", "no_answer")


def test_rerun_is_idempotent_and_cli(graded, capsys):
    root, cfg, *_ = graded
    folder = root / "reports"
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    assert cli.main(["--root", str(root), "report"]) == 0
    assert "rot1.html" in capsys.readouterr().out
    assert cli.main(["--root", str(root), "report", "rot1"]) == 0
    after = {p.name: p.read_bytes() for p in folder.iterdir()}
    assert after == before  # the same bytes, no stray temporary files


def test_grade_summary_points_to_the_report(graded):
    _, _, result, _ = graded
    text = pipeline.format_summary(result["summary"])
    assert "misconceptions: make report → reports/rot1.html" in text


# --- a class written straight into a gradebook and autograded records --------------------


def _verdict_cell(gid, points, verdicts):
    cell = nbformat.v4.new_code_cell("grade(...)")
    cell.metadata["nbgrader"] = {"grade": True, "grade_id": gid, "points": points,
                                 "locked": True, "solution": False}  # fmt: skip
    cell.metadata["rotkit"] = {"verdicts": verdicts}
    return cell


def _v(exercise, code, message=""):
    return {"exercise": exercise, "passed": code == "ok", "code": code,
            "message": message or f"{code} message"}  # fmt: skip


# student -> (cell -> verdicts, aborted, keep the autograded notebook)
WRITTEN = {
    "s1": ({"c1": [_v("ex3_2a", "ok")], "c2": [_v("ex3_2b", "ok"), _v("ex3_3a", "ok")]}, None),
    "s2": (
        {
            "c1": [_v("ex3_2a", "other_variant")],
            "c2": [_v("ex3_2b", "ok"), _v("ex3_3a", "wrong_order")],
        },
        None,
    ),  # fmt: skip
    "s3": (
        {
            "c1": [_v("ex3_2a", "not_numeric", "no answer yet: the answer is still None")],
            "c2": [_v("ex3_2b", "no_identity"), _v("ex3_3a", "no_identity")],
        },
        None,
    ),  # fmt: skip
    "s4": (
        {
            "c1": [_v("ex3_2a", "ok")],
            "c2": [
                _v(
                    "ex3_2b",
                    "no_answer",
                    "No answer reached the grader: this cell did not "
                    "finish: the notebook ran longer than 900 s.",
                ),
                _v(
                    "ex3_3a",
                    "no_answer",
                    "No answer reached the grader: this cell was not "
                    "run: the notebook ran longer than 900 s (at an earlier cell).",
                ),
            ],
        },
        {"cell_index": 1, "reason": "the notebook ran longer than 900 s"},
    ),  # fmt: skip
    # the autograded notebook lost: the record's codes stand in
    "s5": (
        {"c1": [_v("ex3_2a", "inverse")], "c2": [_v("ex3_2b", "ok"), _v("ex3_3a", "ok")]},
        None,
    ),  # fmt: skip
}
POINTS = {"c1": 1.0, "c2": 3.0}


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    root = tmp_path_factory.mktemp("report-written")
    cfg = course.load_config(root)
    cd = course.coursedir(cfg)
    with course.gradebook(cd) as gb:
        gb.update_or_create_assignment("hw")
        gb.add_notebook("nb", "hw")
        for gid, pts in POINTS.items():
            gb.add_grade_cell(gid, "nb", "hw", max_score=pts, cell_type="code")
        for s, (cells, aborted) in WRITTEN.items():
            gb.add_student(s)
            gb.add_submission("hw", s)
            for gid, verdicts in cells.items():
                g = gb.find_grade(gid, "nb", "hw", s)
                g.auto_score = POINTS[gid] if all(v["passed"] for v in verdicts) else 0
            gb.db.commit()
            folder = submissions.autograded_dir(cd, s, "hw")
            folder.mkdir(parents=True)
            nb = nbformat.v4.new_notebook(
                cells=[_verdict_cell(g, POINTS[g], v) for g, v in cells.items()]
            )
            if s != "s5":
                nbformat.write(nb, str(folder / "nb.ipynb"))
            codes = {v["exercise"]: v["code"] for vs in cells.values() for v in vs}
            state = {"assignment": "hw", "student": s, "notebooks": {"nb": {
                "score": 0, "max_score": 4, "notes": [], "aborted": aborted, "codes": codes,
                "identity": []}}}  # fmt: skip
            (folder / submissions.STATE).write_text(json.dumps(state))
    return root, cd


def test_written_class(written):
    root, cd = written
    rep = report.collect(cd, "hw")
    # catalog order (ex3_2a, ex3_2b, ex3_3a are catalog exercises of "rotations")
    assert rep.exercises == ["ex3_2a", "ex3_2b", "ex3_3a"]
    a, b, c = rep.stats
    assert a.other_variant == 1 and {k: n for k, n, _, _ in a.codes}["other_variant"] == 1
    # blank: the placeholder None (not_numeric "no answer yet"), no student id, no answer
    assert a.blank == pytest.approx(1 / 5)
    assert b.blank == pytest.approx(2 / 5) and c.blank == pytest.approx(2 / 5)
    assert (b.timeouts, c.timeouts, b.crashes) == (1, 1, 0)
    # two exercises in one cell of 3 points: split by the catalog's points (1 and 1)
    assert rep.results[("s1", "ex3_2b")].max == 1.5 and rep.results[("s1", "ex3_3a")].points == 1.5
    # s2's cell failed on ex3_3a only: the cell scored zero, ex3_2b passed but scored zero
    assert (rep.results[("s2", "ex3_2b")].code, rep.results[("s2", "ex3_2b")].points) == ("ok", 0)
    assert rep.results[("s2", "ex3_3a")].code == "wrong_order"
    # no autograded notebook: the grading record's codes
    assert rep.results[("s5", "ex3_2a")].code == "inverse"
    assert rep.results[("s5", "ex3_3a")].code == "ok"
    # the page and the CSV are written for it too
    ((_, page, table),) = report.report(course.load_config(root), ["hw"])
    assert page.read_text().count("data:image/png;base64,") == 2
    assert len(table.read_text().splitlines()) == 1 + 5 * 3
    text = page.read_text()
    assert "other_variant" in text and html.escape(report.CODES["other_variant"]) in text


def test_is_blank():
    assert report.is_blank("no_answer", "")
    assert report.is_blank("no_identity", "No student id yet")
    assert report.is_blank("not_numeric", "no answer yet: the answer is still None")
    assert not report.is_blank("not_numeric", "a string, not a number")
    assert not report.is_blank("inverse", "")


def test_nothing_graded_yet(tmp_path, capsys):
    assert report.report(course.load_config(tmp_path)) == []
    assert cli.main(["--root", str(tmp_path), "report"]) == 0
    assert "make grade first" in capsys.readouterr().out
    assert not (tmp_path / "gradebook.db").exists() and not (tmp_path / "reports").exists()
