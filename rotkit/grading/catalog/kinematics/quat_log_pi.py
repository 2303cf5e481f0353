"""The quaternion logarithm near θ = π (05-distances-and-conventions): a unit quaternion
as a filter may hand it over, with λ0 < 0, of a rotation by 150°…178°; its rotation vector
Log q, the principal one (‖v‖ ≤ π)."""

from __future__ import annotations

import random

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

QUAT_LOG_EXAMPLE = {"q": variants.plain(-rk.quat_from_axis_angle([2.0, 3.0, 6.0], rad(170)))}


def _draw(rng: random.Random) -> dict:
    angle = variants.angle(rng, 150, 178, signed=False)
    return {"q": variants.plain(-rk.quat_from_axis_angle(variants.unit_axis(rng), angle))}


SCENARIO = Scenario(
    "ex_quat_log",
    QUAT_LOG_EXAMPLE,
    _draw,
    families=lambda p: {
        "axis": sc.dominant_axis(p["q"][1:]),
        "angle": sc.angle_band(sc.quaternion_angle(p["q"]), edges=(150, 165, 180), signed=False),
    },
)

ex_quat_log = register(
    Exercise(
        id="ex_quat_log",
        kind="vector",
        title=N_("The quaternion logarithm near θ = π: the principal rotation vector Log q"),
        notebook="05-distances-and-conventions",
        scenario=SCENARIO,
        statement=lambda q: _(
            "$q = {q}$ (scalar first; exact values in `p`). Give `v = Log q`, its rotation "
            "vector $v = \\theta\\,n$ with $\\theta \\in [0, \\pi]$, so that "
            "Exp(v) = ±q."
        ).format(q=vec(q, 4)),
        tools=Tools(
            (
                "rotkit.quat_log",
                "rotkit.so3_log",
                "rotkit.axis_angle",
                "rotkit.quat_to_axis_angle",
                "rotkit.quat_to_matrix",
                "rotkit.canonical",
                "scipy",
            ),
            N_(
                "Log q is asked from its formula written by you (with NumPy): not quat_log, "
                "so3_log, the axis–angle conversions or SciPy."
            ),
        ),
        points=1,
    )
)
