"""The distance between two orientations (05-distances-and-conventions): two unit
quaternions as two sensors may print them, of opposite signs (q1·q2 < 0), whose rotations
are 30°…150° apart; the angle of the rotation from one to the other."""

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


def _pair(axis1, angle1, axis2, angle2) -> dict:
    q1 = rk.quat_from_axis_angle(axis1, angle1)
    q2 = rk.quat_multiply(q1, rk.quat_from_axis_angle(axis2, angle2))
    if float(np.dot(q1, q2)) > 0:
        q2 = -q2
    return {"q1": variants.plain(q1), "q2": variants.plain(q2)}


DISTANCE_EXAMPLE = _pair([1.0, 1.0, 0.0], rad(60), [2.0, -1.0, 2.0], rad(100))


def _draw(rng: random.Random) -> dict:
    return _pair(
        variants.unit_axis(rng),
        variants.angle(rng, 20, 160, signed=False),
        variants.unit_axis(rng),
        variants.angle(rng, 30, 150, signed=False),
    )


SCENARIO = Scenario(
    "ex_orientation_distance",
    DISTANCE_EXAMPLE,
    _draw,
    families=lambda p: {
        "distance": sc.angle_band(
            2 * float(np.arccos(min(1.0, abs(float(np.dot(p["q1"], p["q2"])))))), signed=False
        )
    },
)

ex_orientation_distance = register(
    Exercise(
        id="ex_orientation_distance",
        kind="number",
        title=N_("The distance between two orientations: the angle from q₁ to q₂"),
        notebook="05-distances-and-conventions",
        scenario=SCENARIO,
        options={"angle": True},
        statement=lambda q1, q2: _(
            "$q_1 = {q1}$ and $q_2 = {q2}$ (scalar first; exact values in `p`). Give `d`, "
            "the angle in radians of the rotation that takes the first orientation to the "
            "second, in $[0, \\pi]$."
        ).format(q1=vec(q1, 4), q2=vec(q2, 4)),
        tools=Tools(
            (
                "rotkit.quat_distance",
                "rotkit.quat_log",
                "rotkit.so3_log",
                "rotkit.axis_angle",
                "rotkit.quat_to_axis_angle",
                "scipy",
            ),
            N_(
                "The distance is asked from a formula written by you (NumPy and "
                "rk.quat_multiply are fine): not quat_distance, the logarithms, the axis–angle "
                "conversions or SciPy."
            ),
        ),
        points=1,
    )
)
