"""ω in the fixed frame from R and Ṙ, [ω]× = Ṙ Rᵀ (02-angular-velocity); the motion (R, Ṙ)
and its statement are shared with :mod:`.omega_body` (which draws its own)."""

from __future__ import annotations

import random

import numpy as np

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.catalog.kinematics.common import omega
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import bmatrix
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

rad = variants.radians


def draw_motion(rng: random.Random) -> dict:
    """R (a rotation by a drawn angle about a drawn axis) and Ṙ for a drawn ω of three
    decimals, given in the fixed frame (Ṙ = [ω]× R) or in the body frame (Ṙ = R [ω]×), one
    or the other at random: which of the two answers has three decimals tells nothing."""
    axis = variants.unit_axis(rng)
    R = rk.rodrigues(axis, variants.angle(rng, 20, 160, signed=False))
    w = rk.skew(np.array(omega(rng)))
    R_dot = w @ R if rng.random() < 0.5 else R @ w
    return {"R": variants.plain(R), "R_dot": variants.plain(R_dot)}


def motion_families(p) -> dict:
    """The angle band of R and the axis closest to ω (from Ṙ Rᵀ = [ω]×)."""
    w = sc.rotation_axis(np.asarray(p["R_dot"]) @ np.asarray(p["R"]).T)
    return {
        "angle": sc.angle_band(sc.rotation_angle(p["R"]), signed=False),
        "omega": sc.dominant_axis(w),
    }


_R_EXAMPLE = rk.euler_to_matrix([rad(30), rad(20), rad(10)], "ZYX")
#: The worked example: the ZYX turn of 01, ω = (0.5, −1, 2) rad/s in the fixed frame.
OMEGA_EXAMPLE = {
    "R": variants.plain(_R_EXAMPLE),
    "R_dot": variants.plain(rk.skew([0.5, -1.0, 2.0]) @ _R_EXAMPLE),
}


def motion_statement(R, R_dot) -> str:
    return _("$R = {R}$, $\\dot R = {R_dot}$ (in 1/s; exact values in `p`).").format(
        R=bmatrix(R), R_dot=bmatrix(R_dot)
    )


OMEGA_TOOLS = Tools(
    ("rotkit.angular_velocity", "rotkit.sym.angular_velocity", "scipy"),
    N_(
        "ω is asked from the skew matrix you form and read yourself: not rk.angular_velocity, "
        "the converter being practised."
    ),
)

SCENARIO = Scenario("ex_omega_fixed", OMEGA_EXAMPLE, draw_motion, families=motion_families)

ex_omega_fixed = register(
    Exercise(
        id="ex_omega_fixed",
        kind="vector",
        title=N_("ω in the fixed frame from R and Ṙ: [ω]× = Ṙ Rᵀ"),
        notebook="02-angular-velocity",
        scenario=SCENARIO,
        statement=lambda R, R_dot: _(
            "{given} Give `omega_fixed`, the angular velocity in the fixed frame (repère fixe), "
            "rad/s."
        ).format(given=motion_statement(R, R_dot)),
        tools=OMEGA_TOOLS,
        points=2,
    )
)
