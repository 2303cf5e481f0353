"""Rotating a vector with a quaternion: {0, v'} = Q {0, v} Q*, two products (11g)
(02-combined-rotations)."""

from __future__ import annotations

from math import pi

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import OPTIONS, not_allowed, quaternion, rk_names
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def _draw(rng):
    q = quaternion(variants.unit_axis(rng), variants.angle(rng, 20, 160, signed=False))
    v = tuple(float(rng.choice((-1, 1)) * rng.randint(1, 4)) for _ in range(3))
    return {"q": variants.plain(q), "v": v}


SCENARIO = Scenario(
    "ex_quat_rotate_vector",
    {"q": variants.plain(quaternion([1, 1, 1], 2 * pi / 3)), "v": (1.0, 2.0, 3.0)},
    _draw,
    families=lambda p: {
        "axis": sc.dominant_axis(p["q"][1:]),
        "angle": sc.angle_band(sc.quaternion_angle(p["q"]), signed=False),
    },
)

ex_quat_rotate_vector = register(
    Exercise(
        id="ex_quat_rotate_vector",
        kind="vector",
        options=OPTIONS,
        title=N_("The vector Q {0, v} Q* (two products (11g))"),
        notebook="02-combined-rotations",
        scenario=SCENARIO,
        statement=lambda q, v: _(
            "$Q = {q}$ (scalar first; all digits in `params`) and $v = {v}$. Give the rotated "
            "vector $v'$ of $\\{{0, v'\\}} = Q\\,\\{{0, v\\}}\\,Q^*$ (3 numbers)."
        ).format(q=vec(q, 4), v=vec(v, 1)),
        tools=not_allowed(
            *rk_names(
                "quat_rotate",
                "quat_to_matrix",
                "quat_to_axis_angle",
                "rodrigues",
                "axis_angle",
                "so3_exp",
            ),
            why=N_(
                "This exercise is the two products Q {0, v} Q* (11g): rk.quat_multiply, "
                "rk.quat_conjugate or your own product, not rk.quat_rotate or a matrix."
            ),
        ),
        points=1,
    )
)
