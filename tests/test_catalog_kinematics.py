"""The exercises of part 3 (assignment `kinematics`, beyond the slides): every student's draw
is well posed, statements do not give the answer away, each known mistake gets its own
diagnosis, the lecture's answer is told apart from the student's, the tools rules refuse the
shortcut and accept honest code, and the write-your-own matrix → Euler angles is run at and
within 1e-9 of gimbal lock."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

import rotkit as rk
from rotkit.grading import exercise
from rotkit.grading.catalog import assignment_ids, total
from rotkit.grading.diagnose import factor_candidates, normalize_factors
from rotkit.grading.exercises import to_numbers
from rotkit.grading.function_answers import run_function

STUDENTS = [f"{100000 + 7919 * k % 900000:06d}" for k in range(200)]
IDS = assignment_ids("kinematics")
DRAWN = [i for i in IDS if exercise(i).draw is not None]
LECTURE = "the lecture's numbers"


@functools.cache
def drawn(exercise_id: str, student: str) -> dict:
    """A student's parameters (drawn once per test session)."""
    return exercise(exercise_id).params_for(student)


def test_ids_in_notebook_order_and_20_points():
    assert IDS == (
        "ex_euler_zyx",
        "ex_euler_zyz",
        "ex_gimbal_lock",
        "ex_gimbal_rates",
        "ex_matrix_to_euler",
        "ex_omega_fixed",
        "ex_omega_body",
        "ex_quat_rate",
        "ex_so3_log",
        "ex_drift_det",
        "ex_quat_drift",
        "ex_exact_step",
        "ex_project",
    )
    assert total("kinematics") == sum(exercise(i).points for i in IDS)
    assert set(DRAWN) == set(IDS) - {"ex_matrix_to_euler"}


# --- draws -------------------------------------------------------------------------------------


@pytest.mark.parametrize("exercise_id", DRAWN)
def test_every_draw_is_well_posed_and_right_for_its_own_oracle(exercise_id):
    ex = exercise(exercise_id)
    seen = set()
    for student in STUDENTS:
        p = drawn(exercise_id, student)
        assert ex.ambiguities(p) == [], (student, p)
        assert ex.check(ex.expected_for(p), p).passed
        seen.add(repr(sorted(p.items())))
    assert len(seen) > (5 if exercise_id == "ex_gimbal_lock" else 150)


def _angles_in_whole_degrees(values):
    for a in values:
        degrees = math.degrees(a)
        assert abs(degrees - round(degrees)) < 1e-9 and round(degrees) % 45 != 0, degrees


def test_angles_are_whole_degrees_not_multiples_of_45():
    for student in STUDENTS[:50]:
        _angles_in_whole_degrees(drawn("ex_euler_zyx", student).values())
        _angles_in_whole_degrees(drawn("ex_euler_zyz", student).values())
        p = drawn("ex_gimbal_rates", student)
        _angles_in_whole_degrees([p["psi"], p["theta"], p["phi"]])
        assert 78 <= abs(math.degrees(p["theta"])) <= 87  # near the lock, not at it
        _angles_in_whole_degrees([drawn("ex_exact_step", student)["theta0"]])


def test_expected_answers_agree_with_independent_formulas():
    for student in STUDENTS[:40]:
        p = drawn("ex_euler_zyx", student)
        R = rk.rot_z(p["psi"]) @ rk.rot_y(p["theta"]) @ rk.rot_x(p["phi"])
        assert np.allclose(exercise("ex_euler_zyx").expected_for(p), R)
        p = drawn("ex_gimbal_rates", student)
        J = rk.euler_rates_matrix([p["psi"], p["theta"], p["phi"]])
        assert np.allclose(J @ exercise("ex_gimbal_rates").expected_for(p), p["omega"])
        p = drawn("ex_omega_fixed", student)
        w = exercise("ex_omega_fixed").expected_for(p)
        assert np.allclose(rk.skew(w) @ np.array(p["R"]), p["R_dot"])
        p = drawn("ex_drift_det", student)
        M = np.linalg.matrix_power(np.eye(3) + p["dt"] * rk.skew(p["omega"]), p["steps"])
        assert np.isclose(exercise("ex_drift_det").expected_for(p), np.linalg.det(M))
        p = drawn("ex_quat_drift", student)
        q = np.array([1.0, 0, 0, 0])
        for _ in range(p["steps"]):
            q = rk.integrate_step(q, p["omega"], p["dt"], method="euler")
        assert np.isclose(exercise("ex_quat_drift").expected_for(p), np.linalg.norm(q))
        p = drawn("ex_so3_log", student)
        assert np.allclose(rk.so3_exp(exercise("ex_so3_log").expected_for(p)), p["R"])


# --- statements ---------------------------------------------------------------------------------


def _renderings(value) -> list[str]:
    """How an expected answer could appear in a statement: each entry to 2-4 decimals."""
    a = np.atleast_1d(np.asarray(to_numbers(value), dtype=float)).ravel()
    out = []
    for digits in (3, 4):
        out.append(", ".join(f"{x:.{digits}f}".replace("-", "−") for x in a))
        out.append(" & ".join(f"{x:.{digits}f}".replace("-", "−") for x in a[:3]))
    return out


@pytest.mark.parametrize("exercise_id", DRAWN)
def test_statements_render_with_the_numbers_but_without_the_answer(exercise_id):
    ex = exercise(exercise_id)
    for student in STUDENTS[:60]:
        p = drawn(exercise_id, student)
        text = ex.statement_for(p)
        assert text and "{" not in text.replace(r"\begin{bmatrix}", "").replace(
            r"\end{bmatrix}", ""
        ).replace(r"\{", "").replace(r"\}", "").replace("{1, 0, 0, 0}", ""), text
        if ex.kind == "choice":
            assert not any(choice in text for choice in ex.options.choices)
            continue
        for shown in _renderings(ex.expected_for(p)):
            assert shown not in text, (student, shown)


# --- diagnoses ----------------------------------------------------------------------------------


def _diagnosable(ex, p) -> list:
    """What ``ex`` names for these numbers: its known mistakes, and for an exercise defined
    by its factors each distinct rotation its factors' mistakes make (the first explanation
    of one, the one its check names)."""
    out = list(ex.mistakes_for(p))
    factors = ex.factors_for(p)
    if factors is not None:
        seen = []
        for code, message, M in factor_candidates(normalize_factors(factors), ex.options.frame):
            if not any(np.abs(M - S).max() <= 1e-9 for S in seen):
                seen.append(M)
                out.append((M, code, message))
    return out


@pytest.mark.parametrize("exercise_id", [i for i in DRAWN if _diagnosable(exercise(i), None)])
def test_each_known_mistake_gets_its_own_code_and_message(exercise_id):
    ex = exercise(exercise_id)
    codes = set()
    for student in STUDENTS:
        p = drawn(exercise_id, student)
        for wrong, code, message in _diagnosable(ex, p):
            feedback = ex.check(wrong, p)
            assert feedback.code == code, (student, code)
            if message is not None:
                assert feedback.message == message, (student, code)
            codes.add(code)
    assert codes - {"wrong"} or exercise_id in ("ex_drift_det", "ex_project")


def test_the_likely_mistakes_are_named():
    p = drawn("ex_euler_zyx", STUDENTS[0])
    extrinsic = rk.rot_x(p["phi"]) @ rk.rot_y(p["theta"]) @ rk.rot_z(p["psi"])
    assert exercise("ex_euler_zyx").check(extrinsic, p).code == "wrong_order"
    in_degrees = rk.euler_to_matrix(np.degrees([p["psi"], p["theta"], p["phi"]]))
    assert exercise("ex_euler_zyx").check(in_degrees, p).code == "degrees"
    p = drawn("ex_omega_fixed", STUDENTS[1])
    R, R_dot = np.array(p["R"]), np.array(p["R_dot"])
    assert exercise("ex_omega_fixed").check(rk.vee(R.T @ R_dot), p).code == "wrong_order"
    assert exercise("ex_omega_fixed").check(rk.vee(R @ R_dot.T), p).code == "inverse"
    p = drawn("ex_quat_rate", STUDENTS[2])
    body = 0.5 * rk.quat_multiply(p["q"], np.concatenate([[0.0], p["omega"]]))
    assert exercise("ex_quat_rate").check(body, p).code == "wrong_order"
    p = drawn("ex_drift_det", STUDENTS[3])
    h2 = p["dt"] ** 2 * np.dot(p["omega"], p["omega"])
    assert (
        "eigenvector" in exercise("ex_drift_det").check((1 + h2) ** (1.5 * p["steps"]), p).message
    )


@pytest.mark.parametrize("exercise_id", DRAWN)
def test_the_lectures_answer_is_another_variant(exercise_id):
    ex = exercise(exercise_id)
    lecture_answer = ex.serialize(ex.expected_for(None))
    told = 0
    for student in STUDENTS:
        p = drawn(exercise_id, student)
        feedback = ex.judge(lecture_answer, p, [(LECTURE, dict(ex.params))])
        if not feedback.passed:
            assert feedback.code == "other_variant", (student, feedback)
            told += 1
    assert told >= (50 if exercise_id == "ex_gimbal_lock" else 195)


# --- tools --------------------------------------------------------------------------------------

SETUP = "import numpy as np\nimport rotkit as rk\nfrom rotkit.grading import check, params"

SHORTCUTS = {
    "ex_euler_zyx": (
        'R_zyx = rk.euler_to_matrix([p["psi"], p["theta"], p["phi"]], "ZYX")',
        'R_zyx = rk.rot_z(p["psi"]) @ rk.rot_y(p["theta"]) @ rk.rot_x(p["phi"])',
        "R_zyx",
    ),
    "ex_euler_zyz": (
        'R_zyz = rk.compose(rk.rot_z(p["gamma"]), rk.rot_y(p["beta"]), rk.rot_z(p["alpha"]))',
        'R_zyz = rk.rot_z(p["alpha"]) @ rk.rot_y(p["beta"]) @ rk.rot_z(p["gamma"])',
        "R_zyz",
    ),
    "ex_gimbal_rates": (
        'rates = np.linalg.solve(rk.euler_rates_matrix([p["psi"], p["theta"], p["phi"]]), '
        'p["omega"])',
        'e_x, e_y, e_z = np.eye(3)\nJ = np.column_stack([e_z, rk.rot_z(p["psi"]) @ e_y, '
        'rk.rot_z(p["psi"]) @ rk.rot_y(p["theta"]) @ e_x])\nrates = np.linalg.solve(J, p["omega"])',
        "rates",
    ),
    "ex_omega_fixed": (
        'omega_fixed = rk.angular_velocity(p["R"], p["R_dot"])',
        'W = np.asarray(p["R_dot"]) @ np.asarray(p["R"]).T\n'
        "omega_fixed = np.array([W[2, 1], W[0, 2], W[1, 0]])",
        "omega_fixed",
    ),
    "ex_omega_body": (
        'from rotkit import angular_velocity as av\nomega_body = av(p["R"], p["R_dot"], "body")',
        'W = np.asarray(p["R"]).T @ np.asarray(p["R_dot"])\n'
        "omega_body = np.array([W[2, 1], W[0, 2], W[1, 0]])",
        "omega_body",
    ),
    "ex_quat_rate": (
        'q_dot = rk.quat_derivative(p["q"], p["omega"])',
        'q_dot = 0.5 * rk.quat_multiply(np.concatenate([[0.0], p["omega"]]), p["q"])',
        "q_dot",
    ),
    "ex_so3_log": (
        'from scipy.linalg import logm\nv = rk.vee(logm(p["R"]).real)',
        'R = np.asarray(p["R"])\nt = np.arccos((np.trace(R) - 1) / 2)\n'
        "v = t / (2 * np.sin(t)) * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], "
        "R[1, 0] - R[0, 1]])",
        "v",
    ),
    "ex_drift_det": (
        'det_n = np.linalg.det(np.linalg.matrix_power(np.eye(3) + p["dt"] * rk.skew(p["omega"]), '
        'p["steps"]))',
        'det_n = (1 + p["dt"] ** 2 * np.dot(p["omega"], p["omega"])) ** p["steps"]',
        "det_n",
    ),
    "ex_quat_drift": (
        "q = np.array([1.0, 0, 0, 0])\n"
        'for _ in range(p["steps"]):\n    q = rk.integrate_step(q, p["omega"], p["dt"], '
        'method="euler")\nnorm_n = np.linalg.norm(q)',
        'norm_n = (1 + p["dt"] ** 2 * np.dot(p["omega"], p["omega"]) / 4) ** (p["steps"] / 2)',
        "norm_n",
    ),
    "ex_exact_step": (
        'R_1 = rk.integrate_step(rk.rodrigues(p["axis0"], p["theta0"]), p["omega"], p["dt"])',
        'R_1 = rk.so3_exp(p["dt"] * np.asarray(p["omega"])) @ rk.rodrigues(p["axis0"], '
        'p["theta0"])',
        "R_1",
    ),
    "ex_project": (
        'R_near = rk.project_to_so3(p["M"])',
        'U, S, Vt = np.linalg.svd(np.asarray(p["M"]))\nR_near = U @ Vt',
        "R_near",
    ),
    "ex_matrix_to_euler": (
        "def matrix_to_euler(R):\n    return rk.matrix_to_euler(R)",
        "def matrix_to_euler(R):\n    return np.array([np.arctan2(R[1, 0], R[0, 0]), "
        "-np.arcsin(R[2, 0]), np.arctan2(R[2, 1], R[2, 2])])",
        "matrix_to_euler",
    ),
}


def test_every_exercise_with_tools_is_in_the_table():
    with_tools = {i for i in IDS if exercise(i).tools is not None}
    assert with_tools == set(SHORTCUTS)


@pytest.mark.parametrize("exercise_id", sorted(SHORTCUTS))
def test_tools_refuse_the_shortcut_and_accept_honest_code(exercise_id):
    shortcut, honest, name = SHORTCUTS[exercise_id]
    ex = exercise(exercise_id)
    # a function exercise has no parameters (and numpy_only refuses rotkit.grading.params too)
    fetch = "" if exercise(exercise_id).kind == "function" else f'p = params("{exercise_id}")'
    call = f'check("{exercise_id}", {name})'
    refused = ex.forbidden([SETUP, fetch + "\n" + shortcut, call], 2)
    assert refused is not None and refused.code == "forbidden", exercise_id
    assert ex.forbidden([SETUP, fetch + "\n" + honest, call], 2) is None, exercise_id


# --- the function exercise: matrix → ZYX angles -------------------------------------------------


def _pitch_distance_to_lock(R) -> float:
    R = np.array(R)
    return abs(math.pi / 2 - abs(float(np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0])))))


def test_function_cases_include_the_lock_and_within_1e9_of_it():
    cases = exercise("ex_matrix_to_euler").key.function.cases()
    distances = [_pitch_distance_to_lock(args[0]) for _, args in cases]
    assert any(d == 0.0 for d in distances)
    near = [d for d in distances if 0 < d <= 1.5e-9]
    assert len(near) >= 2
    exact = [np.array(args[0]) for _, args in cases if _pitch_distance_to_lock(args[0]) == 0.0]
    assert all(R[0, 0] == R[1, 0] == R[2, 1] == R[2, 2] == 0.0 for R in exact)


def _robust(R):
    c = np.hypot(R[0, 0], R[1, 0])
    theta = np.arctan2(-R[2, 0], c)
    if c < 1e-8:  # √ε: below it r11, r21 of a rounded matrix are noise
        return np.array([np.arctan2(-R[0, 1], R[1, 1]), theta, 0.0])
    return np.array([np.arctan2(R[1, 0], R[0, 0]), theta, np.arctan2(R[2, 1], R[2, 2])])


def _textbook(R):
    return np.array(
        [np.arctan2(R[1, 0], R[0, 0]), -np.arcsin(R[2, 0]), np.arctan2(R[2, 1], R[2, 2])]
    )


def _verdict(fn):
    ex = exercise("ex_matrix_to_euler")
    return ex.check_data(run_function(ex.key.function, fn))


def test_robust_function_passes_and_the_usual_mistakes_are_named():
    assert _verdict(_robust).passed
    textbook = _verdict(_textbook)
    assert not textbook.passed and "lock" in textbook.message
    assert _verdict(lambda R: np.degrees(_robust(R))).code == "degrees"
    assert _verdict(lambda R: _robust(R)[::-1]).code == "wrong_order"

    def extrinsic(R):  # the angles of R = R_x(φ) R_y(θ) R_z(ψ)
        return -_robust(np.asarray(R).T)

    assert _verdict(extrinsic).code == "wrong_order"
    assert _verdict(lambda R: rk.matrix_to_euler(R)).code == "forbidden"


def _zyx(lock_below, naive=False):
    """A student's matrix → ZYX angles: the lock branch below |cos θ| = ``lock_below``, or the
    textbook's (θ = −asin r31, a lock branch only on exact zeros) when ``naive``."""

    def extract(R):
        R = np.asarray(R, dtype=float)
        if naive:
            theta = -np.arcsin(np.clip(R[2, 0], -1.0, 1.0))
            locked = R[0, 0] == 0.0 and R[1, 0] == 0.0
        else:
            cos_theta = np.hypot(R[0, 0], R[1, 0])
            theta, locked = np.arctan2(-R[2, 0], cos_theta), cos_theta < lock_below
        if locked:
            return np.array([np.arctan2(-R[0, 1], R[1, 1]), theta, 0.0])
        return np.array([np.arctan2(R[1, 0], R[0, 0]), theta, np.arctan2(R[2, 1], R[2, 2])])

    return extract


def test_matrix_to_euler_measures_robustness_on_rounded_matrices():
    """Near the lock the inputs are rounded through a quaternion, so the textbook formula
    (and a lock threshold at 1e-12) loses the "near the lock" share; a threshold near √ε
    passes every input."""
    ex = exercise("ex_matrix_to_euler")
    spec = ex.key.function
    for _attempt in range(3):
        assert ex.check_data(run_function(spec, _zyx(1e-8))).passed
    for weak in (_zyx(0.0, naive=True), _zyx(1e-12)):
        feedback = ex.check_data(run_function(spec, weak))
        assert not feedback.passed and "pitch 1e-12 below +90°" in feedback.message


def test_the_lock_category_measures_cos_theta_not_one_minus_sin():
    from rotkit.grading.catalog.kinematics.matrix_to_euler_key import _lock_category, euler_cases

    cases = dict(euler_cases())
    assert _lock_category("", cases["pitch 1e-9 below +90°"]) == "near the lock"
    assert _lock_category("", cases["pitch 1e-7 below +90°"]) == "near the lock"
    assert _lock_category("", cases["pitch exactly +90°, yaw 40°, roll 0°"]) == "at the lock"
    assert _lock_category("", cases["yaw 30°, pitch 20°, roll 10°"]) == "generic"
