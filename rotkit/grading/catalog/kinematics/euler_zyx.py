"""Roll–pitch–yaw (ZYX, intrinsic): R = R_z(ψ) R_y(θ) R_x(φ) from the three angles
(01-euler-angles)."""

from __future__ import annotations

import random

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.catalog.kinematics.common import EULER_TOOLS
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

rad = variants.radians

#: The worked example of the notebook: yaw, pitch, roll.
ZYX_EXAMPLE = {"psi": rad(30), "theta": rad(20), "phi": rad(10)}


def zyx_factors(psi, theta, phi):
    """The turns of ZYX in the order performed, about body axes: R = R_z(ψ) R_y(θ) R_x(φ)."""
    return [("z", psi), ("y", theta), ("x", phi)]


def _draw(rng: random.Random) -> dict:
    return {
        "psi": variants.angle(rng, 20, 160),
        "theta": variants.angle(rng, 10, 80),
        "phi": variants.angle(rng, 20, 160),
    }


SCENARIO = Scenario(
    "ex_euler_zyx",
    ZYX_EXAMPLE,
    _draw,
    families=lambda p: {
        "psi": sc.angle_band(p["psi"]),
        "theta": sc.angle_band(p["theta"], (0, 45, 90)),
        "phi": sc.angle_band(p["phi"]),
    },
)

ex_euler_zyx = register(
    Exercise(
        id="ex_euler_zyx",
        kind="matrix",
        title=N_("Roll–pitch–yaw (ZYX, intrinsic): R from yaw ψ, pitch θ, roll φ"),
        notebook="01-euler-angles",
        scenario=SCENARIO,
        options={"frame": "body"},
        statement=lambda psi, theta, phi: _(
            "yaw $\\psi = {psi}$, pitch $\\theta = {theta}$, roll "
            "$\\varphi = {phi}$ (ZYX, intrinsic: yaw about z, then pitch about the new "
            "y′, then roll about the newest x″). Give `R_zyx`, the 3×3 matrix."
        ).format(psi=deg(psi), theta=deg(theta), phi=deg(phi)),
        tools=EULER_TOOLS,
        points=2,
    )
)
