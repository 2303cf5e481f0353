"""The classmates' index of a grading run, built once in the instructor's process and given to
every worker (issue 19 §1), with the same verdicts as a worker that builds its own.

:func:`rotkit.grading.classmates.share` builds the indexes of a run (from the numbers frozen at
release when there are: no draw), :func:`~rotkit.grading.classmates.install` puts them in a
worker; ``make grade`` does both (:func:`rotkit.classroom.jobs.classmates_index`, the pools'
initializers). The bytes are read in another process than the one that made them, whose
string hashes differ (``PYTHONHASHSEED``): the keys must not depend on them.
"""

from __future__ import annotations

import json
import os
import pickle
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from rotkit.grading import classmates, release_record, verdict
from rotkit.grading.catalog import get
from rotkit.grading.exercises import to_numbers
from rotkit.grading.scenario import Scenario
from rotkit.grading.student_objects import normalize_choice

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
CLASS = [f"{410000 + 97 * i:06d}" for i in range(30)]
#: a matrix, a quaternion (q ≡ −q), an axis/angle, a screw and two choices (sets of names)
EXERCISES = ("ex3_2a", "ex3_5", "ex_quat_to_axis_angle", "ex_screw", "ex_axial_vectors",
             "ex_gimbal_lock")  # fmt: skip


def _right(exercise, params):
    expected = exercise.expected_for(params)
    if exercise.kind == "choice":
        return sorted(normalize_choice(x) for x in expected)
    return to_numbers(expected)


def _payloads(salt: str) -> list[tuple[str, str, dict]]:
    """(exercise, student, payload): for CLASS[0], the own answer, every classmate's, the
    negated first classmate's (a quaternion's −q) and a wrong one."""
    out = []
    for exercise_id in EXERCISES:
        ex = get(exercise_id)
        me = CLASS[0]
        answers = [_right(ex, ex.params_for(other, salt)) for other in CLASS]
        if ex.kind in ("matrix", "quaternion"):
            answers.append((-np.asarray(answers[1])).tolist())
            answers.append((np.asarray(answers[0]) + 0.05).tolist())
        elif ex.kind == "choice":
            answers.append(["nothing", "at all"])
        for data in answers:
            out.append((exercise_id, me, {"exercise": exercise_id, "kind": ex.kind,
                                          "answer": data}))  # fmt: skip
    return out


def _plain(fb) -> list:
    return [fb.passed, fb.code, fb.message, fb.points, fb.fraction]


_JUDGE = textwrap.dedent(
    """
    import json, pickle, sys
    from rotkit.grading import classmates, verdict
    cases, salt, others = pickle.load(open(sys.argv[1], "rb"))
    installed = classmates.install(open(sys.argv[2], "rb").read())
    out = []
    for e, s, p in cases:
        fb = verdict(e, p, student=s, salt=salt, others=others)
        out.append([fb.passed, fb.code, fb.message, fb.points, fb.fraction])
    print(json.dumps({"installed": installed, "built": len(classmates._INDEXES),
                      "verdicts": out}))
    """
)
_SHARE = textwrap.dedent(
    """
    import pickle, sys
    from rotkit.grading import classmates
    ids, salt, others = pickle.load(open(sys.argv[1], "rb"))
    open(sys.argv[2], "wb").write(classmates.share([(ids, salt, others)]))
    """
)


def _python(code: str, *args, seed: str) -> str:
    env = dict(os.environ, PYTHONHASHSEED=seed)
    done = subprocess.run([sys.executable, "-c", code, *map(str, args)], env=env, cwd=ROOT,
                          capture_output=True, text=True, check=True)  # fmt: skip
    return done.stdout


def test_an_index_built_in_another_process_gives_the_same_verdicts(tmp_path):
    salt = "shared-index-processes"
    cases = _payloads(salt)
    classmates.forget()
    expected = [_plain(verdict(e, p, student=s, salt=salt, others=CLASS)) for e, s, p in cases]
    codes = {(e, v[1]) for (e, _s, _p), v in zip(cases, expected, strict=True)}
    for exercise_id in EXERCISES:  # every exercise has a classmate's answer to be found
        assert (exercise_id, "other_variant") in codes, exercise_id
    inputs, shared, judged = tmp_path / "inputs", tmp_path / "shared", tmp_path / "judged"
    inputs.write_bytes(pickle.dumps((list(EXERCISES), salt, CLASS)))
    _python(_SHARE, inputs, shared, seed="1")  # the instructor's process
    judged.write_bytes(pickle.dumps((cases, salt, CLASS)))
    out = json.loads(_python(_JUDGE, judged, shared, seed="2"))  # a worker's, other hashes
    assert out["installed"] == len(EXERCISES)
    assert out["built"] == 0  # no index built in the worker: every one was received
    assert out["verdicts"] == [list(v) for v in expected]


@pytest.fixture
def draws(monkeypatch):
    counted = {"draws": 0}
    draw = Scenario.draw_params

    def counting(self, rng):
        counted["draws"] += 1
        return draw(self, rng)

    monkeypatch.setattr(Scenario, "draw_params", counting)
    return counted


def test_the_index_of_frozen_numbers_draws_nothing(draws):
    salt = "shared-index-frozen"
    ids = [i for i in EXERCISES if get(i).draw is not None]
    recorded = {s: {i: get(i).params_for(s, salt) for i in ids} for s in CLASS}
    for i in ids:  # the draws forgotten: only the record knows the numbers
        get(i).scenario._drawn.clear()
    try:
        for student, params in recorded.items():
            release_record.freeze(params, student, salt)
        draws["draws"] = 0
        data = classmates.share([(ids, salt, CLASS)])
        assert draws["draws"] == 0
        classmates.forget()
        assert classmates.install(data) == len(ids)
        ex = get("ex3_5")
        theirs = _right(ex, recorded[CLASS[9]]["ex3_5"])
        fb = verdict("ex3_5", {"exercise": "ex3_5", "kind": ex.kind, "answer": theirs},
                     student=CLASS[0], salt=salt, others=CLASS)  # fmt: skip
        assert fb.code == "other_variant"
        assert len(classmates._INDEXES) == 0
    finally:
        for i in ids:
            for student in CLASS:
                get(i).scenario.frozen.pop((salt, student), None)
        classmates.forget()


def test_bytes_of_another_format_install_nothing():
    data = pickle.dumps({"format": classmates.SHARE_FORMAT + 1, "parts": []})
    assert classmates.install(data) == 0
    assert classmates.install(None) == 0


# --- make grade: the workers receive the index, and judge as if they had built it ------------


def recording_verdict(*args, **kwargs):
    """The trusted verdict, noting in ``$ROTKIT_TEST_INDEX_LOG`` how many indexes this worker
    built itself and how many it received."""
    fb = verdict(*args, **kwargs)
    with open(os.environ["ROTKIT_TEST_INDEX_LOG"], "a") as log:
        received = getattr(classmates, "_SHARED", ())
        log.write(json.dumps([len(classmates._INDEXES), len(received)]) + "\n")
    return fb


def _graded_verdicts(root: Path) -> dict:
    import nbformat

    out = {}
    for path in sorted(root.glob("autograded/*/*/*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        out[path.parts[-3]] = [c.metadata.get("rotkit", {}).get("verdicts") for c in nb.cells]
    return out


def test_make_grade_builds_the_index_once_for_its_workers(tmp_path, monkeypatch):
    from rotkit.classroom import course, jobs, pipeline
    from rotkit.classroom.settings import RotkitCourse

    first = h.make_course(tmp_path / "shared")
    salt = RotkitCourse(config=course.load_config(first)).salt
    ex = get("ex3_2a")
    theirs = np.asarray(to_numbers(ex.expected_for(ex.params_for("s_right", salt))))
    copied = h.PRELUDE + f"R_a = np.array({theirs.tolist()!r})"  # s_right's, typed in
    h.submit(first, "s_right", h.answered(first))
    h.submit(first, "s_wrong", h.answered(first, h.WRONG_A, h.WRONG_B))
    h.submit(first, "s_copied", h.answered(first, a=copied))
    second = tmp_path / "own"
    shutil.copytree(first, second)
    overrides = {"RecomputeVerdicts": {
        "verdict_function": "tests.test_shared_index:recording_verdict"}}  # fmt: skip
    logs = {}
    for root, index in ((first, True), (second, False)):
        logs[index] = root / "index.log"
        monkeypatch.setenv("ROTKIT_TEST_INDEX_LOG", str(logs[index]))
        if not index:  # as before: each worker builds the index it needs
            monkeypatch.setattr(jobs, "classmates_index", lambda cfg, a: None, raising=False)
        result = pipeline.grade(pipeline.Options(root=str(root), workers=2, progress=False,
                                                 canary=False, overrides=overrides))  # fmt: skip
        assert not result["errors"]
    with_index, without = _graded_verdicts(first), _graded_verdicts(second)
    assert set(with_index) == {"s_right", "s_wrong", "s_copied"}
    assert with_index == without
    codes = {v["code"] for cells in with_index.values() for c in cells if c for v in c}
    # another variant's answer is the process test's: a copied one has digits (forbidden)
    assert {"ok", "forbidden"} <= codes and len(codes) >= 3, codes
    received = [json.loads(x) for x in logs[True].read_text().splitlines()]
    built = [json.loads(x) for x in logs[False].read_text().splitlines()]
    assert received and all(b == 0 and s > 0 for b, s in received)
    assert any(b > 0 for b, _s in built) and all(s == 0 for _b, s in built)
