"""Numbers frozen at release: a draw function changed after the release with a roster leaves
the released students' numbers, and so their scores, as they were; the student's kernel that
draws otherwise says so, and its graded cells tell the grader (a course problem)."""

from __future__ import annotations

import json
from collections import OrderedDict

import pytest

from rotkit.grading import identity, release_record, verdict
from rotkit.grading.catalog import assignment_ids, get
from rotkit.grading.i18n import _
from rotkit.grading.payload import make_payload

SALT = "frozen-numbers-test"
STUDENTS = ["100001", "234567", "345678"]
ASSIGNMENT = "rotations"
DRAWN = [i for i in assignment_ids(ASSIGNMENT) if get(i).draw is not None]
ANSWERED = [i for i in DRAWN if get(i).kind != "function"]


def _answer(ex, params):
    expected = ex.expected_for(params)
    return sorted(expected) if isinstance(expected, set) else expected


@pytest.fixture
def course(tmp_path, monkeypatch):
    """A course folder with the rotations assignment released for STUDENTS (its
    ``releases/rotations.json``); every scenario's recorded and cached numbers emptied for the
    test and restored after it."""
    for i in DRAWN:
        scenario = get(i).scenario
        monkeypatch.setattr(scenario, "frozen", {})
        monkeypatch.setattr(scenario, "_drawn", OrderedDict())
    monkeypatch.setattr(release_record, "_frozen_releases", {})
    (tmp_path / "releases").mkdir()
    record = release_record.frozen_record(ASSIGNMENT, STUDENTS, SALT)
    (tmp_path / "releases" / f"{ASSIGNMENT}.json").write_text(json.dumps(record))
    return tmp_path, record


def _change_every_draw(monkeypatch):
    """A "bug fix" in every draw function of the assignment: one more random number taken
    first, so every student's numbers change; the caches of the old numbers dropped."""
    for scenario in {id(get(i).scenario): get(i).scenario for i in DRAWN}.values():
        old = scenario.draw
        monkeypatch.setattr(scenario, "draw", lambda rng, old=old: (rng.random(), old(rng))[1])
        monkeypatch.setattr(scenario, "_drawn", OrderedDict())
    for i in DRAWN:
        get(i)._cache.clear()


def _scores(payloads):
    return {k: verdict(k[1], p, student=k[0], salt=SALT).points for k, p in payloads.items()}


def test_a_draw_changed_after_the_release_leaves_the_scores(course, monkeypatch):
    root, record = course
    payloads = {}
    for s in STUDENTS:
        for i in ANSWERED:
            ex = get(i)
            payloads[(s, i)] = make_payload(ex, ex.serialize(_answer(ex, ex.params_for(s, SALT))))
    before = _scores(payloads)
    assert all(v == get(i).points for (_s, i), v in before.items())

    _change_every_draw(monkeypatch)
    changed = _scores(payloads)
    # without the record the change costs the released students their points
    assert sum(changed[k] != before[k] for k in before) > len(before) // 2

    release_record.freeze_release(root, ASSIGNMENT)
    assert _scores(payloads) == before
    for s in STUDENTS:
        for i in DRAWN:
            assert release_record.encode(get(i).params_for(s, SALT)) == record["students"][s][i]


def test_the_grader_passes_the_recorded_numbers_to_the_kernel(course):
    from traitlets.config import Config

    from rotkit.classroom.preprocessors import variant_env

    root, record = course
    cfg = Config({"CourseDirectory": {"root": str(root)}, "RotkitCourse": {"salt": SALT}})
    env = variant_env(cfg, {"student": STUDENTS[1], "assignment": ASSIGNMENT})
    assert json.loads(env[release_record.FROZEN_ENV]) == record["students"][STUDENTS[1]]
    # a student the release did not record, an assignment without a record: the grader's own
    # draw, sent as data (the kernel draws nothing)
    for student, assignment in (("999999", ASSIGNMENT), (STUDENTS[1], "quaternions")):
        env = variant_env(cfg, {"student": student, "assignment": assignment})
        sent = json.loads(env[release_record.FROZEN_ENV])
        assert sent == {i: release_record.encode(get(i).params_for(student, SALT))
                        for i in assignment_ids(assignment)}  # fmt: skip


@pytest.fixture
def kernel_env(course, monkeypatch):
    root, record = course
    monkeypatch.setenv("ROTKIT_STUDENT", STUDENTS[0])
    monkeypatch.setenv("ROTKIT_SALT", SALT)
    monkeypatch.setenv(release_record.FROZEN_ENV, json.dumps(record["students"][STUDENTS[0]]))
    identity.forget()
    yield record
    identity.forget()


def test_the_kernel_that_draws_as_the_release_says_nothing(kernel_env):
    who = identity.me("")
    assert who.drew_otherwise == () and who.notes == ()


def test_the_kernel_that_draws_otherwise_says_so_and_uses_the_release(kernel_env, monkeypatch):
    from rotkit.grading import grade, params

    record = kernel_env
    _change_every_draw(monkeypatch)
    who = identity.me("")
    # (a draw may take its numbers from a small set: one more random number need not move it)
    assert len(who.drew_otherwise) > len(DRAWN) // 2 and set(who.drew_otherwise) <= set(DRAWN)
    shown = who._repr_markdown_()
    assert _(identity.DREW_OTHERWISE).split("(")[0].strip() in shown
    for i in DRAWN:
        assert release_record.encode(params(i)) == record["students"][STUDENTS[0]][i]
    # the graded cell tells the grader, which counts it as a course problem
    published = []
    monkeypatch.setattr("rotkit.grading.notebook.publish", lambda p, f: published.append(p))
    ex = get(ANSWERED[0])
    grade(ex.id, _answer(ex, params(ex.id)))
    assert published[0]["drew_otherwise"] == list(who.drew_otherwise)


def test_the_summary_counts_the_kernels_that_drew_otherwise():
    from rotkit.classroom import progress

    row = {
        "assignment": ASSIGNMENT, "students": 2, "max_score": 10, "mean": 5.0,
        "median": 5.0, "failures": 0, "failed": [], "drew_otherwise": ["100001", "234567"],
    }  # fmt: skip
    text = progress.format_summary([row])
    assert "2 submissions" in text and "rotkit" in text


@pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")  # nbgrader's own, as elsewhere
def test_make_grade_keeps_the_released_numbers(tmp_path):
    """End to end, through the grader and its sandboxed kernels: the release recorded numbers
    that today's rotkit no longer draws (a draw changed after it); the submissions made then
    type the statement's angles. Graded with the record: full marks, and the summary counts
    the kernels that drew otherwise as a course problem; without it: the points are lost."""
    import shutil
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
    import classroom_helpers as h

    from rotkit.classroom import course, pipeline
    from rotkit.classroom.settings import RotkitCourse

    with_record = h.make_course(tmp_path / "with")
    salt = RotkitCourse(config=course.load_config(with_record)).salt
    ex = get("ex3_2a")
    students = ["100001", "234567"]
    released = {}
    for s in students:
        old = ex.scenario.params_for(f"old-{s}", salt)  # what the release's rotkit drew
        assert old != ex.scenario.params_for(s, salt)
        released[s] = {i: release_record.encode(old) for i in ("ex3_2a", "ex3_2b")}
        deg = {k: round(float(old[k]) * 180 / 3.141592653589793) for k in ("alpha", "beta")}
        first = f'rot["{old["first"]}"](np.radians({deg["alpha"]}))'
        second = f'rot["{old["second"]}"](np.radians({deg["beta"]}))'
        prelude = "import numpy as np\n" + h.PRELUDE
        nb = h.answered(
            with_record,
            prelude + f"R_a = {second} @ {first}",
            prelude + f"R_b = {first} @ {second}",
        )
        h.submit(with_record, s, nb)
    without = tmp_path / "without"
    shutil.copytree(with_record, without)
    (with_record / "releases").mkdir()
    (with_record / "releases" / f"{h.ASSIGNMENT}.json").write_text(
        json.dumps({"salt": salt, "students": released})
    )
    for root in (with_record, without):
        pipeline.grade(pipeline.Options(root=str(root), workers=1, progress=False))
    kept = h.read_grades(with_record / "grades.csv")
    lost = h.read_grades(without / "grades.csv")
    assert all(kept[s] == h.MAX_SCORE for s in students), kept
    assert all(lost[s] < h.MAX_SCORE for s in students), lost
    from rotkit.classroom import progress
    from rotkit.classroom.course import coursedir

    (row,) = progress.summary(coursedir(course.load_config(with_record)), [h.ASSIGNMENT])
    assert row["drew_otherwise"] == students
    (row,) = progress.summary(coursedir(course.load_config(without)), [h.ASSIGNMENT])
    assert row["drew_otherwise"] == []


def test_the_reports_variant_families_are_the_released_numbers(course, monkeypatch):
    """``make report``'s item statistics file each student under the family of the numbers
    they were graded on: after a draw changed, the released ones (report calls
    ``freeze_release`` as the grader does), not today's draw."""
    from rotkit.classroom import items

    root, record = course
    families = [i for i in DRAWN if get(i).scenario.families is not None]
    released = {i: items.student_families(i, STUDENTS, SALT) for i in families}
    _change_every_draw(monkeypatch)
    changed = {i: items.student_families(i, STUDENTS, SALT) for i in families}
    assert changed != released  # the test can fail: today's draw files some students otherwise
    release_record.freeze_release(root, ASSIGNMENT)
    assert {i: items.student_families(i, STUDENTS, SALT) for i in families} == released
