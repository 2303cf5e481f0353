"""The quaternions assignment per student: every drawn exercise is well posed for 200 ids,
its answers differ between students, its statement does not give the answer away, every
diagnosable mistake gets its own code from the student's own numbers, the lecture's answer
is told ``other_variant``, and each tools rule refuses its shortcut but not the honest answer."""

from __future__ import annotations

import functools
import re

import numpy as np
import pytest

from rotkit.grading import catalog, check
from rotkit.grading.i18n import _

STUDENTS = [str(200000 + 7919 * n % 800000) for n in range(200)]
IDS = catalog.assignment_ids("quaternions")
DRAWN = [i for i in IDS if catalog.get(i).draw is not None]
#: Every exercise of the assignment whose key lists known mistakes (found, not typed).
WITH_MISTAKES = [
    i for i in IDS if catalog.get(i).kind != "function" and catalog.get(i).key.mistakes is not None
]
#: Exercises whose answers take few values (counts): they differ, but not for every pair.
FEW_VALUES = {
    "ex_ops_matrix": 7,
    "ex_ops_quaternion": 7,
    "ex_ops_rotate_vector": 10,
    "ex_axial_vectors": 100,
}


@functools.cache
def _drawn(exercise_id):
    ex = catalog.get(exercise_id)
    return tuple(ex.params_for(s) for s in STUDENTS)


def variants(exercise_id):
    """The exercise and its parameters for the 200 students (drawn once per session)."""
    return catalog.get(exercise_id), [dict(p) for p in _drawn(exercise_id)]


def _key(value) -> str:
    if isinstance(value, set):
        return repr(sorted(value))
    if isinstance(value, tuple) and len(value) in (2, 4) and np.ndim(value[0]) == 1:
        return repr([np.round(np.asarray(v, dtype=float), 6).tolist() for v in value])
    a = np.asarray(value, dtype=float)
    if a.shape == (4,):  # q ≡ −q
        a = a if a[np.argmax(np.abs(a) > 1e-9)] > 0 else -a
    return repr(np.round(a, 6).tolist())


def test_every_exercise_with_numbers_is_drawn():
    assert set(IDS) - set(DRAWN) == {"ex_quat_multiply"}  # a function, run on many inputs
    for exercise_id in DRAWN:
        ex = catalog.get(exercise_id)
        assert ex.statement is not None and ex.params, exercise_id
        assert ex.tools is not None or ex.kind == "choice", exercise_id


@pytest.mark.parametrize("exercise_id", DRAWN)
def test_well_posed_and_different_between_students(exercise_id):
    ex, drawn = variants(exercise_id)
    for p in drawn:
        assert ex.ambiguities(p) == [], (exercise_id, p)
    answers = {_key(ex.expected_for(p)) for p in drawn}
    assert len(answers) >= FEW_VALUES.get(exercise_id, 190), (exercise_id, len(answers))
    assert _key(ex.expected_for(ex.params)) not in answers or exercise_id in FEW_VALUES


def _answer_numbers(ex, p) -> list[float]:
    """The numbers of the expected answer a statement must not show."""
    e = ex.expected_for(p)
    if ex.kind in ("quaternion", "matrix", "vector") and ex.id != "ex_unit_products":
        return list(np.ravel(np.asarray(e, dtype=float)))
    if ex.kind == "transform":  # the rotation part of T⁻¹ is the transpose of T's: excluded
        return list(np.asarray(e, dtype=float)[:3, 3])
    if ex.kind == "axis_angle":
        return [*e[0], np.degrees(e[1])]
    if ex.kind == "screw":
        return [*e[1], e[3]]
    return []


def _shown(text: str, x: float) -> bool:
    """Whether ``x`` is printed in ``text`` to 3 or 4 decimals (a number of its own; the
    statements write the minus sign "−")."""
    forms = {f"{x:.3f}", f"{x:.4f}".rstrip("0")}
    return any(token in forms for token in re.findall(r"-?\d+\.\d+", text.replace("−", "-")))


@pytest.mark.parametrize("exercise_id", DRAWN)
def test_statement_shows_the_numbers_not_the_answer(exercise_id):
    ex, drawn = variants(exercise_id)
    for p in drawn[:50]:
        text = ex.statement_for(p)
        assert text, exercise_id
        numbers = _answer_numbers(ex, p)
        shown = [x for x in numbers if _shown(text, x)]
        # one number may coincide by chance with one of the statement's; an answer shown is all
        assert len(shown) <= 1 or len(shown) < len(numbers) / 2, (exercise_id, shown, text)
        if ex.id.startswith("ex_ops"):
            for n in ex.expected_for(p):
                assert not re.search(rf"\b{n}\b", text), (exercise_id, n, text)


#: The exercises of 2026's diagnosable lists: each still lists its known mistakes.
LISTED_2026 = {
    "ex_unit_products", "ex_quat_axis_angle", "ex_quat_to_axis_angle", "ex3_5",
    "ex_quat_rotate_vector", "ex_quat_to_matrix_3_2a", "ex_matrix_to_quat_3_2b",
    "ex_matrix_to_quat_half_turn", "ex_slerp", "ex_ops_matrix", "ex_ops_quaternion",
    "ex_ops_rotate_vector", "ex_transform_inverse", "ex_transform_chain",
    "ex_rotation_about_point", "ex_screw",
}  # fmt: skip


def test_the_exercises_with_known_mistakes_are_found():
    assert LISTED_2026 <= set(WITH_MISTAKES)
    # every other exercise names its mistakes through its factors, or is a function or a
    # choice (judged by their own comparisons)
    for exercise_id in set(IDS) - set(WITH_MISTAKES):
        ex = catalog.get(exercise_id)
        assert ex.key.factors is not None or ex.kind in ("function", "choice"), exercise_id


@pytest.mark.parametrize("exercise_id", WITH_MISTAKES)
def test_each_mistake_gets_its_own_code_from_the_students_numbers(exercise_id):
    """The right answer passes, and each known mistake of the student's own numbers gets
    its code (and its message when it has one), or ``other_variant`` when it is the right
    answer for the lecture's numbers (one product of two, one vector)."""
    ex, drawn = variants(exercise_id)
    lecture = dict(ex.params)
    for p in drawn:
        assert ex.ambiguities(p) == [], (exercise_id, p)
        feedback = check(exercise_id, ex.expected_for(p), params=p)
        assert feedback.passed, (exercise_id, feedback.message, p)
        mistakes = ex.mistakes_for(p)
        assert mistakes, (exercise_id, p)
        for answer, code, message in mistakes:
            feedback = check(exercise_id, answer, params=p)
            if ex.check(answer, lecture).passed:
                assert feedback.code == "other_variant", (exercise_id, code, feedback, p)
                continue
            got = "ok" if feedback.passed else feedback.code
            assert got == code, (exercise_id, code, got, feedback.message, p)
            if message is not None:
                assert feedback.message == _(message), (exercise_id, code, feedback.message, p)


def test_full_angle_is_not_conjugate_and_scalar_last_is_detected():
    ex, drawn = variants("ex_quat_axis_angle")
    assert catalog.get("ex_quat_axis_angle").params["theta"] == pytest.approx(2 * np.pi / 3)
    for p in drawn:
        assert min(abs(np.degrees(p["theta"]) % 360 - a) for a in (120, 240)) > 0.5  # full = conj
        codes = {code: a for a, code, _message in ex.mistakes_for(p)}
        assert check(ex.id, codes["half_angle"], params=p).code == "half_angle"
        assert check(ex.id, codes["inverse"], params=p).code == "inverse"
        assert check(ex.id, codes["scalar_last"], params=p).code == "scalar_last"
    for exercise_id in ("ex3_5", "ex_matrix_to_quat_3_2b", "ex_matrix_to_quat_half_turn"):
        ex, drawn = variants(exercise_id)
        for p in drawn[:50]:
            q = np.asarray(ex.expected_for(p), dtype=float)
            assert check(exercise_id, np.roll(q, -1), params=p).code == "scalar_last", p


@pytest.mark.parametrize("exercise_id", DRAWN)
def test_the_lectures_answer_is_another_variant(exercise_id):
    ex, drawn = variants(exercise_id)
    lecture = ex.expected_for(ex.params)
    for p in drawn:
        if _key(ex.expected_for(p)) == _key(lecture):
            continue
        feedback = check(exercise_id, lecture, params=p)
        assert feedback.code == "other_variant", (exercise_id, feedback.message, p)


SETUP = """import numpy as np
import rotkit as rk
import rotkit.sym as rs
from rotkit.grading import check, grade, params
from scipy.spatial.transform import Rotation
"""

#: exercise id → (answer name, honest answer cell, shortcut answer cells).
TOOLS = {
    "ex_unit_products": (
        "products",
        'p = params("ex_unit_products")\nproducts = np.eye(4)',
        ["products = [rk.quat_multiply(a, b) for a, b in pairs]", "products = rs.unit_table()"],
    ),
    "ex_quat_axis_angle": (
        "q_w",
        'p = params("ex_quat_axis_angle")\nn = np.asarray(p["w"]) / np.linalg.norm(p["w"])\n'
        'q_w = np.concatenate([[np.cos(p["theta"] / 2)], np.sin(p["theta"] / 2) * n])',
        [
            'p = params("ex_quat_axis_angle")\nq_w = rk.quat_from_axis_angle(p["w"], p["theta"])',
            "q_w = Rotation.from_rotvec([1, 2, 3]).as_quat()",
        ],
    ),
    "ex_quat_to_axis_angle": (
        "axis_q",
        'q = np.asarray(params("ex_quat_to_axis_angle")["q"])\n'
        "axis_q, angle_q = q[1:] / np.linalg.norm(q[1:]), 2 * np.arccos(q[0])",
        [
            'axis_q, angle_q = rk.quat_to_axis_angle(params("ex_quat_to_axis_angle")["q"])',
            "axis_q, angle_q = rk.axis_angle(rk.quat_to_matrix(q))",
        ],
    ),
    "ex_quat_multiply": (
        "mine",
        "def mine(q_m, q_l):\n    return np.concatenate([[q_m[0] * q_l[0] - q_m[1:] @ q_l[1:]],"
        " q_m[0] * q_l[1:] + q_l[0] * q_m[1:] + np.cross(q_m[1:], q_l[1:])])",
        [
            "def mine(q_m, q_l):\n    return rk.quat_multiply(q_m, q_l)",
            "def mine(q_m, q_l):\n    return (Rotation.from_quat(q_m) * Rotation.from_quat(q_l))"
            ".as_quat()",
        ],
    ),
    "ex3_5": (
        "Q_35",
        'p = params("ex3_5")\nphi, theta = p["phi"], p["theta"]\n'
        "Q_z = np.array([np.cos(phi / 2), 0, 0, np.sin(phi / 2)])\n"
        "Q_x = np.array([np.cos(theta / 2), np.sin(theta / 2), 0, 0])\n"
        "Q_35 = rk.quat_multiply(Q_z, rk.quat_multiply(Q_x, rk.quat_conjugate(Q_z)))",
        [
            'p = params("ex3_5")\nQ_35 = rk.quat_from_axis_angle([np.cos(p["phi"]), '
            'np.sin(p["phi"]), 0], p["theta"])',
            "Q_35 = rk.quat_from_matrix(rk.rot_z(1) @ rk.rot_x(2) @ rk.rot_z(-1))",
        ],
    ),
    "ex_quat_rotate_vector": (
        "v_rot",
        'p = params("ex_quat_rotate_vector")\nq = np.asarray(p["q"])\n'
        'v_rot = rk.quat_multiply(rk.quat_multiply(q, [0, *p["v"]]), rk.quat_conjugate(q))[1:]',
        [
            'p = params("ex_quat_rotate_vector")\nv_rot = rk.quat_rotate(p["q"], p["v"])',
            "v_rot = rk.quat_to_matrix(q) @ v",
        ],
    ),
    "ex_quat_to_matrix_3_2a": (
        "R_from_q",
        'l0, l1, l2, l3 = params("ex_quat_to_matrix_3_2a")["q"]\n'
        "R_from_q = np.array([[2 * (l0**2 + l1**2) - 1, 0, 0], [0, 1, 0], [0, 0, 1]])",
        [
            'R_from_q = rk.quat_to_matrix(params("ex_quat_to_matrix_3_2a")["q"])',
            "R_from_q = rk.rot_y(1) @ rk.rot_z(2)",
            "R_from_q = Rotation.from_quat(q).as_matrix()",
        ],
    ),
    "ex_matrix_to_quat_3_2b": (
        "q_b",
        'r = np.asarray(params("ex_matrix_to_quat_3_2b")["R"])\n'
        "l0 = 0.5 * np.sqrt(np.trace(r) + 1)\nq_b = np.array([l0, r[2, 1] - r[1, 2], 0, 0])",
        [
            'q_b = rk.quat_from_matrix(params("ex_matrix_to_quat_3_2b")["R"])',
            "import rotkit.textbook as tb\nq_b = tb.quat_from_matrix_sgn(r)",
        ],
    ),
    "ex_matrix_to_quat_half_turn": (
        "q_h",
        'r = np.asarray(params("ex_matrix_to_quat_half_turn")["R"])\n'
        "q_h = 0.25 * np.array([1 + np.trace(r), 0, 0, 0])",
        [
            'q_h = rk.quat_from_matrix(params("ex_matrix_to_quat_half_turn")["R"])',
            "q_h = np.roll(Rotation.from_matrix(r).as_quat(), 1)",
        ],
    ),
    "ex_slerp": (
        "q_t",
        'p = params("ex_slerp")\nq0, q1 = np.asarray(p["q0"]), np.asarray(p["q1"])\n'
        "q1 = -q1 if q0 @ q1 < 0 else q1\nomega = np.arccos(q0 @ q1)\n"
        'q_t = (np.sin((1 - p["t"]) * omega) * q0 + np.sin(p["t"] * omega) * q1) / np.sin(omega)',
        [
            'p = params("ex_slerp")\nq_t = rk.slerp(p["q0"], p["q1"], p["t"])',
            "from scipy.spatial.transform import Slerp\nq_t = Slerp([0, 1], rots)(0.3).as_quat()",
        ],
    ),
    "ex_ops_matrix": (
        "ops_matrix",
        'k = params("ex_ops_matrix")["k"]\nops_matrix = ((k - 1) * 27, (k - 1) * 18)',
        [
            'k = params("ex_ops_matrix")["k"]\nc = rs.cost_matrix_composition()\n'
            "ops_matrix = ((k - 1) * c.mul, (k - 1) * c.add)"
        ],
    ),
    "ex_ops_quaternion": (
        "ops_quaternion",
        'k = params("ex_ops_quaternion")["k"]\nops_quaternion = ((k - 1) * 16, (k - 1) * 12)',
        ["ops_quaternion = rs.cost_table()['quaternions']"],
    ),
    "ex_ops_rotate_vector": (
        "ops_rotate",
        'm = params("ex_ops_rotate_vector")["m"]\nops_rotate = (9 * m, 6 * m)',
        ["ops_rotate = rs.cost_matrix_rotate_vector()"],
    ),
    "ex_transform_inverse": (
        "T_inv",
        'T = np.asarray(params("ex_transform_inverse")["T"])\nR, t = T[:3, :3], T[:3, 3]\n'
        "T_inv = rk.homogeneous(R.T, -R.T @ t)",
        [
            'T_inv = np.linalg.inv(params("ex_transform_inverse")["T"])',
            "from numpy.linalg import inv\nT_inv = inv(T)",
            "import scipy.linalg\nT_inv = scipy.linalg.inv(T)",
        ],
    ),
    "ex_transform_chain": (
        "T_12",
        'p = params("ex_transform_chain")\nT_12 = np.linalg.inv(p["T01"]) @ np.asarray(p["T02"])',
        [
            "from pytransform3d.transformations import invert_transform\n"
            "T_12 = invert_transform(T01) @ T02"
        ],
    ),
    "ex_rotation_about_point": (
        "T_p",
        'p = params("ex_rotation_about_point")\nR = rk.rodrigues(p["axis"], p["theta"])\n'
        'T_p = rk.homogeneous(R, np.asarray(p["p"]) - R @ p["p"])',
        [
            'p = params("ex_rotation_about_point")\n'
            'T_p = rk.rotation_about_point(rk.rodrigues(p["axis"], p["theta"]), p["p"])',
            "T_p = rk.screw_to_transform(n, c, 1.0, 0.0)",
        ],
    ),
    "ex_screw": (
        "screw_s",
        'T_s = np.asarray(params("ex_screw")["T"])\nn_s, theta_s = rk.axis_angle(T_s[:3, :3])\n'
        "screw_s = (n_s, T_s[:3, 3], theta_s, n_s @ T_s[:3, 3])",
        [
            'screw_s = rk.screw_from_transform(params("ex_screw")["T"])',
            "screw_s = rs.screw_from_transform(T)",
        ],
    ),
}


def test_every_tools_rule_is_tested():
    """The table below adds the shortcuts a student would try for these exercises; every
    exercise's rule, listed here or not, is tested on each name it forbids by
    tests/test_every_exercise.py."""
    with_rules = {i for i in IDS if catalog.get(i).tools is not None}
    assert set(TOOLS) <= with_rules
    assert len(TOOLS) >= 17  # the 17 of 2026 keep their shortcuts


@pytest.mark.parametrize("exercise_id", sorted(TOOLS))
def test_tools_rule_refuses_the_shortcut_and_accepts_the_honest_answer(exercise_id):
    ex = catalog.get(exercise_id)
    name, honest, shortcuts = TOOLS[exercise_id]
    call = f'check("{exercise_id}", {name})'
    assert ex.forbidden([SETUP, honest, call], 2) is None, honest
    for shortcut in shortcuts:
        verdict = ex.forbidden([SETUP, shortcut, call], 2)
        assert verdict is not None and verdict.code == "forbidden", shortcut
        assert not verdict.passed and ex.tools.reason() in verdict.message
