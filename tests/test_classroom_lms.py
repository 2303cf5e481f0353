"""Moodle and Canvas downloads → submitted/, and the grades and feedback files going back.

The zips are built here in each LMS's own naming (see rotkit/classroom/lms.py for where each
format comes from); the rosters and the expected upload files are fixtures in
tests/fixtures/classroom/lms/, written in the LMS's documented layout.
"""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from rotkit.classroom import __main__ as cli
from rotkit.classroom import collect, course, lms

FIXTURES = Path(__file__).parent / "fixtures" / "classroom"
LMS_FIX = FIXTURES / "lms"
WORKSHEET = LMS_FIX / "moodle_worksheet_rot1.csv"
GRADEBOOK = LMS_FIX / "canvas_gradebook.csv"

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")


def _course(tmp_path) -> Path:
    """A course with the fixture assignment rot1 (one notebook), nothing released."""
    root = tmp_path / "course"
    root.mkdir()
    shutil.copy(FIXTURES / "nbgrader_config.py", root)
    shutil.copytree(FIXTURES / "source", root / "solutions")
    return root


def _zip(path, members) -> Path:
    """members: (name, text, date_time) — the date is the zip entry's, as the LMS wrote it."""
    with zipfile.ZipFile(path, "w") as z:
        for name, text, when in members:
            z.writestr(zipfile.ZipInfo(name, date_time=when), text)
    return path


def _nb(tag: str) -> str:
    return json.dumps({"cells": [], "metadata": {"tag": tag}, "nbformat": 4, "nbformat_minor": 5})


EARLY, LATE = (2026, 12, 14, 20, 0, 0), (2026, 12, 14, 21, 30, 0)


def _submitted(root, student, notebook="rot1"):
    return (root / "submitted" / student / "rot1" / f"{notebook}.ipynb").read_text()


# --------------------------------------------------------------------------- names


def test_member_names_of_each_lms():
    m = lms.parse_member("Élodie Dupré_1043_assignsubmission_file_/rotations.ipynb")
    assert (m.lms, m.lms_id, m.name, m.filename) == (
        lms.MOODLE,
        "1043",
        "Élodie Dupré",
        "rotations.ipynb",
    )
    # file-prefix layout (download not in folders), Moodle >= 4.1 folders without the "_"
    m = lms.parse_member("Ann Lee_7_assignsubmission_file_rot1.ipynb")
    assert (m.lms_id, m.filename) == ("7", "rot1.ipynb")
    m = lms.parse_member("Ann Lee_7_assignsubmission_file/sub/rot1.ipynb")
    assert (m.lms_id, m.filename) == ("7", "sub/rot1.ipynb")
    m = lms.parse_member("Ann Lee_7_assignsubmission_onlinetext_/onlinetext.html")
    assert m.plugin == "onlinetext"
    # Canvas: <lastfirst>[_late]_<user id>_<file id>_<name>
    m = lms.parse_member("dupréélodie_late_4711_90210_rotations-1.ipynb")
    assert (m.lms, m.lms_id, m.late, m.filename, m.order) == (
        lms.CANVAS,
        "4711",
        True,
        "rotations-1.ipynb",
        (90210,),
    )
    assert lms.parse_member("smithbob_LATE_222_333_rot1.ipynb").late
    assert lms.parse_member("alice.ipynb") is None
    assert lms.detect(["Ann Lee_7_assignsubmission_file_/a.ipynb", "x.txt", "y/"]) is None
    assert lms.detect(["Ann Lee_7_assignsubmission_file_/a.ipynb", "B_8_assignsubmission_file_/a"])


def test_rosters_give_lms_ids_and_course_ids():
    r = lms.read_roster(WORKSHEET)
    assert r.lms == lms.MOODLE and r.id_column == "Email address"
    assert [(s.lms_id, s.course_id, s.name) for s in r.students] == [
        ("1043", "e.dupre", "Élodie Dupré"),
        ("1044", "ann.lee", "Ann Lee"),
        ("1045", "alee", "Ann Lee"),
        ("1046", "bob.smith", "Bob Smith"),
    ]
    c = lms.read_roster(GRADEBOOK)
    assert c.lms == lms.CANVAS and c.id_column == "SIS Login ID"
    assert [(s.lms_id, s.course_id) for s in c.students] == [
        ("4711", "edupre"),
        ("4712", "alee1"),
        ("4713", "alee2"),
        ("4714", "bsmith"),
    ]
    # a column the instructor chooses; letters of any script are kept
    by_name = lms.read_roster(GRADEBOOK, id_column="SIS User ID")
    assert by_name.students[0].course_id == "S1043"
    with pytest.raises(SystemExit, match="both have the course id"):
        lms.read_roster(WORKSHEET, id_column="Full name")  # two Ann Lee: never merged
    with pytest.raises(SystemExit, match="is a canvas export"):
        lms.read_roster(GRADEBOOK, lms.MOODLE)


# --------------------------------------------------------------------------- collect


def test_moodle_folder_layout_with_roster(tmp_path):
    root = _course(tmp_path)
    zpath = _zip(
        tmp_path / "rot1-download.zip",
        [
            ("Élodie Dupré_1043_assignsubmission_file_/rot1.ipynb", _nb("elodie"), EARLY),
            ("Ann Lee_1044_assignsubmission_file/rot1.ipynb", _nb("ann-1044"), EARLY),
            ("Ann Lee_1045_assignsubmission_file_/rot1.ipynb", _nb("ann-1045-new"), LATE),
            ("Ann Lee_1045_assignsubmission_file_/old/rot1.ipynb", _nb("ann-1045-old"), EARLY),
            ("Ann Lee_1045_assignsubmission_onlinetext_/onlinetext.html", "<p>hi</p>", EARLY),
            ("Zoé Martin_1099_assignsubmission_file_/rot1.ipynb", _nb("zoe"), EARLY),
            ("readme.txt", "not from Moodle", EARLY),
        ],
    )
    done = collect.collect(course.load_config(root), str(zpath), "rot1", roster=str(WORKSHEET))
    assert sorted(s for s, _ in done) == ["alee", "ann.lee", "e.dupre"]
    # same-name students stay apart, matched by participant number; the latest file wins
    assert "elodie" in _submitted(root, "e.dupre")
    assert "ann-1044" in _submitted(root, "ann.lee")
    assert "ann-1045-new" in _submitted(root, "alee")
    assert (root / "submitted" / "alee" / "rot1" / "timestamp.txt").read_text().strip()
    problems = "\n".join(done.problems)
    assert "Zoé Martin (participant 1099) is not in the roster" in problems
    assert "onlinetext.html: not a notebook" in problems
    assert "readme.txt: not named as in a moodle download" in problems
    notes = "\n".join(done.notes)
    assert "alee: 2 files for rot1.ipynb, the latest kept: " in notes
    assert "old/rot1.ipynb" in notes.split("not collected:")[1]
    assert "bob.smith (Bob Smith): no submission" in notes


def test_moodle_file_prefix_layout_and_cli_summary(tmp_path, capsys):
    root = _course(tmp_path)
    zpath = _zip(
        tmp_path / "download.zip",
        [
            ("Élodie Dupré_1043_assignsubmission_file_rot1.ipynb", _nb("e"), EARLY),
            ("Ann Lee_1045_assignsubmission_file_rot1.ipynb", _nb("a1"), EARLY),
            ("Ann Lee_1045_assignsubmission_file_rot1-1.ipynb", _nb("a2"), LATE),
        ],
    )
    rc = cli.main(["--root", str(root), "collect", str(zpath), "--roster", str(WORKSHEET)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "a2" in _submitted(root, "alee")
    assert "note: alee: 2 files for rot1.ipynb, the latest kept" in out
    assert "2 files collected for 2 students" in out


def test_canvas_naming_with_late_and_roster(tmp_path, capsys):
    root = _course(tmp_path)
    zpath = _zip(
        tmp_path / "submissions.zip",
        [
            ("dupréélodie_4711_90001_rot1.ipynb", _nb("elodie"), EARLY),
            ("leeann_late_4712_90002_rot1.ipynb", _nb("ann-4712"), EARLY),
            ("leeann_4713_90003_rot1.ipynb", _nb("ann-4713-old"), EARLY),
            ("leeann_4713_90004_rot1-1.ipynb", _nb("ann-4713-new"), EARLY),
            ("somebody_4799_90005_rot1.ipynb", _nb("stranger"), EARLY),
        ],
    )
    args = ["--root", str(root), "collect", str(zpath), "--roster", str(GRADEBOOK)]
    rc = cli.main(args)
    out = capsys.readouterr().out
    assert rc == 1, out  # a file left out: said, and the exit status says it too
    assert "NOT COLLECTED: somebody_4799_90005_rot1.ipynb: somebody (user id 4799)" in out
    assert "elodie" in _submitted(root, "edupre")
    assert "ann-4712" in _submitted(root, "alee1")
    assert "ann-4713-new" in _submitted(root, "alee2")  # same zip time: the later file id
    assert "note: alee1: rot1.ipynb marked late by the LMS" in out
    assert "note: alee2: 2 files for rot1.ipynb" in out


def test_without_roster_accents_kept_and_same_names_not_merged(tmp_path):
    root = _course(tmp_path)
    zpath = _zip(
        tmp_path / "download.zip",
        [
            ("Élodie Dupré_1043_assignsubmission_file_/rot1.ipynb", _nb("e"), EARLY),
            ("Ann Lee_1044_assignsubmission_file_/rot1.ipynb", _nb("a1"), EARLY),
            ("Ann Lee_1045_assignsubmission_file_/rot1.ipynb", _nb("a2"), EARLY),
        ],
    )
    done = collect.collect(course.load_config(root), str(zpath), "rot1")
    assert sorted(s for s, _ in done) == ["annlee", "annlee-1045", "élodiedupré"]
    assert any("without ROSTER=" in n for n in done.notes)


# --------------------------------------------------------------------------- going back

GRADES = {
    "e.dupre": lms.Grade(3.0, 3.0, {"rot1": (3.0, 3.0)}),
    "ann.lee": lms.Grade(1.5, 3.0, {"rot1": (1.5, 3.0)}),
    "alee": lms.Grade(0.0, 3.0, {"rot1": (0.0, 3.0)}),
    "ghost": lms.Grade(2.0, 3.0, {}),
}


def test_moodle_worksheet_matches_the_fixture(tmp_path):
    roster = lms.read_roster(WORKSHEET)
    r = lms.moodle_worksheet(roster, "rot1", GRADES, tmp_path / "upload.csv")
    text = Path(r["path"]).read_text(encoding="utf-8")
    assert text == (LMS_FIX / "moodle_worksheet_rot1_upload.csv").read_text(encoding="utf-8")
    rows = list(csv.DictReader(text.splitlines()))
    assert list(rows[0])[:5] == ["Identifier", "Full name", "Email address", "Status", "Grade"]
    assert rows[0]["Identifier"] == "Participant 1043"
    assert rows[0]["Grade"] == "10.00"  # 3/3 on the worksheet's maximum grade of 10
    assert rows[1]["Grade"] == "5.00"
    assert rows[3]["Grade"] == ""  # no submission: left empty, Moodle skips it
    assert rows[0]["Last modified (grade)"] == "-"
    assert r["not_in_roster"] == ["ghost"] and r["ungraded"] == ["bob.smith"]


def test_canvas_import_csv_matches_the_fixture(tmp_path):
    roster = lms.read_roster(GRADEBOOK)
    grades = {
        "rot1": {
            "edupre": lms.Grade(3.0, 3.0),
            "alee1": lms.Grade(1.5, 3.0),
            "alee2": lms.Grade(0.0, 3.0),
        },
        "quaternions": {"edupre": lms.Grade(20.0, 20.0)},
    }
    r = lms.canvas_csv(roster, grades, tmp_path / "canvas.csv")
    text = Path(r["path"]).read_text(encoding="utf-8")
    assert text == (LMS_FIX / "canvas_import.csv").read_text(encoding="utf-8")
    rows = list(csv.reader(text.splitlines()))
    assert rows[0] == [*lms.CANVAS_STUDENT_COLUMNS, "rot1 (5501)", "quaternions"]
    assert rows[1][0] == "    Points Possible" and rows[1][5:] == ["3.00", "20"]
    assert rows[2][:2] == ["Dupré, Élodie", "4711"] and rows[2][5] == "3"
    assert r["columns"] == {"rot1": "rot1 (5501)", "quaternions": "quaternions"}


def test_moodle_feedback_zip_layout(tmp_path):
    roster = lms.read_roster(WORKSHEET)
    for student in ("e.dupre", "alee"):
        d = tmp_path / "feedback" / student / "rot1"
        d.mkdir(parents=True)
        (d / "rot1.html").write_text(f"<p>{student}</p>")
    r = lms.moodle_feedback_zip(
        roster, tmp_path / "feedback" / "{student}" / "rot1", tmp_path / "fb.zip"
    )
    with zipfile.ZipFile(r["path"]) as z:
        names = sorted(z.namelist())
        assert z.read("Ann Lee_1045_assignsubmission_file_/rot1.html") == b"<p>alee</p>"
    assert names == [
        "Ann Lee_1045_assignsubmission_file_/rot1.html",
        "Élodie Dupré_1043_assignsubmission_file_/rot1.html",
    ]
    # what Moodle's importer reads out of each name: the participant number, the plugin
    for n in names:
        m = lms.parse_member(n, lms.MOODLE)
        assert m.lms_id in {"1043", "1045"} and m.plugin == "file" and m.filename == "rot1.html"
    assert r["no_feedback"] == ["ann.lee", "bob.smith"]


# --------------------------------------------------------------------------- the real course


def test_lms_download_to_upload_files_end_to_end(tmp_path):
    """Two Moodle downloads of the real course (the solutions for Élodie, the blank release
    for Ann) → collect → ``python -m rotkit.classroom grade`` → the worksheets and feedback
    zips to upload; the same students' Canvas downloads collect to the same files, and the
    Canvas import CSV carries the same grades."""
    from tests.notebooks import RELEASE, ROOT, SOLUTIONS

    root = tmp_path / "course"
    root.mkdir()
    shutil.copy(ROOT / "nbgrader_config.py", root)
    shutil.copytree(SOLUTIONS, root / "solutions")
    shutil.copytree(RELEASE, root / "notebooks")
    header = (
        'Identifier,"Full name","Email address",Status,Grade,"Maximum grade",'
        '"Grade can be changed","Last modified (submission)","Last modified (grade)",'
        '"Feedback comments"\n'
    )
    # participant numbers are per assignment in Moodle
    numbers = {"rotations": (311, 312), "quaternions": (421, 422)}
    for assignment, (pe, pa) in numbers.items():
        sheet = root.parent / f"Grades-ROT101-{assignment}-77.csv"
        sheet.write_text(
            header
            + f'"Participant {pe}","Élodie Dupré",e.dupre@uni.example,"Submitted for grading",'
            ',20.00,Yes,"Monday, 14 December 2026, 9:12 PM",-,\n'
            + f'"Participant {pa}","Ann Lee",ann.lee@uni.example,"Submitted for grading",'
            ',20.00,Yes,"Monday, 14 December 2026, 9:13 PM",-,\n',
            encoding="utf-8",
        )
        members = []
        for pid, name, folder in ((pe, "Élodie Dupré", SOLUTIONS), (pa, "Ann Lee", RELEASE)):
            for nb in sorted((folder / assignment).glob("*.ipynb")):
                members.append(
                    (f"{name}_{pid}_assignsubmission_file_/{nb.name}", nb.read_text(), EARLY)
                )
        zpath = _zip(root.parent / f"ROT101-{assignment}-77.zip", members)
        assert cli.main(["--root", str(root), "collect", str(zpath), "--roster", str(sheet)]) == 0

    # Canvas: one gradebook export, a submissions zip per assignment, user ids 5001/5002
    gradebook = root.parent / "2026-12-14T2200_Grades-ROT101.csv"
    gradebook.write_text(
        "Student,ID,SIS User ID,SIS Login ID,Section,Rotations (9101),Quaternions (9102)\n"
        "    Points Possible,,,,,20.00,20.00\n"
        '"Dupré, Élodie",5001,,e.dupre@uni.example,ROT101,,\n'
        '"Lee, Ann",5002,,ann.lee@uni.example,ROT101,,\n',
        encoding="utf-8",
    )
    canvas_root = tmp_path / "canvas-course"
    canvas_root.mkdir()
    shutil.copy(ROOT / "nbgrader_config.py", canvas_root)
    shutil.copytree(SOLUTIONS, canvas_root / "solutions")
    for k, assignment in enumerate(numbers):
        members = [
            (f"{prefix}_{uid}_{7000 + 10 * k + i}_{nb.name}", nb.read_text(), EARLY)
            for uid, prefix, folder in (
                ("5001", "dupréélodie", SOLUTIONS),
                ("5002", "leeann_late", RELEASE),
            )
            for i, nb in enumerate(sorted((folder / assignment).glob("*.ipynb")))
        ]
        zpath = _zip(tmp_path / f"rot101-{assignment}-submissions.zip", members)
        args = ["--root", str(canvas_root), "collect", str(zpath), assignment]
        assert cli.main([*args, "--roster", str(gradebook)]) == 0
    for path in (canvas_root / "submitted").rglob("*.ipynb"):
        rel = path.relative_to(canvas_root)
        assert path.read_text() == (root / rel).read_text(), rel

    run = subprocess.run(
        [sys.executable, "-m", "rotkit.classroom", "--root", str(root), "grade", "-j", "2"],
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert run.returncode == 0, run.stdout + run.stderr

    for assignment in numbers:
        sheet = root.parent / f"Grades-ROT101-{assignment}-77.csv"
        out = root / f"up-{assignment}.csv"
        args = ["--root", str(root), "export", "--lms", "moodle", "--roster", str(sheet)]
        assert cli.main([*args, "--to", str(out)]) == 0  # assignment told by the file name
        rows = {r["Identifier"]: r for r in csv.DictReader(out.open(encoding="utf-8"))}
        pe, pa = numbers[assignment]
        assert rows[f"Participant {pe}"]["Grade"] == "20.00"
        assert rows[f"Participant {pa}"]["Grade"] == "0.00"
        assert "Autograded" in rows[f"Participant {pe}"]["Feedback comments"]
        fb = root / f"fb-{assignment}.zip"
        args = ["--root", str(root), "feedback-zip", "--roster", str(sheet), "--to", str(fb)]
        assert cli.main(args) == 0
        with zipfile.ZipFile(fb) as z:
            names = z.namelist()
        assert f"Élodie Dupré_{pe}_assignsubmission_file_/" in "".join(names)
        assert len(names) == 2 * len(list((SOLUTIONS / assignment).glob("*.ipynb")))

    out = root / "canvas.csv"
    args = ["--root", str(root), "export", "--lms", "canvas", "--roster", str(gradebook)]
    assert cli.main([*args, "--to", str(out)]) == 0
    rows = list(csv.reader(out.open(encoding="utf-8")))
    assert rows[0][5:] == ["Quaternions (9102)", "Rotations (9101)"]
    assert rows[1][5:] == ["20.00", "20.00"]
    assert rows[2][:2] == ["Dupré, Élodie", "5001"] and rows[2][5:] == ["20", "20"]
    assert rows[3][1] == "5002" and rows[3][5:] == ["0", "0"]
