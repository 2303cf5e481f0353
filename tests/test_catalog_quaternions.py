"""The exercises of part 2 (assignment `quaternions`): the expected answers are right, the
equivalent forms are accepted, and realistic wrong answers get the right diagnosis."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import rotkit as rk
from rotkit.grading import check, exercise
from rotkit.grading.catalog import total as catalog_total
from tests.notebooks import SOLUTIONS

PI = np.pi
one, i, j, k = np.eye(4)


def verdict(exercise_id, answer):
    """The verdict for the lecture's numbers (the exercises' ``params``; students draw
    their own, tests/test_quaternions_variants.py)."""
    feedback = check(exercise_id, answer, params=dict(exercise(exercise_id).params))
    return feedback.passed, feedback.code, feedback.message


# --- the notebooks and the catalog agree -------------------------------------------------------


def graded_cells():
    for path in sorted((SOLUTIONS / "quaternions").glob("*.ipynb")):
        for cell in json.loads(path.read_text())["cells"]:
            meta = cell.get("metadata", {}).get("nbgrader", {})
            if meta.get("grade") and not meta.get("solution"):
                yield path.name, "".join(cell["source"]), meta


def test_points_in_cells_match_the_catalog_and_sum_to_its_total():
    total = 0
    for name, source, meta in graded_cells():
        ids = re.findall(r'grade\("([^"]+)"', source)
        assert len(ids) == 1, (name, meta["grade_id"])
        assert meta["points"] == exercise(ids[0]).points, (name, ids[0])
        assert f"# {meta['points']} point" in source, (name, ids[0])
        total += meta["points"]
    assert total == catalog_total("quaternions")


# --- products of imaginary units (11e) --------------------------------------------------------


def test_unit_products_expected():
    expected = np.array([-k, -j, one, -2 * k])
    assert verdict("ex_unit_products", expected)[0]
    assert verdict("ex_unit_products", expected.tolist())[0]


def test_unit_products_commutativity_assumed():
    passed, code, message = verdict("ex_unit_products", np.array([k, j, -one, 0 * one]))
    assert not passed and "commuted" in message
    # every product reversed: the same misconception
    passed, _, message = verdict("ex_unit_products", np.array([k, j, -one, 2 * k]))
    assert not passed and "commuted" in message


def test_unit_products_one_row_wrong_is_named():
    assert exercise("ex_unit_products").params["products"][2] == "k·j·i"
    answer = np.array([-k, -j, -one, -2 * k])  # k·j·i taken as i·j·k
    passed, _, message = verdict("ex_unit_products", answer)
    # the products are drawn per student, so the diagnosis names the row by its place
    assert not passed and "3rd product" in message and "1st" not in message


def test_unit_products_wrong_shape():
    assert verdict("ex_unit_products", [1, 0, 0, 0])[1] == "wrong_shape"


# --- quaternion of an axis and angle, and back ------------------------------------------------


def test_quat_axis_angle_sign_and_mistakes():
    n = np.ones(3) / np.sqrt(3)
    q = np.concatenate([[0.5], np.sqrt(3) / 2 * n])
    assert verdict("ex_quat_axis_angle", q)[0]
    assert verdict("ex_quat_axis_angle", -q)[0]
    assert verdict("ex_quat_axis_angle", rk.quat_conjugate(q))[1] == "inverse"
    full = np.concatenate([[np.cos(2 * PI / 3)], np.sin(2 * PI / 3) * n])
    # at θ = 120° the full angle gives 240° ≡ −120°: exactly the conjugate, so the check
    # (which tries the inverse first) says "conjugate"; either way it is refused
    assert verdict("ex_quat_axis_angle", full)[1] in ("half_angle", "inverse")
    raw = np.concatenate([[0.5], np.sqrt(3) / 2 * np.ones(3)])
    assert verdict("ex_quat_axis_angle", raw)[1] == "not_unit"


def test_quat_to_axis_angle():
    q = np.array([-np.sqrt(3) / 2, 0.0, 0.3, 0.4])  # λ0 < 0: θ = 300° about n
    n = np.array([0.0, 0.6, 0.8])
    assert np.allclose(rk.quat_from_axis_angle(n, 5 * PI / 3), q)
    assert verdict("ex_quat_to_axis_angle", (n, 5 * PI / 3))[0]
    assert verdict("ex_quat_to_axis_angle", (-n, PI / 3))[0]  # the canonical pair
    assert verdict("ex_quat_to_axis_angle", (n, -PI / 3))[0]
    # θ = arccos(λ0), the factor 2 forgotten
    assert verdict("ex_quat_to_axis_angle", (n, 5 * PI / 6))[1] == "half_angle"
    assert verdict("ex_quat_to_axis_angle", (n, 300.0))[1] == "degrees"
    # the sign of λ0 ignored (θ = 2 arccos |λ0|): the inverse rotation
    assert verdict("ex_quat_to_axis_angle", (n, PI / 3))[1] == "inverse"
    assert verdict("ex_quat_to_axis_angle", (n / 2, 5 * PI / 3))[1] == "not_unit"


# --- the product (11g) and Exercise 3.5 --------------------------------------------------------


def test_quat_multiply_function():
    def mine(q_m, q_l):
        mu0, mu, l0, lam = q_m[0], q_m[1:], q_l[0], q_l[1:]
        return np.concatenate([[mu0 * l0 - mu @ lam], mu0 * lam + l0 * mu + np.cross(mu, lam)])

    def reversed_cross(q_m, q_l):
        mu0, mu, l0, lam = q_m[0], q_m[1:], q_l[0], q_l[1:]
        return np.concatenate([[mu0 * l0 - mu @ lam], mu0 * lam + l0 * mu - np.cross(mu, lam)])

    def blank(q_m, q_l):
        return None

    assert verdict("ex_quat_multiply", mine)[0]
    assert verdict("ex_quat_multiply", reversed_cross)[1] == "wrong_order"
    assert verdict("ex_quat_multiply", lambda a, b: rk.quat_multiply(a, b))[1] == "forbidden"
    assert not verdict("ex_quat_multiply", blank)[0]


def test_exercise_3_5():
    phi, theta = PI / 4, PI / 3
    qz = rk.quat_from_axis_angle([0, 0, 1], phi)
    qx = rk.quat_from_axis_angle([1, 0, 0], theta)
    qz_back = rk.quat_from_axis_angle([0, 0, 1], -phi)
    right = rk.quat_multiply(qz, rk.quat_multiply(qx, qz_back))
    assert verdict("ex3_5", right)[0]
    # Exercice 3.4's form R_z(φ) R_x(θ) R_z(−φ), about w = (cos φ, sin φ, 0) (3.5 has its own
    # parameters and axis, so it does not follow changes to the rotations catalog)
    assert np.allclose(rk.quat_to_matrix(right), rk.rot_z(phi) @ rk.rot_x(theta) @ rk.rot_z(-phi))
    assert exercise("ex3_5").params == {"phi": phi, "theta": theta}
    assert verdict("ex3_5", rk.quat_conjugate(right))[1] == "inverse"
    reversed_order = rk.quat_multiply(qz_back, rk.quat_multiply(qx, qz))
    assert verdict("ex3_5", reversed_order)[1] == "wrong_order"


# --- conversions on Exercise 3.2 ----------------------------------------------------------------


def test_quat_to_matrix_3_2a():
    R = rk.rot_y(PI / 2) @ rk.rot_z(PI / 2)
    assert verdict("ex_quat_to_matrix_3_2a", R)[0]
    assert verdict("ex_quat_to_matrix_3_2a", R.T)[1] == "inverse"
    assert (
        verdict("ex_quat_to_matrix_3_2a", rk.rot_z(PI / 2) @ rk.rot_y(PI / 2))[1] == "wrong_order"
    )
    passed, _, message = verdict("ex_quat_to_matrix_3_2a", R + np.eye(3))
    assert not passed and "diagonal" in message


def test_matrix_to_quat_3_2b():
    R_b = np.array([[0, -1, 0], [0, 0, 1], [-1, 0, 0]])
    assert np.allclose(R_b, rk.rot_z(PI / 2) @ rk.rot_y(PI / 2))
    q = rk.quat_from_matrix(R_b)
    assert verdict("ex_matrix_to_quat_3_2b", q)[0]
    assert verdict("ex_matrix_to_quat_3_2b", -q)[0]
    assert verdict("ex_matrix_to_quat_3_2b", np.roll(q, -1))[1] == "scalar_last"
    assert verdict("ex_matrix_to_quat_3_2b", rk.quat_conjugate(q))[1] == "inverse"
    q_a = rk.quat_from_matrix(rk.rot_y(PI / 2) @ rk.rot_z(PI / 2))  # 3.2 a) instead
    assert verdict("ex_matrix_to_quat_3_2b", q_a)[1] == "wrong_order"


def test_matrix_to_quat_half_turn():
    R_h = np.array([[0.0, -1, 0], [-1, 0, 0], [0, 0, -1]])
    right = np.array([0.0, 1.0, -1.0, 0.0]) / np.sqrt(2)
    assert np.allclose(rk.quat_to_matrix(right), R_h)
    assert verdict("ex_matrix_to_quat_half_turn", right)[0]
    assert verdict("ex_matrix_to_quat_half_turn", -right)[0]
    for sgn_answer in (rk.textbook.quat_from_matrix_sgn(R_h), np.abs(right)):
        passed, _, message = verdict("ex_matrix_to_quat_half_turn", sgn_answer)
        assert not passed and "sgn formula" in message


# --- the cost table -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("exercise_id", "right"),
    [
        ("ex_ops_matrix", (27, 18)),
        ("ex_ops_quaternion", (16, 12)),
        ("ex_ops_rotate_vector", (9, 6)),
    ],
)
def test_operation_counts(exercise_id, right):
    assert verdict(exercise_id, right)[0]
    assert verdict(exercise_id, list(right))[0]
    assert not verdict(exercise_id, right[::-1])[0]


def test_rotate_vector_counts_diagnosed():
    assert "2 additions" in verdict("ex_ops_rotate_vector", (9, 9))[2]
    assert "matrix times a matrix" in verdict("ex_ops_rotate_vector", (27, 18))[2]
    assert "swapped" in verdict("ex_ops_rotate_vector", (6, 9))[2]


# --- transforms, screws, axial vectors ---------------------------------------------------------


def test_rotation_about_point():
    p = np.array([1.0, 2.0, 0.0])
    R = rk.rot_z(PI / 2)
    right = rk.homogeneous(R, p - R @ p)
    assert verdict("ex_rotation_about_point", right)[0]
    # T(−p) Rot T(p): the product in the reverse order, translation R p − p
    assert verdict("ex_rotation_about_point", rk.homogeneous(R, R @ p - p))[1] == "wrong_order"
    assert verdict("ex_rotation_about_point", rk.homogeneous(R, p))[1] == "wrong"
    assert verdict("ex_rotation_about_point", np.linalg.inv(right))[1] == "inverse"
    assert verdict("ex_rotation_about_point", R)[1] == "wrong_shape"


def test_screw_of_the_notebooks_T():
    T_s = np.array([[0, -1, 0, 1], [1, 0, 0, -1], [0, 0, 1, 0.5], [0, 0, 0, 1]], dtype=float)
    n, c, theta, d = rk.screw_from_transform(T_s)
    assert verdict("ex_screw", (n, c, theta, d))[0]
    assert verdict("ex_screw", (-n, c + 3 * n, -theta, -d))[0]  # same screw
    assert verdict("ex_screw", (n, c, np.degrees(theta), d))[1] == "degrees"
    assert verdict("ex_screw", (n, np.zeros(3), theta, d))[1] == "wrong_axis"


def test_axial_vectors():
    right = {"moment", "angular velocity", "angular momentum", "magnetic flux density", "spin"}
    assert verdict("ex_axial_vectors", right)[0]
    assert verdict("ex_axial_vectors", {n.title() for n in right})[0]
    passed, _, message = verdict("ex_axial_vectors", right | {"poynting vector"})
    assert not passed and "1 of your choices" in message
