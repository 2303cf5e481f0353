"""Transformation passive: R_p (V2 = R_p V1) for {2} = {1} turned about one of its axes
(01-direction-cosines)."""

from __future__ import annotations

from math import pi

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import GRADING_INSIDES, OTHER_LIBRARIES
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

# about z, the default axis
SCENARIO = Scenario(
    "ex_passive",
    {"angle": pi / 6},
    lambda rng: {"axis": rng.choice("xyz"), "angle": variants.angle(rng, 20, 70)},
    families=lambda p: {
        "axis": p.get("axis", "z"),
        "angle": sc.angle_band(p["angle"], (0, 45, 90)),
    },
)

ex_passive = register(
    Exercise(
        id="ex_passive",
        kind="matrix",
        title=N_("Transformation passive: R_p (V2 = R_p V1) for {2} = {1} turned about one axis"),
        notebook="01-direction-cosines",
        scenario=SCENARIO,
        statement=lambda angle, axis="z": _(
            "frame (*repère*) {{2}} is frame {{1}} turned by **{angle} about ${axis}_1$**. "
            "Give $R_p$, the matrix with $V_2 = R_p\\,V_1$."
        ).format(angle=deg(angle), axis=axis),
        tools=Tools(
            ("rotkit.dcm_from_frames", "rotkit.sym.dcm", "rotkit.sym.dcm_passive")
            + OTHER_LIBRARIES
            + GRADING_INSIDES,
            N_(
                "This exercise asks for R_p from an elementary rotation (rk.rot_x / rk.rot_y / "
                "rk.rot_z, transposed or not): not dcm_from_frames or dcm_passive."
            ),
        ),
        points=1,
    )
)
