"""Predict the drift of explicit Euler, R ← (I + Δt[ω]×) R: det R_n from a formula
(03-integration-drift). The draw of ω, Δt and n (Δt²‖ω‖² n between about 0.3 and 2, a drift
that shows) and the statement's givens are shared with :mod:`.quat_drift`."""

from __future__ import annotations

import math
import random

from rotkit.grading import scenario as sc
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.catalog.kinematics.common import omega
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import num, vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

DRIFT_EXAMPLE = {"omega": (0.5, -1.0, 2.0), "dt": 0.05, "steps": 200}


def draw_drift(rng: random.Random) -> dict:
    w = omega(rng, 0.5, 3.0)
    dt = rng.choice((0.04, 0.05, 0.08, 0.1))
    h2 = dt * dt * sum(c * c for c in w)
    steps = rng.randint(max(5, math.ceil(0.3 / h2)), max(10, math.floor(2.0 / h2)))
    return {"omega": w, "dt": dt, "steps": steps}


def drift_statement(omega, dt, steps, what) -> str:
    return _(
        "$\\omega = {omega}$ rad/s (constant, fixed frame), $\\Delta t = {dt}$ s, "
        "$n = {steps}$ explicit Euler steps from {start}. "
    ).format(omega=vec(omega, 3), dt=num(dt), steps=steps, start=what)


SCENARIO = Scenario(
    "ex_drift_det",
    DRIFT_EXAMPLE,
    draw_drift,
    families=lambda p: {"dt": f"{p['dt']:g} s", "omega": sc.dominant_axis(p["omega"])},
)

ex_drift_det = register(
    Exercise(
        id="ex_drift_det",
        kind="number",
        title=N_("Predict the drift: det R after n explicit Euler steps R ← (I + Δt[ω]×) R"),
        notebook="03-integration-drift",
        scenario=SCENARIO,
        statement=lambda omega, dt, steps: _(
            "{given}Give `det_n`, the determinant of $R_n$, from a formula you derive."
        ).format(given=drift_statement(omega, dt, steps, "$R_0 = I$")),
        tools=Tools(
            (
                "rotkit.integrate_step",
                "rotkit.skew",
                "rotkit.so3_exp",
                "numpy.linalg.det",
                "numpy.linalg.matrix_power",
                "scipy",
            ),
            N_(
                "The drift is asked as a prediction from a formula, not measured: no "
                "integrate_step, no matrices (skew, np.linalg.det) in the answer."
            ),
        ),
        points=2,
    )
)
