"""Exercice 3.4: rotation by θ about w = R_z(φ) x̂ = (cos φ, sin φ, 0) (02-successive-rotations).

Erratum 3: bring w onto x (R_z(−φ)), turn by θ about x, bring it back (R_z(φ)):
R = R_z(φ) R_x(θ) R_z(−φ). The slide prints R(−φ) R(θ) R(φ), the same product for the
mirrored axis (cos φ, −sin φ, 0); the statement says so and the diagnosis recognises it.
"""

from __future__ import annotations

from math import pi

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import CONJUGATION_BY_HAND
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

SCENARIO = Scenario(
    "ex3_4",
    {"phi": pi / 4, "theta": pi / 3},
    lambda rng: {"phi": variants.angle(rng, 20, 160), "theta": variants.angle(rng, 20, 160)},
    families=lambda p: {"phi": sc.angle_band(p["phi"]), "theta": sc.angle_band(p["theta"])},
)

ex3_4 = register(
    Exercise(
        id="ex3_4",
        kind="matrix",
        title=N_("Exercice 3.4: rotation by θ about w = (cos φ, sin φ, 0)"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        statement=lambda phi, theta: _(
            "the rotation by $\\theta = {theta}$ about "
            "$\\underline w = (\\cos\\varphi, \\sin\\varphi, 0)$, $\\varphi = {phi}$, as "
            "a product of elementary rotations. (The slide's $R(-\\varphi)R(\\theta)R(\\varphi)$ "
            "is the same construction for the axis $(\\cos\\varphi, -\\sin\\varphi, 0)$; with "
            "this $\\underline w$ the factors are in the reverse order.)"
        ).format(theta=deg(theta), phi=deg(phi)),
        tools=CONJUGATION_BY_HAND,
        points=1,
    )
)
