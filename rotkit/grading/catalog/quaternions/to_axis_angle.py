"""Angle et quaternions (11b): the axis and angle of a given quaternion with λ0 < 0
(01-quaternions)."""

from __future__ import annotations

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import CONVERTERS, OPTIONS, not_converter, quaternion
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def _draw(rng):
    n = variants.unit_axis(rng)
    theta = variants.angle(rng, 200, 340, signed=False)
    return {"q": variants.plain(quaternion(n, theta))}


# the lecture's: 300° about (0, 0.6, 0.8)
SCENARIO = Scenario(
    "ex_quat_to_axis_angle",
    {"q": (-(3**0.5) / 2, 0.0, 0.3, 0.4)},
    _draw,
    families=lambda p: {
        "axis": sc.dominant_axis(p["q"][1:]),
        "angle": sc.angle_band(
            sc.quaternion_angle(p["q"], fold=False), (180, 270, 360), signed=False
        ),
    },
)

ex_quat_to_axis_angle = register(
    Exercise(
        id="ex_quat_to_axis_angle",
        kind="axis_angle",
        options=OPTIONS,
        title=N_("Axis and angle of the quaternion Q (11b)"),
        notebook="01-quaternions",
        scenario=SCENARIO,
        statement=lambda q: _(
            "the quaternion $Q = {q}$ (scalar first; to 4 decimals here, all its digits in "
            "`params`). Give its unit axis and its angle in radians."
        ).format(q=vec(q, 4)),
        tools=not_converter("rk.quat_to_axis_angle", *CONVERTERS),
        points=1,
    )
)
