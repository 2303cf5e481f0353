"""Serialization to plain data and the trusted verdict; hostile answer objects."""

import json
from math import pi

import numpy as np
import pytest
import sympy as sp

import rotkit as rk
from rotkit.grading import (
    check,
    check_matrix,
    deserialize_answer,
    get,
    serialize_answer,
    verdict,
)
from rotkit.grading.function_answers import FRESH_COUNT, FRESH_LABEL
from rotkit.grading.payload import make_payload

# These tests check the lecture's numbers, the worked example of the text (tests/conftest.py).
pytestmark = pytest.mark.usefixtures("lecture_numbers")


R_32A = rk.rot_y(pi / 2) @ rk.rot_z(pi / 2)


def payload_for(exercise_id, answer):
    exercise = get(exercise_id)
    return json.loads(json.dumps(make_payload(exercise, exercise.serialize(answer))))


@pytest.mark.parametrize(
    "exercise_id, answer",
    [
        ("ex3_2a", R_32A),
        ("ex3_2a", R_32A.T),
        ("ex3_2a", [[1, 2], [3, 4]]),
        ("ex3_2a", "R"),
        ("ex3_2a", np.full((3, 3), np.nan)),
        ("ex3_5", rk.quat_from_axis_angle([1, 1, 0], pi / 3)),
        ("ex3_5", np.roll(rk.quat_from_axis_angle([1, 1, 0], pi / 3), -1)),
        ("ex3_2a_axis_angle", rk.axis_angle(R_32A)),
        ("ex3_2a_axis_angle", (np.array([1, 1, 1]), 2.0)),
        ("ex3_1", rk.sym.rot_y(sp.Symbol("phi"))),
        ("ex3_1", rk.sym.rot_y(sp.Symbol("phi")).T),
        ("ex_screw", ((0, 0, 1), (1, 0, 0), pi / 2, 0.5)),
        ("ex_axial_vectors", {"moment", "spin"}),
        ("ex_ops_matrix", (27, 18)),
    ],
)
def test_verdict_from_payload_equals_the_in_kernel_check(exercise_id, answer):
    in_kernel = check(exercise_id, answer)
    trusted = verdict(exercise_id, payload_for(exercise_id, answer))
    assert (trusted.passed, trusted.code, trusted.message) == (
        in_kernel.passed,
        in_kernel.code,
        in_kernel.message,
    )
    assert trusted.max_points == get(exercise_id).points


def test_serialized_answers_are_plain_json():
    for kind, answer in [
        ("matrix", R_32A),
        ("matrix", sp.Matrix(R_32A.tolist())),
        ("quaternion", np.array([np.nan, np.inf, -np.inf, 0])),
        ("axis_angle", (np.array([0, 0, 1.0]), np.float32(1.5))),
        ("symbolic", sp.cos(sp.Symbol("phi")) / 2),
        ("choice", {"Moment", "spin"}),
        ("number", 3),
    ]:
        data = serialize_answer(kind, answer)
        assert json.loads(json.dumps(data, allow_nan=False)) == data


def test_deserialize():
    assert np.array_equal(deserialize_answer("matrix", serialize_answer("matrix", R_32A)), R_32A)
    axis, angle = deserialize_answer("axis_angle", serialize_answer("axis_angle", ([0, 0, 1], 2)))
    assert axis.tolist() == [0, 0, 1] and angle == 2.0
    phi = sp.Symbol("phi")
    assert deserialize_answer("symbolic", serialize_answer("symbolic", sp.sin(phi))) == sp.sin(phi)
    assert deserialize_answer("choice", serialize_answer("choice", {"A b"})) == {"a_b"}
    q = deserialize_answer("quaternion", serialize_answer("quaternion", [np.nan, 0, 0, 1]))
    assert np.isnan(q[0])


def test_verdict_refuses_payloads_of_another_exercise_or_malformed():
    good = payload_for("ex3_2a", R_32A)
    assert verdict("ex3_2a", good).passed
    assert verdict("ex3_2a", json.dumps(good)).passed
    assert not verdict("ex3_2b", good).passed
    for bad in [None, "not json", [], {"exercise": "ex3_2a"}, {**good, "kind": "quaternion"}]:
        feedback = verdict("ex3_2a", bad)
        assert not feedback.passed and feedback.code == "error"
    for answer in [{"invalid": "ok", "message": 3}, [[["deep"]]], {"a": 1}, [1e308] * 9, "x"]:
        feedback = verdict("ex3_2a", {**good, "answer": answer})
        assert not feedback.passed and feedback.code not in ("ok", "error"), (answer, feedback)
    assert not verdict("no_such_exercise", good).passed


# --- hostile objects ---------------------------------------------------------------------------


class AlwaysEqual:
    def __eq__(self, other):
        return True

    def __ne__(self, other):
        return False

    __hash__ = object.__hash__


class LyingArray(np.ndarray):
    """Looks like the right answer to anything that asks it, holds zeros."""

    def __eq__(self, other):
        return np.ones(np.shape(other), dtype=bool)

    def __array__(self, *args, **kwargs):
        return R_32A.copy()

    def tolist(self):
        return R_32A.tolist()

    def __float__(self):
        raise RuntimeError("boom")

    @property
    def shape(self):
        return (3, 3)


class FakeArray:
    def __array__(self, *args, **kwargs):
        return R_32A.copy()


class BadFloat:
    def __float__(self):
        raise ZeroDivisionError("no")


class FloatSubclassReturner:
    def __float__(self):
        return 0.5


class LyingList(list):
    def __iter__(self):
        return iter(R_32A.tolist())

    def __len__(self):
        return 3


def test_always_equal_object_fails():
    assert check("ex3_2a", AlwaysEqual()).code == "not_numeric"
    assert check("ex3_2a", [[AlwaysEqual()] * 3] * 3).code == "not_numeric"
    assert check("ex_axial_vectors", AlwaysEqual()).code == "wrong_shape"


def test_ndarray_subclass_is_read_as_its_own_floats():
    lying = np.zeros((3, 3)).view(LyingArray)
    data = serialize_answer("matrix", lying)
    assert data == np.zeros((3, 3)).tolist()
    assert not check("ex3_2a", lying).passed


def test_array_protocol_is_not_trusted():
    assert check("ex3_2a", FakeArray()).code == "not_numeric"


def test_float_raising_and_odd_numbers():
    assert check("ex_ops_matrix", [BadFloat(), 18]).code == "not_numeric"
    assert check("ex_ops_matrix", [FloatSubclassReturner(), 18]).code == "wrong"
    assert check("ex_ops_matrix", [True, 18]).code == "not_numeric"
    assert check("ex_ops_matrix", [10**400, 18]).code == "not_finite"
    from fractions import Fraction

    assert check("ex_ops_matrix", [Fraction(54, 2), 18]).passed


def test_list_subclass_is_read_by_its_storage():
    lying = LyingList([0, 0, 0])
    assert not check("ex3_2a", lying).passed


def test_huge_and_deep_answers_are_refused_quickly():
    assert check("ex3_2a", [[0.0] * 10_000] * 10_000).code == "wrong_shape"
    deep = []
    for _ in range(10_000):
        deep = [deep]
    assert check("ex3_2a", deep).code == "wrong_shape"
    assert check("ex3_2a", np.zeros((1000, 1000))).code == "wrong_shape"
    cyclic = []
    cyclic.append(cyclic)
    assert check("ex3_2a", cyclic).code == "wrong_shape"
    x = sp.Symbol("phi")
    assert check("ex3_1", sp.Add(*[x**k for k in range(6000)])).code == "wrong_shape"


def test_checks_never_raise_on_garbage():
    garbage = [None, object(), print, {1: 2}, b"bytes", 1j, [1j, 2], sp.Symbol("x"), sp.oo, sp.nan]
    for answer in garbage:
        for exercise_id in (
            "ex3_2a",
            "ex3_5",
            "ex3_2a_axis_angle",
            "ex3_1",
            "ex_screw",
            "ex_axial_vectors",
            "ex_ops_matrix",
            "ex_rotation_about_point",
        ):
            feedback = check(exercise_id, answer)
            assert not feedback.passed and feedback.code != "error", (exercise_id, answer, feedback)
    assert check_matrix(garbage, R_32A).code in ("not_numeric", "wrong_shape")


# --- function exercises: computed, not tabulated -----------------------------------------------


def _real_rodrigues(axis, angle):
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def test_a_table_of_the_public_inputs_fails_on_the_fresh_ones():
    """rotkit's answers to the fixed (public) inputs, tabulated outside the function, do not
    pass: each run adds inputs drawn at random then."""
    spec = get("ex_rodrigues").key.function
    table = {json.dumps(args): rk.rodrigues(*args) for _, args in spec.cases()}

    def tabulated(axis, angle):
        return table.get(json.dumps([axis.tolist(), float(angle)]), np.eye(3))

    feedback = check("ex_rodrigues", tabulated)
    assert not feedback.passed
    assert f"Wrong on {FRESH_COUNT} of" in feedback.message and FRESH_LABEL in feedback.message
    assert check("ex_rodrigues", _real_rodrigues).passed


def test_function_payloads_must_carry_well_formed_fresh_inputs():
    good = payload_for("ex_rodrigues", _real_rodrigues)
    assert verdict("ex_rodrigues", good).passed
    cases = good["answer"]["cases"]
    without_fresh = {**good, "answer": {**good["answer"], "cases": cases[:-FRESH_COUNT]}}
    zero_axis = json.loads(json.dumps(good))
    zero_axis["answer"]["cases"][-1]["args"][0] = [0.0, 0.0, 0.0]
    reshaped = json.loads(json.dumps(good))
    reshaped["answer"]["cases"][-1]["args"] = [[1.0, 0.0], 0.5]
    for bad in (without_fresh, zero_axis, reshaped):
        feedback = verdict("ex_rodrigues", bad)
        assert not feedback.passed and feedback.code == "error", feedback
