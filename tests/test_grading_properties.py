"""Property tests: no right answer, in any accepted form, is ever rejected; the common
mistakes are named for random rotations, not only for the textbook 90° cases."""

from math import pi

import numpy as np
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import rotkit as rk
from rotkit.grading import (
    check_axis_angle,
    check_matrix,
    check_quaternion,
    check_screw,
    check_transform,
)

#: Applied to each test (a profile would change the settings of every test in the session).
properties = settings(max_examples=60, deadline=None)

unit_axes = (
    st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 3)
    .map(np.array)
    .filter(lambda v: np.linalg.norm(v) > 0.1)
    .map(lambda v: v / np.linalg.norm(v))
)
EDGE_ANGLES = [0.0, 1e-12, pi / 2, pi - 1e-12, pi, -pi, 2 * pi]
angles = st.one_of(st.floats(-2 * pi, 2 * pi, allow_nan=False), st.sampled_from(EDGE_ANGLES))
rotations = st.tuples(unit_axes, angles).map(lambda na: rk.rodrigues(*na))
noise = st.floats(-1e-9, 1e-9)

FORMS = {
    "ndarray": lambda M: M,
    "list": lambda M: M.tolist(),
    "tuple": lambda M: tuple(map(tuple, M.tolist())) if M.ndim == 2 else tuple(M.tolist()),
    "sympy": lambda M: sp.Matrix(M.tolist()),
    "float32-ish": lambda M: M.astype(np.float64) + 1e-10,
    "object array": lambda M: np.array(M.tolist(), dtype=object),
}
forms = st.sampled_from(sorted(FORMS))


@properties
@given(rotations, forms, noise)
def test_any_rotation_in_any_form_passes(R, form, eps):
    assert check_matrix(FORMS[form](R + eps), R).passed


@properties
@given(unit_axes, angles, unit_axes, angles, forms)
def test_composed_rotation_with_factors_passes(n1, t1, n2, t2, form):
    factors = [(n1, t1), (n2, t2)]
    for frame in ("fixed", "body"):
        R = rk.compose(rk.rodrigues(n1, t1), rk.rodrigues(n2, t2), frame=frame)
        assert check_matrix(FORMS[form](R), R, factors, frame=frame).passed


@properties
@given(unit_axes, angles, st.sampled_from([1, -1]), forms)
def test_any_quaternion_and_its_negative_pass(n, theta, sign, form):
    q = rk.quat_from_axis_angle(n, theta)
    answer = FORMS[form](sign * q)
    assert check_quaternion(answer, q, [(n, theta)]).passed
    assert check_quaternion(answer, rk.quat_from_matrix(rk.rodrigues(n, theta))).passed


@properties
@given(unit_axes, angles, st.integers(-3, 3), st.booleans(), forms)
def test_axis_angle_equivalent_forms_pass(n, theta, k, flip, form):
    axis, angle = (-n, -theta) if flip else (n, theta)
    angle = angle + 2 * pi * k
    assert check_axis_angle(FORMS[form](axis), angle, n, theta).passed
    axis_r, angle_r = rk.axis_angle(rk.rodrigues(n, theta))
    assert check_axis_angle(axis_r, angle_r, n, theta).passed


@properties
@given(unit_axes, st.booleans())
def test_both_axes_at_pi_and_any_axis_at_zero(n, flip):
    assert check_axis_angle(-n if flip else n, pi, n, pi).passed
    assert check_axis_angle(n, 0.0, [1, 0, 0], 0.0).passed
    assert check_axis_angle(n, 2 * pi, [0, 1, 0], 0.0).passed


@properties
@given(unit_axes, angles, st.tuples(*[st.floats(-5, 5)] * 3), st.floats(-3, 3), st.floats(-4, 4))
def test_screw_equivalent_forms_pass(n, theta, p, d, slide):
    p = np.array(p)
    expected = (n, p, theta, d)
    assert check_screw((n, p + slide * n, theta, d), expected).passed
    assert check_screw((-n, p, -theta, -d), expected).passed
    assert check_screw((n, p, theta + 2 * pi, d), expected).passed
    assume(abs(np.sin(theta / 2)) > 1e-3)
    assert check_screw(rk.screw_from_transform(rk.screw_to_transform(*expected)), expected).passed


@properties
@given(rotations, st.tuples(*[st.floats(-10, 10)] * 3), forms)
def test_transform_forms_pass(R, t, form):
    T = rk.homogeneous(R, t)
    assert check_transform(FORMS[form](T), T).passed


@properties
@given(st.floats(0.2, 2.9), st.floats(0.2, 2.9), st.sampled_from(["xy", "yz", "zx", "xz"]))
def test_reversed_order_and_transpose_named_for_any_angles(a, b, axes):
    factors = [(axes[0], a), (axes[1], b)]
    R1 = rk.rodrigues(np.eye(3)["xyz".index(axes[0])], a)
    R2 = rk.rodrigues(np.eye(3)["xyz".index(axes[1])], b)
    expected = R2 @ R1
    assert check_matrix(R1 @ R2, expected, factors).code == "wrong_order"
    assert check_matrix(expected.T, expected, factors).code == "inverse"


@properties
@given(unit_axes, st.floats(0.3, 2.8))
def test_quaternion_mistakes_named_for_any_rotation(n, theta):
    q = rk.quat_from_axis_angle(n, theta)
    assert check_quaternion(rk.quat_conjugate(q), q).code == "inverse"
    full = np.concatenate([[np.cos(theta)], np.sin(theta) * n])
    assert check_quaternion(full, q, [(n, theta)]).code == "half_angle"
    assume(np.max(np.abs(np.roll(q, -1) - q)) > 1e-3 and np.max(np.abs(np.roll(q, -1) + q)) > 1e-3)
    assert check_quaternion(np.roll(q, -1), q).code == "scalar_last"
