"""rotkit.sym: the lecture's formulas derived in SymPy, step by step.

Conventions (docs/DESIGN.md): right-handed orthonormal frames, column vectors; the direction
cosine matrix maps frame-{2} coordinates to frame {1}, V1 = R V2; active rotations, right-hand
rule; successive rotations about fixed axes R = R_n ⋯ R_1, about body axes R = R_1 ⋯ R_n;
quaternions scalar first, Q = λ0 + iλ1 + jλ2 + kλ3, Q_M Q_L applies Q_L first;
homogeneous T = [[R, t], [0, 1]].

Modules: frames (direction cosines), elementary (R_x, R_y, R_z), composition, rodrigues (10),
axis_angle (11), hamilton (unit table from 11e), quaternions (11a–11g), transforms (12, 13,
screw), counts ("Effort de calcul"), identities (exact checks under |n| = 1, |Q| = 1).
:func:`derive_all` runs every derivation once.
"""

import sympy as sp

from .axis_angle import (
    AxisAngle,
    axis_angle_eq11,
    sign_ambiguity,
    singularity_examples,
    slide_matrix,
)
from .composition import compose
from .counts import (
    OpCount,
    cost_matrix_composition,
    cost_matrix_rotate_vector,
    cost_quaternion_composition,
    cost_quaternion_rotate_vector,
    cost_quaternion_to_matrix,
    cost_table,
    count_ops,
)
from .display import latex, show
from .elementary import angle_table, rot, rot_x, rot_y, rot_z, rotation_from_angles
from .frames import dcm, dcm_passive, dcm_symbolic, dot_symbol, project_onto_frame1
from .hamilton import derive_unit_products, reduce_word, unit_table
from .identities import equal_modulo, is_zero_modulo, unit_norm
from .quaternions import (
    matrix_symbols,
    product_terms,
    pure,
    quadratic_products,
    quat_conjugate,
    quat_from_axis_angle,
    quat_from_matrix_branches,
    quat_from_matrix_sgn,
    quat_norm_squared,
    quat_product,
    quat_product_slide,
    quat_rotate,
    quat_symbols,
    quat_to_matrix,
    quat_to_matrix_slide,
    quaternion,
)
from .rodrigues import rodrigues, rodrigues_derivation, rodrigues_slide, skew
from .transforms import (
    Screw,
    homogeneous,
    rotation_about_point,
    screw_axis_point,
    screw_from_transform,
    screw_to_transform,
    translation,
)

__all__ = [
    "AxisAngle",
    "OpCount",
    "Screw",
    "angle_table",
    "axis_angle_eq11",
    "compose",
    "cost_matrix_composition",
    "cost_matrix_rotate_vector",
    "cost_quaternion_composition",
    "cost_quaternion_rotate_vector",
    "cost_quaternion_to_matrix",
    "cost_table",
    "count_ops",
    "dcm",
    "dcm_passive",
    "dcm_symbolic",
    "derive_all",
    "derive_unit_products",
    "dot_symbol",
    "equal_modulo",
    "is_zero_modulo",
    "latex",
    "homogeneous",
    "matrix_symbols",
    "product_terms",
    "project_onto_frame1",
    "pure",
    "quadratic_products",
    "quat_conjugate",
    "quat_from_axis_angle",
    "quat_from_matrix_branches",
    "quat_from_matrix_sgn",
    "quat_norm_squared",
    "quat_product",
    "quat_product_slide",
    "quat_rotate",
    "quat_symbols",
    "quat_to_matrix",
    "quat_to_matrix_slide",
    "quaternion",
    "reduce_word",
    "rodrigues",
    "rodrigues_derivation",
    "rodrigues_slide",
    "rot",
    "rot_x",
    "rot_y",
    "rot_z",
    "rotation_about_point",
    "rotation_from_angles",
    "screw_axis_point",
    "screw_from_transform",
    "screw_to_transform",
    "show",
    "sign_ambiguity",
    "singularity_examples",
    "skew",
    "slide_matrix",
    "translation",
    "unit_norm",
    "unit_table",
]


def derive_all():
    """Run every derivation of the lecture once, with symbolic inputs; return the results.

    A dict keyed by the slide / equation. Only cheap simplifications are used (expand,
    targeted substitutions), so the whole run takes well under the 5 s budget.
    """
    phi, theta = sp.symbols("phi theta", real=True)
    x, y, z = sp.symbols("x y z", real=True)
    axis = sp.Matrix([x, y, z])
    lam, mu = quat_symbols("lambda"), quat_symbols("mu")
    p = sp.Matrix(sp.symbols("p_x p_y p_z", real=True))
    R = matrix_symbols()
    results = {
        "direction_cosines": project_onto_frame1(),
        "angle_table_z": angle_table("z", theta),
        "rot_x": rot_x(phi),
        "rot_y": rot_y(phi),
        "rot_z": rot_z(phi),
        "exercise_3_2": {
            "a": compose(rot_z(sp.pi / 2), rot_y(sp.pi / 2)),
            "b": compose(rot_y(sp.pi / 2), rot_z(sp.pi / 2)),
            "a_body": compose(rot_z(sp.pi / 2), rot_y(sp.pi / 2), frame="body"),
        },
        "eq10_rodrigues": rodrigues_derivation(axis, theta),
        "eq10_slide": rodrigues_slide(axis, theta),
        "eq11_axis_angle": axis_angle_eq11(slide_matrix()),
        "eq11_sign_ambiguity": sign_ambiguity(axis, theta),
        "eq11_singularity": singularity_examples(),
        "eq11e_unit_products": derive_unit_products(),
        "eq11g_product": quat_product(mu, lam),
        "eq11b_quaternion": quat_from_axis_angle(axis, theta),
        "quaternion_to_matrix": quat_to_matrix(lam),
        "matrix_to_quaternion_sgn": quat_from_matrix_sgn(R),
        "matrix_to_quaternion_branches": quat_from_matrix_branches(R),
        "eq12_homogeneous": homogeneous(R, p),
        "eq13_rotation_about_point": rotation_about_point(R, p),
        "screw": screw_from_transform(
            screw_to_transform(sp.Matrix([2, 3, 6]) / 7, sp.Matrix([3, -2, 0]), sp.pi / 3, 5)
        ),
        "cost_table": cost_table(),
        "cost_rotate_vector": {
            "matrix": cost_matrix_rotate_vector(),
            "quaternion": cost_quaternion_rotate_vector(),
        },
        "cost_quaternion_to_matrix": cost_quaternion_to_matrix(),
    }
    return results
