"""Reading other libraries' conventions (05-distances-and-conventions): a quaternion as ROS
prints it (x, y, z, w), an Euler triple as SciPy prints it (its sequence string: lower case
extrinsic, upper case intrinsic), and a product computed by a JPL-convention estimator
(scalar last, ij = −k). One draw for the three."""

from __future__ import annotations

import random

import numpy as np

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

rad = variants.radians

#: The sequences drawn, SciPy's strings.
SEQUENCES = ("xyz", "XYZ", "zyx", "ZYX", "zxy", "ZXY", "yxz", "YXZ", "xzy", "XZY")


def scalar_last(axis, angle) -> tuple:
    """The (x, y, z, w) a library that writes the scalar last prints for (axis, angle)."""
    return variants.plain(np.roll(rk.quat_from_axis_angle(axis, angle), -1))


CONVENTIONS_EXAMPLE = {
    "q_ros": scalar_last([1.0, -2.0, 2.0], rad(70)),
    "sequence": "ZYX",
    "angles_deg": (30, -20, 50),
    "qa_jpl": scalar_last([0.0, 0.6, 0.8], rad(40)),
    "qb_jpl": scalar_last([1.0, 0.0, 0.0], rad(110)),
}


def _draw(rng: random.Random) -> dict:
    return {
        "q_ros": scalar_last(variants.unit_axis(rng), variants.angle(rng, 20, 160)),
        "sequence": rng.choice(SEQUENCES),
        "angles_deg": tuple(variants.angle_deg(rng, 10, 80) for _ in range(3)),
        "qa_jpl": scalar_last(variants.unit_axis(rng), variants.angle(rng, 20, 160)),
        "qb_jpl": scalar_last(variants.unit_axis(rng), variants.angle(rng, 20, 160)),
    }


SCENARIO = Scenario(
    "ex_ros_quaternion",
    CONVENTIONS_EXAMPLE,
    _draw,
    families=lambda p: {
        "sequence": p["sequence"],
        "frame": "intrinsic" if p["sequence"].isupper() else "extrinsic",
        "angle": sc.angle_band(sc.quaternion_angle(np.roll(p["q_ros"], 1)), signed=False),
    },
)

_SCIPY = N_("Reading the convention is the exercise: SciPy's Rotation would read it for you.")

ex_ros_quaternion = register(
    Exercise(
        id="ex_ros_quaternion",
        kind="matrix",
        title=N_("A quaternion as ROS prints it: (x, y, z, w)"),
        notebook="05-distances-and-conventions",
        scenario=SCENARIO,
        statement=lambda q_ros, sequence, angles_deg, qa_jpl, qb_jpl: _(
            "A ROS node publishes the orientation of a robot as a `geometry_msgs/Quaternion`, "
            "printed `x, y, z, w` = ${q}$ (exact values in `p`). Give `R_ros`, the rotation "
            "matrix of that orientation (body coordinates → world coordinates)."
        ).format(q=vec(q_ros, 4)),
        tools=Tools(("scipy",), _SCIPY),
        points=1,
    )
)

ex_scipy_euler = register(
    Exercise(
        id="ex_scipy_euler",
        kind="matrix",
        title=N_("Euler angles as SciPy prints them: the case of the sequence string"),
        notebook="05-distances-and-conventions",
        scenario=SCENARIO,
        statement=lambda q_ros, sequence, angles_deg, qa_jpl, qb_jpl: _(
            'SciPy prints `r.as_euler("{seq}", degrees=True)` = `[{a}, {b}, {c}]` for a '
            "rotation `r`. Give `R_euler`, its rotation matrix, from the three turns you read "
            "off the sequence string."
        ).format(seq=sequence, a=angles_deg[0], b=angles_deg[1], c=angles_deg[2]),
        tools=Tools(
            ("scipy", "rotkit.euler_to_matrix", "rotkit.sym.euler_to_matrix"),
            N_(
                "Reading the sequence string is the exercise: SciPy's Rotation and "
                "euler_to_matrix (which reads strings by SciPy's rule) would read it for you."
            ),
        ),
        points=1,
    )
)

ex_jpl_product = register(
    Exercise(
        id="ex_jpl_product",
        kind="quaternion",
        title=N_("A product computed in the JPL convention, read in Hamilton's"),
        notebook="05-distances-and-conventions",
        scenario=SCENARIO,
        statement=lambda q_ros, sequence, angles_deg, qa_jpl, qb_jpl: _(
            "An estimator written in the JPL convention (scalar last, $ij = -k$; for one "
            "attitude its four numbers are Hamilton's) prints `x, y, z, w` = ${qa}$ for "
            "$q_a$ and ${qb}$ for $q_b$, and computes $q_c = q_a \\otimes q_b$ with its own "
            "product. Give `q_c` as this course writes quaternions (Hamilton, scalar first)."
        ).format(qa=vec(qa_jpl, 4), qb=vec(qb_jpl, 4)),
        tools=Tools(("scipy",), _SCIPY),
        points=1,
    )
)
