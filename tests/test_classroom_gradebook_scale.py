"""The gradebook at class size, without timing anything: the SQL statements a
stage sends and the database connections it opens must not grow with the class, the
gradebook's score queries must use an index, and the faster export must be nbgrader's file.

Two synthetic classes of the fixture course (4 and 40 students, built by bulk inserts and
the writer, no kernels: ``class_gradebook.py``) are compared stage by stage. The timings at
10, 100 and 1,000 students are ``benchmarks/bench_gradebook.py``'s.
"""

from __future__ import annotations

import datetime
import sqlite3
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import class_gradebook as cg  # noqa: E402
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import course, gradebook, lms, progress, report  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

WRITTEN = 4  # submissions the writer writes in each class


class Counter:
    """SQL statements sent and DBAPI connections opened, by every engine of the process."""

    def __init__(self):
        from sqlalchemy import event
        from sqlalchemy.engine import Engine
        from sqlalchemy.pool import Pool

        self.statements = self.connections = 0
        self._listeners = [
            (Engine, "before_cursor_execute", self._statement),
            (Pool, "connect", self._connection),
        ]
        for target, name, fn in self._listeners:
            event.listen(target, name, fn)

    def _statement(self, *args, **kwargs):
        self.statements += 1

    def _connection(self, *args, **kwargs):
        self.connections += 1

    def close(self):
        from sqlalchemy import event

        for target, name, fn in self._listeners:
            event.remove(target, name, fn)

    def __call__(self, fn):
        """(statements, connections, value) of ``fn()``."""
        s0, c0 = self.statements, self.connections
        value = fn()
        return self.statements - s0, self.connections - c0, value


@pytest.fixture(scope="module")
def counter():
    c = Counter()
    yield c
    c.close()


def _class(root: Path, n: int, counter: Counter) -> dict:
    """A class of ``n``: the writer writes the first WRITTEN submissions of rot1, the others
    are bulk-inserted; then every reading stage, counted."""
    h.make_course(root)
    cfg = course.load_config(root)
    cd = course.coursedir(cfg)
    cg.fill(cd, n, WRITTEN, h.ASSIGNMENT)
    students = [cg.student_id(i) for i in range(WRITTEN)]
    cg.write_submissions(cd, students, h.ASSIGNMENT)
    writer = gradebook.GradebookWriter(cfg)
    per_submission, done = [], {}
    for i, s in enumerate(students):
        st, conn, job = counter(lambda s=s: writer.prepare(h.ASSIGNMENT, s))
        results = cg.synthetic_results(job, cfg, cg.kind_of(i))
        st2, conn2, fjob = counter(lambda job=job, results=results: writer.save(job, results))
        writer.mark_done(fjob)
        per_submission.append((st + st2, conn + conn2))
        done.setdefault(cg.kind_of(i), s)
    others = [(i, cg.student_id(i)) for i in range(WRITTEN, n)]
    cg.copy_records(cd, done, others, h.ASSIGNMENT)
    stages = {
        "export": counter(lambda: writer.export(str(root / "grades.csv"))),
        "lms": counter(lambda: lms.read_grades(cfg, h.ASSIGNMENT)),
        "report": counter(lambda: report.collect(cd, h.ASSIGNMENT)),
        "summary": counter(lambda: progress.summary(cd, [h.ASSIGNMENT])),
    }
    writer.close()
    return {"root": root, "cfg": cfg, "cd": cd, "n": n, "writer": per_submission,
            "stages": stages}  # fmt: skip


@pytest.fixture(scope="module")
def classes(tmp_path_factory, counter):
    return [_class(tmp_path_factory.mktemp(f"class{n}"), n, counter) for n in (4, 40)]


def test_reading_stages_send_as_many_statements_for_40_students_as_for_4(classes):
    small, large = classes
    for stage in ("export", "lms", "report", "summary"):
        s_small, s_large = small["stages"][stage][0], large["stages"][stage][0]
        assert s_large == s_small, (stage, s_small, s_large)
    # what they read is the whole class
    assert len(large["stages"]["lms"][2]) == 40
    assert len(large["stages"]["report"][2].students) == 40
    assert large["stages"]["summary"][2][0]["students"] == 40
    rows = (large["root"] / "grades.csv").read_text().splitlines()
    assert len(rows) == 1 + 40


def test_writer_statements_per_submission_do_not_grow_and_one_connection(classes):
    small, large = classes
    # the first submission opens the writer's connection (and the indexes' check its
    # own); the next ones open none, where nbgrader opens one per Gradebook (a dozen)
    for c in classes:
        assert c["writer"][0][1] <= 2, c["writer"]
        assert all(conn == 0 for _, conn in c["writer"][1:]), c["writer"]
    # the same statements for the same kind of submission, whatever the class's size
    assert [st for st, _ in small["writer"]] == [st for st, _ in large["writer"]]


def test_report_and_summary_of_the_written_class(classes):
    _, large = classes
    rep = large["stages"]["report"][2]
    assert rep.exercises == ["ex3_2a", "ex3_2b"]
    codes = {s: rep.results[(s, "ex3_2a")].code for s in rep.students}
    for i, s in enumerate(rep.students):
        assert codes[s] == {"right": "ok", "wrong": "inverse", "blank": "no_answer",
                            "other_variant": "other_variant"}[cg.kind_of(i)]  # fmt: skip
    assert rep.scores[cg.student_id(0)] == h.MAX_SCORE and rep.scores[cg.student_id(1)] == 0
    row = large["stages"]["summary"][2][0]
    assert row["other_variant"] == [cg.student_id(i) for i in range(40) if i % 4 == 3]
    assert row["max_score"] == h.MAX_SCORE


def _plan(db: str, statement: str, params) -> str:
    with sqlite3.connect(db) as con:
        rows = con.execute("EXPLAIN QUERY PLAN " + statement, params).fetchall()
    return "\n".join(r[-1] for r in rows)


def test_score_queries_use_an_index(classes):
    """nbgrader's submission score and late penalty are subqueries on grade.notebook_id and
    submitted_notebook.assignment_id, which nbgrader leaves unindexed: without the writer's
    indexes each one scans the whole table."""
    from sqlalchemy import event
    from sqlalchemy.engine import Engine

    _, large = classes
    cd = large["cd"]
    seen = []

    def keep(conn, cursor, statement, parameters, context, executemany):
        seen.append((statement, parameters))

    event.listen(Engine, "before_cursor_execute", keep)
    try:
        with course.gradebook(cd) as gb:
            sub = gb.find_submission(h.ASSIGNMENT, cg.student_id(0))
            seen.clear()
            assert sub.score == h.MAX_SCORE
            assert sub.late_submission_penalty == 0
    finally:
        event.remove(Engine, "before_cursor_execute", keep)
    db = cd.db_url[len("sqlite:///") :]
    plans = [_plan(db, st, p) for st, p in seen]
    assert len(plans) == 2, seen
    for plan in plans:
        assert "SCAN grade" not in plan and "SCAN submitted_notebook" not in plan, plan


def test_indexes_are_added_once_and_kept(tmp_path):
    cfg = course.load_config(tmp_path)
    cd = course.coursedir(cfg)
    assert gradebook.ensure_indexes(cd.db_url) is False  # no gradebook yet: nothing made
    assert not (tmp_path / "gradebook.db").exists()
    with course.gradebook(cd):
        pass
    assert gradebook.ensure_indexes(cd.db_url) is True
    assert gradebook.ensure_indexes(cd.db_url) is True  # again: nothing to do, no error
    with sqlite3.connect(tmp_path / "gradebook.db") as con:
        names = {r[0] for r in con.execute("select name from sqlite_master where type='index'")}
    assert {name for name, _, _ in gradebook.INDEXES} <= names


# --- the export is nbgrader's file, byte for byte -------------------------------------------


def nbgrader_csv(gb, to) -> str:
    from nbgrader.plugins import CsvExportPlugin

    CsvExportPlugin(to=str(to)).export(gb)
    return Path(to).read_bytes()


def test_export_is_nbgraders_csv(tmp_path):
    """Names missing or with commas, a due date, a late penalty, manual and extra credit,
    students without a submission, assignments without any: the same bytes as
    ``CsvExportPlugin``."""
    cfg = course.load_config(tmp_path)
    cd = course.coursedir(cfg)
    with course.gradebook(cd) as gb:
        due = datetime.datetime(2026, 11, 2, 23, 59)
        gb.update_or_create_assignment("hw1", duedate=due)
        gb.update_or_create_assignment("hw0")
        gb.update_or_create_assignment("hw2")  # nobody handed it in
        for a, cells in (("hw1", {"c1": 1.0, "c2": 2.5}), ("hw0", {"c1": 3.0})):
            gb.add_notebook("nb", a)
            for name, pts in cells.items():
                gb.add_grade_cell(name, "nb", a, max_score=pts, cell_type="code")
        gb.add_student("ann", first_name="Ann", last_name="Zed", email="ann@example.org")
        gb.add_student("bob")
        gb.add_student("cat", first_name="Cat", last_name="Ab, Cd")
        gb.add_student("dan", first_name="Dan", last_name="Zed")
        gb.add_submission("hw1", "ann", timestamp="2026-11-03 10:00:00")
        gb.add_submission("hw1", "bob", timestamp="2026-11-01 09:30:15.250000")
        gb.add_submission("hw0", "cat")
        gb.add_submission("hw0", "dan")
        gb.find_grade("c1", "nb", "hw1", "ann").auto_score = 1.0
        gb.find_grade("c2", "nb", "hw1", "ann").manual_score = 1.25
        gb.find_grade("c2", "nb", "hw1", "bob").auto_score = 2.5
        gb.find_grade("c2", "nb", "hw1", "bob").extra_credit = 0.5
        gb.find_grade("c1", "nb", "hw0", "cat").auto_score = 3.0
        gb.find_submission_notebook("nb", "hw1", "ann").late_submission_penalty = 0.75
        gb.find_submission_notebook("nb", "hw0", "dan").late_submission_penalty = 5.0
        gb.db.commit()
        expected = nbgrader_csv(gb, tmp_path / "nbgrader.csv")
    ours = gradebook.GradebookWriter(cfg).export(str(tmp_path / "ours.csv"))
    assert Path(ours).read_bytes() == expected
    assert expected.count(b"\n") == 1 + 3 * 4
