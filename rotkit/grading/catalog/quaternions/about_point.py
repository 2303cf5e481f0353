"""Eq. (13): the rotation by ϑ about the axis along n through the point p, as a 4×4
homogeneous transform (03-cost-and-transforms)."""

from __future__ import annotations

from math import pi

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import OPTIONS, not_allowed, offset, rk_names
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg, vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

SCENARIO = Scenario(
    "ex_rotation_about_point",
    {"axis": (0.0, 0.0, 1.0), "theta": pi / 2, "p": (1.0, 2.0, 0.0)},
    lambda rng: {
        "axis": variants.unit_axis(rng),
        "theta": variants.angle(rng),
        "p": tuple(offset(rng) for _ in range(3)),
    },
    families=lambda p: {"axis": sc.dominant_axis(p["axis"]), "theta": sc.angle_band(p["theta"])},
)

ex_rotation_about_point = register(
    Exercise(
        id="ex_rotation_about_point",
        kind="transform",
        options=OPTIONS,
        title=N_("Rotation by ϑ about the axis along n through p (eq. 13)"),
        notebook="03-cost-and-transforms",
        scenario=SCENARIO,
        statement=lambda axis, theta, p: _(
            "the rotation by $\\vartheta = {theta}$ about the axis along "
            "$n = {axis}$ (all digits in `params`) through the point "
            "$p = {p}$. Give its 4×4 homogeneous matrix."
        ).format(theta=deg(theta), axis=vec(axis, 3), p=vec(p, 1)),
        tools=not_allowed(
            *rk_names("rotation_about_point", "screw_to_transform"),
            why=N_(
                "(13) is the exercise: build T from R and p yourself (rk.rodrigues and "
                "rk.homogeneous are fine), not with rk.rotation_about_point or "
                "rk.screw_to_transform."
            ),
        ),
        points=1,
    )
)
