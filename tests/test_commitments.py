"""The self-check without the key (rotkit/grading/commitments.py): the right answer passes,
the grader's mistakes get the grader's codes, nothing passes that the grader refuses, and the
student's side runs with the key modules absent."""

from __future__ import annotations

import contextlib
import functools
import json
import os
import random
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import rotkit as rk
from rotkit.grading import catalog
from rotkit.grading import commitments as C
from rotkit.grading.diagnose import factor_candidates, normalize_factors
from rotkit.grading.exprtree import to_tree
from rotkit.grading.student_objects import to_plain
from tests import fp_paths
from tests.notebooks import solution_function_source

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IDS = [f"s{k:03d}" for k in range(3)]
LECTURE = "the lecture's numbers"
SALT = "course-salt"


def _committed():
    """The course's committed exercises with an answer (not those other test files register:
    a subprocess without them could not judge them); the function exercises apart."""
    course = [i for a in catalog.MODULES for i in catalog.assignment_ids(a)]
    return [i for i in course if catalog.get(i).kind in C.KINDS_COMMITTED
            and catalog.get(i).kind != "function"]  # fmt: skip


def _functions():
    course = [i for a in catalog.MODULES for i in catalog.assignment_ids(a)]
    return [i for i in course if catalog.get(i).kind == "function"]


@functools.cache
def _commitment(exercise_id: str, student: str) -> tuple[dict, dict]:
    ex = catalog.get(exercise_id)
    p = ex.params_for(student)
    cm = C.commit(ex, p, salt=SALT + student, others=[(LECTURE, dict(ex.params))])
    return json.loads(json.dumps(cm)), p


def _data(ex, answer):
    return to_tree(answer) if ex.kind == "symbolic" else ex.rule.serialize(answer, None)


def _both(ex, student, data):
    cm, p = _commitment(ex.id, student)
    trusted = ex.judge(data, p, [(LECTURE, dict(ex.params))])
    mine = C.judge(ex, data, p, cm, salt=SALT + student)
    return trusted, mine


def test_every_kind_with_numbers_is_committed():
    """Every kind is committed, a function by its outputs on the fixed inputs, but a choice
    (four letters cannot be hidden) and a frame turned by hand (its 3° ball is ~10⁻⁵ of
    SO(3): the group is searched in seconds): those two are checked at grading only, and the
    key-less self-check says so."""
    kinds = {catalog.get(i).kind for i in catalog.ids()}
    assert kinds - set(C.KINDS_COMMITTED) == {"choice", "frame"}
    assert {catalog.get(i).key.function.reference for i in _functions()} <= set(C.OUTPUTS)


@pytest.mark.parametrize("exercise_id", _committed())
def test_the_right_answer_passes_for_every_student(exercise_id):
    ex = catalog.get(exercise_id)
    for student in IDS:
        _cm, p = _commitment(exercise_id, student)
        trusted, mine = _both(ex, student, _data(ex, ex.expected_for(p)))
        assert trusted.passed
        assert mine.passed, (student, mine)


def _mistakes(ex, p):
    """Every wrong answer the key makes: its known mistakes, its factors' mistakes, the
    kind's generic ones."""
    expected = ex.expected_for(p)
    found = [m.answer for m in ex.mistakes_for(p)]
    factors = ex.factors_for(p)
    if factors is not None and ex.rule.from_rotation is not None:
        rep = "quaternion" if ex.kind == "quaternion" else "matrix"
        for _code, _message, M in factor_candidates(normalize_factors(factors), ex.options.frame,
                                                    rep):  # fmt: skip
            try:
                found.append(ex.rule.from_rotation(M))
            except ValueError:
                continue
    if ex.kind != "symbolic":
        found += [a for a, _code in ex.rule.generic(expected)]
    if ex.kind == "axis_angle":
        n, theta = expected
        found += [(n, np.degrees(theta)), (n, theta / 2), (n, 2 * theta), (-np.asarray(n), theta)]
    if ex.kind == "quaternion":
        found += [np.roll(np.asarray(expected, dtype=float), -1)]
    return found


@pytest.mark.parametrize("exercise_id", [i for i in _committed()
                                         if catalog.get(i).kind != "symbolic"])  # fmt: skip
def test_each_mistake_of_the_key_gets_the_graders_code(exercise_id):
    ex = catalog.get(exercise_id)
    checked = 0
    for student in IDS[:2]:
        _cm, p = _commitment(exercise_id, student)
        for answer in _mistakes(ex, p):
            data = _data(ex, answer)
            trusted, mine = _both(ex, student, data)
            if trusted.passed:
                continue
            assert not mine.passed
            assert mine.code == trusted.code, (student, answer, trusted, mine)
            assert mine.message == trusted.message
            checked += 1
    assert checked > 0


@pytest.mark.parametrize(
    "exercise_id",
    [i for i in _committed() if catalog.get(i).has_key],  # fmt: skip
)
def test_the_lectures_numbers_are_told_another_variant(exercise_id):
    ex = catalog.get(exercise_id)
    if not ex.tells_other_variants():
        pytest.skip("this kind never tells another variant")
    student = IDS[0]
    _cm, p = _commitment(exercise_id, student)
    data = _data(ex, ex.expected_for(dict(ex.params)))
    trusted, mine = _both(ex, student, data)
    assert (mine.code, mine.passed) == (trusted.code, trusted.passed)


@pytest.mark.parametrize("exercise_id", _committed())
def test_a_random_wrong_answer_fails(exercise_id):
    ex = catalog.get(exercise_id)
    rng = np.random.default_rng(7)
    for student in IDS[:2]:
        _cm, p = _commitment(exercise_id, student)
        expected = ex.expected_for(p)
        if ex.kind == "symbolic":
            import sympy

            wrong = sympy.Matrix(expected) + sympy.ones(*sympy.Matrix(expected).shape) / 7
        elif ex.kind in ("matrix",):
            wrong = rk.rodrigues(rng.normal(size=3) / 2, 1.0) @ np.asarray(expected, float)
        elif ex.kind == "quaternion":
            wrong = rk.quat_from_matrix(
                rk.rodrigues([0.3, 0.5, 0.8] / np.linalg.norm([0.3, 0.5, 0.8]), 0.7)
                @ rk.quat_to_matrix(np.asarray(expected, float))
            )
        elif ex.kind == "axis_angle":
            wrong = (expected[0], float(expected[1]) + 0.3)
        elif ex.kind == "screw":
            n, point, theta, d = expected
            wrong = (n, point, float(theta) + 0.3, d + 0.2)
        else:
            e = np.asarray(expected, dtype=float)
            wrong = e + rng.uniform(0.1, 1.0, size=e.shape)
        trusted, mine = _both(ex, student, _data(ex, wrong))
        assert not trusted.passed
        assert not mine.passed


# --- never ✓ where the grader says ✗ -----------------------------------------------------------


def _perturbed(ex, expected, factor: float, rng, on_manifold: bool):
    """The expected answer moved in a random direction by ``factor`` × its tolerance, in the
    numbers the trusted check compares (max entry difference)."""
    tol = ex.options.atol
    if ex.kind == "matrix":
        E = np.asarray(expected, dtype=float)
        if on_manifold:
            w = rng.normal(size=3)
            w /= np.linalg.norm(w)
            # a rotation δ away changes the entries by about δ: scale δ to the wanted max
            delta = 1e-3 * factor * tol / np.abs(rk.rodrigues(w, 1e-3) @ E - E).max()
            return rk.rodrigues(w, delta) @ E
        step = rng.normal(size=(3, 3))
        return E + factor * tol * step / np.abs(step).max()
    if ex.kind == "quaternion":
        e = np.asarray(expected, dtype=float)
        step = rng.normal(size=4)
        q = e + factor * tol * step / np.abs(step).max()
        return q / np.linalg.norm(q) if on_manifold else q
    if ex.kind == "axis_angle":
        n, theta = np.asarray(expected[0], float), float(expected[1])
        return (n, theta + factor * tol * rng.choice([-1, 1]) / 1.0)
    if ex.kind == "transform":
        E = np.asarray(expected, dtype=float)
        step = rng.normal(size=(4, 4))
        step[3] = 0 if on_manifold else step[3]
        return E + factor * tol * step / np.abs(step).max()
    if ex.kind == "screw":
        n, point, theta, d = expected
        return (n, point, float(theta), float(d) + factor * tol * rng.choice([-1, 1]))
    if ex.kind in ("number", "vector"):
        e = np.asarray(expected, dtype=float)
        step = rng.normal(size=e.shape)
        return e + factor * tol * step / np.abs(step).max()
    return None


@pytest.mark.parametrize("exercise_id", [i for i in _committed()
                                         if catalog.get(i).kind != "symbolic"])  # fmt: skip
def test_never_a_pass_the_grader_refuses_near_the_tolerance(exercise_id):
    ex = catalog.get(exercise_id)
    rng = np.random.default_rng(11)
    seen = {f: [0, 0] for f in (0.5, 0.9, 1.1, 2.0)}
    for student in IDS[:1]:
        _cm, p = _commitment(exercise_id, student)
        expected = ex.expected_for(p)
        for factor in seen:
            for trial in range(6):
                answer = _perturbed(ex, expected, factor, rng, on_manifold=trial % 2 == 0)
                data = _data(ex, answer)
                cm, p = _commitment(exercise_id, student)
                mine = C.judge(ex, data, p, cm, salt=SALT + student)
                trusted = ex.judge(data, p, [(LECTURE, dict(ex.params))])
                assert not (mine.passed and not trusted.passed), (factor, answer)
                seen[factor][0] += trusted.passed
                seen[factor][1] += mine.passed
    # the test can fail: at 2 × the tolerance the grader refuses some of them
    assert seen[2.0][0] < 6


@pytest.mark.parametrize("kind", ["matrix", "quaternion", "vector", "transform"])
def test_every_answer_well_within_the_tolerance_passes(kind):
    """Within atol (1 − 1/k) of the expected answer the cell of the expected lies inside the
    ball: a match, whatever the direction."""
    ids = [i for i in _committed() if catalog.get(i).kind == kind]
    rng = np.random.default_rng(3)
    for exercise_id in ids[:3]:
        ex = catalog.get(exercise_id)
        _cm, p = _commitment(exercise_id, IDS[0])
        expected = np.asarray(ex.expected_for(p), dtype=float)
        d = 9 if kind in ("matrix", "transform") else expected.size
        k = C._k(d, d < 3)
        for _ in range(20):
            step = rng.normal(size=expected.shape)
            if kind == "transform":
                step[3] = 0
            answer = expected + 0.95 * (1 - 1 / k) * ex.options.atol * step / np.abs(step).max()
            trusted, mine = _both(ex, IDS[0], _data(ex, answer))
            assert trusted.passed and mine.passed, (exercise_id, mine)


def test_a_naive_grid_would_pass_what_the_grader_refuses():
    """The tests above can fail: a lookup that takes the cells *meeting* the ball (the
    neighbours of the answer's cell) instead of those wholly inside it says ✓ at 1.2 × the
    tolerance, where the grader says ✗."""
    ex = catalog.get("ex3_2a")
    cm, p = _commitment(ex.id, IDS[0])
    E = np.asarray(ex.expected_for(p), dtype=float).reshape(9)
    key = C._key(SALT + IDS[0], ex.id)
    h, r = C._grid(ex, 9, False)
    hasher = C._Hasher(key, "R", False)
    wanted = set(cm["cells"]["R"])
    A = E.copy()
    A[0] += 1.2 * ex.options.atol
    own = np.floor(E / h).astype(np.int64)
    meeting = range(int(np.floor((A[0] - r) / h)), int(np.floor((A[0] + r) / h)) + 1)
    naive = [np.concatenate([[j], own[1:]]).astype(np.int64).tobytes() for j in meeting]
    assert any(hasher(c) in wanted for c in naive)
    data = _data(ex, A.reshape(3, 3))
    assert not ex.judge(data, p).passed
    assert not C.judge(ex, data, p, cm, salt=SALT + IDS[0]).passed


# --- symbolic, choices, functions, records -----------------------------------------------------


def test_a_symbolic_answer_is_judged_by_its_values():
    import sympy

    ex = catalog.get("ex3_1")
    cm, p = _commitment(ex.id, IDS[0])
    expected = ex.expected_for(p)
    phi = sorted(expected.free_symbols, key=str)[0]
    rewritten = expected.applyfunc(lambda e: e.rewrite(sympy.tan))
    assert rewritten != expected
    assert C.judge(ex, to_tree(rewritten), p, cm, salt=SALT + IDS[0]).passed
    wrong = expected.subs(phi, phi / 2)
    feedback = C.judge(ex, to_tree(wrong), p, cm, salt=SALT + IDS[0])
    assert not feedback.passed and feedback.code == "not_equivalent"


UNCOMMITTED = [i for i in catalog.ids() if catalog.get(i).kind not in C.KINDS_COMMITTED]


def _wrong_choice(ex, p):
    """Well-formed wrong choices: options the key refuses."""
    options = sorted(ex.options.choices)
    found = []
    for k in range(len(options)):
        for chosen in ([options[k]], options[: k + 1]):
            data = ex.serialize(set(chosen))
            if not ex.judge(data, p).passed and data not in found:
                found.append(data)
    return found


@pytest.mark.parametrize("exercise_id", UNCOMMITTED)
def test_a_choice_or_a_frame_is_checked_at_grading(exercise_id):
    """Its answer is never judged key-less (neither ✓ nor ✗), the right one included: the
    message says it is checked at grading."""
    ex = catalog.get(exercise_id)
    p = ex.params_for(IDS[0])
    cm = C.commit(ex, p, salt=SALT)
    assert cm["checked"] == "grading"
    expected = ex.expected_for(p)
    right = ex.serialize(set(expected) if ex.kind == "choice" else expected)
    assert ex.judge(right, p).passed
    if ex.kind == "choice":
        wrong = _wrong_choice(ex, p)
    else:
        E = np.asarray(expected, float)
        wrong = [ex.serialize(E.T), ex.serialize(rk.rodrigues([0, 0, 1], 1.0) @ E)]
    assert wrong
    for data in [right, *wrong]:
        feedback = C.judge(ex, data, p, cm, salt=SALT)
        assert not feedback.passed and isinstance(feedback, C.Unchecked), (data, feedback)
        assert not str(feedback).startswith(("✓", "✗"))
        message = C.CHOICE_AT_GRADING if ex.kind == "choice" else C.FRAME_AT_GRADING
        assert feedback.message == message


@pytest.mark.parametrize("exercise_id", UNCOMMITTED)
def test_a_malformed_choice_or_frame_is_refused_key_less(exercise_id):
    """The form is checked without the key, as the trusted check words it: a choice of names
    among the options, a frame a rotation matrix turned from the identity."""
    ex = catalog.get(exercise_id)
    p = ex.params_for(IDS[0])
    cm = C.commit(ex, p, salt=SALT)
    if ex.kind == "choice":
        malformed = [3.0, [1, 2], "A", ["no such option"], [*ex.options.choices[:1], "nope"]]
    else:
        malformed = [3.0, [[1, 2], [3, 4]], [[2.0, 0, 0], [0, 1, 0], [0, 0, 1]],
                     [[1.0, 0, 0], [0, 1, 0], [0, 0, -1]], np.eye(3).tolist()]  # fmt: skip
    for data in malformed:
        trusted = ex.judge(data, p)
        mine = C.judge(ex, data, p, cm, salt=SALT)
        assert not trusted.passed
        assert not mine.passed and not isinstance(mine, C.Unchecked), (data, mine)
        if not (ex.kind == "frame" and data == np.eye(3).tolist()):
            assert (mine.code, mine.message) == (trusted.code, trusted.message), data


def test_no_frame_asked_is_the_identity():
    """A frame "not turned" (within 1e-9 of the identity) refuses no right answer: no draw
    asks for a frame near it."""
    for exercise_id in [i for i in UNCOMMITTED if catalog.get(i).kind == "frame"]:
        ex = catalog.get(exercise_id)
        rng = random.Random(3)
        for _ in range(200):
            p = ex.draw_params(rng) if ex.draw is not None else ex.params
            E = np.asarray(ex.expected_for(p), float)
            assert np.abs(E - np.eye(3)).max() > 1e-3, p


def test_another_salt_or_no_record_never_passes():
    ex = catalog.get("ex3_2a")
    cm, p = _commitment(ex.id, IDS[0])
    data = _data(ex, ex.expected_for(p))
    assert not C.judge(ex, data, p, cm, salt="another").passed
    assert isinstance(C.judge(ex, data, p, {}, salt=SALT + IDS[0]), C.Unchecked)


@pytest.mark.parametrize("exercise_id", _committed())
def test_a_commitment_holds_no_digits_of_the_answer(exercise_id):
    ex = catalog.get(exercise_id)
    cm, p = _commitment(exercise_id, IDS[0])
    expected = ex.expected_for(p)
    text = json.dumps(cm)
    if ex.kind == "symbolic":
        assert str(expected) not in text
        return
    numbers = np.abs(np.concatenate([np.ravel(np.asarray(x, dtype=float))
                                     for x in (expected if ex.kind in ("axis_angle", "screw")
                                               else [expected])]))  # fmt: skip
    for x in numbers:
        if x > 1e-3 and abs(x - round(x)) > 1e-6:
            assert f"{x:.5f}"[:-1] not in text, x


# --- the student's side without the key modules ------------------------------------------------

HIDDEN = textwrap.dedent(
    """
    import importlib.abc, json, sys

    class NoKey(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name.startswith("rotkit.grading.catalog.") and name.endswith("_key"):
                raise ModuleNotFoundError(f"no module named {name!r}", name=name)
            return None

    sys.meta_path.insert(0, NoKey())
    from rotkit.grading import catalog
    from rotkit.grading import commitments as C

    cases = json.load(sys.stdin)
    catalog.ids()  # loads every public part, and every key there is
    out = []
    for case in cases:
        ex = catalog.get(case["id"])
        assert not ex.has_key, ex.id
        feedback = C.judge(ex, case["data"], case["params"], case["commitment"], salt=case["salt"])
        out.append([feedback.passed, feedback.code])
    loaded = sorted(m for m in sys.modules if m.endswith("_key"))
    print(json.dumps({"verdicts": out, "keys": loaded}))
    """
)


def test_the_students_side_runs_without_the_key_modules():
    from rotkit.grading.exercises import plain_params

    cases, want = [], []
    for exercise_id in _committed():
        ex = catalog.get(exercise_id)
        for student in IDS[:2]:
            cm, p = _commitment(exercise_id, student)
            answers = [ex.expected_for(p)] + (_mistakes(ex, p)[:4] if ex.kind != "symbolic"
                                              else [])  # fmt: skip
            for answer in answers:
                data = json.loads(json.dumps(_data(ex, answer)))
                cases.append({"id": ex.id, "data": data, "params": plain_params(p),
                              "commitment": cm, "salt": SALT + student})  # fmt: skip
                mine = C.judge(ex, data, p, cm, salt=SALT + student)
                want.append([mine.passed, mine.code])
    done = subprocess.run(
        [sys.executable, "-c", HIDDEN],
        input=json.dumps(cases),
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=600,
        env={**os.environ, "PYTHONPATH": ROOT},
    )
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads(done.stdout)
    assert result["keys"] == []
    assert result["verdicts"] == want
    assert [v for v in result["verdicts"] if v[0]]  # the right answers passed there too


def test_the_hidden_key_finder_really_hides_the_key():
    """The subprocess above can fail: without the finder, the keys load."""
    probe = HIDDEN.replace("sys.meta_path.insert(0, NoKey())", "")
    done = subprocess.run(
        [sys.executable, "-c", probe], input="[]", capture_output=True, text=True, cwd=ROOT,
        timeout=300, env={**os.environ, "PYTHONPATH": ROOT},
    )  # fmt: skip
    assert json.loads(done.stdout)["keys"] != []


def test_many_students_right_answers_never_rejected():
    """0 false rejects over many roster ids, on one exercise of each cheap kind."""
    rng = random.Random(5)
    picked = {}
    for i in _committed():
        picked.setdefault(catalog.get(i).kind, i)
    for kind, exercise_id in sorted(picked.items()):
        if kind in ("number", "symbolic", "screw"):
            continue
        ex = catalog.get(exercise_id)
        for _ in range(15):
            student = f"r{rng.randrange(10**6):06d}"
            p = ex.params_for(student)
            cm = C.commit(ex, p, salt=SALT, near=False)
            feedback = C.judge(ex, _data(ex, ex.expected_for(p)), p, cm, salt=SALT)
            assert feedback.passed, (exercise_id, student, feedback)


@pytest.mark.parametrize("kind", ["matrix", "quaternion", "axis_angle"])
def test_a_rounded_answer_is_told_as_the_grader_tells_it(kind):
    """Three decimals: "close, but rounded" (the coarse grid) where the grader says so."""
    near = 0
    for exercise_id in [i for i in _committed() if catalog.get(i).kind == kind][:4]:
        ex = catalog.get(exercise_id)
        _cm, p = _commitment(exercise_id, IDS[0])
        expected = ex.expected_for(p)
        if kind == "axis_angle":
            answer = (np.round(np.asarray(expected[0], float), 3), round(float(expected[1]), 3))
        else:
            answer = np.round(np.asarray(expected, float), 3)
        trusted, mine = _both(ex, IDS[0], _data(ex, answer))
        assert not trusted.passed and not mine.passed
        assert mine.code == trusted.code, (exercise_id, trusted, mine)
        if trusted.message.startswith("Close"):
            assert mine.message == trusted.message
            near += 1
    assert near or kind != "matrix"


MALFORMED = [None, "x", [[1, 2], [3, 4]], [float("nan")] * 4, [[0.0] * 3] * 3, [[0, 0, 0], 1.0],
             [[0, 0, 0], [0, 0, 0], 1.0, 1.0], 3.0, [1e308] * 3, [[1e308] * 3] * 3]  # fmt: skip


@pytest.mark.parametrize("exercise_id", _committed())
def test_a_malformed_answer_fails_without_a_crash(exercise_id):
    ex = catalog.get(exercise_id)
    cm, p = _commitment(exercise_id, IDS[0])
    for data in MALFORMED:
        assert not C.judge(ex, data, p, cm, salt=SALT + IDS[0]).passed, data


# --- a function exercise: its outputs on the fixed inputs ----------------------------------------


@functools.cache
def _solution_function(exercise_id: str):
    """The function the solution notebook writes for the exercise, defined afresh."""
    name, code = solution_function_source(exercise_id)
    space = {"np": np, "rk": rk}
    exec(code, space)
    return space[name]


def _fixed_spec(ex):
    """The key-less kernel's spec: the fixed inputs only (the commitment's), the tripwires."""
    import dataclasses

    return dataclasses.replace(ex.key.function, fresh=None)


@functools.cache
def _function_commitment(exercise_id: str, salt: str) -> dict:
    return json.loads(json.dumps(C.commit(catalog.get(exercise_id), {}, salt=salt)))


def _function_both(ex, fn, salt=SALT):
    """(trusted, mine): the trusted check of the fixed inputs, the key-less one."""
    from rotkit.grading.function_answers import check_function_data, run_function

    spec = _fixed_spec(ex)
    data = json.loads(json.dumps(run_function(spec, fn)))
    cm = _function_commitment(ex.id, salt)
    return check_function_data(spec, data), C.judge(ex, data, ex.params, cm, salt=salt)


def _later() -> str:
    return C.FRESH_AT_GRADING.format(count=4)


@pytest.mark.parametrize("exercise_id", _functions())
def test_the_solutions_function_passes_key_less(exercise_id):
    ex = catalog.get(exercise_id)
    trusted, mine = _function_both(ex, _solution_function(exercise_id))
    assert trusted.passed
    assert mine.passed, mine
    total = len(ex.key.function.cases())
    assert mine.message == C.ALL_FIXED.format(total=total) + " " + _later()


@pytest.mark.parametrize("exercise_id", _functions())
def test_the_solutions_function_passes_for_many_roster_ids(exercise_id):
    """0 false rejects: the commitment made under many students' salts."""
    ex = catalog.get(exercise_id)
    fn = _solution_function(exercise_id)
    for k in range(8):
        _trusted, mine = _function_both(ex, fn, salt=f"{SALT}r{k:06d}")
        assert mine.passed, (k, mine)


def _outputs_of(reference: str):
    """Wrong functions built from the right one: (what, the function's output → wrong)."""
    if reference == "rodrigues":
        return [
            ("transposed", lambda f: lambda n, t: np.asarray(f(n, t)).T),
            ("degrees", lambda f: lambda n, t: f(n, np.degrees(t))),
            ("half angle", lambda f: lambda n, t: f(n, t / 2)),
            ("double angle", lambda f: lambda n, t: f(n, 2 * t)),
            ("negated", lambda f: lambda n, t: -np.asarray(f(n, t))),
            ("scaled", lambda f: lambda n, t: 1.001 * np.asarray(f(n, t))),
        ]
    if reference == "axis_angle":
        return [
            ("degrees", lambda f: lambda R: (f(R)[0], np.degrees(f(R)[1]))),
            ("half angle", lambda f: lambda R: (f(R)[0], f(R)[1] / 2)),
            ("double angle", lambda f: lambda R: (f(R)[0], 2 * f(R)[1])),
            ("inverse", lambda f: lambda R: (-np.asarray(f(R)[0]), f(R)[1])),
            ("transposed", lambda f: lambda R: f(np.asarray(R).T)),
            ("not unit", lambda f: lambda R: (2 * np.asarray(f(R)[0]), f(R)[1])),
        ]
    if reference == "quat_multiply":
        return [
            ("other order", lambda f: lambda a, b: f(b, a)),
            ("conjugate", lambda f: lambda a, b: f(a, b) * np.array([1, -1, -1, -1])),
            ("negated", lambda f: lambda a, b: -np.asarray(f(a, b))),
            ("scalar last", lambda f: lambda a, b: np.roll(f(a, b), -1)),
            ("normalised", lambda f: lambda a, b: f(a, b) / np.linalg.norm(f(a, b))),
        ]
    if reference == "matrix_to_euler":
        return [
            ("degrees", lambda f: lambda R: np.degrees(f(R))),
            ("other order", lambda f: lambda R: np.asarray(f(R))[::-1]),
            ("transposed", lambda f: lambda R: f(np.asarray(R).T)),
            ("fixed axes", lambda f: lambda R: -np.asarray(f(np.asarray(R).T))),
            (
                "pitch outside",
                lambda f: (
                    lambda R: np.array(
                        [f(R)[0] + np.pi, np.copysign(np.pi, f(R)[1]) - f(R)[1], f(R)[2] + np.pi]
                    )
                ),
            ),
            (
                "no lock case",
                lambda f: (
                    lambda R: np.array(
                        [
                            np.arctan2(R[1, 0], R[0, 0]),
                            np.arcsin(-R[2, 0]),
                            np.arctan2(R[2, 1], R[2, 2]),
                        ]
                    )
                ),
            ),
        ]
    raise LookupError(reference)


@pytest.mark.parametrize("exercise_id", _functions())
def test_a_wrong_function_is_told_as_the_trusted_check_tells_it(exercise_id):
    """Per category, as the lab: the same first mistake named, the same failing inputs, the
    same partial credit; then the fresh inputs left to the grader."""
    ex = catalog.get(exercise_id)
    right = _solution_function(exercise_id)
    named = 0
    for what, make in _outputs_of(ex.key.function.reference):
        trusted, mine = _function_both(ex, make(right))
        assert not trusted.passed, what
        assert not mine.passed, what
        assert (mine.code, mine.fraction) == (trusted.code, trusted.fraction), (what, mine, trusted)
        assert mine.message == f"{trusted.message} {_later()}", what
        named += trusted.code not in ("wrong",)
    assert named


@pytest.mark.parametrize("exercise_id", _functions())
def test_a_function_is_never_passed_where_the_trusted_check_refuses_near_the_tolerance(exercise_id):
    """Per fixed input: the right output moved by 0.5, 0.9, 1.1, 2 × the tolerance, in the
    numbers the comparison reads; the key-less lookup never says ✓ where it says ✗."""
    from rotkit.grading.function_answers import run_function

    ex = catalog.get(exercise_id)
    spec = _fixed_spec(ex)
    right = _solution_function(exercise_id)
    cm = _function_commitment(ex.id, SALT)
    output = C.OUTPUTS[spec.reference]
    key = C._key(SALT, ex.id)
    rng = np.random.default_rng(13)
    seen = {f: [0, 0] for f in (0.5, 0.9, 1.1, 2.0)}
    for factor in seen:
        for _trial in range(3):

            def moved(*args, factor=factor):
                out = right(*args)
                if isinstance(out, tuple):  # (axis, angle): the angle moved
                    return out[0], out[1] + factor * C.ATOL * rng.choice([-1, 1])
                out = np.asarray(out, dtype=float)
                step = rng.normal(size=out.shape)
                return out + factor * C.ATOL * step / np.abs(step).max()

            data = json.loads(json.dumps(run_function(spec, moved)))
            for k, (record, case) in enumerate(zip(data["cases"], cm["cases"], strict=True)):
                trusted = spec.compare(record["output"], record["args"])
                mine = C._judge_case(output, case, cm["verdicts"], key, k, record["output"])
                assert not (mine.passed and not trusted.passed), (factor, record)
                seen[factor][0] += trusted.passed
                seen[factor][1] += mine.passed
    total = 3 * len(cm["cases"])
    assert seen[0.5][1] > 0  # within half the tolerance: found (the grid guarantees atol/2)
    assert seen[2.0][0] < total  # the test can fail: at 2 × the grader refuses some


@pytest.mark.parametrize("exercise_id", _functions())
def test_the_forbidden_call_is_caught_in_the_key_less_self_check(exercise_id):
    from rotkit.grading.function_answers import run_function

    ex = catalog.get(exercise_id)
    spec = _fixed_spec(ex)
    reference = getattr(rk, spec.reference)
    data = json.loads(json.dumps(run_function(spec, lambda *a: reference(*a))))
    assert data["forbidden_calls"]
    mine = C.judge(ex, data, ex.params, _function_commitment(ex.id, SALT), salt=SALT)
    assert not mine.passed and mine.code == "forbidden", mine


def test_a_function_commitment_ships_its_inputs_and_needs_its_salt():
    from rotkit.grading.function_answers import run_function

    ex = catalog.get(_functions()[0])
    cm = _function_commitment(ex.id, SALT)
    inputs = [json.loads(json.dumps(args)) for _label, args in ex.key.function.cases()]
    assert [c["args"] for c in cm["cases"]] == inputs
    assert not C.judge(ex, {"cases": [], "forbidden_calls": []}, ex.params, cm, salt=SALT).passed
    data = json.loads(json.dumps(run_function(_fixed_spec(ex), _solution_function(ex.id))))
    assert C.judge(ex, data, ex.params, cm, salt=SALT).passed
    assert not C.judge(ex, data, ex.params, cm, salt="another salt").passed


def test_the_fast_commit_makes_the_plain_commitments(monkeypatch):
    """The build's shortcuts (the memoized factor rotations, the other-variant test skipped
    far from the others, one commitment of everyone's numbers per salt) change no byte."""
    from rotkit.grading.release_record import _others

    course = [i for a in catalog.MODULES for i in catalog.assignment_ids(a)]
    fast = {}
    for exercise_id in course:
        ex = catalog.get(exercise_id)
        p = ex.params_for("r123456", SALT)
        fast[exercise_id] = json.dumps(C.commit(ex, p, salt=SALT, others=_others(ex)))
    monkeypatch.setattr(C.diagnose, "remembering", contextlib.nullcontext)
    monkeypatch.setattr(C, "FAR", float("inf"))
    monkeypatch.setattr(C, "_SAME", {})
    for exercise_id in course:
        ex = catalog.get(exercise_id)
        p = ex.params_for("r123456", SALT)
        plain = json.dumps(C.commit(ex, p, salt=SALT, others=_others(ex)))
        assert plain == fast[exercise_id], exercise_id


# --- on another machine: the same answer in other last bits ------------------------------------

NUDGES = fp_paths.NUDGES
_nudged = fp_paths.nudged


def _same_verdict(a, b) -> bool:
    return (a.passed, a.code, a.message, type(a)) == (b.passed, b.code, b.message, type(b))


def _nudged_answers(ex, p):
    """(what, answer) of the right answer and each classic mistake, plainly serialised."""
    yield "right", ex.expected_for(p)
    if ex.kind != "symbolic":
        for k, wrong in enumerate(_mistakes(ex, p)):
            yield f"mistake {k}", wrong


@pytest.mark.parametrize("exercise_id", [i for i in _committed()
                                         if catalog.get(i).kind != "symbolic"])  # fmt: skip
@pytest.mark.parametrize("how", NUDGES)
def test_another_machines_answer_is_judged_as_the_exact_one(exercise_id, how):
    """The right answer and every classic mistake, computed on another machine (nudged): the
    grader's verdict and the key-less self-check's are those of the exact answer, mistakes
    still named by the same code and words."""
    ex = catalog.get(exercise_id)
    rng = np.random.default_rng(17)
    for student in IDS[:2]:
        _cm, p = _commitment(exercise_id, student)
        for what, answer in _nudged_answers(ex, p):
            exact = _data(ex, answer)
            trusted, mine = _both(ex, student, exact)
            for _trial in range(3):
                nudged = _nudged(json.loads(json.dumps(exact)), how, rng)
                trusted2, mine2 = _both(ex, student, nudged)
                assert _same_verdict(trusted2, trusted), (student, what, trusted, trusted2)
                assert _same_verdict(mine2, mine), (student, what, mine, mine2)


def test_a_symbolic_answers_values_are_the_same_on_every_blas_path():
    """A symbolic answer has no float to nudge: it is exact, and the self-check hashes its
    values at fixed points, computed by SymPy's arbitrary-precision arithmetic (mpmath, pure
    Python), never by BLAS: the same bits under every OpenBLAS core type."""
    symbolic = [i for i in _committed() if catalog.get(i).kind == "symbolic"]
    assert symbolic
    code = textwrap.dedent(
        """
        import json, sys
        from rotkit.grading import catalog
        from rotkit.grading import commitments as C
        from rotkit.grading.exprtree import to_tree
        out = {}
        for i in sys.argv[1:]:
            ex = catalog.get(i)
            p = ex.params_for("s000")
            data = to_tree(ex.expected_for(p))
            blocks, _ = C.FEATURES[ex.kind].read(data, None, C._symbols(ex, ex.expected_for(p)))
            out[i] = [blocks[name].tolist() for name in sorted(blocks)]
        print(json.dumps(out))
        """
    )
    seen = set()
    for coretype in fp_paths.differing_pair():
        env = fp_paths.environment(OPENBLAS_CORETYPE=coretype)
        run = subprocess.run([sys.executable, "-c", code, *symbolic], env=env, check=True,
                             capture_output=True, text=True, timeout=600)  # fmt: skip
        seen.add(run.stdout)
    assert len(seen) == 1


@pytest.mark.parametrize("exercise_id", UNCOMMITTED)
@pytest.mark.parametrize("how", NUDGES)
def test_another_machines_frame_or_choice_is_judged_as_the_exact_one(exercise_id, how):
    """A frame computed on another machine (nudged; a choice has no number): the grader's
    verdict and the key-less form check are the exact frame's."""
    ex = catalog.get(exercise_id)
    rng = np.random.default_rng(19)
    _cm, p = _commitment(exercise_id, IDS[0])
    exact = _data(ex, ex.expected_for(p))
    trusted, mine = _both(ex, IDS[0], exact)
    for _trial in range(3):
        trusted2, mine2 = _both(ex, IDS[0], _nudged(json.loads(json.dumps(exact)), how, rng))
        assert _same_verdict(trusted2, trusted), (trusted, trusted2)
        assert _same_verdict(mine2, mine), (mine, mine2)


def _nudging(fn, how: str, rng):
    """``fn`` with its outputs computed as on another machine."""

    def nudged(*args):
        out = fn(*args)
        if isinstance(out, tuple):
            return tuple(_nudged(to_plain(o), how, rng) for o in out)
        return np.asarray(_nudged(to_plain(out), how, rng))

    return nudged


@pytest.mark.parametrize("exercise_id", _functions())
@pytest.mark.parametrize("how", NUDGES)
def test_another_machines_function_is_judged_as_the_exact_one(exercise_id, how):
    """The solution's function and each wrong one built from it, their outputs computed on
    another machine: the same verdicts, trusted and key-less, as the exact outputs'."""
    ex = catalog.get(exercise_id)
    right = _solution_function(exercise_id)
    rng = np.random.default_rng(23)
    candidates = [("right", lambda f: f), *_outputs_of(ex.key.function.reference)]
    for what, make in candidates:
        trusted, mine = _function_both(ex, make(right))
        trusted2, mine2 = _function_both(ex, _nudging(make(right), how, rng))
        assert (trusted2.passed, trusted2.code, trusted2.fraction) == (
            trusted.passed, trusted.code, trusted.fraction), (what, trusted, trusted2)  # fmt: skip
        assert (mine2.passed, mine2.code, mine2.fraction) == (
            mine.passed, mine.code, mine.fraction), (what, mine, mine2)  # fmt: skip
        assert mine2.message == mine.message, what
