"""rotkit.sym: the lecture's formulas derived in SymPy, step by step.

Conventions (docs/DESIGN.md): right-handed orthonormal frames, column vectors; the direction
cosine matrix maps frame-{2} coordinates to frame {1}, V1 = R V2; active rotations, right-hand
rule; successive rotations about fixed axes R = R_n ⋯ R_1, about body axes R = R_1 ⋯ R_n;
quaternions scalar first, Q = λ0 + iλ1 + jλ2 + kλ3, Q_M Q_L applies Q_L first;
homogeneous T = [[R, t], [0, 1]].

Modules: frames (direction cosines), elementary (R_x, R_y, R_z), composition, rodrigues (10),
axis_angle (11), hamilton (unit table from 11e), quaternions (11a–11g), transforms (12, 13,
screw), counts ("Effort de calcul"), identities (exact checks under |n| = 1, |Q| = 1), and,
beyond the slides, euler (Euler angles, their rate Jacobian, gimbal lock) and kinematics
(Ṙ Rᵀ = [ω]×, q̇ = ½ ω ⊗ q, Rodrigues as exp(θ[n]×) and its logarithm).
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
from .conventions import jpl_identities, jpl_matrix, jpl_product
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
from .euler import (
    EulerRates,
    GimbalLock,
    euler_rates_jacobian,
    euler_symbols,
    euler_to_matrix,
    gimbal_lock,
)
from .frames import dcm, dcm_passive, dcm_symbolic, dot_symbol, project_onto_frame1
from .hamilton import derive_unit_products, reduce_word, unit_table
from .identities import equal_modulo, is_zero_modulo, trig_reduce, unit_norm
from .kinematics import (
    AngularVelocity,
    ExpDerivation,
    LogDerivation,
    QuatExpDerivation,
    QuatRate,
    angular_velocity,
    exp_coefficients,
    exp_derivation,
    log_derivation,
    quat_derivative,
    quat_exp_derivation,
    quat_rate_derivation,
    rate_symbols,
    so3_log,
    time_derivative,
    vee,
)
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
    "AngularVelocity",
    "AxisAngle",
    "EulerRates",
    "ExpDerivation",
    "GimbalLock",
    "LogDerivation",
    "OpCount",
    "QuatRate",
    "Screw",
    "angle_table",
    "angular_velocity",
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
    "euler_rates_jacobian",
    "euler_symbols",
    "euler_to_matrix",
    "exp_coefficients",
    "exp_derivation",
    "gimbal_lock",
    "homogeneous",
    "is_zero_modulo",
    "jpl_identities",
    "jpl_matrix",
    "jpl_product",
    "latex",
    "log_derivation",
    "matrix_symbols",
    "product_terms",
    "project_onto_frame1",
    "pure",
    "quadratic_products",
    "quat_conjugate",
    "QuatExpDerivation",
    "quat_derivative",
    "quat_exp_derivation",
    "quat_from_axis_angle",
    "quat_from_matrix_branches",
    "quat_from_matrix_sgn",
    "quat_norm_squared",
    "quat_product",
    "quat_product_slide",
    "quat_rate_derivation",
    "quat_rotate",
    "quat_symbols",
    "quat_to_matrix",
    "quat_to_matrix_slide",
    "quaternion",
    "rate_symbols",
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
    "so3_log",
    "time_derivative",
    "translation",
    "trig_reduce",
    "unit_norm",
    "unit_table",
    "vee",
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
        "euler_zyx": euler_to_matrix(convention="ZYX"),
        "euler_zyz": euler_to_matrix(convention="ZYZ"),
        "euler_rates_zyx": euler_rates_jacobian(convention="ZYX"),
        "euler_rates_zyz": euler_rates_jacobian(convention="ZYZ"),
        "gimbal_lock_zyx": gimbal_lock("ZYX"),
        "angular_velocity_rot_z": angular_velocity(rot_z(phi), [phi]),
        "quaternion_rate": quat_rate_derivation(),
        "exp_rodrigues": exp_derivation(axis, theta),
        "log_rodrigues": log_derivation(axis, theta),
    }
    return results
