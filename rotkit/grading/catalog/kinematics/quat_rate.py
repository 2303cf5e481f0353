"""The quaternion rate q̇ = ½ {0, ω} ⊗ q, ω in the fixed frame (02-angular-velocity)."""

from __future__ import annotations

import random

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.catalog.kinematics.common import omega
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

rad = variants.radians

QUAT_RATE_EXAMPLE = {
    "q": variants.plain(rk.quat_from_axis_angle([1.0, 2.0, 2.0], rad(60))),
    "omega": (0.5, -1.0, 2.0),
}


def _draw(rng: random.Random) -> dict:
    q = rk.quat_from_axis_angle(variants.unit_axis(rng), variants.angle(rng, 20, 160))
    return {"q": variants.plain(q), "omega": omega(rng)}


SCENARIO = Scenario(
    "ex_quat_rate",
    QUAT_RATE_EXAMPLE,
    _draw,
    families=lambda p: {
        "angle": sc.angle_band(sc.quaternion_angle(p["q"]), signed=False),
        "omega": sc.dominant_axis(p["omega"]),
    },
)

ex_quat_rate = register(
    Exercise(
        id="ex_quat_rate",
        kind="vector",
        title=N_("The quaternion rate q̇ = ½ {0, ω} ⊗ q (ω in the fixed frame)"),
        notebook="02-angular-velocity",
        scenario=SCENARIO,
        statement=lambda q, omega: _(
            "$q = {q}$ (scalar first; exact values in `p`), $\\omega = {omega}$ "
            "rad/s in the fixed frame (repère fixe). Give `q_dot`, the four components of "
            "$\\dot q$ (scalar first), in 1/s."
        ).format(q=vec(q, 4), omega=vec(omega, 3)),
        tools=Tools(
            (
                "rotkit.quat_derivative",
                "rotkit.sym.quat_derivative",
                "rotkit.integrate_step",
                "scipy",
            ),
            N_(
                "q̇ is asked from the Hamilton product you write (rk.quat_multiply is allowed): "
                "not rk.quat_derivative, the formula being practised."
            ),
        ),
        points=2,
    )
)
