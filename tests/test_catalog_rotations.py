"""The exercises of part 1 (assignment `rotations`): the expected answers are the ones worked
out by hand, every equivalent form is accepted, and realistic wrong answers get the right
diagnosis."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
import sympy as sp

import rotkit as rk
from rotkit.grading import check, check_axis_angle, exercise
from rotkit.grading.catalog import assignment_ids
from rotkit.grading.catalog import total as catalog_total
from rotkit.grading.catalog.rotations.axis_angle_key import axis_angle_cases
from rotkit.grading.catalog.rotations.dcm_frames import FRAMES
from rotkit.grading.function_answers import FRESH_COUNT
from tests.notebooks import SOLUTIONS

PI = np.pi
H = 1 / np.sqrt(2)
R_32A = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]])  # 90° about z, then 90° about y (fixed)
R_32B = np.array([[0, -1, 0], [0, 0, 1], [-1, 0, 0]])  # 90° about y, then 90° about z (fixed)
phi = sp.Symbol("phi")


def verdict(exercise_id, answer):
    """The self-check's verdict on the lecture's numbers (the exercise's ``params``)."""
    feedback = check(exercise_id, answer, params=dict(exercise(exercise_id).params))
    return feedback.passed, feedback.code, feedback.message


def expected(exercise_id):
    return exercise(exercise_id).expected_for()


# --- the notebooks and the catalog agree -------------------------------------------------------


def graded_cells():
    for path in sorted((SOLUTIONS / "rotations").glob("*.ipynb")):
        for cell in json.loads(path.read_text())["cells"]:
            meta = cell.get("metadata", {}).get("nbgrader", {})
            if meta.get("grade") and not meta.get("solution"):
                yield path.name, "".join(cell["source"]), meta


def test_every_exercise_is_graded_once_with_the_catalog_points_and_they_sum_to_its_total():
    seen, total = [], 0
    for name, source, meta in graded_cells():
        ids = set(re.findall(r'grade\("([^"]+)"', source))
        assert len(ids) == 1, (name, meta["grade_id"])
        (exercise_id,) = ids
        points = exercise(exercise_id).points
        assert meta["points"] == points, (name, exercise_id)
        assert re.search(rf"# {points:g} points?\b", source), (name, exercise_id)
        seen.append(exercise_id)
        total += meta["points"]
    assert seen == list(assignment_ids("rotations"))
    assert total == catalog_total("rotations")
    assert sum(exercise(i).points for i in assignment_ids("rotations")) == total


def test_the_parameters_are_the_ones_the_prompts_state():
    frames = exercise("ex_dcm_frames").params
    assert np.allclose(frames["frame1"], [[0, 1, 0], [-1, 0, 0], [0, 0, 1]])
    assert np.allclose(frames["frame2"], [[0, 0, 1], [H, H, 0], [-H, H, 0]])
    assert exercise("ex_passive").params == {"angle": PI / 6}
    assert exercise("ex3_4").params == {"phi": PI / 4, "theta": PI / 3}
    for exercise_id in ("ex3_2a", "ex3_2b", "ex3_3a", "ex3_3b"):
        assert exercise(exercise_id).params == {"alpha": PI / 2, "beta": PI / 2}


def test_exercise_3_4_and_3_5_share_their_axis_and_angle():
    q = exercise("ex3_5").expected_for()
    assert np.allclose(rk.quat_to_matrix(q), expected("ex3_4"), atol=1e-12)


# --- the expected answers, worked out by hand -------------------------------------------------


def test_dcm_from_two_frames():
    assert np.allclose(expected("ex_dcm_frames"), [[0, H, H], [0, -H, H], [1, 0, 0]])


def test_passive_is_the_transpose_of_rz_30():
    c, s = np.sqrt(3) / 2, 0.5
    assert np.allclose(expected("ex_passive"), [[c, s, 0], [-s, c, 0], [0, 0, 1]])


def test_exercise_3_1_symbolic():
    half = sp.pi / 2
    angles = sp.Matrix([[phi, half, half - phi], [half, 0, half], [half + phi, half, phi]])
    assert sp.simplify(expected("ex3_1_angles") - angles) == sp.zeros(3)
    R_y = sp.Matrix([[sp.cos(phi), 0, sp.sin(phi)], [0, 1, 0], [-sp.sin(phi), 0, sp.cos(phi)]])
    assert sp.simplify(expected("ex3_1") - R_y) == sp.zeros(3)
    assert sp.simplify(expected("ex3_1_angles").applyfunc(sp.cos) - R_y) == sp.zeros(3)


def test_exercise_3_2():
    assert np.allclose(expected("ex3_2a"), R_32A, atol=1e-15)
    assert np.allclose(expected("ex3_2b"), R_32B, atol=1e-15)


def test_exercise_3_3_body_axes_are_the_fixed_products_reversed():
    assert np.allclose(expected("ex3_3a"), R_32B, atol=1e-15)  # z, then y': R = R_z R_y
    assert np.allclose(expected("ex3_3b"), R_32A, atol=1e-15)  # y, then z': R = R_y R_z


def test_exercise_3_4_by_hand():
    q = np.sqrt(6) / 4
    by_hand = [[0.75, 0.25, q], [0.25, 0.75, -q], [-q, q, 0.5]]
    assert np.allclose(expected("ex3_4"), by_hand)
    w = np.array([H, H, 0.0])
    assert np.allclose(expected("ex3_4") @ w, w)


def test_eq11_on_exercise_3_2():
    axis, angle = expected("ex3_2a_axis_angle")
    assert np.allclose(axis, np.ones(3) / np.sqrt(3)) and np.isclose(angle, 2 * PI / 3)
    axis, angle = expected("ex3_2b_axis_angle")
    assert np.allclose(axis, np.array([-1, 1, 1]) / np.sqrt(3)) and np.isclose(angle, 2 * PI / 3)


# --- every accepted form passes ----------------------------------------------------------------


@pytest.mark.parametrize(
    "exercise_id, answer",
    [
        ("ex_dcm_frames", [[0, H, H], [0, -H, H], [1, 0, 0]]),
        ("ex_dcm_frames", sp.Matrix([[0, 1, 1], [0, -1, 1], [sp.sqrt(2), 0, 0]]) / sp.sqrt(2)),
        (
            "ex_dcm_frames",
            rk.dcm_from_frames(np.array(FRAMES["frame1"]).T, np.array(FRAMES["frame2"]).T),
        ),
        ("ex_passive", rk.rot_z(np.radians(30)).T),
        (
            "ex_passive",
            sp.Matrix(
                [
                    [sp.sqrt(3) / 2, sp.Rational(1, 2), 0],
                    [-sp.Rational(1, 2), sp.sqrt(3) / 2, 0],
                    [0, 0, 1],
                ]
            ),
        ),
        ("ex3_2a", R_32A.tolist()),
        ("ex3_2a", tuple(map(tuple, R_32A))),
        ("ex3_2a", sp.Matrix(R_32A)),
        ("ex3_2a", rk.compose(rk.rot_z(PI / 2), rk.rot_y(PI / 2))),
        ("ex3_2b", R_32B.astype(float)),
        ("ex3_3a", rk.compose(rk.rot_z(PI / 2), rk.rot_y(PI / 2), frame="body")),
        ("ex3_3b", rk.rot_y(PI / 2) @ rk.rot_z(PI / 2)),
        ("ex3_4", rk.rot_z(PI / 4) @ rk.rot_x(PI / 3) @ rk.rot_z(-PI / 4)),
        ("ex3_4", rk.rodrigues([1, 1, 0], PI / 3)),
        ("ex3_2a_axis_angle", (np.ones(3) / np.sqrt(3), 2 * PI / 3)),
        ("ex3_2a_axis_angle", (-np.ones(3) / np.sqrt(3), -2 * PI / 3)),  # (−n, −θ)
        ("ex3_2a_axis_angle", ([1 / np.sqrt(3)] * 3, 2 * PI / 3 + 2 * PI)),  # θ + 2π
        ("ex3_2a_axis_angle", (sp.Matrix([1, 1, 1]) / sp.sqrt(3), 2 * sp.pi / 3)),
        ("ex3_2b_axis_angle", rk.axis_angle(R_32B.astype(float))),
        ("ex3_2b_axis_angle", rk.textbook.axis_angle_eq11(R_32B.astype(float))),
    ],
)
def test_right_answers_in_any_form_pass(exercise_id, answer):
    passed, code, message = verdict(exercise_id, answer)
    assert passed and code == "ok", message


@pytest.mark.parametrize(
    "answer",
    [
        sp.Matrix([[sp.cos(phi), 0, sp.sin(phi)], [0, 1, 0], [-sp.sin(phi), 0, sp.cos(phi)]]),
        sp.Matrix(
            [
                [sp.cos(sp.Symbol("phi", real=True)), 0, sp.sin(sp.Symbol("phi", real=True))],
                [0, 1, 0],
                [-sp.sin(sp.Symbol("phi", real=True)), 0, sp.cos(sp.Symbol("phi", real=True))],
            ]
        ),
        sp.Matrix(
            [
                [sp.cos(phi), 0, sp.cos(sp.pi / 2 - phi)],
                [0, 1, 0],
                [sp.cos(sp.pi / 2 + phi), 0, sp.sin(phi + sp.pi / 2)],
            ]
        ),
        rk.sym.rot_y(phi),
    ],
)
def test_exercise_3_1_equivalent_symbolic_forms_pass(answer):
    passed, code, message = verdict("ex3_1", answer)
    assert passed, message


def test_exercise_3_1_angles_in_another_form_pass():
    half = sp.pi / 2
    angles = sp.Matrix(
        [[phi, half, sp.acos(sp.sin(phi))], [half, 0, half], [sp.pi - (half - phi), half, phi]]
    )
    passed, _, message = verdict("ex3_1_angles", angles)
    assert passed, message


# --- realistic wrong answers and their diagnosis ----------------------------------------------


def test_dcm_transposed_is_passive_for_active():
    passed, code, message = verdict("ex_dcm_frames", expected("ex_dcm_frames").T)
    assert (passed, code) == (False, "inverse") and "passive" in message


def test_dcm_rounded_by_hand_is_a_near_miss():
    passed, code, message = verdict(
        "ex_dcm_frames", [[0, 0.707, 0.707], [0, -0.707, 0.707], [1, 0, 0]]
    )
    assert not passed and "digits" in message


def test_dcm_with_a_column_sign_wrong_is_a_reflection():
    wrong = expected("ex_dcm_frames") * [1, 1, -1]
    assert verdict("ex_dcm_frames", wrong)[:2] == (False, "reflection")


def test_dcm_blank_says_no_answer():
    passed, code, message = verdict("ex_dcm_frames", None)
    assert (passed, code) == (False, "not_numeric") and "None" in message


def test_passive_given_the_active_matrix():
    passed, code, message = verdict("ex_passive", rk.rot_z(PI / 6))
    assert (passed, code) == (False, "inverse") and "passive" in message


def test_passive_in_degrees():
    passed, code, message = verdict("ex_passive", rk.rot_z(-30))
    assert (passed, code) == (False, "degrees") and "radians" in message


def test_exercise_3_1_sign_of_the_sines_swapped():
    R_y_wrong = sp.Matrix(
        [[sp.cos(phi), 0, -sp.sin(phi)], [0, 1, 0], [sp.sin(phi), 0, sp.cos(phi)]]
    )
    passed, code, _ = verdict("ex3_1", R_y_wrong)
    assert (passed, code) == (False, "inverse")


def test_exercise_3_1_rotation_about_another_axis():
    passed, code, _ = verdict("ex3_1", rk.sym.rot_x(phi))
    assert (passed, code) == (False, "wrong_axis")


def test_exercise_3_1_in_degrees():
    in_degrees = rk.sym.rot_y(phi * sp.pi / 180)
    passed, code, _ = verdict("ex3_1", in_degrees)
    assert not passed and code in ("degrees", "not_equivalent")


def test_exercise_3_1_angles_with_the_wrong_turn():
    half = sp.pi / 2
    swapped = sp.Matrix([[phi, half, half + phi], [half, 0, half], [half - phi, half, phi]])
    passed, code, message = verdict("ex3_1_angles", swapped)
    assert (passed, code) == (False, "not_equivalent") and "2 of the 9 entries" in message


def test_exercise_3_1_angles_blank():
    passed, code, _ = verdict("ex3_1_angles", None)
    assert (passed, code) == (False, "not_numeric")


@pytest.mark.parametrize(
    "exercise_id, answer, code, words",
    [
        # the product in the order performed, R1 R2 (the rule read backwards)
        ("ex3_2a", rk.rot_z(PI / 2) @ rk.rot_y(PI / 2), "wrong_order", "last rotation"),
        ("ex3_2b", rk.rot_y(PI / 2) @ rk.rot_z(PI / 2), "wrong_order", "last rotation"),
        # rk.rot_z(90): degrees fed to radians
        ("ex3_2a", rk.rot_y(90) @ rk.rot_z(90), "degrees", "radians"),
        ("ex3_2a", R_32A.T, "inverse", "inverse"),
        ("ex3_2a", R_32A[:2], "wrong_shape", "3×3"),
        ("ex3_2a", "R_y R_z", "not_numeric", ""),
        ("ex3_2a", np.full((3, 3), np.nan), "not_finite", ""),
        # body axes composed as if the axes were fixed
        ("ex3_3a", rk.rot_y(PI / 2) @ rk.rot_z(PI / 2), "wrong_order", "body"),
        ("ex3_3b", rk.rot_z(PI / 2) @ rk.rot_y(PI / 2), "wrong_order", "body"),
        # Exercise 3.4: the slide's R_z(−φ) R_x(θ) R_z(φ) read literally, as a product: the
        # message explains the two conventions
        ("ex3_4", rk.rot_z(-PI / 4) @ rk.rot_x(PI / 3) @ rk.rot_z(PI / 4), "wrong_order", "slide"),
        ("ex3_4", rk.rot_z(PI / 4) @ rk.rot_x(-PI / 3) @ rk.rot_z(-PI / 4), "inverse", ""),
        ("ex3_4", rk.rot_z(45) @ rk.rot_x(60) @ rk.rot_z(-45), "degrees", "radians"),
    ],
)
def test_wrong_matrices_are_diagnosed(exercise_id, answer, code, words):
    passed, got, message = verdict(exercise_id, answer)
    assert (passed, got) == (False, code), message
    assert words in message


def test_exercise_3_4_with_rodrigues_on_an_unnormalised_axis():
    w = np.array([1.0, 1.0, 0.0])  # (cos 45°, sin 45°, 0) × √2
    c, s = np.cos(PI / 3), np.sin(PI / 3)
    raw = (1 - c) * np.outer(w, w) + c * np.eye(3) + s * rk.skew(w)
    passed, code, message = verdict("ex3_4", raw)
    assert not passed and code in ("not_unit", "not_orthogonal"), message


@pytest.mark.parametrize(
    "answer, code",
    [
        ((np.ones(3), 2 * PI / 3), "not_unit"),  # (11) without normalising, or [1, 1, 1]
        ((np.ones(3) / np.sqrt(3), 120.0), "degrees"),
        ((np.array([-1, 1, 1]) / np.sqrt(3), 2 * PI / 3), "wrong_axis"),  # b)'s axis
        ((np.ones(3) / np.sqrt(3), PI / 3), "half_angle"),
        ((None, None), "not_numeric"),
        ((np.ones(3) / np.sqrt(3),), "wrong_shape"),
    ],
)
def test_wrong_axis_angle_of_3_2a(answer, code):
    passed, got, message = verdict("ex3_2a_axis_angle", answer)
    assert (passed, got) == (False, code), message


def test_the_negative_root_with_the_positive_axis_is_the_inverse():
    passed, got, message = verdict("ex3_2a_axis_angle", (np.ones(3) / np.sqrt(3), -2 * PI / 3))
    assert (passed, got) == (False, "inverse"), message


# --- the function exercises --------------------------------------------------------------------


def good_rodrigues(axis, angle):
    n = np.asarray(axis, dtype=float)
    n = n / np.linalg.norm(n)
    x, y, z = n
    cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return (1 - np.cos(angle)) * np.outer(n, n) + np.cos(angle) * np.eye(3) + np.sin(angle) * cross


def good_axis_angle(R):
    R = np.asarray(R, dtype=float)
    d = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s, c = 0.5 * np.linalg.norm(d), 0.5 * (np.trace(R) - 1.0)
    angle = float(np.arctan2(s, c))
    if c > 0:
        return (np.array([1.0, 0.0, 0.0]), 0.0) if s == 0 else (d / (2 * s), angle)
    B = 0.5 * (R + R.T) - c * np.eye(3)
    k = int(np.argmax(np.diag(B)))
    n = B[:, k] / np.linalg.norm(B[:, k])
    return (-n if n @ d < 0 else n), angle


def test_a_correct_rodrigues_passes_on_every_input():
    passed, code, message = verdict("ex_rodrigues", good_rodrigues)
    assert passed and f"{56 + FRESH_COUNT} inputs" in message, message


def test_rodrigues_with_the_sine_term_of_the_wrong_sign_is_the_inverse():
    def transposed(axis, angle):
        return good_rodrigues(axis, angle).T

    passed, code, message = verdict("ex_rodrigues", transposed)
    assert (passed, code) == (False, "inverse"), message
    assert message.startswith("Wrong on")


def test_rodrigues_that_calls_rotkit_is_refused():
    def reuse(axis, angle):
        return rk.rodrigues(axis, angle)

    passed, code, message = verdict("ex_rodrigues", reuse)
    assert (passed, code) == (False, "forbidden") and "rotkit.rodrigues" in message


def test_rodrigues_blank_fails_with_a_message():
    def blank(axis, angle):
        R = None
        return R

    passed, code, message = verdict("ex_rodrigues", blank)
    assert not passed and message.startswith("No answer yet"), message


def test_a_robust_axis_angle_passes_on_every_input():
    passed, code, message = verdict("ex_axis_angle", good_axis_angle)
    assert passed and f"{42 + FRESH_COUNT} inputs" in message, message


def test_the_textbook_formula_fails_at_0_and_pi():
    def eq11(R):
        R = np.asarray(R, dtype=float)
        d = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        angle = np.arccos((np.trace(R) - 1) / 2)
        return d / (2 * np.sin(angle)), angle

    passed, code, message = verdict("ex_axis_angle", eq11)
    assert not passed, message
    assert "rotation by 0 about x" in message and "1e-12" in message
    failed_at_pi = [
        label
        for label, (R,) in axis_angle_cases()
        if "by π about" in label and not check_axis_angle(*eq11(R), *rk.axis_angle(np.array(R)))
    ]
    assert failed_at_pi, "(11) should fail at θ = π for some axis"


def test_an_axis_angle_robust_at_0_only_still_fails_at_pi():
    def zero_only(R):
        R = np.asarray(R, dtype=float)
        d = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        s, c = 0.5 * np.linalg.norm(d), 0.5 * (np.trace(R) - 1)
        if s == 0 and c > 0:
            return np.array([1.0, 0.0, 0.0]), 0.0
        return d / (2 * s), np.arctan2(s, c)

    passed, _, message = verdict("ex_axis_angle", zero_only)
    assert not passed and "0 about x" not in message.split("For")[0] and "π" in message


@pytest.mark.parametrize("name", ["axis_angle", "quat_from_matrix", "quat_to_axis_angle"])
def test_axis_angle_that_calls_rotkit_is_refused(name):
    def reuse(R):
        if name == "axis_angle":
            return rk.axis_angle(R)
        if name == "quat_from_matrix":
            q = rk.quat_from_matrix(R)
            return good_axis_angle(rk.quat_to_matrix(q))
        return rk.quat_to_axis_angle(rk.canonical(np.array([1.0, 0, 0, 0])))

    passed, code, _ = verdict("ex_axis_angle", reuse)
    assert (passed, code) == (False, "forbidden")


def test_a_repeated_self_check_recomputes_nothing(recomputations, lecture_numbers):
    """What keeps a self-check fast (its time: benchmarks/bench_latency.py): the second check
    of an exercise draws nothing and computes no expected answer again (the exercise's cache),
    and a function answer is run once on each input, no more."""
    counts = recomputations
    counts["runs"] = 0

    def counted_rodrigues(axis, angle):
        counts["runs"] += 1
        return good_rodrigues(axis, angle)

    for exercise_id, answer in [
        ("ex3_2a", R_32A),
        ("ex_rodrigues", counted_rodrigues),
        ("ex3_1", rk.sym.rot_y(phi)),
    ]:
        assert check(exercise_id, answer).passed  # the first call: imports and caches
        counts.update(draws=0, expected=0, runs=0)
        assert check(exercise_id, answer).passed
        spec = exercise(exercise_id).key.function
        runs = 0 if spec is None else len(spec.cases()) + FRESH_COUNT
        assert counts == {"draws": 0, "expected": 0, "runs": runs}, exercise_id
