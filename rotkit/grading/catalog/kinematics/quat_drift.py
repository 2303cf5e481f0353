"""Predict the drift of explicit Euler for a quaternion, q ← q + Δt q̇: ‖q_n‖ from a formula
(03-integration-drift); ω, Δt and n drawn as for :mod:`.drift_det`, apart."""

from __future__ import annotations

from rotkit.grading import scenario as sc
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.catalog.kinematics.drift_det import draw_drift, drift_statement
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

QUAT_DRIFT_EXAMPLE = {"omega": (0.5, -1.0, 2.0), "dt": 0.05, "steps": 200}

SCENARIO = Scenario(
    "ex_quat_drift",
    QUAT_DRIFT_EXAMPLE,
    draw_drift,
    families=lambda p: {"dt": f"{p['dt']:g} s", "omega": sc.dominant_axis(p["omega"])},
)

ex_quat_drift = register(
    Exercise(
        id="ex_quat_drift",
        kind="number",
        title=N_("Predict the drift: ‖q‖ after n explicit Euler steps q ← q + Δt q̇"),
        notebook="03-integration-drift",
        scenario=SCENARIO,
        statement=lambda omega, dt, steps: _(
            "{given}Give `norm_n`, the norm of $q_n$, from a formula you derive."
        ).format(given=drift_statement(omega, dt, steps, "$q_0 = \\{1, 0, 0, 0\\}$")),
        tools=Tools(
            ("rotkit.integrate_step", "rotkit.quat_multiply", "rotkit.quat_derivative", "scipy"),
            N_(
                "The drift is asked as a prediction from a formula, not measured: no "
                "integrate_step or quaternion products in the answer."
            ),
        ),
        points=1,
    )
)
