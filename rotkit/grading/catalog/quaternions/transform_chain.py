"""A chain of three frames {0}, {1}, {2}: ¹T₂ from the poses ⁰T₁ and ⁰T₂
(03-cost-and-transforms)."""

from __future__ import annotations

from math import pi

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import (
    OPTIONS,
    not_allowed,
    random_transform,
    rk_names,
)
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import bmatrix
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

SCENARIO = Scenario(
    "ex_transform_chain",
    {
        "T01": variants.plain(rk.homogeneous(rk.rot_z(pi / 2), [1.0, 0.0, 0.0])),
        "T02": variants.plain(rk.homogeneous(rk.rot_x(pi / 2), [1.0, 2.0, 0.0])),
    },
    lambda rng: {
        "T01": variants.plain(random_transform(rng)),
        "T02": variants.plain(random_transform(rng)),
    },
    families=lambda p: {
        "T01": sc.angle_band(sc.rotation_angle(p["T01"]), signed=False),
        "T02": sc.angle_band(sc.rotation_angle(p["T02"]), signed=False),
    },
)

ex_transform_chain = register(
    Exercise(
        id="ex_transform_chain",
        kind="transform",
        options=OPTIONS,
        title=N_("A chain of three frames: ¹T₂ from ⁰T₁ and ⁰T₂"),
        notebook="03-cost-and-transforms",
        scenario=SCENARIO,
        statement=lambda T01, T02: _(
            "the pose of frame {{1}} in {{0}}, ${{}}^0T_1 = {T01}$, and of frame {{2}} "
            "in {{0}}, ${{}}^0T_2 = {T02}$ (all digits in `params`). Give "
            "${{}}^1T_2$, the pose of {{2}} in {{1}}."
        ).format(T01=bmatrix(T01), T02=bmatrix(T02)),
        tools=not_allowed(
            *rk_names("screw_from_transform", "screw_to_transform"),
            why=N_(
                "Chain the transforms yourself (NumPy, np.linalg.inv allowed): not a transform "
                "manager of pytransform3d or transforms3d."
            ),
        ),
        points=1,
    )
)
