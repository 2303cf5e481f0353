"""The derivations of the kinematics assignment (rotkit.sym.euler, rotkit.sym.kinematics)."""

import pytest
import sympy as sp

from rotkit.sym import (
    angular_velocity,
    equal_modulo,
    euler_rates_jacobian,
    euler_symbols,
    euler_to_matrix,
    exp_coefficients,
    exp_derivation,
    gimbal_lock,
    is_zero_modulo,
    log_derivation,
    quat_rate_derivation,
    rodrigues,
    rot_x,
    rot_y,
    rot_z,
    skew,
    trig_reduce,
    unit_norm,
)

psi, theta, phi = euler_symbols("ZYX")
alpha, beta, gamma = euler_symbols("ZYZ")
t = sp.Symbol("t", real=True)
N = sp.Matrix(sp.symbols("n_x n_y n_z", real=True))


def test_trig_reduce():
    assert trig_reduce(sp.sin(theta) ** 2 + sp.cos(theta) ** 2) == 1
    assert trig_reduce(sp.sin(theta) ** 2 * sp.cos(phi) + sp.cos(theta) ** 2 * sp.cos(phi)) == (
        sp.cos(phi)
    )
    assert trig_reduce(sp.Matrix([sp.sin(phi) ** 2 - 1 + sp.cos(phi) ** 2])) == sp.zeros(1)


def test_euler_matrices_are_the_products_of_elementary_rotations():
    assert euler_to_matrix(convention="ZYX") == rot_z(psi) * rot_y(theta) * rot_x(phi)
    assert euler_to_matrix(convention="ZYZ") == rot_z(alpha) * rot_y(beta) * rot_z(gamma)
    # extrinsic = intrinsic with the sequence and the angles reversed
    assert euler_to_matrix((phi, theta, psi), "xyz") == euler_to_matrix((psi, theta, phi), "ZYX")


@pytest.mark.parametrize("bad", ["ZY", "ZZX", "Zyx", "abc", "XYZX"])
def test_bad_convention_refused(bad):
    with pytest.raises(ValueError, match="convention"):
        euler_to_matrix(convention=bad)


@pytest.mark.parametrize(
    ("R", "variables", "omega"),
    [
        (rot_z(t), [t], [0, 0, 1]),
        (rot_x(t), [t], [1, 0, 0]),
        (rot_y(2 * t), [t], [0, 2, 0]),
    ],
)
def test_R_dot_R_transpose_is_the_skew_of_omega(R, variables, omega):
    for frame in ("fixed", "body"):
        velocity = angular_velocity(R, variables, frame)
        rate = velocity.rates[0]
        assert velocity.is_skew
        assert velocity.omega == sp.Matrix(omega) * rate
        assert velocity.W == skew(velocity.omega)


def test_body_and_space_omega_differ_by_R():
    R = euler_to_matrix(convention="ZYX")
    space = angular_velocity(R, (psi, theta, phi), "fixed")
    body = angular_velocity(R, (psi, theta, phi), "body")
    assert space.is_skew and body.is_skew
    assert trig_reduce(space.omega - R * body.omega) == sp.zeros(3, 1)


def test_zyx_rates_jacobian_and_its_determinant():
    rates = euler_rates_jacobian(convention="ZYX")
    c, s = sp.cos, sp.sin
    expected = sp.Matrix(
        [
            [0, -s(psi), c(psi) * c(theta)],
            [0, c(psi), s(psi) * c(theta)],
            [1, 0, -s(theta)],
        ]
    )
    assert trig_reduce(rates.jacobian - expected) == sp.zeros(3)
    assert rates.det == -sp.cos(theta)
    assert euler_rates_jacobian(convention="ZYX", frame="body").det == -sp.cos(theta)
    assert euler_rates_jacobian(convention="ZYZ").det == -sp.sin(beta)
    assert euler_rates_jacobian(convention="ZYZ", frame="body").det == -sp.sin(beta)


@pytest.mark.parametrize(
    ("convention", "middle", "combination", "null"),
    [
        ("ZYX", sp.pi / 2, psi - phi, [1, 0, 1]),
        ("ZYX", -sp.pi / 2, psi + phi, [-1, 0, 1]),
        ("ZYZ", 0, alpha + gamma, [-1, 0, 1]),
        ("ZYZ", sp.pi, alpha - gamma, [1, 0, 1]),
    ],
)
def test_gimbal_lock(convention, middle, combination, null):
    lock = gimbal_lock(convention, middle)
    assert lock.same_matrix and sp.expand(lock.combination - combination) == 0
    assert lock.rank == 2
    (vector,) = lock.null_space
    assert list(vector) == null
    # away from the lock the Jacobian has full rank
    rates = euler_rates_jacobian(convention=convention)
    assert rates.jacobian.subs(rates.angles[1], sp.Rational(1, 3)).rank(simplify=True) == 3


def test_quaternion_rate_from_R_dot_R_transpose():
    rate = quat_rate_derivation()
    constraints = rate.constraints
    # Ṙ Rᵀ = [ω]× with ω the vector part of 2 q̇ ⊗ q*, on the unit sphere
    assert equal_modulo(rate.W, skew(rate.omega_fixed), constraints)
    assert is_zero_modulo(rate.scalar_space, constraints)
    # so q̇ = ½ {0, ω} ⊗ q, and in the body frame q̇ = ½ q ⊗ {0, ω_body}, ω_fixed = R ω_body
    assert equal_modulo(rate.q_dot_space, rate.q_dot, constraints)
    assert equal_modulo(rate.q_dot_body, rate.q_dot, constraints)
    assert equal_modulo(rate.omega_fixed, rate.R * rate.omega_body, constraints)


def test_exp_is_rodrigues_by_cayley_hamilton():
    steps = exp_derivation(N, theta, order=9)
    lam = sp.Symbol("lambda")
    assert steps.charpoly == sp.expand(lam**3 + (N.T * N)[0] * lam)
    assert equal_modulo(steps.K**3, -steps.K, [unit_norm(N)])
    assert steps.powers[3] == (-1, 0) and steps.powers[4] == (0, -1)
    assert sp.expand(steps.series_K - steps.sin_series) == 0
    assert sp.expand(steps.series_K2 - steps.versine_series) == 0
    assert equal_modulo(steps.closed_form, steps.slide, [unit_norm(N)])
    assert equal_modulo(steps.closed_form, rodrigues(N, theta), [unit_norm(N)])


def test_exp_series_coefficients():
    a, b = exp_coefficients(6)
    assert sp.expand(a - (1 - theta**2 / 6 + theta**4 / 120)) == 0
    assert sp.expand(b - (sp.Rational(1, 2) - theta**2 / 24 + theta**4 / 720)) == 0


def test_log_is_eq11_times_theta():
    steps = log_derivation(N, theta)
    assert steps.antisymmetric == (sp.sin(theta) * skew(N)).applyfunc(sp.expand)
    assert is_zero_modulo(steps.cos_theta - sp.cos(theta), [unit_norm(N)])
    assert steps.log == theta * skew(N)
    assert steps.rotvec == theta * N
