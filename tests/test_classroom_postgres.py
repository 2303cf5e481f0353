"""The whole class-grading workflow against a real PostgreSQL server started by the test.

The server runs as an unprivileged user (``postgres`` when the tests run as root, else the
current user) on a temporary data directory, listening on a Unix socket only, in a directory
closed to everyone else (so a student's kernel cannot reach the gradebook). Skipped, saying
why, where the PostgreSQL server binaries or psycopg2 are not installed.
"""

from __future__ import annotations

import pwd
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import class_gradebook as cg  # noqa: E402
import classroom_helpers as h  # noqa: E402
import postgres_server as pg  # noqa: E402

from rotkit.classroom import pipeline  # noqa: E402

#: Wall-clock seconds that only bound a hang (a test fails after them instead of hanging).
HANG = 600


@pytest.fixture(scope="module")
def postgres_server():
    bindir = pg.pg_bin()
    if bindir is None:
        pytest.skip("PostgreSQL server not installed (apt-get install postgresql)")
    pytest.importorskip("psycopg2", reason="psycopg2-binary not installed")
    user = pg.server_user()
    try:
        pwd.getpwnam(user)
    except KeyError:
        pytest.skip(f"no user {user!r} to run the PostgreSQL server as")
    server = pg.start_server(bindir, user)
    try:
        yield server
    finally:
        server.remove()


@pytest.fixture(scope="module")
def postgres_url(postgres_server):
    return postgres_server.url


def test_whole_workflow_on_postgresql(tmp_path, postgres_url):
    import sqlalchemy

    root = h.make_course(tmp_path / "course")
    (root / "gradebook.db").unlink()  # the release went to SQLite; grading must not
    expected = {"pg_right": 3, "pg_half": 1, "pg_junk": 0, "pg_loop": 1}
    h.submit(root, "pg_right", h.answered(root))
    h.submit(root, "pg_half", h.answered(root, b=h.WRONG_B))
    h.submit(root, "pg_junk", "{ not json")
    h.submit(root, "pg_loop", h.answered(root, b="import time\nwhile True:\n    time.sleep(1)"))
    opts = pipeline.Options(root=str(root), db_url=postgres_url, workers=2, progress=False)
    result = pipeline.grade(opts)
    assert not result["errors"]
    assert h.read_grades(root / "grades.csv") == expected
    for s in expected:
        assert (root / "feedback" / s / "rot1" / "rot1.html").exists()
    assert not (root / "gradebook.db").exists()  # nothing went to SQLite

    engine = sqlalchemy.create_engine(postgres_url)
    with engine.connect() as con:
        count = con.execute(sqlalchemy.text("select count(*) from grade")).scalar()
    assert count == 2 * len(expected)
    # a second grader's forced re-run: same grades, no duplicated rows
    again = pipeline.grade(
        pipeline.Options(root=str(root), db_url=postgres_url, workers=2, progress=False,
                         force=True, students=["pg_right", "pg_junk"])
    )  # fmt: skip
    assert again["graded"] == 2 and not again["errors"]
    assert h.read_grades(root / "grades.csv") == expected
    with engine.connect() as con:
        assert con.execute(sqlalchemy.text("select count(*) from grade")).scalar() == count
    engine.dispose()


def test_gradebook_gone_mid_run_clear_error_and_rerun_finishes(tmp_path, postgres_server):
    """The server stops (immediate shutdown) while the class is being graded: the run stops
    with a message that says so, and the next run, once the server is back, finishes."""
    import threading

    root = h.make_course(tmp_path / "course")
    (root / "gradebook.db").unlink()
    expected = {"gone_right": 3, "gone_half": 1, "gone_wrong": 0}
    h.submit(root, "gone_right", h.answered(root))
    h.submit(root, "gone_half", h.answered(root, b=h.WRONG_B))
    h.submit(root, "gone_wrong", h.answered(root, h.WRONG_A, h.WRONG_B))
    hold = tmp_path / "hold"
    overrides = h.hold_overrides(hold, allow=0)

    def stop_after_first_save():
        # the first feedback begun: one submission saved, the others still running (held
        # there until the server is stopped); HANG s only bound a hang
        end = time.monotonic() + HANG
        while h.started(hold) < 1 and time.monotonic() < end:
            time.sleep(0.1)
        postgres_server.stop()
        (hold / "hold").unlink()

    watcher = threading.Thread(target=stop_after_first_save, daemon=True)
    watcher.start()
    opts = pipeline.Options(root=str(root), db_url=postgres_server.url, workers=2,
                            progress=False, overrides=overrides)  # fmt: skip
    try:
        with pytest.raises(SystemExit) as err:
            pipeline.grade(opts)
    finally:
        watcher.join()
        postgres_server.start()
    message = str(err.value)
    assert "gradebook" in message and "again" in message, message
    assert "Traceback" not in message

    again = pipeline.grade(
        pipeline.Options(root=str(root), db_url=postgres_server.url, workers=2, progress=False)
    )
    assert not again["errors"]
    assert again["graded"] + again["skipped"] == len(expected)
    grades = h.read_grades(root / "grades.csv")  # the server also holds the other test's class
    assert {s: grades[s] for s in expected} == expected
    for s in expected:
        assert (root / "feedback" / s / "rot1" / "rot1.html").exists()


def test_class_records_on_postgresql(tmp_path, postgres_server):
    """A class of 30 on PostgreSQL (bulk-inserted, two submissions written by the writer):
    the indexes are made, grades.csv is nbgrader's file, the report and the summary read
    the whole class."""
    import sqlalchemy
    from nbgrader.plugins import CsvExportPlugin

    from rotkit.classroom import course, gradebook, progress, report

    url = postgres_server.createdb("records")
    root = h.make_course(tmp_path / "course")
    cfg = course.load_config(root, url)
    course.register(cfg, [h.ASSIGNMENT])
    cd = course.coursedir(cfg)
    cg.fill(cd, 30, 2, h.ASSIGNMENT)
    cg.write_submissions(cd, [cg.student_id(0), cg.student_id(1)], h.ASSIGNMENT)
    writer = gradebook.GradebookWriter(cfg)
    for i in (0, 1):
        job = writer.prepare(h.ASSIGNMENT, cg.student_id(i))
        writer.mark_done(writer.save(job, cg.synthetic_results(job, cfg, cg.kind_of(i))))
    cg.copy_records(cd, {"right": cg.student_id(0), "wrong": cg.student_id(1),
                         "blank": cg.student_id(1), "other_variant": cg.student_id(1)},
                    [(i, cg.student_id(i)) for i in range(2, 30)], h.ASSIGNMENT)  # fmt: skip
    ours = writer.export(str(tmp_path / "ours.csv"))
    writer.close()
    with course.gradebook(cd) as gb:
        CsvExportPlugin(to=str(tmp_path / "nbgrader.csv")).export(gb)
    assert Path(ours).read_bytes() == (tmp_path / "nbgrader.csv").read_bytes()
    rep = report.collect(cd, h.ASSIGNMENT)
    assert len(rep.students) == 30
    assert rep.scores[cg.student_id(0)] == h.MAX_SCORE and rep.scores[cg.student_id(1)] == 0
    assert progress.summary(cd, [h.ASSIGNMENT])[0]["students"] == 30
    engine = sqlalchemy.create_engine(url)
    with engine.connect() as con:
        names = set(con.execute(sqlalchemy.text("select indexname from pg_indexes")).scalars())
    engine.dispose()
    assert {name for name, _, _ in gradebook.INDEXES} <= names
