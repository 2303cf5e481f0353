"""Back onto SO(3): the rotation nearest to a drifted matrix M, the polar factor of its SVD
(03-integration-drift). M is a rotation after explicit Euler steps, drawn per student."""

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


def drifted(axis0, theta0, omega, dt, steps) -> np.ndarray:
    """The rotation by ``theta0`` about ``axis0`` after ``steps`` explicit Euler steps."""
    R = rk.rodrigues(axis0, theta0)
    for _step in range(steps):
        R = rk.integrate_step(R, omega, dt, method="euler")
    return R


PROJECT_EXAMPLE = {
    "M": variants.plain(drifted((2 / 3, 1 / 3, 2 / 3), rad(50), (0.5, -1.0, 2.0), 0.1, 20))
}


def _draw(rng: random.Random) -> dict:
    M = drifted(
        variants.unit_axis(rng),
        variants.angle(rng, 20, 160, signed=False),
        omega(rng, 0.5, 2.5),
        0.05,
        rng.randint(10, 30),
    )
    return {"M": variants.plain(M)}


SCENARIO = Scenario(
    "ex_project",
    PROJECT_EXAMPLE,
    _draw,
    families=lambda p: {"angle": sc.angle_band(sc.rotation_angle(p["M"]), signed=False)},
)

ex_project = register(
    Exercise(
        id="ex_project",
        kind="matrix",
        title=N_("Back onto SO(3): the rotation nearest to a drifted matrix M"),
        notebook="03-integration-drift",
        scenario=SCENARIO,
        statement=lambda M: _(
            "$M = {M}$ (exact values in `p`), a rotation matrix after explicit "
            "Euler steps. Give `R_near`, the rotation nearest to M (Frobenius norm)."
        ).format(M=bmatrix(M)),
        tools=Tools(
            ("rotkit.project_to_so3", "rotkit.integrate_step", "scipy"),
            N_(
                "The nearest rotation is asked from the SVD you take (np.linalg.svd): not "
                "project_to_so3 or SciPy."
            ),
        ),
        points=1,
    )
)
