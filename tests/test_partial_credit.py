"""Partial credit where it teaches: a function right on some kinds of input earns their
share, named in the feedback; a graded cell of independent parts earns the parts that are
right; nbgrader's own partial-credit rule carries it into the gradebook."""

from __future__ import annotations

import math

import nbformat
import numpy as np
import pytest
from nbgrader import utils

import rotkit as rk
from rotkit.classroom.preprocessors import RecomputeVerdicts
from rotkit.grading import checks
from rotkit.grading.feedback import Feedback
from rotkit.grading.function_answers import FunctionSpec, check_function_data, run_function
from rotkit.grading.payload import MIME

ANGLES = {"generic": 1.0, "near 0": 1e-12, "near π": math.pi - 1e-12}


def _category(label, args):
    angle = args[1]
    if abs(angle) < 1e-6:
        return "near 0"
    if abs(abs(angle) - math.pi) < 1e-6:
        return "near π"
    return "generic"


SPEC = FunctionSpec(
    reference="rodrigues",
    cases=lambda: [
        (f"{name}, axis {k}", [axis, angle])
        for name, angle in ANGLES.items()
        for k, axis in enumerate(([0.0, 0.0, 1.0], [0.6, 0.0, 0.8]))
    ],
    compare=lambda out, args, diagnose=True: checks.check_matrix_data(
        out, rk.rodrigues(*args), None
    ),
    category=_category,
    weights={
        "generic": (0.5, "generic inputs"),
        "near 0": (0.25, "near 0"),
        "near π": (0.25, "near 180°"),
    },  # fmt: skip
)


def good(axis, angle):
    """Rodrigues (10) written with NumPy (calling rotkit's would be refused)."""
    n = np.asarray(axis) / np.linalg.norm(axis)
    K = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def bad_near_pi(axis, angle):
    return np.eye(3) if abs(abs(angle) - math.pi) < 1e-6 else good(axis, angle)


def bad_everywhere(axis, angle):
    return np.eye(3) * 2


def test_a_function_right_but_near_pi_earns_three_quarters_and_is_told_where():
    fb = check_function_data(SPEC, run_function(SPEC, bad_near_pi)).with_points(4)
    assert not fb.passed and fb.fraction == pytest.approx(0.75) and fb.points == pytest.approx(3)
    assert "Correct everywhere except near 180°" in fb.message


def test_right_everywhere_earns_all_and_wrong_everywhere_nothing():
    assert check_function_data(SPEC, run_function(SPEC, good)).with_points(4).points == 4
    fb = check_function_data(SPEC, run_function(SPEC, bad_everywhere)).with_points(4)
    assert fb.points == 0 and fb.fraction is None


def test_weights_must_be_whole_and_come_with_a_category():
    with pytest.raises(ValueError, match="sum to 1"):
        FunctionSpec("rodrigues", list, None, category=_category, weights={"generic": (0.4, "g")})
    with pytest.raises(ValueError, match="both"):
        FunctionSpec("rodrigues", list, None, weights={"generic": (1.0, "g")})


def _graded_cell(source, points, payloads):
    cell = nbformat.v4.new_code_cell(source)
    cell.metadata["nbgrader"] = dict(
        grade=True, solution=False, locked=True, points=points, grade_id="g1", schema_version=3
    )
    cell.outputs = [
        nbformat.v4.new_output("display_data", data={MIME: p, "text/plain": "…"}) for p in payloads
    ]
    return cell


def _recompute(cell, judge):
    nb = nbformat.v4.new_notebook(cells=[cell])
    resources = {"nbgrader": {"student": "s1", "assignment": "none"}, "rotkit": {}}
    nb, _ = RecomputeVerdicts(judge=judge).preprocess(nb, resources)
    return nb.cells[0]


def test_nbgrader_scores_the_partial_points_of_a_graded_cell():
    def judge(exercise, payload, **context):
        return Feedback(False, "wrong", "Correct everywhere except near 180°.", fraction=0.75)\
            .with_points(4)  # fmt: skip

    cell = _recompute(_graded_cell('grade("ex_f", f)', 4, [{"exercise": "ex_f"}]), judge)
    assert utils.determine_grade(cell) == (3.0, 4.0)
    assert "near 180°" in cell.outputs[0]["text"]


def test_a_cell_of_independent_parts_earns_the_parts_that_are_right():
    def judge(exercise, payload, **context):
        if exercise == "ex_a":
            return Feedback(True, "ok", "Correct.").with_points(1)
        return Feedback(False, "inverse", "The transpose.").with_points(2)

    source = 'grade("ex_a", a)\ngrade("ex_b", b)'
    cell = _recompute(_graded_cell(source, 3, [{"exercise": "ex_a"}, {"exercise": "ex_b"}]), judge)
    assert utils.determine_grade(cell) == (1.0, 3.0)
    all_wrong = _recompute(
        _graded_cell(source, 3, [{"exercise": "ex_a"}, {"exercise": "ex_b"}]),
        lambda e, p, **k: Feedback(False, "wrong", "No.").with_points(1),
    )
    assert utils.determine_grade(all_wrong) == (0, 3.0)


def test_the_slides_formula_11_earns_three_quarters_of_ex_axis_angle():
    """Equation (11) as printed works everywhere but near 180° (Limitations): its share."""
    from rotkit.grading import catalog

    def slide_11(R):
        R = np.asarray(R)
        theta = math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2)))
        if theta < 1e-9:
            return np.array([1.0, 0.0, 0.0]), 0.0
        v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        return v / (2 * math.sin(theta)), theta

    spec = catalog.get("ex_axis_angle").key.function
    fb = check_function_data(spec, run_function(spec, slide_11)).with_points(2)
    assert fb.points == pytest.approx(1.5) and "near 180°" in fb.message


def test_a_hamilton_product_that_normalises_earns_three_quarters():
    from rotkit.grading import catalog

    def normalising(m, l):
        q = good_product(m, l)
        return q / np.linalg.norm(q)

    spec = catalog.get("ex_quat_multiply").key.function
    assert check_function_data(spec, run_function(spec, good_product)).passed
    fb = check_function_data(spec, run_function(spec, normalising)).with_points(2)
    assert fb.points == pytest.approx(1.5) and "not of norm 1" in fb.message


def good_product(m, l):
    """(11g) written out with NumPy."""
    m0, m1, m2, m3 = m
    l0, l1, l2, l3 = l
    return np.array(
        [
            m0 * l0 - m1 * l1 - m2 * l2 - m3 * l3,
            m0 * l1 + m1 * l0 + m2 * l3 - m3 * l2,
            m0 * l2 + m2 * l0 + m3 * l1 - m1 * l3,
            m0 * l3 + m3 * l0 + m1 * l2 - m2 * l1,
        ]
    )
