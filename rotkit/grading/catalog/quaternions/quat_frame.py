"""Passage entre quaternions et matrice des cosinus directeurs, with the hands: the student
turns a frame with the mouse (``rp.turnable_frame()``) to the orientation of a given unit
quaternion (02-combined-rotations). Graded by the geodesic angle, within a few degrees.

The quaternion is the student's own: ϑ between 50° and 140° about an axis off the
coordinate planes, so that reading it scalar last, halving or doubling ϑ, or the conjugate
give frames well apart.
"""

from __future__ import annotations

import math
from dataclasses import replace

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import CONVERTERS, OPTIONS, not_converter
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import NOTEBOOK_API


def given_quaternion(axis, theta) -> tuple:
    """The unit quaternion (scalar first) of the rotation by ϑ about the unit ``axis``."""
    return variants.plain(rk.quat_from_axis_angle(axis, theta))


def _draw(rng):
    axis = variants.unit_axis(rng)
    theta = variants.angle(rng, 50, 140, signed=False)
    return {"q": given_quaternion(axis, theta)}


SCENARIO = Scenario(
    "ex_quat_turn_frame",
    {"q": given_quaternion((1 / math.sqrt(3),) * 3, 2 * math.pi / 3)},
    _draw,
    families=lambda p: {
        "axis": sc.dominant_axis(p["q"][1:]),
        "angle": sc.angle_band(sc.quaternion_angle(p["q"]), edges=(0, 90, 180), signed=False),
    },
)

ex_quat_turn_frame = register(
    Exercise(
        id="ex_quat_turn_frame",
        kind="frame",
        title=N_("The frame of a quaternion, turned by hand"),
        notebook="02-combined-rotations",
        scenario=SCENARIO,
        options={**OPTIONS, "within": math.radians(3.0)},
        statement=lambda q: _(
            "$Q = {q}$ (scalar first; all digits in `params`). Turn the frame `frame_q` with "
            "the mouse to the orientation $Q$ gives the body (within 3°): read its axis and "
            "its angle from $Q$ (11b) first."
        ).format(q=vec(q, 4)),
        tools=replace(
            not_converter("rk.quat_to_matrix", *CONVERTERS),
            allow=NOTEBOOK_API + ("rotkit.plot.turnable_frame",),
        ),
        points=1,
    )
)
