"""Exercice 3.5: Exercice 3.4 with quaternions, about w = (cos φ, sin φ, 0) = R_z(φ) x̂
(02-combined-rotations): Q = Q_z(φ) Q_x(ϑ) Q_z(−φ), a product of three elementary quaternions.

Its own numbers and axis (it does not follow Exercice 3.4 of the ``rotations`` catalog).
"""

from __future__ import annotations

from math import pi

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import OPTIONS, not_allowed, rk_names
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

EX3_5_PARAMS = {"phi": pi / 4, "theta": pi / 3}

SCENARIO = Scenario(
    "ex3_5",
    EX3_5_PARAMS,
    lambda rng: {"phi": variants.angle(rng, 20, 160), "theta": variants.angle(rng, 20, 160)},
    families=lambda p: {"phi": sc.angle_band(p["phi"]), "theta": sc.angle_band(p["theta"])},
)

ex3_5 = register(
    Exercise(
        id="ex3_5",
        kind="quaternion",
        options=OPTIONS,
        title=N_("Exercice 3.5: Exercice 3.4 with quaternions"),
        notebook="02-combined-rotations",
        scenario=SCENARIO,
        statement=lambda phi, theta: _(
            "$\\varphi = {phi}$, $\\vartheta = {theta}$: the rotation by "
            "$\\vartheta$ about $w = (\\cos\\varphi, \\sin\\varphi, 0)$, as the product "
            "$Q_z(\\varphi)\\,Q_x(\\vartheta)\\,Q_z(-\\varphi)$ of three elementary quaternions."
        ).format(phi=deg(phi), theta=deg(theta)),
        tools=not_allowed(
            *rk_names(
                "quat_from_axis_angle",
                "quat_from_matrix",
                "rodrigues",
                "axis_angle",
                "so3_exp",
                "rotation_from_factors",
                "compose",
                "rot_x",
                "rot_y",
                "rot_z",
                "quat_to_matrix",
            ),
            why=N_(
                "Exercice 3.5 asks for a product of elementary quaternions, each written from "
                "(11b') by you: not rk.quat_from_axis_angle or a matrix converted "
                "(rk.quat_multiply or your own product may multiply them)."
            ),
        ),
        points=2,
    )
)
