"""Quaternion Exp and Log, the distance between orientations, and the JPL product, three
ways (docs/DESIGN.md): against their SymPy derivations, by properties (hypothesis), and
against SciPy's ``Rotation`` (scalar last: rolled)."""

import numpy as np
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import rotkit as rk
import rotkit.sym as rs
from tests.strategies import axes, half_open_angles, unit_quaternions

PI = np.pi


def _rotvecs(axis, angle):
    return np.asarray(axis) * angle


# symbolic ------------------------------------------------------------------------------------


def test_the_pure_quaternion_squares_to_minus_its_norm():
    d = rs.quat_exp_derivation()
    n = d.axis
    assert sp.expand(d.square[0] + d.theta**2 * sum(c**2 for c in n) / 4) == 0
    assert all(sp.expand(c) == 0 for c in d.square[1:])


def test_the_exp_series_is_the_taylor_polynomial_of_the_half_angle_quaternion():
    order = 9
    d = rs.quat_exp_derivation(order=order)
    unit = {d.axis[0] ** 2: 1 - d.axis[1] ** 2 - d.axis[2] ** 2}
    for got, closed in zip(d.series, d.closed_form, strict=True):
        taylor = sp.series(closed, d.theta, 0, order + 1).removeO()
        assert sp.expand(sp.expand(got - taylor).subs(unit)) == 0


def test_the_kernel_is_the_derived_closed_form():
    d = rs.quat_exp_derivation()
    rng = np.random.default_rng(3)
    for _ in range(20):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        theta = rng.uniform(0, 2 * PI)
        subs = dict(zip([*d.axis, d.theta], [*n, theta], strict=True))
        expected = np.array([float(c.subs(subs)) for c in d.closed_form])
        assert np.allclose(rk.quat_exp(theta * n), expected, atol=1e-15)


def test_the_jpl_product_is_hamiltons_in_the_other_order():
    identities = rs.jpl_identities()
    assert identities["product"] == sp.zeros(4, 1)
    assert identities["matrix"] == sp.zeros(3, 3)


def test_the_jpl_product_is_not_hamiltons_in_the_same_order():
    q, p = sp.Matrix(sp.symbols("q_0:4", real=True)), sp.Matrix(sp.symbols("p_0:4", real=True))
    assert (rs.jpl_product(q, p) - rs.quat_product(q, p)).applyfunc(sp.expand) != sp.zeros(4, 1)


# properties ---------------------------------------------------------------------------------


@given(axes, half_open_angles)
def test_log_inverts_exp_in_the_principal_range(axis, angle):
    v = _rotvecs(axis, angle)
    back = rk.quat_log(rk.quat_exp(v))
    if angle < PI - 1e-9:
        assert np.allclose(back, v, atol=1e-12)
    else:  # at π, v and −v are both logarithms
        assert np.allclose(back, v, atol=1e-7) or np.allclose(back, -v, atol=1e-7)


@given(unit_quaternions)
def test_exp_of_log_is_the_same_rotation_and_log_is_principal(q):
    v = rk.quat_log(q)
    assert np.linalg.norm(v) <= PI + 1e-12
    assert rk.quat_distance(rk.quat_exp(v), q) < 1e-12
    if abs(q[0]) > 1e-9:  # at λ0 = 0 exactly −q has the other canonical form
        assert np.allclose(rk.quat_log(-np.asarray(q)), v, atol=1e-12)


def test_log_near_zero_keeps_full_relative_precision():
    v = np.array([3e-12, -1e-12, 2e-12])
    assert np.allclose(rk.quat_log(rk.quat_exp(v)), v, rtol=1e-12, atol=0)
    assert np.array_equal(rk.quat_log([1.0, 0.0, 0.0, 0.0]), np.zeros(3))


def test_log_of_a_quaternion_with_negative_scalar_is_principal():
    # q = −Exp(θ n): λ0 < 0; the naive 2 acos(λ0) gives 2π − θ about −n
    n = np.array([2.0, -1.0, 2.0]) / 3
    theta = np.radians(170)
    q = -rk.quat_exp(theta * n)
    assert q[0] < 0
    assert np.allclose(rk.quat_log(q), theta * n, atol=1e-13)


def test_log_at_pi_is_the_canonical_ones():
    n = np.array([0.0, 0.6, -0.8])
    v = rk.quat_log(rk.quat_exp(PI * n))
    assert np.isclose(np.linalg.norm(v), PI)
    assert np.allclose(np.abs(v), PI * np.abs(n), atol=1e-12)
    assert np.allclose(rk.quat_exp(v), rk.canonical(rk.quat_exp(v)))


@given(unit_quaternions, unit_quaternions, st.booleans())
def test_distance_is_a_metric_on_rotations_not_on_quaternions(q1, q2, flip):
    d = rk.quat_distance(q1, q2)
    assert 0.0 <= d <= PI + 1e-12
    assert np.isclose(d, rk.quat_distance(q2, q1), atol=1e-12)
    assert np.isclose(d, rk.quat_distance(q1, -np.asarray(q2) if flip else q2), atol=1e-12)
    R1, R2 = rk.quat_to_matrix(q1), rk.quat_to_matrix(q2)
    assert np.isclose(d, np.linalg.norm(rk.so3_log(R1.T @ R2)), atol=1e-7)


def test_distance_keeps_its_digits_near_zero():
    q = rk.quat_exp([0.3, -0.2, 0.5])
    dq = rk.quat_exp([1e-10, 0.0, 0.0])
    assert np.isclose(rk.quat_distance(q, rk.quat_multiply(q, dq)), 1e-10, rtol=1e-6)


def test_integrate_step_uses_quat_exp():
    q0 = rk.quat_exp([0.1, 0.2, 0.3])
    w, dt = np.array([0.5, -1.0, 2.0]), 0.1
    step = rk.integrate_step(q0, w, dt, method="exact", frame="body")
    assert np.allclose(step, rk.quat_multiply(q0, rk.quat_exp(dt * w)), atol=1e-15)


# SciPy ---------------------------------------------------------------------------------------


def test_exp_log_and_distance_agree_with_scipy():
    rng = np.random.default_rng(21)
    v = rng.normal(size=(500, 3)) * rng.uniform(0, PI, size=(500, 1)) / np.sqrt(3)
    ours = rk.quat_exp(v)
    theirs = np.roll(Rotation.from_rotvec(v).as_quat(), 1, axis=-1)
    assert np.allclose(rk.canonical(ours), rk.canonical(theirs), atol=1e-14)
    q = np.roll(Rotation.random(500, random_state=5).as_quat(), 1, axis=-1)
    assert np.allclose(
        rk.quat_log(q), Rotation.from_quat(np.roll(q, -1, -1)).as_rotvec(), atol=1e-12
    )
    r1, r2 = Rotation.random(500, random_state=6), Rotation.random(500, random_state=7)
    q1, q2 = np.roll(r1.as_quat(), 1, -1), np.roll(r2.as_quat(), 1, -1)
    assert np.allclose(rk.quat_distance(q1, q2), (r1.inv() * r2).magnitude(), atol=1e-12)
