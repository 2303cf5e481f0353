"""`make collect`: an LMS zip (one file per student) into submitted/<student>/<assignment>/."""

from __future__ import annotations

import sys
import zipfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import collect, course  # noqa: E402
from rotkit.classroom.submissions import read_submission  # noqa: E402


def test_collect_lms_zip(tmp_path):
    root = h.make_course(tmp_path / "course")
    text = (root / "notebooks" / "rot1" / "rot1.ipynb").read_text()
    zpath = tmp_path / "download.zip"
    with zipfile.ZipFile(zpath, "w") as z:
        z.writestr("doejane_12345_678901_rot1.ipynb", text)  # Canvas
        z.writestr("smithbob_LATE_222_333_rot1-1.ipynb", text)  # Canvas, resubmitted
        z.writestr("Ann Lee_777_assignsubmission_file_/rot1.ipynb", text)  # Moodle
    done = collect.collect(course.load_config(root), str(zpath), "rot1")
    assert sorted(s for s, _ in done) == ["annlee", "doejane", "smithbob"]
    for s, _ in done:
        d = root / "submitted" / s / "rot1"
        assert (d / "rot1.ipynb").read_text() == text
        assert (d / "timestamp.txt").read_text().strip()


def test_read_submission_never_raises(tmp_path):
    cases = {
        "missing": None,
        "binary": b"\x00\xff\xfe",
        "not_json": b"{ nope",
        "list": b"[1, 2]",
        "bad_cells": b'{"cells": [{"cell_type": "code", "source": 3}, 7], "metadata": {}}',
    }
    for name, data in cases.items():
        path = tmp_path / f"{name}.ipynb"
        if data is not None:
            path.write_bytes(data)
        notes = []
        nb, run = read_submission(path, notes)
        assert notes, name
        assert isinstance(nb.cells, list)
