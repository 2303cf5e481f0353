"""The third edition's corrections of part 3 (assignment ``kinematics``): each wrong answer
the second edition misdiagnosed gets the diagnosis of its real mistake, ω is drawn so that
roundness tells nothing, the log is drawn near π too, the q-drift hint does not state the
answer, and the reasoning exercises (ω_body from Euler angles of time, the direction no
rates produce at the lock) are diagnosed."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

import rotkit as rk
from rotkit.grading import exercise

STUDENTS = [f"{100000 + 7919 * k % 900000:06d}" for k in range(120)]


@functools.cache
def drawn(exercise_id: str, student: str) -> dict:
    return exercise(exercise_id).params_for(student)


# --- §1.2: three diagnoses that said the wrong thing --------------------------------------------


@pytest.mark.parametrize("student", STUDENTS[:40])
def test_rates_from_the_body_jacobian_are_told_they_are_rates(student):
    ex = exercise("ex_gimbal_rates")
    p = drawn("ex_gimbal_rates", student)
    angles = [p["psi"], p["theta"], p["phi"]]
    rates = np.linalg.solve(rk.euler_rates_matrix(angles, "ZYX", "body"), p["omega"])
    feedback = ex.check(rates, p)
    assert feedback.code == "wrong_order"
    assert "This is ω in the body frame" not in feedback.message
    assert "J_body = RᵀJ" in feedback.message and "rates" in feedback.message


@pytest.mark.parametrize("student", STUDENTS[:40])
def test_the_exact_step_with_omega_read_in_the_body_frame_is_told_so(student):
    ex = exercise("ex_exact_step")
    p = drawn("ex_exact_step", student)
    R0 = rk.rodrigues(p["axis0"], p["theta0"])
    feedback = ex.check(R0 @ rk.so3_exp(p["dt"] * np.asarray(p["omega"])), p)
    assert feedback.code == "wrong_order"
    assert "body-frame vector" in feedback.message, feedback.message
    assert "wrong order" not in feedback.message


@pytest.mark.parametrize("student", STUDENTS[:40])
def test_the_log_of_the_same_rotation_beyond_pi_is_told_so(student):
    ex = exercise("ex_so3_log")
    p = drawn("ex_so3_log", student)
    v = ex.expected_for(p)
    theta = float(np.linalg.norm(v))
    beyond = (theta - 2 * math.pi) * v / theta  # ‖·‖ = 2π − θ, the same rotation
    assert np.allclose(rk.so3_exp(beyond), p["R"], atol=1e-9)
    feedback = ex.check(beyond, p)
    assert feedback.code == "wrong"
    assert "same rotation" in feedback.message and "[0, π]" in feedback.message
    assert "numbers are not right" not in feedback.message


# --- §1.4: one angle symbol per assignment (ϑ in the quaternion chapter, as the lecture) -------

SYMBOL = {"rotations": "θ", "quaternions": "ϑ", "kinematics": "θ"}


def _symbols(text: str) -> set[str]:
    found = set()
    if "ϑ" in text or "\\vartheta" in text:
        found.add("ϑ")
    if "θ" in text or "\\theta" in text.replace("\\vartheta", ""):
        found.add("θ")
    return found


def _texts(exercise_id: str):
    """What the student reads of one exercise: its title, its statement (the lecture's numbers
    and one student's) and its key's messages."""
    ex = exercise(exercise_id)
    yield "title", ex.shown_title()
    for p in (None, ex.params_for(STUDENTS[0])):
        yield "statement", ex.statement_for(p)
        if ex.has_key:
            for m in ex.mistakes_for(p):
                if m.message is not None:
                    yield f"mistake {m.code}", m.message


@pytest.mark.parametrize("lang", ["en", "fr"])
@pytest.mark.parametrize("assignment", sorted(SYMBOL))
def test_an_assignment_writes_its_angle_with_one_symbol(assignment, lang):
    from rotkit.grading import i18n
    from rotkit.grading.catalog import assignment_ids

    wrong = []
    i18n.set_language(lang)
    try:
        for exercise_id in assignment_ids(assignment):
            for where, text in _texts(exercise_id):
                other = _symbols(i18n._(text)) - {SYMBOL[assignment]}
                if other:
                    wrong.append((exercise_id, where, i18n._(text)[:90]))
    finally:
        i18n.set_language(None)
    assert not wrong, wrong


def _turn(R, degrees):
    """R turned a further ``degrees`` about a fixed axis off the coordinate planes."""
    return rk.rodrigues(np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8]),
                        math.radians(degrees)) @ R  # fmt: skip


def _wrong_answers(ex, p):
    """Wrong answers of every kind of mistake the checks name for exercise ``ex`` with the
    numbers ``p``: its key's mistakes, its factors' (the other order, signs, degrees, halved
    and doubled angles, another axis), the kind's generic ones, and per kind the answers the
    check diagnoses from the expected one alone (an axis/angle halved, doubled, in degrees, the
    axis not unit; a quaternion scalar last, not unit; a screw's sense reversed…)."""
    from rotkit.grading.diagnose import factor_candidates, generic_candidates, normalize_factors

    rule, e = ex.rule, ex.expected_for(p)
    yield from (m.answer for m in ex.mistakes_for(p))
    yield from (answer for answer, _code in rule.generic(e))
    rotations = []
    factors = ex.factors_for(p)
    if factors is not None and rule.from_rotation is not None:
        rep = "quaternion" if ex.kind == "quaternion" else "matrix"
        rotations += [M for _c, _m, M in factor_candidates(normalize_factors(factors),
                                                           ex.options.frame, rep)]  # fmt: skip
    if ex.kind in ("matrix", "quaternion", "frame"):
        E = rk.quat_to_matrix(e) if ex.kind == "quaternion" else np.asarray(e, dtype=float)
        rotations += [M for _c, _m, M in generic_candidates(E)]
        rotations += [_turn(E, 0.05), _turn(E, 5.0), _turn(E, 60.0)]
    for M in rotations:
        if ex.kind == "quaternion":
            if np.allclose(M.T @ M, np.eye(3), atol=1e-9) and np.linalg.det(M) > 0:
                yield rk.quat_from_matrix(M)
        else:
            yield M
    if ex.kind == "matrix":
        yield np.ones((3, 3))
        yield np.diag([1.0, 1.0, -1.0]) @ np.asarray(e)
    if ex.kind == "quaternion":
        q = np.asarray(e, dtype=float)
        yield from (2 * q, q + 1e-4, np.roll(q, -1), rk.quat_conjugate(q))
    if ex.kind == "axis_angle":
        n, theta = np.asarray(e[0], dtype=float), float(e[1])
        other = np.cross(n, [0.6, 0.0, 0.8])
        other /= np.linalg.norm(other)
        for angle in (theta / 2, 2 * theta, np.degrees(theta), -theta, theta + 1e-4):
            yield (n, angle)
        yield from ((2 * n, theta), (0.0 * n, theta), (other, theta), (other, 0.3))
    if ex.kind == "screw":
        n, point, theta, d = (np.asarray(e[0], float), np.asarray(e[1], float), float(e[2]),
                              float(e[3]))  # fmt: skip
        for angle, dd in ((np.degrees(theta), d), (-theta, d), (theta, -d), (theta / 2, d)):
            yield (n, point, angle, dd)
        yield from ((2 * n, point, theta, d), (n, point + 0.5, theta, d), (-n, point, theta, d))
    if ex.kind == "transform":
        T = np.asarray(e, dtype=float)
        for R in (T[:3, :3].T, _turn(T[:3, :3], 20.0), np.ones((3, 3))):
            yield np.block([[R, T[:3, 3:]], [T[3:]]])
        yield from (np.linalg.inv(T), T.T, np.block([[T[:3, :3], -T[:3, 3:]], [T[3:]]]))
    if ex.kind in ("number", "vector"):
        x = np.asarray(e, dtype=float)
        yield from (x / 2, 2 * x, np.degrees(x), -x, x + 0.5)
    if ex.kind == "symbolic":
        import sympy as sp

        expr = sp.sympify(e)
        yield expr.T if hasattr(expr, "T") else -expr
        for symbol in sorted(expr.free_symbols, key=str):
            yield from (expr.subs(symbol, symbol / 2), expr.subs(symbol, 2 * symbol))
    if ex.kind == "choice":
        yield from (set(), {"none of these"})


@pytest.mark.parametrize("lang", ["en", "fr"])
@pytest.mark.parametrize("assignment", sorted(SYMBOL))
def test_every_message_of_a_check_writes_the_assignments_angle(assignment, lang):
    """What a student is told of a wrong answer writes the angle as the assignment does: ϑ
    in the quaternion chapter, θ in the others, for every mistake the checks name (halved,
    doubled, degrees, scalar last, the sense of a screw…), in English and in French."""
    from rotkit.grading import i18n
    from rotkit.grading.catalog import assignment_ids

    wrong, told = [], 0
    with i18n.using(lang):
        for exercise_id in assignment_ids(assignment):
            ex = exercise(exercise_id)
            if ex.kind == "function":
                continue  # run on inputs of its own: tests/test_partial_credit.py
            for p in (None, ex.params_for(STUDENTS[0])):
                for answer in _wrong_answers(ex, p):
                    feedback = ex.check(answer, p)
                    told += 1
                    other = _symbols(feedback.message) - {SYMBOL[assignment]}
                    if other:
                        wrong.append((exercise_id, feedback.code, feedback.message[:100]))
    assert told > 100
    assert not wrong, sorted(set(wrong))


@pytest.mark.parametrize("assignment", sorted(SYMBOL))
def test_every_exercise_checks_with_its_assignments_angle(assignment):
    """The checks write the angle with the exercise's ``Options.symbol``: each exercise of an
    assignment sets its assignment's (a new one too, whatever mistakes the test above drives)."""
    from rotkit.grading.catalog import assignment_ids
    from rotkit.grading.kinds import Options

    assert {exercise(i).options.symbol for i in assignment_ids(assignment)} == {SYMBOL[assignment]}
    with pytest.raises(ValueError, match="symbol"):
        Options(symbol="t")


def test_the_quaternion_notebook_prints_the_angle_it_names():
    """quaternions/01 promises ϑ everywhere: no cell prints a θ (only the erratum's remark
    and the check that there is none may name it)."""
    import json
    from pathlib import Path

    nb = json.loads(
        (Path(__file__).parents[1] / "solutions/quaternions/01-quaternions.ipynb").read_text()
    )
    for cell in nb["cells"]:
        if cell["cell_type"] != "code":
            continue
        for line in "".join(cell["source"]).splitlines():
            if "print(" in line and "θ" in line:
                assert "a θ beside it" in line, line


# --- §1.5: give-aways and plug-ins ---------------------------------------------------------------

#: The exercises that draw an ω (rad/s) with :func:`catalog.kinematics.common.omega`.
OMEGA_DRAWN = ("ex_gimbal_rates", "ex_quat_rate", "ex_drift_det", "ex_quat_drift", "ex_exact_step")


def _decimals(x: float) -> int:
    for k in range(8):
        if abs(x * 10**k - round(x * 10**k)) < 1e-9:
            return k
    return 8


@pytest.mark.parametrize("exercise_id", OMEGA_DRAWN)
def test_omega_is_drawn_with_three_decimals(exercise_id):
    places = [_decimals(c) for s in STUDENTS for c in drawn(exercise_id, s)["omega"]]
    assert max(places) == 3 and places.count(3) > len(places) / 2


def _round(v, places=3) -> bool:
    return all(_decimals(float(c)) <= places for c in np.asarray(v, dtype=float))


def test_the_roundness_of_omega_does_not_tell_the_frame():
    """ex_omega_fixed: the drawn ω is given in either frame, so the right answer is the round
    one for about half of the students, the other frame's for the others."""
    ex = exercise("ex_omega_fixed")
    round_right = 0
    for student in STUDENTS:
        p = drawn("ex_omega_fixed", student)
        R, R_dot = np.array(p["R"]), np.array(p["R_dot"])
        right, other = ex.expected_for(p), rk.vee(R.T @ R_dot)
        assert _round(right) != _round(other), student  # exactly one is the drawn ω
        round_right += _round(right)
    assert 0.3 * len(STUDENTS) < round_right < 0.7 * len(STUDENTS)


def test_the_log_is_drawn_near_pi_too_and_stays_well_posed():
    ex = exercise("ex_so3_log")
    angles = []
    for student in STUDENTS:
        p = drawn("ex_so3_log", student)
        assert ex.ambiguities(p) == []
        angles.append(math.degrees(float(np.linalg.norm(ex.expected_for(p)))))
    near = [a for a in angles if a >= 170]
    assert len(near) > len(STUDENTS) / 5 and max(near) <= 179.9 + 1e-9
    assert all(20 - 1e-9 <= a <= 160 + 1e-9 or 170 - 1e-9 <= a <= 179.9 + 1e-9 for a in angles)


def test_near_pi_the_inverse_and_the_same_rotation_beyond_pi_are_told_apart():
    """Near π the inverse (−θ n) and the same rotation beyond π ((θ − 2π) n) are close: both
    are named, each with its own message, for every near-π draw."""
    ex = exercise("ex_so3_log")
    seen = 0
    for student in STUDENTS:
        p = drawn("ex_so3_log", student)
        v = ex.expected_for(p)
        theta = float(np.linalg.norm(v))
        if theta < math.radians(170):
            continue
        seen += 1
        inverse, beyond = ex.check(-v, p), ex.check((theta - 2 * math.pi) * v / theta, p)
        assert inverse.code == "inverse" and beyond.code == "wrong"
        assert inverse.message != beyond.message
    assert seen > 0


def _notebook(name: str) -> list[dict]:
    import json
    from pathlib import Path

    path = Path(__file__).parents[1] / "solutions" / "kinematics" / f"{name}.ipynb"
    return json.loads(path.read_text())["cells"]


def test_the_q_drift_hint_does_not_state_the_one_step_factor():
    cells = _notebook("03-integration-drift")
    end = next(i for i, c in enumerate(cells) if c.get("id") == "ex-qnorm-answer")
    start = max(i for i, c in enumerate(cells[:end]) if "grade(" in "".join(c["source"]))
    above = "".join("".join(c["source"]) for c in cells[start:end] if c["cell_type"] == "markdown")
    squeezed = above.replace(" ", "").replace("\\,", "").replace("\n", "")
    for giveaway in (
        "\\{1,\\tfrac12\\Deltat",
        "\\{1,\\frac12\\Deltat",
        "{1,½Δtω}",
        "normsmultiply",
    ):
        assert giveaway not in squeezed, giveaway


# --- §1.5: the reasoning exercises ---------------------------------------------------------------


@pytest.mark.parametrize("student", STUDENTS[:30])
def test_omega_body_from_euler_angles_of_time_and_its_mistakes(student):
    ex = exercise("ex_omega_body")
    p = drawn("ex_omega_body", student)
    t = p["t1"]

    def angles(s):
        return np.array(
            [p["psi0"] + p["a"] * s, p["theta0"] + p["b"] * s * s, p["phi0"] + p["c"] * s]
        )

    def R(s):
        a = angles(s)
        return rk.rot_z(a[0]) @ rk.rot_y(a[1]) @ rk.rot_x(a[2])

    h = 1e-6  # an independent oracle: Rᵀ Ṙ by central differences
    W = R(t).T @ (R(t + h) - R(t - h)) / (2 * h)
    assert np.allclose(ex.expected_for(p), rk.vee(W), atol=1e-6)
    rates = np.array([p["a"], 2 * p["b"] * t, p["c"]])
    fixed = rk.euler_rates_matrix(angles(t)) @ rates
    assert ex.check(fixed, p).code == "wrong_order"
    assert "rates" in ex.check(rates, p).message
    assert (
        "2 b t"
        in ex.check(
            rk.euler_rates_matrix(angles(t), "ZYX", "body") @ (rates * [1, 0.5, 1]), p
        ).message
    )
    assert "t = 0" in ex.check(rk.euler_rates_matrix(angles(0.0), "ZYX", "body") @ rates, p).message


@pytest.mark.parametrize("student", STUDENTS[:30])
def test_the_direction_no_rates_produce_at_the_lock(student):
    ex = exercise("ex_lock_direction")
    p = drawn("ex_lock_direction", student)
    J = rk.euler_rates_matrix([p["psi"], p["theta"], p["phi"]])
    assert abs(abs(math.degrees(p["theta"])) - 90) < 1e-9
    n = ex.expected_for(p)
    # an independent oracle: the left null vector of J, from the SVD
    U, S, _Vt = np.linalg.svd(J)
    assert S[2] < 1e-12 and np.isclose(abs(U[:, 2] @ n), 1.0) and n[0] > 0
    assert np.allclose(n @ J, 0.0, atol=1e-12)
    assert ex.check(-n, p).code == "inverse"
    assert ex.check(np.array([0.0, 0.0, 1.0]), p).code == "wrong"
    R = rk.euler_to_matrix([p["psi"], p["theta"], p["phi"]])
    assert ex.check(R.T @ n, p).code == "wrong_order"
    assert ex.check(-(R.T @ n), p).code == "wrong_order"
