"""The exact update over Δt at constant ω: R₁ = exp(Δt[ω]×) R₀ (03-integration-drift)."""

from __future__ import annotations

import random

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.catalog.kinematics.common import omega
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg, num, vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

rad = variants.radians

STEP_EXAMPLE = {
    "axis0": (2 / 3, 1 / 3, 2 / 3),
    "theta0": rad(50),
    "omega": (0.5, -1.0, 2.0),
    "dt": 0.4,
}


def _draw(rng: random.Random) -> dict:
    return {
        "axis0": variants.unit_axis(rng),
        "theta0": variants.angle(rng, 20, 160, signed=False),
        "omega": omega(rng, 0.5, 2.5),
        "dt": rng.choice((0.2, 0.25, 0.3, 0.4, 0.5)),
    }


SCENARIO = Scenario(
    "ex_exact_step",
    STEP_EXAMPLE,
    _draw,
    families=lambda p: {"theta0": sc.angle_band(p["theta0"], signed=False), "dt": f"{p['dt']:g} s"},
)

ex_exact_step = register(
    Exercise(
        id="ex_exact_step",
        kind="matrix",
        title=N_("The exact update over Δt at constant ω: R₁ = exp(Δt[ω]×) R₀"),
        notebook="03-integration-drift",
        scenario=SCENARIO,
        statement=lambda axis0, theta0, omega, dt: _(
            "$R_0$ = the rotation by ${theta0}$ about $n_0 = {axis0}$; "
            "$\\omega = {omega}$ rad/s in the fixed frame (repère fixe), constant over "
            "$\\Delta t = {dt}$ s. Give `R_1`, the orientation after $\\Delta t$."
        ).format(theta0=deg(theta0), axis0=vec(axis0, 3), omega=vec(omega, 3), dt=num(dt)),
        tools=Tools(
            ("rotkit.integrate_step", "scipy"),
            N_(
                "The exact update is asked from exp(Δt[ω]×) you build (rk.rodrigues or "
                "rk.so3_exp), not from integrate_step."
            ),
        ),
        points=1,
    )
)
