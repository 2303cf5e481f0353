"""The gyro lab, Log q near π, the distance between orientations and the foreign conventions
(kinematics 04 and 05): each answer against an oracle of its own (SciPy, the SymPy
derivation, an independent integration), and each slip the exercises promise to catch
caught for every student drawn."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

import rotkit as rk
import rotkit.sym as rs
from rotkit.grading import exercise
from rotkit.grading.catalog.kinematics.gyro_lab import ORDERS
from rotkit.grading.catalog.kinematics.gyro_lab_key import Motion, errors, slope

STUDENTS = [f"{100000 + 7919 * k % 900000:06d}" for k in range(40)]


@functools.cache
def drawn(exercise_id: str, student: str) -> dict:
    return exercise(exercise_id).params_for(student)


def _motion(p):
    return (p["axis_a"], p["rate_a"], p["axis_b"], p["rate_b"], p["duration"], p["steps"])


# --- the gyro lab ----------------------------------------------------------------------------


def test_the_true_orientation_solves_the_gyros_ode():
    # an independent integration (SciPy's adaptive RK45 at a tight tolerance) of q̇ = ½ q ⊗ ω_b
    for student in STUDENTS[:5]:
        p = drawn("ex_gyro_order", student)
        m = Motion(p["axis_a"], p["rate_a"], p["axis_b"], p["rate_b"])

        def rate(t, q, m=m):
            return 0.5 * rk.quat_multiply(q, np.concatenate([[0.0], m.omega(t)]))

        sol = solve_ivp(rate, (0, p["duration"]), [1.0, 0, 0, 0], rtol=1e-12, atol=1e-12)
        assert rk.quat_distance(sol.y[:, -1], m.truth(p["duration"])) < 1e-9


def test_omega_varies_so_the_exponential_step_is_not_exact():
    for student in STUDENTS[:10]:
        p = drawn("ex_gyro_order", student)
        _, errs = errors(*_motion(p), "exp")
        assert errs.min() > 1e-6


@pytest.mark.parametrize("student", STUDENTS)
def test_the_order_tolerance_fails_every_method_of_another_order(student):
    ex = exercise("ex_gyro_order")
    p = drawn("ex_gyro_order", student)
    expected = ex.expected_for(p)
    assert abs(expected - ORDERS[p["method"]]) < 0.15
    for method, order in ORDERS.items():
        measured = slope(*errors(*_motion(p), method))
        passed = ex.check(measured, p).passed
        assert passed == (order == ORDERS[p["method"]]), (method, p["method"], measured)
    # the slope against N instead of Δt, and stages that read ω at the start of the step
    assert ex.check(-expected, p).code == "wrong"
    if ORDERS[p["method"]] > 1:
        frozen = slope(*errors(*_motion(p), p["method"], frozen=True))
        feedback = ex.check(frozen, p)
        assert not feedback.passed and "first-order" in feedback.message


def test_the_drift_options_follow_the_runs():
    ex = exercise("ex_gyro_drift")
    seen = set()
    for student in STUDENTS:
        p = drawn("ex_gyro_drift", student)
        expected = ex.expected_for(p)
        seen.add(frozenset(expected))
        dts, second = errors(*_motion(p), p["other"])
        ratio = second[-2] / second[-1]
        told = {"halves": 2, "quarters": 4, "sixteenths": 16}
        assert {n for n in expected if n in told} == {
            min(told, key=lambda n: abs(math.log(ratio / told[n])))
        }
        assert "exact" not in expected
        if p["other"].startswith("exp"):
            wrong = ex.check(sorted(expected - {"halves", "quarters"} | {"exact"}), p)
            assert wrong.code == "wrong" and "constant" in wrong.message
    assert len(seen) >= 3  # the answer depends on the draw


# --- Log q near π and the distance -----------------------------------------------------------


def test_log_near_pi_is_drawn_with_a_negative_scalar_and_the_naive_log_is_caught():
    ex = exercise("ex_quat_log")
    for student in STUDENTS:
        p = drawn("ex_quat_log", student)
        q = np.asarray(p["q"])
        assert q[0] < 0 and 150 <= math.degrees(2 * math.acos(-q[0])) <= 178.5
        v = ex.expected_for(p)
        assert np.allclose(v, Rotation.from_quat(np.roll(q, -1)).as_rotvec(), atol=1e-12)
        naive = 2 * math.acos(q[0]) * q[1:] / np.linalg.norm(q[1:])
        feedback = ex.check(naive, p)
        assert feedback.code == "wrong" and "[0, π]" in feedback.message


def test_the_distance_needs_the_absolute_value_and_the_factor_two():
    ex = exercise("ex_orientation_distance")
    for student in STUDENTS:
        p = drawn("ex_orientation_distance", student)
        q1, q2 = np.asarray(p["q1"]), np.asarray(p["q2"])
        assert np.dot(q1, q2) < 0
        r1, r2 = Rotation.from_quat(np.roll(q1, -1)), Rotation.from_quat(np.roll(q2, -1))
        d = ex.expected_for(p)
        assert math.isclose(d, (r1.inv() * r2).magnitude(), abs_tol=1e-12)
        no_abs = ex.check(2 * math.acos(np.dot(q1, q2)), p)
        assert no_abs.code == "wrong" and "absolute value" in no_abs.message
        assert ex.check(math.acos(abs(np.dot(q1, q2))), p).code == "half_angle"
        chord = np.linalg.norm(rk.quat_to_matrix(q1) - rk.quat_to_matrix(q2))
        assert math.isclose(chord, 2 * math.sqrt(2) * math.sin(d / 2), rel_tol=1e-12)
        assert "chord" in ex.check(chord, p).message


# --- conventions -----------------------------------------------------------------------------


def test_ros_and_scipy_printouts_are_read_as_scipy_reads_them():
    ros, euler = exercise("ex_ros_quaternion"), exercise("ex_scipy_euler")
    sequences = set()
    for student in STUDENTS:
        p = drawn("ex_ros_quaternion", student)
        assert np.allclose(ros.expected_for(p), Rotation.from_quat(p["q_ros"]).as_matrix())
        assert ros.check(rk.quat_to_matrix(p["q_ros"]), p).code == "scalar_last"
        R = Rotation.from_euler(p["sequence"], p["angles_deg"], degrees=True).as_matrix()
        assert np.allclose(euler.expected_for(p), R)
        swapped = p["sequence"].swapcase()
        other = Rotation.from_euler(swapped, p["angles_deg"], degrees=True).as_matrix()
        feedback = euler.check(other, p)
        assert feedback.code == "wrong_order" and "intrinsic" in feedback.message
        sequences.add(p["sequence"].islower())
    assert sequences == {True, False}


def test_the_jpl_product_is_the_derived_one_and_hamiltons_order_is_caught():
    ex = exercise("ex_jpl_product")
    q, p_ = sp.Matrix(sp.symbols("q_0:4", real=True)), sp.Matrix(sp.symbols("p_0:4", real=True))
    product = sp.lambdify([q, p_], rs.jpl_product(q, p_))
    for student in STUDENTS:
        p = drawn("ex_jpl_product", student)
        qa, qb = np.roll(p["qa_jpl"], 1), np.roll(p["qb_jpl"], 1)
        expected = ex.expected_for(p)
        assert np.allclose(np.ravel(product(qa, qb)), expected, atol=1e-14)
        feedback = ex.check(rk.quat_multiply(qa, qb), p)
        assert feedback.code == "wrong_order" and "JPL" in feedback.message
        # the same attitude: C_JPL(q) = R(q)ᵀ maps world to body
        C = np.array(rs.jpl_matrix(sp.Matrix(qa)), dtype=float)
        assert np.allclose(C, rk.quat_to_matrix(qa).T, atol=1e-14)
