"""Near gimbal lock: the angle rates (ψ̇, θ̇, φ̇) = J⁻¹ ω that give a wanted ω, ZYX
(01-euler-angles). The pitch is drawn 3° to 12° from ±90°: near the lock, not at it."""

from __future__ import annotations

import random

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.catalog.kinematics.common import omega
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg, vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

rad = variants.radians

RATES_EXAMPLE = {"psi": rad(30), "theta": rad(80), "phi": rad(10), "omega": (0.5, -0.2, 1.0)}


def _draw(rng: random.Random) -> dict:
    sign = rng.choice((-1, 1))
    return {
        "psi": variants.angle(rng, 20, 160),
        "theta": rad(sign * (90 - rng.randint(3, 12))),
        "phi": variants.angle(rng, 20, 160),
        "omega": omega(rng, 0.2, 1.5),
    }


SCENARIO = Scenario(
    "ex_gimbal_rates",
    RATES_EXAMPLE,
    _draw,
    families=lambda p: {
        "psi": sc.angle_band(p["psi"]),
        "theta": "near +90°" if p["theta"] > 0 else "near −90°",
        "phi": sc.angle_band(p["phi"]),
    },
)

ex_gimbal_rates = register(
    Exercise(
        id="ex_gimbal_rates",
        kind="vector",
        title=N_("Near gimbal lock: the angle rates (ψ̇, θ̇, φ̇) that give a wanted ω (ZYX)"),
        notebook="01-euler-angles",
        scenario=SCENARIO,
        statement=lambda psi, theta, phi, omega: _(
            "yaw $\\psi = {psi}$, pitch $\\theta = {theta}$, roll "
            "$\\varphi = {phi}$ (ZYX); the wanted angular velocity, in the fixed frame "
            "(repère fixe), $\\omega = {omega}$ rad/s. Give `rates`, the angle rates "
            "$(\\dot\\psi, \\dot\\theta, \\dot\\varphi)$ in rad/s that produce it."
        ).format(psi=deg(psi), theta=deg(theta), phi=deg(phi), omega=vec(omega, 3)),
        tools=Tools(
            ("rotkit.euler_rates_matrix", "rotkit.sym.euler_rates_jacobian", "scipy"),
            N_(
                "J is asked from its columns (the axes of the three turns, as the derivation "
                "shows): build it with rk.rot_z, rk.rot_y and the unit vectors, not "
                "euler_rates_matrix."
            ),
        ),
        points=2,
    )
)
