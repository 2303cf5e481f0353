"""Every Feedback code, produced by a realistic wrong answer; and right answers pass."""

from math import pi

import numpy as np
import pytest
import sympy as sp

import rotkit as rk
from rotkit.grading import (
    CODES,
    Feedback,
    check_axis_angle,
    check_choice,
    check_matrix,
    check_number,
    check_quaternion,
    check_screw,
    check_transform,
    check_vector,
)

Z90_THEN_Y90 = [("z", pi / 2), ("y", pi / 2)]
R_32A = rk.rot_y(pi / 2) @ rk.rot_z(pi / 2)


def code(feedback: Feedback) -> str:
    assert isinstance(feedback, Feedback)
    assert feedback.code in CODES
    assert feedback.passed == (feedback.code == "ok")
    return feedback.code


# --- matrices ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "answer",
    [
        R_32A,
        R_32A.tolist(),
        tuple(map(tuple, R_32A.tolist())),
        sp.Matrix([[0, 0, 1], [1, 0, 0], [0, 1, 0]]),
        [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
        np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]], dtype=np.int64),
        R_32A + 1e-9,
    ],
)
def test_matrix_right_in_every_form(answer):
    assert code(check_matrix(answer, R_32A, Z90_THEN_Y90)) == "ok"


def test_wrong_order():
    # R_z R_y instead of R_y R_z: composed as if the first rotation went on the left
    answer = rk.rot_z(pi / 2) @ rk.rot_y(pi / 2)
    feedback = check_matrix(answer, R_32A, Z90_THEN_Y90)
    assert code(feedback) == "wrong_order"
    assert "order" in feedback.message


def test_wrong_order_body_axes():
    expected = rk.compose(rk.rot_z(pi / 2), rk.rot_y(pi / 2), frame="body")
    answer = rk.compose(rk.rot_z(pi / 2), rk.rot_y(pi / 2), frame="fixed")
    feedback = check_matrix(answer, expected, Z90_THEN_Y90, frame="body")
    assert code(feedback) == "wrong_order"
    assert "body" in feedback.message


def test_transpose_is_inverse():
    assert code(check_matrix(R_32A.T, R_32A, Z90_THEN_Y90)) == "inverse"
    assert code(check_matrix(R_32A.T, R_32A)) == "inverse"  # without factors too


def test_one_factor_with_the_wrong_sign_is_inverse():
    # R_y written with the signs of sin swapped (the classic R_y mistake)
    answer = rk.rot_y(-pi / 2) @ rk.rot_z(pi / 2)
    feedback = check_matrix(answer, R_32A, Z90_THEN_Y90)
    assert code(feedback) == "inverse"
    assert "about y" in feedback.message


def test_degrees():
    expected = rk.rot_z(pi / 2)
    answer = rk.rot_z(90)  # 90 "radians"
    assert code(check_matrix(answer, expected, [("z", pi / 2)])) == "degrees"
    assert code(check_matrix(answer, expected)) == "degrees"  # from the axis/angle alone
    two = rk.rot_y(90) @ rk.rot_z(90)
    assert code(check_matrix(two, R_32A, Z90_THEN_Y90)) == "degrees"


def test_half_angle_in_a_matrix():
    expected = rk.rodrigues([1, 2, 3], 1.2)
    answer = rk.rodrigues([1, 2, 3], 0.6)
    assert code(check_matrix(answer, expected, [([1, 2, 3], 1.2)])) == "half_angle"
    assert code(check_matrix(answer, expected)) == "half_angle"


def test_wrong_axis():
    answer = rk.rot_y(pi / 2) @ rk.rot_x(pi / 2)  # the first turn about x instead of z
    assert code(check_matrix(answer, R_32A, Z90_THEN_Y90)) == "wrong_axis"
    # no factors: the right angle about another axis
    assert code(check_matrix(rk.rot_x(0.7), rk.rot_y(0.7))) == "wrong_axis"


def test_not_unit_axis_in_rodrigues():
    w = np.array([1.0, 1.0, 1.0])
    theta = 0.9
    c, s = np.cos(theta), np.sin(theta)
    unnormalised = (1 - c) * np.outer(w, w) + c * np.eye(3) + s * rk.skew(w)
    assert code(check_matrix(unnormalised, rk.rodrigues(w, theta), [(w, theta)])) == "not_unit"


def test_reflection():
    answer = R_32A.copy()
    answer[:, 0] *= -1
    assert code(check_matrix(answer, R_32A, Z90_THEN_Y90)) == "reflection"
    assert code(check_matrix(-np.eye(3), np.eye(3))) == "reflection"


def test_not_orthogonal():
    assert code(check_matrix(R_32A * 2, R_32A)) == "not_orthogonal"
    assert code(check_matrix(np.ones((3, 3)), R_32A)) == "not_orthogonal"


def test_matrix_malformed():
    assert code(check_matrix("R_y R_z", R_32A)) == "not_numeric"
    assert code(check_matrix(None, R_32A)) == "not_numeric"
    assert code(check_matrix([[1, 0], [0, 1]], R_32A)) == "wrong_shape"
    assert code(check_matrix([[1, 0, 0], [0, 1], [0, 0, 1]], R_32A)) == "wrong_shape"
    assert code(check_matrix(np.eye(4), R_32A)) == "wrong_shape"
    bad = R_32A.copy()
    bad[1, 1] = np.nan
    assert code(check_matrix(bad, R_32A)) == "not_finite"
    assert code(check_matrix([[np.inf, 0, 0], [0, 1, 0], [0, 0, 1]], R_32A)) == "not_finite"
    phi = sp.Symbol("phi")
    assert code(check_matrix(sp.Matrix(rk.sym.rot_y(phi)), R_32A)) == "not_numeric"


def test_rounded_answer_gets_the_digits_hint():
    feedback = check_matrix(np.round(rk.rot_x(pi / 4), 3), rk.rot_x(pi / 4))
    assert code(feedback) == "wrong"
    assert "digits" in feedback.message


def test_wrong_without_diagnosis():
    assert code(check_matrix(rk.rodrigues([1, -2, 0.5], 2.0), R_32A, Z90_THEN_Y90)) == "wrong"


def test_exact_sympy_values_are_accepted():
    s = sp.sqrt(2) / 2
    answer = sp.Matrix([[1, 0, 0], [0, s, -s], [0, s, s]])
    assert code(check_matrix(answer, rk.rot_x(pi / 4))) == "ok"
    assert code(check_matrix(answer.tolist(), rk.rot_x(pi / 4))) == "ok"


def test_messages_never_contain_the_expected_numbers():
    expected = rk.rodrigues([0.3, -0.2, 0.9], 1.234)
    for answer in (expected.T, expected * 2, rk.rot_x(1.0), -expected):
        feedback = check_matrix(answer, expected, [([0.3, -0.2, 0.9], 1.234)])
        for value in expected.ravel():
            assert f"{value:.3f}" not in feedback.message
            assert f"{value:.2f}" not in feedback.message


# --- quaternions -------------------------------------------------------------------------------

Q = rk.quat_from_axis_angle([1, 2, 2], 1.1)


def test_quaternion_right_and_minus_q():
    assert code(check_quaternion(Q, Q)) == "ok"
    assert code(check_quaternion(-Q, Q)) == "ok"
    assert code(check_quaternion(list(Q), Q)) == "ok"
    assert code(check_quaternion(Q.reshape(4, 1), Q)) == "ok"


def test_scalar_last():
    answer = np.roll(Q, -1)  # SciPy's (x, y, z, w)
    assert code(check_quaternion(answer, Q)) == "scalar_last"


def test_conjugate_is_inverse():
    assert code(check_quaternion(rk.quat_conjugate(Q), Q)) == "inverse"


def test_full_angle_instead_of_half():
    n = np.array([1, 2, 2]) / 3
    answer = np.concatenate([[np.cos(1.1)], np.sin(1.1) * n])  # θ where θ/2 belongs
    feedback = check_quaternion(answer, Q, [([1, 2, 2], 1.1)])
    assert code(feedback) == "half_angle"
    assert code(check_quaternion(answer, Q)) == "half_angle"


def test_quaternion_not_unit():
    w = np.array([1.0, 1.0, 1.0])
    theta = 2 * pi / 3
    expected = rk.quat_from_axis_angle(w, theta)
    raw = np.concatenate([[np.cos(theta / 2)], np.sin(theta / 2) * w])  # axis not normalised
    assert code(check_quaternion(raw, expected, [(w, theta)])) == "not_unit"
    assert code(check_quaternion(2 * expected, expected)) == "not_unit"
    assert code(check_quaternion([1, 1, 0, 0], expected)) == "not_unit"


def test_quaternion_wrong_order_and_degrees():
    qz = rk.quat_from_axis_angle([0, 0, 1], pi / 2)
    qy = rk.quat_from_axis_angle([0, 1, 0], pi / 2)
    expected = rk.quat_multiply(qy, qz)  # z first, then y
    assert code(check_quaternion(rk.quat_multiply(qz, qy), expected, Z90_THEN_Y90)) == "wrong_order"
    degrees = rk.quat_from_axis_angle([0, 0, 1], 90.0)
    assert code(check_quaternion(degrees, qz, [("z", pi / 2)])) == "degrees"


def test_quaternion_malformed():
    assert code(check_quaternion([0.5, 0.5, 0.5], Q)) == "wrong_shape"
    assert code(check_quaternion(np.eye(3), Q)) == "wrong_shape"
    assert code(check_quaternion("1 + i", Q)) == "not_numeric"
    assert code(check_quaternion([np.nan, 0, 0, 1], Q)) == "not_finite"


# --- axis and angle ----------------------------------------------------------------------------

N = np.array([2.0, -1.0, 2.0]) / 3


def test_axis_angle_equivalences():
    assert code(check_axis_angle(N, 1.0, N, 1.0)) == "ok"
    assert code(check_axis_angle(-N, -1.0, N, 1.0)) == "ok"
    assert code(check_axis_angle(N, 1.0 + 4 * pi, N, 1.0)) == "ok"
    assert code(check_axis_angle(-N, pi, N, pi)) == "ok"
    assert code(check_axis_angle([0, 0, 1], 0.0, [1, 0, 0], 0.0)) == "ok"
    assert code(check_axis_angle(tuple(N), sp.Rational(1), N, 1.0)) == "ok"


def test_axis_angle_codes():
    assert code(check_axis_angle(N, np.degrees(1.0), N, 1.0)) == "degrees"
    assert code(check_axis_angle(N, 0.5, N, 1.0)) == "half_angle"
    assert code(check_axis_angle(-N, 1.0, N, 1.0)) == "inverse"
    assert code(check_axis_angle(N, -1.0, N, 1.0)) == "inverse"
    assert code(check_axis_angle(3 * N, 1.0, N, 1.0)) == "not_unit"
    assert code(check_axis_angle([0, 0, 0], 1.0, N, 1.0)) == "not_unit"
    assert code(check_axis_angle([1, 0, 0], 1.0, N, 1.0)) == "wrong_axis"
    assert code(check_axis_angle(N, 2.5, N, 1.0)) == "wrong"
    assert code(check_axis_angle(N, "1", N, 1.0)) == "not_numeric"
    assert code(check_axis_angle(N[:2], 1.0, N, 1.0)) == "wrong_shape"
    assert code(check_axis_angle([np.nan, 0, 1], 1.0, N, 1.0)) == "not_finite"


# --- transforms and screws ---------------------------------------------------------------------

P = np.array([1.0, 2.0, 0.0])
T_EXPECTED = rk.rotation_about_point(rk.rot_z(pi / 2), P)
FACTORS_T = [
    rk.homogeneous(np.eye(3), -P),
    rk.homogeneous(rk.rot_z(pi / 2), [0, 0, 0]),
    rk.homogeneous(np.eye(3), P),
]


def test_transform_codes():
    assert code(check_transform(T_EXPECTED, T_EXPECTED)) == "ok"
    assert code(check_transform(T_EXPECTED.tolist(), T_EXPECTED)) == "ok"
    reverse = FACTORS_T[0] @ FACTORS_T[1] @ FACTORS_T[2]
    assert code(check_transform(reverse, T_EXPECTED, FACTORS_T)) == "wrong_order"
    assert code(check_transform(np.linalg.inv(T_EXPECTED), T_EXPECTED)) == "inverse"
    assert code(check_transform(rk.rot_z(pi / 2), T_EXPECTED)) == "wrong_shape"
    assert code(check_transform("T", T_EXPECTED)) == "not_numeric"
    reflected = T_EXPECTED.copy()
    reflected[:3, 0] *= -1
    assert code(check_transform(reflected, T_EXPECTED)) == "reflection"
    wrong_t = T_EXPECTED.copy()
    wrong_t[:3, 3] = -T_EXPECTED[:3, 3]
    feedback = check_transform(wrong_t, T_EXPECTED)
    assert code(feedback) == "wrong" and "sign" in feedback.message


def test_screw_equivalences_and_codes():
    n, p, theta, d = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]), pi / 2, 0.5
    expected = (n, p, theta, d)
    assert code(check_screw(expected, expected)) == "ok"
    assert code(check_screw((n, p + 3 * n, theta, d), expected)) == "ok"  # another point
    assert code(check_screw((-n, p, -theta, -d), expected)) == "ok"
    assert code(check_screw((n, p, theta + 2 * pi, d), expected)) == "ok"
    assert (
        code(check_screw(rk.screw_from_transform(rk.screw_to_transform(*expected)), expected))
        == "ok"
    )
    assert code(check_screw((n, p, 90.0, d), expected)) == "degrees"
    assert code(check_screw((n, [0, 1, 0], theta, d), expected)) == "wrong_axis"
    assert code(check_screw((2 * n, p, theta, d), expected)) == "not_unit"
    assert code(check_screw((n, p, -theta, d), expected)) == "inverse"
    assert code(check_screw((n, p, theta), expected)) == "wrong_shape"
    assert code(check_screw((n, p, theta, -d), expected)) == "wrong"


# --- numbers, vectors, choices -----------------------------------------------------------------


def test_numbers_vectors_choices():
    assert code(check_number(27, 27)) == "ok"
    assert code(check_number(27.0000001, 27)) == "ok"
    assert code(check_number(np.int64(27), 27)) == "ok"
    assert code(check_number(28, 27)) == "wrong"
    assert code(check_number(90, pi / 2, angle=True)) == "degrees"
    assert code(check_number("27", 27)) == "not_numeric"
    assert code(check_number([1, 2], 27)) == "wrong_shape"
    assert code(check_number(float("nan"), 27)) == "not_finite"
    assert code(check_vector((27, 18), (27, 18))) == "ok"
    assert code(check_vector([27, 19], (27, 18))) == "wrong"
    assert code(check_vector([27], (27, 18))) == "wrong_shape"
    axial = {"moment", "angular velocity", "spin"}
    assert code(check_choice({"Moment", "angular-velocity", "SPIN"}, axial)) == "ok"
    assert code(check_choice(["moment", "spin"], axial)) == "wrong"
    assert code(check_choice({"moment", "spin", "angular_velocity", "force"}, axial)) == "wrong"
    assert code(check_choice(3, axial)) == "wrong_shape"
    assert code(check_choice({"moment", 3}, axial)) == "wrong_shape"
    feedback = check_choice({"torque"}, axial, choices=["moment", "spin", "angular velocity"])
    assert "torque" in feedback.message


def test_feedback_rendering():
    good = check_matrix(R_32A, R_32A)
    bad = check_matrix(R_32A.T, R_32A)
    assert str(good).startswith("✓") and str(bad).startswith("✗")
    assert "#1a7f37" in good._repr_html_() and "#cf222e" in bad._repr_html_()
    assert bool(good) and not bool(bad)
    with pytest.raises(ValueError):
        Feedback(True, "no_such_code", "")


@pytest.mark.parametrize("off", [0.0, 3e-6, 4.5e-6])
def test_a_rotation_a_little_off_so3_is_diagnosed_not_an_error(off):
    """A matrix orthogonal within the diagnosis' ORTHO_TOL (1e-5) but not within rotkit's own
    1e-6 (|AᵀA − I| ≈ 2·off here; rounded digits) is read as its nearest rotation: the
    axis/angle hint names it, the checker does not fail."""
    from rotkit.grading.diagnose import diagnose_matrix

    expected = rk.rodrigues(np.array([0.0, 0.0, 1.0]), 0.7)
    same_angle = rk.rodrigues(np.array([1.0, 0.0, 0.0]), 0.7)
    other_angle = rk.rodrigues(np.array([0.0, 0.0, 1.0]), 1.1)
    bump = np.zeros((3, 3))
    bump[0, 0] = off
    assert diagnose_matrix(same_angle + bump, expected).code == "wrong_axis"
    assert diagnose_matrix(other_angle + bump, expected).code == "wrong"
    assert "axis of rotation is right" in diagnose_matrix(other_angle + bump, expected).message


def test_remembering_gives_the_same_values_in_this_thread_only():
    """diagnose.remembering (what commitments.commit judges its candidates under): the same
    candidates and rotations as computed afresh, each call its own copy, per language; another
    thread computes afresh, and nothing is remembered once it ends."""
    import threading

    from rotkit.grading import diagnose, i18n

    factors = [("z", 0.7), ("x", -1.2)]
    plain = list(diagnose.factor_candidates(factors, "fixed"))
    calls = []
    real = diagnose.rk.rotation_from_factors

    def counted(*args, **kwargs):
        calls.append(threading.get_ident())
        return real(*args, **kwargs)

    diagnose.rk.rotation_from_factors = counted
    try:
        with diagnose.remembering():
            first = list(diagnose.factor_candidates(factors, "fixed"))
            n = len(calls)
            again = list(diagnose.factor_candidates(factors, "fixed"))
            assert len(calls) == n  # nothing recomputed
            again[0][2][:] = 0  # a copy: the next call is not changed by it
            third = list(diagnose.factor_candidates(factors, "fixed"))
            with i18n.using("fr"):
                french = list(diagnose.factor_candidates(factors, "fixed"))
            other = threading.Thread(target=lambda: diagnose.compose_factors(factors))
            other.start()
            other.join()
            assert calls[-1] != threading.get_ident()  # the other thread computed afresh
        assert diagnose._REMEMBERED.get() is None
        n = len(calls)
        diagnose.compose_factors(factors)
        assert len(calls) == n + 1
    finally:
        diagnose.rk.rotation_from_factors = real
    for got in (first, third):
        assert [(c, m) for c, m, _ in got] == [(c, m) for c, m, _ in plain]
        for (_, _, M), (_, _, P) in zip(got, plain, strict=True):
            np.testing.assert_array_equal(M, P)
    assert [c for c, _, _ in french] == [c for c, _, _ in plain]
    assert [m for _, m, _ in french] != [m for _, m, _ in plain]
