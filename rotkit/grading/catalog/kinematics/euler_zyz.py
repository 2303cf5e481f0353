"""Proper Euler angles (ZYZ, intrinsic): R = R_z(α) R_y(β) R_z(γ) (01-euler-angles)."""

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

#: The worked example of the notebook: α, β, γ.
ZYZ_EXAMPLE = {"alpha": rad(30), "beta": rad(40), "gamma": rad(60)}


def zyz_factors(alpha, beta, gamma):
    """The turns of ZYZ in the order performed, about body axes."""
    return [("z", alpha), ("y", beta), ("z", gamma)]


def _draw(rng: random.Random) -> dict:
    return {
        "alpha": variants.angle(rng, 20, 160),
        "beta": variants.angle(rng, 20, 160, signed=False),
        "gamma": variants.angle(rng, 20, 160),
    }


SCENARIO = Scenario(
    "ex_euler_zyz",
    ZYZ_EXAMPLE,
    _draw,
    families=lambda p: {
        "alpha": sc.angle_band(p["alpha"]),
        "beta": sc.angle_band(p["beta"], signed=False),
        "gamma": sc.angle_band(p["gamma"]),
    },
)

ex_euler_zyz = register(
    Exercise(
        id="ex_euler_zyz",
        kind="matrix",
        title=N_("Proper Euler angles (ZYZ, intrinsic): R from α, β, γ"),
        notebook="01-euler-angles",
        scenario=SCENARIO,
        options={"frame": "body"},
        statement=lambda alpha, beta, gamma: _(
            "$\\alpha = {alpha}$, $\\beta = {beta}$, $\\gamma = {gamma}$ "
            "(ZYZ, intrinsic: α about z, then β about the new y′, then γ about the new z″). "
            "Give `R_zyz`, the 3×3 matrix."
        ).format(alpha=deg(alpha), beta=deg(beta), gamma=deg(gamma)),
        tools=EULER_TOOLS,
        points=1,
    )
)
