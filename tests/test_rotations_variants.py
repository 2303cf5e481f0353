"""Per-student variants of the `rotations` exercises: over many student ids every
draw is well posed, students get different answers, the statement gives none away, every
diagnosable mistake computed from the student's own numbers gets its own diagnosis, the
lecture's answer is told ``other_variant``, and each tools rule refuses the shortcut."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import sympy as sp

import rotkit as rk
from rotkit.grading import exercise
from rotkit.grading.catalog import assignment_ids
from rotkit.grading.catalog.rotations import common, elementary, elementary_key, predict
from rotkit.grading.diagnose import factor_candidates, normalize_factors

IDS = [f"{100000 + 7919 * k % 900000}" for k in range(200)]
DRAWN = [i for i in assignment_ids("rotations") if exercise(i).draw is not None]
FUNCTIONS = ["ex_rodrigues", "ex_axis_angle"]
MATRIX = [i for i in DRAWN if exercise(i).kind == "matrix"]
FACTORED = [i for i in MATRIX if exercise(i).key.factors is not None]
CHOICE = [i for i in DRAWN if exercise(i).kind == "choice"]


def student_params(exercise_id, student):
    return exercise(exercise_id).params_for(student)


def judge(exercise_id, answer, params):
    ex = exercise(exercise_id)
    data = ex.serialize(answer)
    return ex.judge(data, params, [("the lecture's numbers", dict(ex.params))])


def test_every_exercise_draws_but_the_function_exercises():
    assert set(assignment_ids("rotations")) - set(DRAWN) == set(FUNCTIONS)
    # the 13 of the lecture and at least 4 new ones
    assert len(assignment_ids("rotations")) >= 13 + 4


@pytest.mark.parametrize("exercise_id", DRAWN)
def test_draws_are_well_posed_and_in_whole_degrees(exercise_id):
    ex = exercise(exercise_id)
    for student in IDS:
        p = student_params(exercise_id, student)
        assert ex.ambiguities(p) == [], (student, p)
        for name, value in p.items():
            if name in ("alpha", "beta", "gamma", "phi", "psi", "theta", "angle"):
                degrees = math.degrees(value)
                assert abs(degrees - round(degrees)) < 1e-9 and round(degrees) % 45, (name, p)


@pytest.mark.parametrize("exercise_id", DRAWN)
def test_students_get_different_answers(exercise_id):
    ex = exercise(exercise_id)
    answers = set()
    for student in IDS:
        expected = ex.expected_for(student_params(exercise_id, student))
        if ex.kind == "choice":
            answers.add(repr(sorted(student_params(exercise_id, student).items())))
        elif ex.kind == "symbolic":
            answers.add(sp.srepr(expected))
        else:
            answers.add(repr(np.round(entries(expected), 6).tolist()))
    # mostly different: the passive turn has 3 axes × 100 angles, 3.1 nine variants
    least = {"symbolic": 8}.get(ex.kind, 120 if exercise_id == "ex_passive" else 180)
    assert len(answers) >= least, (exercise_id, len(answers))


def numbers_in(text):
    return {m.replace("−", "-") for m in re.findall(r"[−-]?\d+\.\d+", text)}


def entries(value):
    flat = []
    for part in value if isinstance(value, tuple) else (value,):
        flat += list(np.ravel(np.asarray(part, dtype=float)))
    return flat


@pytest.mark.parametrize("exercise_id", DRAWN)
def test_the_statement_renders_and_gives_no_answer_away(exercise_id):
    ex = exercise(exercise_id)
    for student in IDS[:60]:
        p = student_params(exercise_id, student)
        text = ex.statement_for(p)
        assert text and "{" in text or "$" in text, text
        assert text.count("$") % 2 == 0, text  # every formula closed
        expected = ex.expected_for(p)
        if ex.kind == "choice":
            assert not re.search(r"\b(right|correct) (one|answer)\b", text)
            continue
        if ex.kind == "symbolic":
            assert sp.latex(expected) not in text
            continue
        shown = numbers_in(text)
        values = [v for v in entries(expected) if abs(v) > 0.05]
        given = [v for v in values if any(f"{v:.{d}f}".rstrip("0") in shown for d in (3, 4))]
        assert len(given) <= 1, (exercise_id, student, given, text)  # one by chance, at most


def candidates(exercise_id, p):
    ex = exercise(exercise_id)
    factors = normalize_factors(ex.factors_for(p))
    return list(factor_candidates(factors, ex.options.frame))


@pytest.mark.parametrize("exercise_id", FACTORED)
def test_each_mistake_of_the_students_numbers_gets_its_own_diagnosis(exercise_id):
    ex = exercise(exercise_id)
    for student in IDS[:40]:
        p = student_params(exercise_id, student)
        found = candidates(exercise_id, p)
        known = {code: message for _, code, message in ex.mistakes_for(p)}
        for k, (code, message, M) in enumerate(found):
            if "Also," in message:  # two mistakes at once: may be one of the single ones
                continue
            feedback = ex.check(M, p)
            assert not feedback.passed, (student, code, message)
            same = [c for c, m, M2 in found[: k + 1] if np.abs(M2 - M).max() < 1e-9]
            if feedback.code in known and feedback.message == known[feedback.code]:
                continue  # the exercise's own, more specific diagnosis of that matrix
            assert feedback.code == same[0], (student, code, message, feedback)


def test_exercise_3_4_recognises_the_slides_order_for_every_student():
    for student in IDS[:50]:
        p = student_params("ex3_4", student)
        slide = rk.rot_z(-p["phi"]) @ rk.rot_x(p["theta"]) @ rk.rot_z(p["phi"])
        feedback = exercise("ex3_4").check(slide, p)
        assert feedback.code == "wrong_order" and "slide" in feedback.message
        assert "(cos φ, −sin φ, 0)" in feedback.message
        # R_y instead of R_x: about another axis, never "every angle's sign"
        about_y = rk.rot_z(p["phi"]) @ rk.rot_y(p["theta"]) @ rk.rot_z(-p["phi"])
        feedback = exercise("ex3_4").check(about_y, p)
        assert feedback.code == "wrong_axis", (p, feedback)


def test_exercise_3_4_tilted_mirrored_axis():
    for student in IDS[:50]:
        p = student_params("ex3_4_tilted", student)
        phi, psi, theta = p["phi"], p["psi"], p["theta"]
        mirrored = rk.rot_z(phi) @ rk.rot_y(psi) @ rk.rot_x(theta) @ rk.rot_y(-psi) @ rk.rot_z(-phi)
        feedback = exercise("ex3_4_tilted").check(mirrored, p)
        assert feedback.code == "wrong_axis" and "mirrored" in feedback.message
        right = rk.rot_z(phi) @ rk.rot_y(-psi) @ rk.rot_x(theta) @ rk.rot_y(psi) @ rk.rot_z(-phi)
        assert exercise("ex3_4_tilted").check(right, p).passed


def test_dcm_frames_mistakes_for_every_student():
    ex = exercise("ex_dcm_frames")
    for student in IDS[:50]:
        p = student_params("ex_dcm_frames", student)
        F1, F2 = (np.array(p[k]).T for k in ("frame1", "frame2"))
        assert ex.check(F1.T @ F2, p).passed
        assert ex.check(F2.T @ F1, p).code == "inverse"
        assert ex.check(F2 @ F1.T, p).code == "wrong_order"


def test_exercise_3_1_mistakes_for_every_variant():
    phi = sp.Symbol("phi")
    for axis, k in elementary.VARIANTS_31:
        p = {"axis": axis, "k": k}
        right = rk.sym.rot(axis, k * phi)
        assert exercise("ex3_1").check(right, p).passed
        assert exercise("ex3_1").check(rk.sym.rot(axis, -k * phi), p).code == "inverse"
        other = "xyz"[("xyz".index(axis) + 1) % 3]
        assert exercise("ex3_1").check(rk.sym.rot(other, k * phi), p).code == "wrong_axis"
        assert exercise("ex3_1_angles").check(elementary_key._angles(axis, k), p).passed
        cosines = elementary_key._angles(axis, k).applyfunc(sp.cos)
        assert sp.simplify(cosines - right) == sp.zeros(3)


def test_axis_angle_of_3_2_mistakes_for_every_student():
    for exercise_id in ("ex3_2a_axis_angle", "ex3_2b_axis_angle"):
        ex = exercise(exercise_id)
        for student in IDS[:40]:
            p = student_params(exercise_id, student)
            n, t = ex.expected_for(p)
            assert ex.check((n, t), p).passed
            assert ex.check((n, math.degrees(t)), p).code == "degrees"
            assert ex.check((2 * n, t), p).code == "not_unit"
            assert ex.check((n, t / 2), p).code == "half_angle"
            assert ex.check((n, -t), p).code == "inverse"


def test_3_2_b_and_the_axis_angle_of_3_2_share_the_students_turns():
    for student in IDS[:20]:
        a = student_params("ex3_2a", student)
        for other in ("ex3_2b", "ex3_2a_axis_angle", "ex3_2b_axis_angle"):
            assert student_params(other, student) == a
        assert student_params("ex3_3b", student) == student_params("ex3_3a", student)
        assert student_params("ex3_1", student) == student_params("ex3_1_angles", student)


def test_predict_the_frame_each_wrong_frame_has_its_diagnosis():
    ex = exercise("ex3_3_predict")
    for student in IDS[:60]:
        p = student_params("ex3_3_predict", student)
        kinds = common.decode(p["labels"], predict.PREDICT_KINDS)
        codes = {}
        for letter, kind in zip(common.LETTERS, kinds, strict=True):
            feedback = ex.check({letter}, p)
            codes[kind] = (feedback.passed, feedback.code, feedback.message)
        assert codes["right"][:2] == (True, "ok")
        assert codes["body"][:2] == (False, "wrong_order") and "body" in codes["body"][2]
        assert codes["order"][:2] == (False, "wrong_order") and "swapped" in codes["order"][2]
        assert codes["sign"][:2] == (False, "inverse")
        assert len({c[2] for c in codes.values()}) == 4
        # the candidates are four different frames, and the right one is the turns' product
        frames = ex.data_for(p)["frames"]
        turns = predict.turns_3(**p)
        R = np.eye(3)
        for axis, angle in turns:
            R = {"x": rk.rot_x, "y": rk.rot_y, "z": rk.rot_z}[axis](angle) @ R
        assert np.allclose(frames[common.letter(p["labels"], predict.PREDICT_KINDS, "right")], R)


def test_which_order_gives_M_each_mistake_has_its_diagnosis():
    ex = exercise("ex3_3_order")
    for student in IDS[:60]:
        p = student_params("ex3_3_order", student)
        right = ex.expected_for(p)
        assert len(right) == 2 and ex.check(right, p).passed
        M = np.array(p["M"])
        for letter, (turns, frame) in ex.data_for(p)["options"].items():
            made = rk.rotation_from_factors(turns, frame)
            assert np.allclose(made, M) == (letter in right)
        seen = set()
        for names, code, message in ex.mistakes_for(p):
            feedback = ex.check(set(names), p)
            assert (feedback.passed, feedback.code, feedback.message) == (False, code, message)
            seen.add(message)
        assert len(seen) == 4


@pytest.mark.parametrize("exercise_id", [i for i in DRAWN if i not in CHOICE])
def test_the_lectures_answer_is_another_variant(exercise_id):
    ex = exercise(exercise_id)
    lecture = ex.expected_for(dict(ex.params))
    told = []
    for student in IDS[:40]:
        p = student_params(exercise_id, student)
        feedback = judge(exercise_id, lecture, p)
        told.append(feedback.code)
    assert set(told) == {"other_variant"}, (exercise_id, told)


# --- the tools rules -----------------------------------------------------------------------------

SETUP = (
    "import numpy as np\nimport sympy as sp\nimport rotkit as rk\nimport rotkit.sym as rs\n"
    "from rotkit.grading import check, exercise, params\n"
)


def refused(exercise_id, answer_source, name, call=None):
    call = call or f'check("{exercise_id}", {name})'
    return exercise(exercise_id).forbidden([SETUP, answer_source, call], 2)


HONEST_AND_SHORTCUTS = {
    "ex_dcm_frames": (
        "R = np.array([[x2 @ x1, y2 @ x1, z2 @ x1], [x2 @ y1, y2 @ y1, z2 @ y1], "
        "[x2 @ z1, y2 @ z1, z2 @ z1]])",
        ["R = rk.dcm_from_frames(F1, F2)", "R = rs.dcm(F1, F2)"],
    ),
    "ex_passive": (
        "R = rk.rot_z(a).T",
        ["R = rk.dcm_from_frames(np.eye(3), rk.rot_z(a)).T"],
    ),
    "ex3_1_angles": (
        "R = sp.Matrix([[phi, sp.pi / 2, sp.pi / 2 - phi], [0, 0, 0], [0, 0, 0]])",
        ['R = rs.angle_table("y", phi)'],
    ),
    "ex3_1": (
        "R = sp.Matrix([[sp.cos(phi), 0, sp.sin(phi)], [0, 1, 0], [-sp.sin(phi), 0, sp.cos(phi)]])",
        [
            "R = rs.rot_y(phi)",
            "R = sp.rot_axis2(-phi)",
            "from rotkit.sym import rot_y\nR = rot_y(phi)",
        ],
    ),
    "ex3_2a": (
        "R = rk.rot_y(b) @ rk.rot_z(a)",
        [
            "R = rk.compose(rk.rot_z(a), rk.rot_y(b))",
            'R = rk.rotation_from_factors([("z", a), ("y", b)])',
            "from scipy.spatial.transform import Rotation\n"
            'R = Rotation.from_euler("zy", [a, b]).as_matrix()',
            'R = exercise("ex3_2a").expected_for(params("ex3_2a"))',
        ],
    ),
    "ex3_2b": ("R = rk.rot_z(b) @ rk.rot_y(a)", ["R = rk.compose(rk.rot_y(a), rk.rot_z(b))"]),
    "ex3_3a": (
        "R = rk.rot_z(a) @ rk.rot_y(b)",
        ['R = rk.compose(rk.rot_z(a), rk.rot_y(b), frame="body")'],
    ),
    "ex3_3b": ("R = rk.rot_y(a) @ rk.rot_z(b)", ["R = rk.successive_frames([])[-1]"]),
    "ex3_3_three": (
        "R = rk.rot_z(a) @ rk.rot_y(b) @ rk.rot_x(c)",
        ['R = rk.euler_to_matrix([a, b, c], "zyx")'],
    ),
    "ex3_4": (
        "R = rk.rot_z(f) @ rk.rot_x(t) @ rk.rot_z(-f)",
        [
            "R = rk.rodrigues([np.cos(f), np.sin(f), 0], t)",
            "R = rk.compose(rk.rot_z(-f), rk.rot_x(t), rk.rot_z(f))",
            "R = rk.quat_to_matrix(rk.quat_from_axis_angle(w, t))",
        ],
    ),
    "ex3_4_tilted": (
        "R = rk.rot_z(f) @ rk.rot_y(-s) @ rk.rot_x(t) @ rk.rot_y(s) @ rk.rot_z(-f)",
        ["R = rk.rodrigues(w, t)", "R = rk.so3_exp(w * t)"],
    ),
    "ex3_2a_axis_angle": (
        "(a, d, g), (b, e, h), (c, f, i) = M\nt = np.arccos((np.trace(M) - 1) / 2)\n"
        "R = (np.array([f - h, g - c, b - d]) / (2 * np.sin(t)), t)",
        ["R = rk.axis_angle(M)", "R = rk.textbook.axis_angle_eq11(M)"],
    ),
    "ex3_2b_axis_angle": ("R = (n, t)", ["R = rk.quat_to_axis_angle(rk.quat_from_matrix(M))"]),
    "ex3_3_predict": ('R = {"A"}', ['R = exercise("ex3_3_predict").expected_for(p)']),
    "ex3_3_order": (
        'R = {"A", "C"}',
        ['from rotkit.grading.catalog import get\nR = get("ex3_3_order").expected_for(p)'],
    ),
}


def test_every_exercise_has_a_tools_rule_with_a_reason():
    for exercise_id in assignment_ids("rotations"):
        tools = exercise(exercise_id).tools
        assert tools is not None and tools.why and tools.forbid, exercise_id


@pytest.mark.parametrize("exercise_id", sorted(HONEST_AND_SHORTCUTS))
def test_the_tools_rule_refuses_the_shortcut_and_accepts_the_honest_answer(exercise_id):
    honest, shortcuts = HONEST_AND_SHORTCUTS[exercise_id]
    assert refused(exercise_id, honest, "R") is None, honest
    for shortcut in shortcuts:
        feedback = refused(exercise_id, shortcut, "R")
        assert feedback is not None and feedback.code == "forbidden", shortcut
        assert exercise(exercise_id).tools.why in feedback.message


@pytest.mark.parametrize(
    "exercise_id, source",
    [
        (
            "ex_rodrigues",
            "from scipy.spatial.transform import Rotation\n"
            "def rodrigues(axis, angle):\n"
            "    return Rotation.from_rotvec(np.asarray(axis) * angle).as_matrix()",
        ),
        ("ex_rodrigues", "def rodrigues(axis, angle):\n    return rk.rodrigues(axis, angle)"),
        (
            "ex_rodrigues",
            "import transforms3d\ndef rodrigues(axis, angle):\n"
            "    return transforms3d.axangles.axangle2mat(axis, angle)",
        ),
        (
            "ex_axis_angle",
            "from scipy.spatial.transform import Rotation\n"
            "def axis_angle(R):\n    v = Rotation.from_matrix(R).as_rotvec()\n"
            "    return v / np.linalg.norm(v), np.linalg.norm(v)",
        ),
        (
            "ex_axis_angle",
            "from sympy.algebras.quaternion import Quaternion\n"
            "def axis_angle(R):\n    return Quaternion.from_rotation_matrix(R).to_axis_angle()",
        ),
    ],
)
def test_function_exercises_are_numpy_only(exercise_id, source):
    name = "rodrigues" if exercise_id == "ex_rodrigues" else "axis_angle"
    feedback = refused(exercise_id, source, name)
    assert feedback is not None and feedback.code == "forbidden"
    honest = f"def {name}(*args):\n    return np.eye(3)"
    assert refused(exercise_id, honest, name) is None
