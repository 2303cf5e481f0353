"""At gimbal lock (ZYX, pitch ±90°): the direction of ω that no angle rates produce, a
reasoning exercise (01-euler-angles). The columns of J are the turn axes; at the lock the
first and third coincide, so J has rank 2 and ω along the normal of its columns is out of
reach. Yaw is drawn with |cos ψ| ≥ sin 20° so that "the one with a positive x component"
names one of ±n."""

from __future__ import annotations

import random

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

rad = variants.radians

LOCK_EXAMPLE = {"psi": rad(30), "theta": rad(90), "phi": rad(10)}


def _draw(rng: random.Random) -> dict:
    psi = variants.angle_deg(rng, 20, 160)
    while 70 < abs(psi) < 110:
        psi = variants.angle_deg(rng, 20, 160)
    return {
        "psi": rad(psi),
        "theta": rad(rng.choice((-90, 90))),
        "phi": variants.angle(rng, 20, 160),
    }


SCENARIO = Scenario(
    "ex_lock_direction",
    LOCK_EXAMPLE,
    _draw,
    families=lambda p: {
        "lock": "+90°" if p["theta"] > 0 else "−90°",
        "psi": sc.angle_band(p["psi"], edges=(0, 70, 180)),
    },
)

ex_lock_direction = register(
    Exercise(
        id="ex_lock_direction",
        kind="vector",
        title=N_("At gimbal lock: the direction of ω that no angle rates produce (ZYX)"),
        notebook="01-euler-angles",
        scenario=SCENARIO,
        statement=lambda psi, theta, phi: _(
            "yaw $\\psi = {psi}$, pitch $\\theta = {theta}$, roll $\\varphi = {phi}$ (ZYX): "
            "gimbal lock. Whatever the angle rates $(\\dot\\psi, \\dot\\theta, \\dot\\varphi)$, "
            "the angular velocity $\\omega = J\\,(\\dot\\psi, \\dot\\theta, \\dot\\varphi)$ "
            "misses one direction. Give `n_missing`, the unit vector of that direction in the "
            "fixed frame (repère fixe), the one with a positive x component."
        ).format(psi=deg(psi), theta=deg(theta), phi=deg(phi)),
        tools=Tools(
            ("rotkit.euler_rates_matrix", "rotkit.sym.euler_rates_jacobian", "scipy"),
            N_(
                "The missing direction is asked from the turn axes you place (the columns of "
                "J, built with rk.rot_z, rk.rot_y and the unit vectors): not "
                "euler_rates_matrix."
            ),
        ),
        points=2,
    )
)
