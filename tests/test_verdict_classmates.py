"""Verdicts whose cost does not grow with the class, and that say exactly what
they said before.

``verdict(..., others=classmates)`` tells ``other_variant`` when a wrong answer is right for a
classmate's numbers (or the lecture's). It used to draw every classmate's parameters for every
answer and check the answer against each of them; it now looks only after a failure, through
an index of the classmates' expected answers (:mod:`rotkit.grading.classmates`) whose hits are
confirmed by the exact check. The equivalence test keeps the old path (:func:`old_verdict`,
the loop over :meth:`Exercise.judge` with every alternative) to compare with.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotkit.grading import catalog, classmates, variants, verdict
from rotkit.grading.catalog import get
from rotkit.grading.exercises import CACHE_SIZE, Exercise, to_numbers
from rotkit.grading.feedback import Feedback, fail
from rotkit.grading.i18n import _
from rotkit.grading.payload import make_payload
from rotkit.grading.registry import register
from rotkit.grading.scenario import Scenario
from rotkit.grading.student_objects import normalize_choice
from tests.defining import define

CLASS = [f"{200000 + 7919 * i % 100000:06d}" for i in range(40)]


def old_verdict(exercise_id, data, *, student, salt, others) -> Feedback:
    """The verdict as it was computed before the index: every alternative drawn up front,
    then :meth:`Exercise.judge` looping over all of them."""
    exercise = get(exercise_id)
    params = exercise.params_for(student, salt)
    alternatives = []
    if exercise.draw is not None:
        alternatives.append((_("the lecture's numbers"), dict(exercise.params)))
        alternatives += [
            (_("another student's numbers"), exercise.params_for(other, salt))
            for other in others
            if other != student
        ]
    try:
        feedback = exercise.judge(data, params, alternatives)
    except Exception as error:  # noqa: BLE001 - as verdict does
        message = _("The answer could not be checked ({error}).")
        return fail("error", message.format(error=type(error).__name__)).with_points(
            exercise.points
        )
    return feedback.with_points(exercise.points)


def payload(exercise: Exercise, data) -> dict:
    return {"exercise": exercise.id, "kind": exercise.kind, "answer": data}


def right(exercise: Exercise, params):
    """The right answer's plain data for ``params`` (None for a function exercise)."""
    if exercise.kind == "function":
        return None
    if exercise.kind == "symbolic":
        return exercise.serialize(exercise.expected_for(params))
    if exercise.kind == "choice":
        return sorted(normalize_choice(x) for x in exercise.expected_for(params))
    return to_numbers(exercise.expected_for(params))


def nudged(data, delta):
    """The numbers of ``data`` with ``delta`` added to the first one (to the last part of an
    (axis, ..., angle, translation) tuple)."""
    if isinstance(data, float | int):
        return data + delta
    if isinstance(data[-1], float | int):
        return [*data[:-1], data[-1] + delta]
    flat = np.asarray(data, dtype=np.float64).copy()
    flat.reshape(-1)[0] += delta
    return flat.tolist()


def answers(exercise: Exercise, student: str, salt: str):
    """Answers of every sort: the student's own right one, a classmate's, the lecture's, a
    known mistake, near the classmate's (inside and outside the tolerance), garbage."""
    mine = exercise.params_for(student, salt)
    yield "own", right(exercise, mine)
    classmate = CLASS[(CLASS.index(student) + 7) % len(CLASS)]
    theirs = right(exercise, exercise.params_for(classmate, salt))
    yield "classmate", theirs
    yield "lecture", right(exercise, dict(exercise.params))
    if exercise.key.mistakes is not None:
        for wrong, code, _message in exercise.mistakes_for(mine)[:2]:
            if exercise.kind == "choice":
                yield f"mistake {code}", sorted(normalize_choice(x) for x in wrong)
            else:
                yield f"mistake {code}", to_numbers(wrong)
    if exercise.kind in ("matrix", "quaternion", "transform", "vector", "number"):
        yield "transposed", np.asarray(theirs).T.tolist()
        yield "negated", (-np.asarray(theirs)).tolist()
        yield "classmate + atol/2", nudged(theirs, 0.5e-6)
        yield "classmate + 3 atol", nudged(theirs, 3e-6)
        yield "own + 1e-4", nudged(right(exercise, mine), 1e-4)
    if exercise.kind in ("axis_angle", "screw"):
        flipped = list(theirs)
        flipped[0] = (-np.asarray(theirs[0])).tolist()
        yield "classmate's axis reversed", flipped
    yield "garbage", [["a", 1], [2]]
    yield "empty", []
    yield "nan", [math.nan] * 4


def _judged(exercise_id, data, student, salt):
    exercise = get(exercise_id)
    new = verdict(exercise_id, payload(exercise, data), student=student, salt=salt, others=CLASS)
    old = old_verdict(exercise_id, data, student=student, salt=salt, others=CLASS)
    return old, new


@pytest.mark.parametrize("exercise_id", [i for i in catalog.ids() if get(i).kind != "function"])
def test_the_verdict_is_the_old_one_for_every_sort_of_answer(exercise_id):
    exercise = get(exercise_id)
    seen = set()
    for student in CLASS[:3]:
        for what, data in answers(exercise, student, "equivalence"):
            old, new = _judged(exercise_id, data, student, "equivalence")
            assert (new.passed, new.code, new.message, new.points, new.fraction) == (
                old.passed,
                old.code,
                old.message,
                old.points,
                old.fraction,
            ), f"{exercise_id}, {student}, {what}"
            seen.add((what, new.code))
    codes = {code for _what, code in seen}
    assert "ok" in codes
    if exercise.draw is not None and not exercise.options.shuffled:
        assert "other_variant" in codes, exercise_id
        if exercise.kind not in ("choice", "symbolic"):  # few choices: a classmate's may be mine
            assert ("classmate", "other_variant") in seen, exercise_id
    if exercise.options.shuffled:
        assert "other_variant" not in codes


def test_function_exercises_are_never_another_variant():
    exercise = get("ex_rodrigues")
    data = exercise.serialize(lambda axis, angle: np.eye(3))
    old, new = _judged("ex_rodrigues", data, CLASS[0], "equivalence")
    assert new == old and new.code != "other_variant"


# --- the cost: nothing is drawn for a right answer, nothing per classmate after a failure ------


@pytest.fixture
def counted(monkeypatch):
    """How many times each exercise drew parameters and checked an answer."""
    counts = {"draws": 0, "checks": 0}
    draw, check = Scenario.draw_params, Exercise.check_data

    def counting_draw(self, rng):
        counts["draws"] += 1
        return draw(self, rng)

    def counting_check(self, data, params=None):
        counts["checks"] += 1
        return check(self, data, params)

    monkeypatch.setattr(Scenario, "draw_params", counting_draw)
    monkeypatch.setattr(Exercise, "check_data", counting_check)
    return counts


def _class(n: int) -> list[str]:
    return [f"{300000 + i:06d}" for i in range(n)]


def test_a_right_answer_draws_no_classmate(counted):
    exercise = get("ex3_2a")
    salt = "right-answer-draws"
    data = right(exercise, exercise.params_for("123456", salt))
    counted["draws"] = counted["checks"] = 0
    fb = verdict("ex3_2a", payload(exercise, data), student="123456", salt=salt, others=_class(60))
    assert fb.passed
    assert counted == {"draws": 0, "checks": 1}


@pytest.mark.parametrize("exercise_id", ["ex3_2a", "ex3_5", "ex_ops_matrix", "ex_screw"])
def test_a_wrong_answer_costs_the_same_in_a_class_of_20_and_of_200(counted, exercise_id):
    exercise = get(exercise_id)
    cost = {}
    for n in (20, 200):
        salt, others = f"wrong-answer-{n}", _class(n)
        student = others[3]
        # the first wrong answer of the exercise, in this class, builds the index
        first = right(exercise, exercise.params_for(others[4], salt))
        verdict(exercise_id, payload(exercise, nudged(first, 0.1)), salt=salt, others=others)
        wrong = nudged(right(exercise, exercise.params_for(student, salt)), 0.01)
        counted["draws"] = counted["checks"] = 0
        fb = verdict(
            exercise_id, payload(exercise, wrong), student=student, salt=salt, others=others
        )
        assert not fb.passed and fb.code != "other_variant"
        cost[n] = dict(counted)
    assert cost[20] == cost[200]
    assert cost[200] == {"draws": 0, "checks": 1}  # its own check, no other variant


def test_a_classmates_answer_is_still_found_in_a_class_of_1000():
    exercise = get("ex3_5")
    salt, others = "class-of-1000", _class(1000)
    theirs = right(exercise, exercise.params_for(others[777], salt))
    for data in (theirs, (-np.asarray(theirs)).tolist()):  # q and −q
        fb = verdict("ex3_5", payload(exercise, data), student=others[1], salt=salt, others=others)
        assert fb.code == "other_variant" and "another student" in fb.message


def test_the_parameters_of_a_class_of_300_stay_cached(counted):
    exercise = get("ex3_5")
    students = _class(300)
    for student in students:
        exercise.params_for(student, "cached-300")
    counted["draws"] = 0
    for student in students:
        exercise.params_for(student, "cached-300")
    assert counted["draws"] == 0


def test_the_parameter_cache_is_sized():
    exercise = define(id="test_sized_cache", kind="number", params={"x": 0.0}, expected=lambda x: x)
    for k in range(CACHE_SIZE + 10):
        assert exercise.expected_for({"x": k * 1e-3}) == k * 1e-3
    assert len(exercise._cache) == CACHE_SIZE
    assert exercise.expected_for({"x": (CACHE_SIZE + 9) * 1e-3}) == (CACHE_SIZE + 9) * 1e-3


# --- the index: rounded keys, cell borders, q ≡ −q, confirmed by the exact check ---------------


def _border_exercise(exercise_id: str) -> Exercise:
    """A vector exercise whose every classmate's answer lies on borders of the index's grid."""
    h = classmates.cell_size(1e-6)

    def draw(rng):
        return {"k": [rng.randrange(-50, 50) for _ in range(3)]}

    return register(
        define(
            id=exercise_id,
            kind="vector",
            params={"k": [0, 0, 0]},
            expected=lambda k: np.array([(c + 0.5) * h for c in k]),
            draw=draw,
        ),
        replace=True,
    )


@pytest.mark.parametrize("delta", [-0.9e-6, -0.3e-6, 0.0, 0.3e-6, 0.9e-6])
def test_an_answer_across_a_cell_border_still_hits(delta):
    exercise = _border_exercise("test_cell_borders")
    others = _class(50)
    for other in others[:10]:
        theirs = np.asarray(exercise.expected_for(exercise.params_for(other, "borders")))
        # each entry pushed across its border, some up and some down
        data = (theirs + delta * np.array([1.0, -1.0, 1.0])).tolist()
        fb = verdict(
            exercise.id, payload(exercise, data), student="1", salt="borders", others=others
        )
        assert fb.code == "other_variant", (other, delta)


def test_an_answer_on_too_many_borders_is_compared_with_every_classmate(monkeypatch):
    exercise = _border_exercise("test_cell_borders_everyone")
    others = _class(20)
    theirs = np.asarray(exercise.expected_for(exercise.params_for(others[7], "everyone")))
    data = (theirs + 0.5e-6).tolist()  # three numbers on borders: 8 cells
    index = classmates.index_for(exercise, "everyone", others)
    assert len(index.candidates(data).classmates) < len(others)
    monkeypatch.setattr(classmates, "MAX_PROBES", 4)
    assert index.candidates(data) == (True, others)
    fb = verdict(exercise.id, payload(exercise, data), student="1", salt="everyone", others=others)
    assert fb.code == "other_variant"


def test_a_hit_of_the_index_is_confirmed_by_the_exact_check():
    exercise = _border_exercise("test_cell_borders_confirmed")
    others = _class(50)
    theirs = np.asarray(exercise.expected_for(exercise.params_for(others[5], "confirm")))
    data = (theirs + 2e-6).tolist()  # in the classmate's cell, outside the tolerance
    index = classmates.index_for(exercise, "confirm", others)
    assert others[5] in index.candidates(data).classmates
    fb = verdict(exercise.id, payload(exercise, data), student="1", salt="confirm", others=others)
    assert fb.code == "wrong"


def test_the_candidates_are_few_and_include_every_classmate_the_answer_is_right_for():
    exercise = get("ex3_2a")
    salt, others = "candidates", _class(200)
    index = classmates.index_for(exercise, salt, others)
    theirs = right(exercise, exercise.params_for(others[42], salt))
    found = index.candidates(theirs)
    assert others[42] in found.classmates and len(found.classmates) < 5 and not found.lecture
    assert index.candidates(nudged(theirs, 0.3)) == (False, [])
    assert index.candidates([["x"]]) == (False, [])  # cannot pass for anyone
    lecture = right(exercise, exercise.params)
    assert index.candidates(lecture).lecture
    assert index.nbytes < 40 * len(others)


def test_a_symbolic_exercise_is_looked_at_only_after_a_failure(counted):
    exercise = get("ex3_1")
    salt, others = "symbolic", _class(30)
    mine = exercise.params_for(others[0], salt)
    data = right(exercise, mine)
    counted["draws"] = counted["checks"] = 0
    assert verdict("ex3_1", payload(exercise, data), student=others[0], salt=salt, others=others)
    assert counted == {"draws": 0, "checks": 1}
    index = classmates.index_for(exercise, salt, others)
    assert index.candidates(data) == (True, others)  # not indexed: every variant, in order


def test_a_new_definition_under_the_same_id_gets_a_new_index():
    first = _border_exercise("test_cell_borders_replaced")
    second = _border_exercise("test_cell_borders_replaced")
    assert first is not second
    others = _class(5)
    assert classmates.index_for(first, "s", others) is classmates.index_for(first, "s", others)
    assert classmates.index_for(second, "s", others) is not classmates.index_for(first, "s", others)


def test_a_class_given_as_a_generator_works():
    exercise = get("ex3_5")
    salt, others = "generator", _class(30)
    theirs = right(exercise, exercise.params_for(others[9], salt))
    fb = verdict(
        "ex3_5", payload(exercise, theirs), student=others[0], salt=salt, others=iter(others)
    )
    assert fb.code == "other_variant"


def test_payload_made_by_the_notebook_is_judged_the_same():
    exercise = get("ex3_2a")
    salt = variants.DEFAULT_SALT
    p = exercise.params_for(CLASS[1], salt)
    made = make_payload(exercise, exercise.serialize(exercise.expected_for(p)))
    fb = verdict("ex3_2a", made, student=CLASS[2], salt=salt, others=CLASS)
    assert fb.code == "other_variant" and fb.points == 0


# --- a frame: the cells of its canonical quaternion, for the geodesic tolerance ---------------


def _random_axis(rng) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


@pytest.mark.parametrize("exercise_id", ["ex3_3_turn_frame", "ex_quat_turn_frame"])
def test_a_frame_is_indexed_and_every_classmate_it_is_right_for_is_found(exercise_id):
    """The frame kind has forms: a wrong frame is looked up, not compared with the class. Every
    frame the exact check says ✓ to for a classmate (turned up to the tolerance, in any
    direction, q or −q, rounded to the four decimals the widget keeps, orthogonal only within
    its 1e-5) has that classmate among its candidates, and the candidates are few."""
    import rotkit as rk
    from rotkit.grading.kinds import FRAME_WITHIN_MAX, TABLE

    assert TABLE["frame"].forms is not None
    exercise = get(exercise_id)
    within = exercise.options.within
    salt, others = f"frames-{exercise_id}", _class(300)
    index = classmates.index_for(exercise, salt, others)
    assert index.indexed
    rng = np.random.default_rng(7)
    found = 0
    for k, other in enumerate(others[:60]):
        E = np.asarray(exercise.expected_for(exercise.params_for(other, salt)))
        for off in (0.0, 0.5, 0.999):
            A = rk.rodrigues(_random_axis(rng), off * within) @ E
            if k % 3 == 1:  # the kept call's four decimals, put back onto SO(3) by the widget
                U, _s, Vt = np.linalg.svd(np.round(A, 4))
                A = U @ Vt
            if k % 3 == 2:
                A = A @ (np.eye(3) + 4e-6 * np.diag([1.0, -1.0, 1.0]))  # orthogonal within 1e-5
            data = A.tolist()
            if exercise.check_data(data, exercise.params_for(other, salt)).passed:
                found += 1
                assert other in index.candidates(data).classmates, (other, off)
        # a frame beyond 2 × the index's angle in any direction: not a candidate
        far = rk.rodrigues(_random_axis(rng), 6 * FRAME_WITHIN_MAX) @ E
        assert other not in index.candidates(far.tolist()).classmates
    assert found >= 170  # all but the few turned 0.999 × within off a kept matrix
    sizes = [len(index.candidates(rk.rodrigues(_random_axis(rng), 1.0).tolist()).classmates)
             for _ in range(50)]  # fmt: skip
    assert sum(sizes) / len(sizes) <= 0.01 * len(others), sizes  # ~0.8 of 300 classmates
    assert index.candidates(np.diag([1.0, 1.0, -1.0]).tolist()) == (False, [])  # a reflection
    assert index.candidates(np.ones((3, 3)).tolist()) == (False, [])


def test_a_frame_on_the_borders_of_the_grid_still_finds_its_classmate():
    """The worst case of the proof: a classmate's quaternion whose components sit on cell
    borders, and answers at the full tolerance either side of them."""
    import rotkit as rk
    from rotkit.grading import kinds

    h = kinds._FRAME_CELL
    # a unit quaternion with three components on borders (k + ½) h, the scalar making it unit
    q = np.array([0.0, 1.5 * h, -2.5 * h, 0.5 * h])
    q[0] = math.sqrt(1.0 - float(q[1:] @ q[1:]))
    E = rk.quat_to_matrix(q)
    exercise = register(
        define(id="test_frame_borders", kind="frame", expected=lambda: E), replace=True
    )
    index = classmates.Index(exercise, "borders", [])
    rng = np.random.default_rng(3)
    for _turn in range(200):
        A = rk.rodrigues(_random_axis(rng), exercise.options.within * 0.9999) @ E
        assert exercise.check_data(A.tolist()).passed
        assert index.candidates(A.tolist()).lecture
    assert not index.candidates(rk.rodrigues([0, 0, 1.0], 0.5) @ E).lecture


def test_a_frame_exercise_may_not_ask_for_more_than_the_index_is_cut_for():
    from rotkit.grading.kinds import FRAME_WITHIN_MAX, Options

    Options(within=FRAME_WITHIN_MAX)
    with pytest.raises(ValueError, match="within"):
        Options(within=FRAME_WITHIN_MAX * 1.01)
