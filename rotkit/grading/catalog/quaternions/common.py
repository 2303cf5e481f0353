"""What the scenarios of part 2 share: the tools rules, the lecture's angles of Exercice 3.2
and the draw of a coordinate."""

from __future__ import annotations

import random
from math import pi

import numpy as np

import rotkit as rk
from rotkit.grading import variants
from rotkit.grading.i18n import N_, _
from rotkit.grading.tools import Tools

#: The options every exercise of part 2 sets: its messages write the angle ϑ, as the
#: lecture's quaternion chapter and its statements do (the other chapters write θ).
OPTIONS = {"symbol": "ϑ"}

#: Libraries that rotate for you, whatever the exercise (rotkit's own are named per exercise:
#: the notebooks' ``params``, ``check`` come from ``rotkit.grading`` and stay allowed).
LIBRARIES = (
    "scipy.spatial.transform",
    "transforms3d",
    "pytransform3d",
    "sympy.algebras",
    "sympy.Quaternion",
    "quaternion",
    "pyquaternion",
    "spatialmath",
    "rotkit.sym",
    "rotkit.textbook",
    "rotkit.plot",
)


def rk_names(*names: str) -> tuple[str, ...]:
    """``rotkit.<name>`` for each name."""
    return tuple(f"rotkit.{name}" for name in names)


#: rotkit functions that turn a rotation from one form into another.
CONVERTERS = rk_names(
    "quat_from_axis_angle",
    "quat_to_axis_angle",
    "quat_to_matrix",
    "quat_from_matrix",
    "quat_rotate",
    "rodrigues",
    "axis_angle",
    "so3_exp",
    "so3_log",
    "euler_to_matrix",
    "matrix_to_euler",
    "rotation_from_factors",
    "compose",
    "rot_x",
    "rot_y",
    "rot_z",
)


def not_allowed(*forbid: str, why: str, what: str = "") -> Tools:
    """The rule: ``forbid`` and :data:`LIBRARIES`; ``why`` marked with ``N_`` (translated when
    it is shown)."""
    return Tools(tuple(dict.fromkeys(forbid + LIBRARIES)), why, what=what)


def not_converter(name: str, *forbid: str) -> Tools:
    """The rule of a conversion exercise: not ``name`` (shown in the reason), nor ``forbid``."""
    return not_allowed(
        *forbid,
        why=N_(
            "This conversion is the exercise: do it with the formula, not with {what} (or "
            "another converter, SciPy's Rotation, transforms3d, pytransform3d, SymPy's "
            "Quaternion)."
        ),
        what=name,
    )


#: The rule of the operation counts.
COUNT_RULE = not_allowed(
    why=N_(
        "Count the operations yourself: rotkit.sym's counts (rs.count_ops, rs.cost_…) do it "
        "for you."
    ),
)

#: The lecture's angles of Exercice 3.2 (90° each), which the conversions work on.
EX3_2_PARAMS = {"alpha": pi / 2, "beta": pi / 2}


def quaternion(axis, angle):
    """The unit quaternion (4,) of the rotation by ``angle`` about ``axis`` (11b')."""
    return rk.quat_from_axis_angle(axis, angle)


def offset(rng: random.Random, low: float = 0.3, high: float = 2.5) -> float:
    """A coordinate of a point or translation, one decimal, |x| in [low, high]."""
    return round(rng.choice((-1, 1)) * rng.uniform(low, high), 1)


def chain_statement(written: str):
    """The statement of composing k rotations; ``written`` (how the rotations are given)
    marked with ``N_``."""
    return lambda k: _(
        "composing $k = {k}$ rotations given as {written}, multiplied two at a time "
        "with general entries (no zeros, no symmetry used): (multiplications, additions); a "
        "subtraction counts as an addition."
    ).format(k=k, written=_(written))


def draw_chain(rng) -> dict:
    """How many rotations are composed: 3 to 9 (the lecture's 2 is the slide's table)."""
    return {"k": rng.randint(3, 9)}


def random_transform(rng) -> np.ndarray:
    """A homogeneous transform (4, 4) (12): a rotation by 20° to 160° about an axis off the
    coordinate planes, a translation of coordinates drawn by :func:`offset`."""
    R = rk.rodrigues(variants.unit_axis(rng), variants.angle(rng, 20, 160, signed=False))
    return rk.homogeneous(R, [offset(rng) for _ in range(3)])
