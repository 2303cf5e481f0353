"""Screw parameters (axis, point on the axis, angle, translation) of a given rigid motion T
(03-cost-and-transforms)."""

from __future__ import annotations

from math import pi

import numpy as np

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import OPTIONS, not_allowed, offset, rk_names
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import bmatrix
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def screw_transform(axis, point, theta, d) -> tuple:
    """The motion T (4, 4) the student is given, of the screw (axis, point, ϑ, d)."""
    return variants.plain(rk.screw_to_transform(axis, point, theta, d))


def _draw(rng):
    axis = variants.unit_axis(rng)
    theta = variants.angle(rng, 20, 160, signed=False)
    shift = np.array([offset(rng) for _ in range(3)])
    n = np.asarray(axis)
    point = shift - (shift @ n) * n  # the point of the axis closest to the origin
    d = offset(rng, 0.3, 2.0)
    return {
        "axis": axis,
        "point": variants.plain(point),
        "theta": theta,
        "d": d,
        "T": screw_transform(axis, point, theta, d),
    }


_LECTURE = {"axis": (0.0, 0.0, 1.0), "point": (1.0, 0.0, 0.0), "theta": pi / 2, "d": 0.5}
SCENARIO = Scenario(
    "ex_screw",
    {**_LECTURE, "T": screw_transform(**_LECTURE)},
    _draw,
    families=lambda p: {
        "axis": sc.dominant_axis(p["axis"]),
        "theta": sc.angle_band(p["theta"], signed=False),
        "d": "d > 0" if p["d"] > 0 else "d < 0",
    },
)

ex_screw = register(
    Exercise(
        id="ex_screw",
        kind="screw",
        options=OPTIONS,
        title=N_("Screw parameters of T: (axis, point on the axis, angle, translation)"),
        notebook="03-cost-and-transforms",
        scenario=SCENARIO,
        statement=lambda axis, point, theta, d, T: _(
            "the rigid motion $T_s = {T}$ (all digits in `params`), a screw. Give "
            "(axis, point on the axis, angle in radians, translation along the axis)."
        ).format(T=bmatrix(T)),
        tools=not_allowed(
            *rk_names("screw_from_transform"),
            why=N_(
                "The screw's parameters are the exercise: find them from R and t "
                "(rk.axis_angle for R is fine), not with rk.screw_from_transform."
            ),
        ),
        points=1,
    )
)
