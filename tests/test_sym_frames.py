"""Direction cosine matrix (slides "Matrice des Cosinus directeurs", "Transformation passive")."""

import sympy as sp

from rotkit.sym import (
    dcm,
    dcm_passive,
    dcm_symbolic,
    dot_symbol,
    is_zero_modulo,
    project_onto_frame1,
    rot_x,
    rot_y,
    rot_z,
)

a, b, c = sp.symbols("a b c", real=True)
FRAME1 = rot_x(a)  # any orthonormal frame: its columns are x1, y1, z1
FRAME2 = rot_z(b) * rot_y(c)


def test_dcm_entries_are_dot_products():
    R = dcm(FRAME1, FRAME2)
    for i in range(3):
        for j in range(3):
            assert R[i, j] == FRAME2[:, j].dot(FRAME1[:, i])


def test_dcm_maps_frame2_coordinates_to_frame1():
    """V1 = R V2: the same vector, written in the two frames."""
    v2 = sp.Matrix(sp.symbols("u v w", real=True))
    vector = FRAME2 * v2  # in the common reference
    v1 = dcm(FRAME1, FRAME2) * v2
    assert is_zero_modulo(FRAME1 * v1 - vector)


def test_dcm_from_reference_frame_is_frame2():
    assert dcm(sp.eye(3), FRAME2) == FRAME2


def test_passive_is_transpose():
    R_p = dcm_passive(FRAME1, FRAME2)
    assert R_p == dcm(FRAME1, FRAME2).T
    v1 = sp.Matrix(sp.symbols("u v w", real=True))
    assert is_zero_modulo(FRAME2 * (R_p * v1) - FRAME1 * v1)  # V2 = R_p V1


def test_projection_steps_reproduce_slide():
    steps = project_onto_frame1()
    vx1, vy1, vz1 = steps.coordinates1
    vx2, vy2, vz2 = steps.coordinates2
    # the third equation, with the "+" the slide lost (erratum 2)
    assert steps.equations[2] == sp.Eq(
        vz1,
        vx2 * dot_symbol("x2", "z1") + vy2 * dot_symbol("y2", "z1") + vz2 * dot_symbol("z2", "z1"),
    )
    assert steps.equations[0].lhs == vx1 and steps.equations[1].lhs == vy1
    assert steps.dotted[0].lhs.has(dot_symbol("x1", "x1"), dot_symbol("y1", "x1"))
    assert steps.matrix == dcm_symbolic()
    assert str(steps.matrix[0, 1]) == "y2·x1"
    assert steps.matrix_equation.lhs == steps.coordinates1


def test_symbolic_matrix_evaluates_to_dcm():
    steps = project_onto_frame1()
    values = {}
    for i, row in enumerate("xyz"):
        for j, col in enumerate("xyz"):
            values[dot_symbol(f"{col}2", f"{row}1")] = FRAME2[:, j].dot(FRAME1[:, i])
    assert steps.matrix.xreplace(values) == dcm(FRAME1, FRAME2)
