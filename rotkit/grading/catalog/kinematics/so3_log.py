"""Rodrigues (11) as a logarithm: the rotation vector v = θ n = vee(log R) of a drawn R
(02-angular-velocity). One student in three draws θ in the band 170°–179.9° (tenths of a
degree), near the π branch, where R − Rᵀ is small and a vector of the same rotation of length
2π − θ is close to −v; the well-posedness check keeps those apart. Not exactly π: there v and
−v are both the logarithm, which a vector answer cannot accept."""

from __future__ import annotations

import random

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import bmatrix
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

rad = variants.radians

LOG_EXAMPLE = {"R": variants.plain(rk.rodrigues([2.0, 3.0, 6.0], rad(100)))}


def _draw(rng: random.Random) -> dict:
    if rng.random() < 1 / 3:
        angle = rad(rng.randint(1700, 1799) / 10)
    else:
        angle = variants.angle(rng, 20, 160, signed=False)
    return {"R": variants.plain(rk.rodrigues(variants.unit_axis(rng), angle))}


SCENARIO = Scenario(
    "ex_so3_log",
    LOG_EXAMPLE,
    _draw,
    families=lambda p: {
        "axis": sc.dominant_axis(sc.rotation_axis(p["R"])),
        "angle": sc.angle_band(sc.rotation_angle(p["R"]), signed=False),
    },
)

ex_so3_log = register(
    Exercise(
        id="ex_so3_log",
        kind="vector",
        title=N_("Rodrigues (11) as the logarithm: the rotation vector v = θ n of R"),
        notebook="02-angular-velocity",
        scenario=SCENARIO,
        statement=lambda R: _(
            "$R = {R}$ (exact values in `p`). Give `v`, its rotation vector "
            "$v = \\theta\\,n$ with $\\theta \\in [0, \\pi]$: $[v]_\\times = \\log R$."
        ).format(R=bmatrix(R)),
        tools=Tools(
            (
                "rotkit.so3_log",
                "rotkit.axis_angle",
                "rotkit.quat_from_matrix",
                "rotkit.quat_to_axis_angle",
                "rotkit.sym.so3_log",
                "scipy",
            ),
            N_(
                "log R is asked from (11) written by you (trace and R − Rᵀ, with NumPy): not "
                "so3_log, axis_angle, the quaternion conversions or scipy.linalg.logm."
            ),
        ),
        points=1,
    )
)
