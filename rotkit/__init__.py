"""rotkit: 3D rotations and quaternions, derived with SymPy, computed with NumPy.

The numeric API (float64, vectorized over leading axes) is imported here; the symbolic
derivations live in :mod:`rotkit.sym`, answer checking in :mod:`rotkit.grading` and figures
in :mod:`rotkit.plot`, each imported on first use so that ``import rotkit`` stays fast.

Conventions (see README): active rotations, right-hand rule, radians; V1 = R V2 for the
direction cosine matrix; quaternions scalar first, Q_M Q_L applies Q_L first; fixed-axis
composition R = R_n ⋯ R_1, body-axis composition R = R_1 ⋯ R_n. Euler angles (``euler``),
exp/log on SO(3) (``so3``) and angular velocity and integration (``kinematics``) go beyond
the slides and say so in their docstrings.
"""

from importlib import import_module

from rotkit.axis_angle import axis_angle, rodrigues, skew
from rotkit.elementary import (
    axis_vector,
    compose,
    dcm_from_frames,
    rot_x,
    rot_y,
    rot_z,
    rotation_from_factors,
    successive_frames,
)
from rotkit.euler import euler_rates_matrix, euler_to_matrix, matrix_to_euler
from rotkit.kinematics import angular_velocity, integrate_step, quat_derivative
from rotkit.quaternions import (
    canonical,
    quat_conjugate,
    quat_distance,
    quat_exp,
    quat_from_axis_angle,
    quat_from_matrix,
    quat_log,
    quat_multiply,
    quat_rotate,
    quat_to_axis_angle,
    quat_to_matrix,
    slerp,
)
from rotkit.so3 import project_to_so3, quat_normalize, so3_exp, so3_log, vee
from rotkit.transforms import (
    homogeneous,
    rotation_about_point,
    screw_from_transform,
    screw_to_transform,
)

__version__ = "0.1.0"

__all__ = [
    "angular_velocity",
    "axis_angle",
    "axis_vector",
    "canonical",
    "compose",
    "dcm_from_frames",
    "euler_rates_matrix",
    "euler_to_matrix",
    "homogeneous",
    "integrate_step",
    "matrix_to_euler",
    "project_to_so3",
    "quat_conjugate",
    "quat_derivative",
    "quat_distance",
    "quat_exp",
    "quat_from_axis_angle",
    "quat_from_matrix",
    "quat_log",
    "quat_multiply",
    "quat_normalize",
    "quat_rotate",
    "quat_to_axis_angle",
    "quat_to_matrix",
    "rodrigues",
    "rot_x",
    "rot_y",
    "rot_z",
    "rotation_about_point",
    "rotation_from_factors",
    "screw_from_transform",
    "screw_to_transform",
    "skew",
    "slerp",
    "so3_exp",
    "so3_log",
    "successive_frames",
    "vee",
]

_LAZY_SUBMODULES = {"sym", "grading", "plot", "textbook"}


def __getattr__(name):
    if name in _LAZY_SUBMODULES:
        return import_module(f"rotkit.{name}")
    raise AttributeError(f"module 'rotkit' has no attribute {name!r}")
