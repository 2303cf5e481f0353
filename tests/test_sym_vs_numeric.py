"""The numeric NumPy kernels of ``rotkit`` agree with the SymPy derivations of ``rotkit.sym``,
expression by expression: each derivation is lambdified and evaluated on ~50 random inputs
plus the edge cases (angle 0, π, 2π), and compared with the kernel of the same name."""

import numpy as np
import pytest
import sympy as sp

import rotkit
import rotkit.sym as sym

RNG = np.random.default_rng(20240531)
COUNT = 50
EDGE_ANGLES = [0.0, np.pi, -np.pi, 2 * np.pi, 1e-8, np.pi - 1e-8]
COORDINATE_AXES = [np.eye(3)[k] for k in range(3)] + [np.array([1.0, 1.0, 1.0]) / np.sqrt(3)]
TOL = 1e-12


def kernel(name, module=rotkit):
    """The numeric function ``name`` (a rename fails here, never turns into a skip)."""
    function = getattr(module, name, None)
    assert function is not None, f"numeric kernel {module.__name__}.{name} is missing"
    return function


def textbook(name):
    return kernel(name, rotkit.textbook)


def random_axes(count=COUNT):
    axes = RNG.normal(size=(count, 3))
    return axes / np.linalg.norm(axes, axis=1, keepdims=True)


def random_angles(count=COUNT, low=-2 * np.pi, high=2 * np.pi):
    return RNG.uniform(low, high, size=count)


def random_unit_quaternions(count=COUNT):
    q = RNG.normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def axis_angle_cases(low=-2 * np.pi, high=2 * np.pi, edges=True):
    """(axis, angle) pairs: random ones, then the coordinate axes at the edge angles."""
    cases = list(zip(random_axes(), random_angles(low=low, high=high), strict=True))
    if edges:
        cases += [(axis, angle) for axis in COORDINATE_AXES for angle in EDGE_ANGLES]
    return cases


def array(function, *args):
    return np.asarray(function(*args), dtype=float)


# symbols shared by the lambdified derivations
PHI = sp.Symbol("phi", real=True)
AXIS = sp.Matrix(sp.symbols("n_x n_y n_z", real=True))
THETA = sp.Symbol("theta", real=True)
Q_M, Q_L = sym.quat_symbols("mu"), sym.quat_symbols("lambda")
V = sp.Matrix(sp.symbols("v_x v_y v_z", real=True))
P = sp.Matrix(sp.symbols("p_x p_y p_z", real=True))
R_SYM = sym.matrix_symbols()
R_ENTRIES = list(R_SYM)


def lambdify(arguments, expression):
    return sp.lambdify(arguments, expression, modules="numpy")


def rotation(axis, angle):
    """A rotation matrix from the derived Rodrigues formula (no numeric kernel involved)."""
    return array(ROD, *axis, angle)


ROD = lambdify([*AXIS, THETA], sym.rodrigues(AXIS, THETA))
QUAT_TO_MATRIX = lambdify([*Q_L], sym.quat_to_matrix(Q_L))


@pytest.mark.parametrize("name", ["rot_x", "rot_y", "rot_z"])
def test_elementary_rotations(name):
    derived = lambdify([PHI], getattr(sym, name)(PHI))
    numeric = kernel(name)
    angles = np.concatenate([random_angles(), EDGE_ANGLES])
    for angle in angles:
        np.testing.assert_allclose(numeric(angle), array(derived, angle), atol=TOL)
    stacked = np.stack([array(derived, angle) for angle in angles])
    np.testing.assert_allclose(numeric(angles), stacked, atol=TOL)


@pytest.mark.parametrize("frame", ["fixed", "body"])
def test_compose(frame):
    a, b, c = sp.symbols("a b c", real=True)
    derived = lambdify(
        [a, b, c], sym.compose(sym.rot_z(a), sym.rot_y(b), sym.rot_x(c), frame=frame)
    )
    compose = kernel("compose")
    for x, y, z in RNG.uniform(-np.pi, np.pi, size=(COUNT, 3)):
        numeric = compose(rotkit.rot_z(x), rotkit.rot_y(y), rotkit.rot_x(z), frame=frame)
        np.testing.assert_allclose(numeric, array(derived, x, y, z), atol=TOL)


def test_dcm_from_frames():
    f1 = sym.matrix_symbols("f")
    f2 = sym.matrix_symbols("g")
    derived = lambdify([*f1, *f2], sym.dcm(f1, f2))
    dcm = kernel("dcm_from_frames")
    for (n1, t1), (n2, t2) in zip(axis_angle_cases(), axis_angle_cases(), strict=True):
        frame1, frame2 = rotation(n1, t1), rotation(n2, t2)
        expected = array(derived, *frame1.ravel(), *frame2.ravel())
        np.testing.assert_allclose(dcm(frame1, frame2), expected, atol=TOL)


def test_skew():
    derived = lambdify([*AXIS], sym.skew(AXIS))
    skew = kernel("skew")
    for axis in RNG.normal(size=(COUNT, 3)):
        np.testing.assert_allclose(skew(axis), array(derived, *axis), atol=TOL)


def test_eq10_rodrigues():
    rodrigues = kernel("rodrigues")
    slide = lambdify([*AXIS, THETA], sym.rodrigues_slide(AXIS, THETA))
    for axis, angle in axis_angle_cases():
        expected = rotation(axis, angle)
        np.testing.assert_allclose(rodrigues(axis, angle), expected, atol=TOL)
        np.testing.assert_allclose(array(slide, *axis, angle), expected, atol=TOL)


EQ11_PLUS = sym.axis_angle_eq11(R_SYM)[0]
EQ11_AXIS = lambdify(R_ENTRIES, EQ11_PLUS.axis)
EQ11_ANGLE = lambdify(R_ENTRIES, EQ11_PLUS.theta)


def test_eq11_axis_angle_robust_kernel():
    """rotkit.axis_angle agrees with (11) where (11) is well conditioned, and is right at 0, π."""
    axis_angle = kernel("axis_angle")
    for axis, angle in axis_angle_cases(low=0.05, high=np.pi - 0.05, edges=False):
        R = rotation(axis, angle)
        n, theta = axis_angle(R)
        np.testing.assert_allclose(theta, EQ11_ANGLE(*R.ravel()), atol=1e-10)
        np.testing.assert_allclose(n, array(EQ11_AXIS, *R.ravel()).ravel(), atol=1e-9)
        np.testing.assert_allclose(n, axis, atol=1e-9)
    for axis in COORDINATE_AXES:
        n, theta = axis_angle(rotation(axis, 0.0))
        assert abs(theta) < TOL and abs(np.linalg.norm(n) - 1) < TOL
        n, theta = axis_angle(rotation(axis, np.pi))
        assert abs(theta - np.pi) < 1e-9
        assert min(np.abs(n - axis).max(), np.abs(n + axis).max()) < 1e-9


def test_eq11_textbook_formula():
    eq11 = textbook("axis_angle_eq11")
    for axis, angle in axis_angle_cases(low=0.05, high=np.pi - 0.05, edges=False):
        R = rotation(axis, angle)
        n, theta = eq11(R)
        np.testing.assert_allclose(theta, EQ11_ANGLE(*R.ravel()), atol=1e-10)
        np.testing.assert_allclose(n, array(EQ11_AXIS, *R.ravel()).ravel(), atol=1e-10)
    # θ = 0: both give 0/0
    with np.errstate(invalid="ignore", divide="ignore"):
        n, theta = eq11(np.eye(3))
        assert np.all(np.isnan(n)) and np.all(np.isnan(array(EQ11_AXIS, *np.eye(3).ravel())))
    assert theta == 0.0


def test_eq11b_quat_from_axis_angle():
    derived = lambdify([*AXIS, THETA], sym.quat_from_axis_angle(AXIS, THETA))
    from_axis_angle = kernel("quat_from_axis_angle")
    for axis, angle in axis_angle_cases():
        np.testing.assert_allclose(
            from_axis_angle(axis, angle), array(derived, *axis, angle).ravel(), atol=TOL
        )
    np.testing.assert_allclose(from_axis_angle([0, 0, 1], 2 * np.pi), [-1, 0, 0, 0], atol=TOL)


def test_eq11g_quat_multiply():
    derived = lambdify([*Q_M, *Q_L], sym.quat_product(Q_M, Q_L))
    multiply = kernel("quat_multiply")
    for m, l in zip(RNG.normal(size=(COUNT, 4)), RNG.normal(size=(COUNT, 4)), strict=True):
        np.testing.assert_allclose(multiply(m, l), array(derived, *m, *l).ravel(), atol=TOL)


def test_quat_conjugate():
    derived = lambdify([*Q_L], sym.quat_conjugate(Q_L))
    conjugate = kernel("quat_conjugate")
    for q in RNG.normal(size=(COUNT, 4)):
        np.testing.assert_allclose(conjugate(q), array(derived, *q).ravel(), atol=TOL)


def unit_quaternion_cases():
    cases = list(random_unit_quaternions())
    cases += [np.array([1.0, 0, 0, 0]), np.array([-1.0, 0, 0, 0])]
    cases += [np.concatenate([[0.0], axis]) for axis in COORDINATE_AXES]  # half turns
    return cases


def test_quaternion_to_matrix():
    derived = QUAT_TO_MATRIX
    slide = lambdify([*Q_L], sym.quat_to_matrix_slide(Q_L))
    to_matrix = kernel("quat_to_matrix")
    for q in unit_quaternion_cases():
        np.testing.assert_allclose(to_matrix(q), array(derived, *q), atol=TOL)
        np.testing.assert_allclose(to_matrix(q), array(slide, *q), atol=TOL)


def test_quat_rotate():
    derived = lambdify([*Q_L, *V], sym.quat_rotate(Q_L, V))
    rotate = kernel("quat_rotate")
    for q, v in zip(unit_quaternion_cases(), RNG.normal(size=(COUNT + 6, 3)), strict=True):
        np.testing.assert_allclose(rotate(q, v), array(derived, *q, *v).ravel(), atol=1e-12)


BRANCHES = {k: lambdify(R_ENTRIES, q) for k, q in sym.quat_from_matrix_branches(R_SYM).items()}
SQUARES = lambdify(R_ENTRIES, [4 * sym.quadratic_products(R_SYM)[k, k] for k in range(4)])


def same_rotation_quaternion(a, b, atol):
    return min(np.abs(a - b).max(), np.abs(a + b).max()) < atol


def test_quat_from_matrix_branches():
    """The robust kernel is the derived branch of the largest λk², made λ0 ≥ 0."""
    from_matrix = kernel("quat_from_matrix")
    for q in unit_quaternion_cases():
        R = array(QUAT_TO_MATRIX, *q)
        entries = R.ravel()
        best = int(np.argmax(SQUARES(*entries)))
        expected = array(BRANCHES[best], *entries).ravel()
        if expected[0] < 0:
            expected = -expected
        numeric = from_matrix(R)
        assert numeric[0] >= 0
        if abs(expected[0]) > 1e-9:
            np.testing.assert_allclose(numeric, expected, atol=1e-12)
        else:  # θ = π: q and −q both have λ0 = 0
            assert same_rotation_quaternion(numeric, expected, 1e-12)
        assert same_rotation_quaternion(numeric, q, 1e-9)


SGN = lambdify(R_ENTRIES, sym.quat_from_matrix_sgn(R_SYM))


def test_quat_from_matrix_sgn_textbook():
    sgn = textbook("quat_from_matrix_sgn")
    for q in random_unit_quaternions():
        if np.min(np.abs(q)) < 1e-3:
            continue  # a radicand near 0: the numeric version clips rounding below 0
        R = array(QUAT_TO_MATRIX, *q)
        np.testing.assert_allclose(sgn(R), array(SGN, *R.ravel()).ravel(), atol=1e-12)
        assert same_rotation_quaternion(sgn(R), q, 1e-9)


def test_eq12_homogeneous():
    t = sp.Matrix(sp.symbols("t_x t_y t_z", real=True))
    derived = lambdify([*R_SYM, *t], sym.homogeneous(R_SYM, t))
    homogeneous = kernel("homogeneous")
    for (axis, angle), vector in zip(
        axis_angle_cases(), RNG.normal(size=(COUNT + 24, 3)), strict=True
    ):
        R = rotation(axis, angle)
        np.testing.assert_allclose(
            homogeneous(R, vector), array(derived, *R.ravel(), *vector), atol=TOL
        )


def test_eq13_rotation_about_point():
    derived = lambdify([*R_SYM, *P], sym.rotation_about_point(R_SYM, P))
    about_point = kernel("rotation_about_point")
    for (axis, angle), point in zip(
        axis_angle_cases(), RNG.normal(size=(COUNT + 24, 3)), strict=True
    ):
        R = rotation(axis, angle)
        np.testing.assert_allclose(
            about_point(R, point), array(derived, *R.ravel(), *point), atol=1e-12
        )


def test_screw_to_transform():
    d = sp.Symbol("d", real=True)
    derived = lambdify([*AXIS, *P, THETA, d], sym.screw_to_transform(AXIS, P, THETA, d))
    to_transform = kernel("screw_to_transform")
    for (axis, angle), point, shift in zip(
        axis_angle_cases(),
        RNG.normal(size=(COUNT + 24, 3)),
        RNG.normal(size=COUNT + 24),
        strict=True,
    ):
        np.testing.assert_allclose(
            to_transform(axis, point, angle, shift),
            array(derived, *axis, *point, angle, shift),
            atol=1e-12,
        )


def test_screw_from_transform():
    T = sp.Matrix(4, 4, lambda i, j: sp.Symbol(f"T{i}{j}", real=True) if i < 3 else int(j == 3))
    entries = list(T[:3, :])
    screw = sym.screw_from_transform(T)
    derived = lambdify(entries, [screw.axis, screw.point, screw.angle, screw.translation])
    from_transform = kernel("screw_from_transform")
    for axis, angle in axis_angle_cases(low=0.05, high=np.pi - 0.05, edges=False):
        R = rotation(axis, angle)
        transform = np.eye(4)
        transform[:3, :3] = R
        transform[:3, 3] = RNG.normal(size=3)
        n, point, theta, shift = from_transform(transform)
        n_s, point_s, theta_s, shift_s = derived(*transform[:3, :].ravel())
        np.testing.assert_allclose(n, np.ravel(n_s), atol=1e-9)
        np.testing.assert_allclose(point, np.ravel(point_s), atol=1e-8)
        np.testing.assert_allclose(theta, theta_s, atol=1e-10)
        np.testing.assert_allclose(shift, shift_s, atol=1e-9)
