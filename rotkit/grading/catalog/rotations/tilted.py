"""Exercice 3.4, the axis off the plane: w at azimuth φ and elevation ψ (02-successive-rotations).

w = R_z(φ) R_y(−ψ) x̂ = (cos ψ cos φ, cos ψ sin φ, sin ψ). Bring it onto x: R_z(−φ), then
R_y(ψ); turn by θ about x; bring it back: R_y(−ψ), then R_z(φ).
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
    "ex3_4_tilted",
    {"phi": pi / 4, "psi": pi / 6, "theta": pi / 3},
    lambda rng: {
        "phi": variants.angle(rng, 20, 160),
        "psi": variants.angle(rng, 15, 70),
        "theta": variants.angle(rng, 20, 160),
    },
    families=lambda p: {
        "phi": sc.angle_band(p["phi"]),
        "psi": sc.angle_band(p["psi"], (0, 45, 90)),
        "theta": sc.angle_band(p["theta"]),
    },
)

ex3_4_tilted = register(
    Exercise(
        id="ex3_4_tilted",
        kind="matrix",
        title=N_("Exercice 3.4 with the axis off the xy-plane (azimuth φ, elevation ψ)"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        statement=lambda phi, psi, theta: _(
            "the rotation by $\\theta = {theta}$ about "
            "$\\underline w = (\\cos\\psi\\cos\\varphi, \\cos\\psi\\sin\\varphi, \\sin\\psi)$, "
            "$\\varphi = {phi}$, $\\psi = {psi}$, as a product of elementary "
            "rotations (bring w onto x in two turns, turn, bring it back)."
        ).format(theta=deg(theta), phi=deg(phi), psi=deg(psi)),
        tools=CONJUGATION_BY_HAND,
        points=1,
    )
)
