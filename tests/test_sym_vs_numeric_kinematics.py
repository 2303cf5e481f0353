"""The kinematics kernels (rotkit.euler, rotkit.so3, rotkit.kinematics) agree with the SymPy
derivations (rotkit.sym.euler, rotkit.sym.kinematics), lambdified and evaluated on random
inputs plus the edge cases, as in tests/test_sym_vs_numeric.py."""

import numpy as np
import pytest
import sympy as sp

import rotkit
import rotkit.sym as sym
from rotkit.so3 import _exp_coefficients

RNG = np.random.default_rng(20261215)
COUNT = 50
TOL = 1e-12
EDGE_MIDDLE = {
    "ZYX": [np.pi / 2, -np.pi / 2, np.pi / 2 - 1e-9, -np.pi / 2 + 1e-9, 0.0, 1e-12],
    "ZYZ": [0.0, np.pi, 1e-9, np.pi - 1e-9, 1e-12, np.pi / 2],
}


def lambdify(arguments, expression):
    return sp.lambdify(arguments, expression, modules="numpy")


def angle_cases(convention):
    angles = RNG.uniform(-np.pi, np.pi, size=(COUNT, 3))
    edges = RNG.uniform(-np.pi, np.pi, size=(len(EDGE_MIDDLE[convention]), 3))
    edges[:, 1] = EDGE_MIDDLE[convention]
    return np.concatenate([angles, edges])


@pytest.mark.parametrize("convention", ["ZYX", "ZYZ"])
def test_euler_to_matrix(convention):
    symbols = sym.euler_symbols(convention)
    derived = lambdify(symbols, sym.euler_to_matrix(symbols, convention))
    angles = angle_cases(convention)
    expected = np.stack([np.asarray(derived(*a), dtype=float) for a in angles])
    np.testing.assert_allclose(rotkit.euler_to_matrix(angles, convention), expected, atol=TOL)


@pytest.mark.parametrize("frame", ["fixed", "body"])
@pytest.mark.parametrize("convention", ["ZYX", "ZYZ", "xyz"])
def test_euler_rates_matrix(convention, frame):
    rates = sym.euler_rates_jacobian(convention=convention, frame=frame)
    derived = lambdify(rates.angles, rates.jacobian)
    det = lambdify(rates.angles, rates.det)
    angles = angle_cases(convention.upper() if convention != "xyz" else "ZYX")
    J = rotkit.euler_rates_matrix(angles, convention, frame)
    for a, numeric in zip(angles, J, strict=True):
        np.testing.assert_allclose(numeric, np.asarray(derived(*a), dtype=float), atol=TOL)
        assert abs(np.linalg.det(numeric) - det(*a)) < TOL


def test_textbook_zyx_angles_agree_away_from_the_lock():
    """Where asin and atan2 of single entries are well conditioned, they agree with the kernel."""
    R = sym.matrix_symbols()
    textbook = lambdify(
        list(R),
        [sp.atan2(R[1, 0], R[0, 0]), -sp.asin(R[2, 0]), sp.atan2(R[2, 1], R[2, 2])],
    )
    angles = RNG.uniform(-np.pi, np.pi, size=(COUNT, 3))
    angles[:, 1] = RNG.uniform(-1.4, 1.4, size=COUNT)
    for a in angles:
        matrix = rotkit.euler_to_matrix(a, "ZYX")
        np.testing.assert_allclose(
            rotkit.matrix_to_euler(matrix, "ZYX"), textbook(*matrix.ravel()), atol=1e-12
        )


def test_so3_exp_series_coefficients_are_the_derived_ones():
    a, b = (lambdify([sym.exp_derivation().theta], c) for c in sym.exp_coefficients(6))
    theta = np.array([0.0, 1e-12, 1e-8, 5e-5, 9.99e-5, 1e-4, 1e-3, 0.5, 3.0, np.pi])
    A, B, C = _exp_coefficients(theta)
    np.testing.assert_allclose(C, np.cos(theta), rtol=0, atol=4e-16)
    small = theta < 1e-4
    np.testing.assert_allclose(A[small], a(theta[small]), rtol=1e-15, atol=0)
    np.testing.assert_allclose(B[small], b(theta[small]), rtol=1e-15, atol=0)
    big = ~small
    np.testing.assert_allclose(A[big], np.sin(theta[big]) / theta[big], rtol=1e-14)
    np.testing.assert_allclose(B[big], (1 - np.cos(theta[big])) / theta[big] ** 2, rtol=1e-8)


def test_so3_exp_is_the_derived_closed_form():
    steps = sym.exp_derivation()
    derived = lambdify([*steps.axis, steps.theta], steps.closed_form)
    axes = RNG.normal(size=(COUNT, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    thetas = np.concatenate([RNG.uniform(-2 * np.pi, 2 * np.pi, COUNT - 4), [0, 1e-12, np.pi, 1]])
    for n, theta in zip(axes, thetas, strict=True):
        expected = np.asarray(derived(*n, theta), dtype=float)
        np.testing.assert_allclose(rotkit.so3_exp(n * theta), expected, atol=TOL)


def test_so3_log_is_the_derived_formula_away_from_0_and_pi():
    R = sym.matrix_symbols()
    derived = lambdify(list(R), sym.vee(sym.so3_log(R)))
    axes = RNG.normal(size=(COUNT, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    for n, theta in zip(axes, RNG.uniform(0.05, np.pi - 0.05, COUNT), strict=True):
        matrix = rotkit.rodrigues(n, theta)
        expected = np.ravel(derived(*matrix.ravel()))
        np.testing.assert_allclose(rotkit.so3_log(matrix), expected, atol=1e-10)
        np.testing.assert_allclose(rotkit.so3_log(matrix), n * theta, atol=1e-12)


@pytest.mark.parametrize("frame", ["fixed", "body"])
def test_quat_derivative(frame):
    q, w = sym.quat_symbols("lambda"), sp.Matrix(sp.symbols("w_x w_y w_z", real=True))
    derived = lambdify([*q, *w], sym.quat_derivative(q, w, frame))
    quats = RNG.normal(size=(COUNT, 4))
    omegas = RNG.normal(size=(COUNT, 3))
    numeric = rotkit.quat_derivative(quats, omegas, frame)
    for qq, ww, got in zip(quats, omegas, numeric, strict=True):
        np.testing.assert_allclose(got, np.ravel(derived(*qq, *ww)), atol=TOL)


@pytest.mark.parametrize("frame", ["fixed", "body"])
def test_angular_velocity_of_euler_angles(frame):
    """ω of the derived Ṙ Rᵀ (Rᵀ Ṙ) equals the kernel's on the derived R and Ṙ."""
    symbols = sym.euler_symbols("ZYX")
    velocity = sym.angular_velocity(sym.euler_to_matrix(symbols, "ZYX"), symbols, frame)
    arguments = [*symbols, *velocity.rates]
    R_f = lambdify(arguments, velocity.R)
    R_dot_f = lambdify(arguments, velocity.R_dot)
    omega_f = lambdify(arguments, velocity.omega)
    for a, r in zip(angle_cases("ZYX"), RNG.normal(size=(COUNT + 6, 3)), strict=True):
        R = np.asarray(R_f(*a, *r), dtype=float)
        R_dot = np.asarray(R_dot_f(*a, *r), dtype=float)
        omega = rotkit.angular_velocity(R, R_dot, frame)
        np.testing.assert_allclose(omega, np.ravel(omega_f(*a, *r)), atol=TOL)
