"""ω in the body frame from R and Ṙ, [ω]× = Rᵀ Ṙ (02-angular-velocity): the motion of
:mod:`.omega_fixed`, drawn apart."""

from __future__ import annotations

from rotkit.grading.catalog.kinematics import register
from rotkit.grading.catalog.kinematics.omega_fixed import (
    OMEGA_EXAMPLE,
    OMEGA_TOOLS,
    draw_motion,
    motion_families,
    motion_statement,
)
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

SCENARIO = Scenario("ex_omega_body", OMEGA_EXAMPLE, draw_motion, families=motion_families)

ex_omega_body = register(
    Exercise(
        id="ex_omega_body",
        kind="vector",
        title=N_("ω in the body frame from R and Ṙ: [ω]× = Rᵀ Ṙ"),
        notebook="02-angular-velocity",
        scenario=SCENARIO,
        statement=lambda R, R_dot: _(
            "{given} Give `omega_body`, the angular velocity in the body frame (axes liés au "
            "corps), rad/s."
        ).format(given=motion_statement(R, R_dot)),
        tools=OMEGA_TOOLS,
        points=1,
    )
)
