"""Quaternion of the rotation by ϑ about w, an axis not of unit length (11b') (01-quaternions).

The lecture's numbers: 120° about (1, 1, 1).
"""

from __future__ import annotations

from math import pi

import numpy as np

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import CONVERTERS, OPTIONS, not_converter
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg, vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def usable_axis(w) -> bool:
    """w, printed to one decimal, is well off the coordinate planes and clearly not of unit
    length (so that forgetting to normalise it shows)."""
    return min(abs(c) for c in w) >= 0.3 and abs(np.linalg.norm(w) - 1) > 0.3


def _draw(rng):
    u = variants.unit_axis(rng)
    scale = rng.uniform(1.5, 3.0)
    w = tuple(round(scale * c, 1) for c in u)
    if not usable_axis(w):
        # the key's condition refuses this candidate; ϑ is not drawn for it (the pinned draws)
        return {"w": w}
    return {"w": w, "theta": variants.angle(rng)}


SCENARIO = Scenario(
    "ex_quat_axis_angle",
    {"w": (1.0, 1.0, 1.0), "theta": 2 * pi / 3},
    _draw,
    families=lambda p: {"axis": sc.dominant_axis(p["w"]), "theta": sc.angle_band(p["theta"])},
)

ex_quat_axis_angle = register(
    Exercise(
        id="ex_quat_axis_angle",
        kind="quaternion",
        options=OPTIONS,
        title=N_("Quaternion of the rotation by ϑ about w (11b')"),
        notebook="01-quaternions",
        scenario=SCENARIO,
        statement=lambda w, theta: _(
            "the rotation by $\\vartheta = {theta}$ about the axis along $w = {w}$ (not of unit "
            "length). Give its quaternion, scalar first."
        ).format(theta=deg(theta), w=vec(w, 1)),
        tools=not_converter("rk.quat_from_axis_angle", *CONVERTERS),
        points=1,
    )
)
