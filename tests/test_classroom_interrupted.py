"""`make grade` interrupted (kill -9 mid-class) and started twice at once.

One run (a subprocess, its own process group) is held in its feedback step after one
submission is completely done and a second one's grade is saved; while it is held, a second
run on the same course must refuse, naming the first one's pid; then the first run is killed
with SIGKILL, and the next run must finish the class: nothing lost, nothing graded twice, no
half-written feedback left.

What the tests wait for is what they assert (files the run writes, the run's process); the
one wall-clock bound, :data:`HANG`, only turns a hang into a failure.
"""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

HELPERS = Path(__file__).parent / "fixtures" / "classroom"
sys.path.insert(0, str(HELPERS))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import pipeline  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

EXPECTED = {"k_right": 3, "k_half": 1, "k_empty": 0, "k_junk": 0}
#: Wall-clock seconds that only bound a hang (the held run takes well under a minute alone).
HANG = 600

RUN = """
import json, sys
sys.path.insert(0, {helpers!r})
from rotkit.classroom import pipeline
pipeline.grade(pipeline.Options(root={root!r}, workers=2, progress=False,
                                overrides=json.loads({overrides!r})))
"""


def _wait(predicate, timeout=HANG, what=""):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


def _done(root: Path) -> list[str]:
    """The students whose grading record (written with their feedback) exists."""
    return [
        s for s in EXPECTED if (root / "autograded" / s / "rot1" / ".rotkit-grading.json").exists()
    ]


@pytest.fixture(scope="module")
def held_run(tmp_path_factory):
    root = h.make_course(tmp_path_factory.mktemp("course"))
    h.submit(root, "k_right", h.answered(root))
    h.submit(root, "k_half", h.answered(root, b=h.WRONG_B))
    h.submit(root, "k_empty", h.release_nb(root))
    h.submit(root, "k_junk", "{ not json")
    hold = root.parent / "hold"
    overrides = h.hold_overrides(hold, allow=1)
    code = RUN.format(helpers=str(HELPERS), root=str(root), overrides=json.dumps(overrides))
    proc = subprocess.Popen([sys.executable, "-c", code], start_new_session=True)
    try:
        # one submission completely done, a second one's feedback begun (its grade saved).
        # Two feedback starts are not enough: the first one's record is written after its
        # feedback preprocessors, and a second worker can start its feedback before that.
        _wait(
            lambda: (h.started(hold) >= 2 and len(_done(root)) >= 1) or proc.poll() is not None,
            what="the held run",
        )
        assert proc.poll() is None, "the held run ended early"
        yield root, proc
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def test_second_run_refuses_and_names_the_first(held_run, monkeypatch):
    root, proc = held_run
    before = sorted(p.name for p in (root / "autograded").rglob("*"))
    graded = []  # what the second run would grade past the lock: nothing, it is refused there
    monkeypatch.setattr(pipeline, "_grade", lambda *args: graded.append(args))
    with pytest.raises(SystemExit) as err:
        pipeline.grade(pipeline.Options(root=str(root), workers=2, progress=False))
    assert graded == []  # refused at once: no worker, no kernel, nothing graded
    message = str(err.value)
    assert str(proc.pid) in message and "grading" in message.lower()
    assert sorted(p.name for p in (root / "autograded").rglob("*")) == before


def test_killed_run_is_finished_by_the_next(held_run):
    root, proc = held_run
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert len(_done(root)) == 1  # the one whose feedback was written
    result = pipeline.grade(pipeline.Options(root=str(root), workers=2, progress=False))
    assert not result["errors"]
    # the saved-but-no-feedback one is graded again, the done one is not graded twice
    assert result["skipped"] == 1 and result["graded"] == len(EXPECTED) - 1
    assert h.read_grades(root / "grades.csv") == EXPECTED
    for s in EXPECTED:
        folder = root / "feedback" / s
        assert [p.name for p in folder.iterdir()] == ["rot1"], s  # no half-written copy left
        html = (folder / "rot1" / "rot1.html").read_text()
        assert "Score:" in html and html.rstrip().endswith("</html>")
    db = sqlite3.connect(root / "gradebook.db")
    assert db.execute("select count(*) from submitted_assignment").fetchone()[0] == len(EXPECTED)
    assert db.execute("select count(*) from grade").fetchone()[0] == 2 * len(EXPECTED)
