"""Rotation autour d'axes liés au corps, with the hands: the student turns a frame with the
mouse (``rp.turnable_frame()``) to where three turns about body axes take it
(02-successive-rotations). Graded by the geodesic angle, within a few degrees.
"""

from __future__ import annotations

import math

from rotkit.grading import variants
from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import PRODUCT_BY_HAND
from rotkit.grading.catalog.rotations.predict import three_axes, three_turns_text, turns_3
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def _draw(rng):
    axes = three_axes(rng)
    # angles a hand can set: 30° to 100°, not multiples of 45°
    return {
        "first": axes[0],
        "alpha": variants.angle(rng, 30, 100),
        "second": axes[1],
        "beta": variants.angle(rng, 30, 100),
        "third": axes[2],
        "gamma": variants.angle(rng, 30, 100),
    }


LECTURE = {
    "first": "z",
    "alpha": math.radians(60),
    "second": "x",
    "beta": math.radians(40),
    "third": "y",
    "gamma": math.radians(-70),
}
SCENARIO = Scenario(
    "ex3_3_turn_frame",
    LECTURE,
    _draw,
    families=lambda p: {"axes": p["first"] + p["second"] + p["third"]},
)

ex3_3_turn_frame = register(
    Exercise(
        id="ex3_3_turn_frame",
        kind="frame",
        title=N_("Rotation autour d'axes liés au corps: turn the frame by hand"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        options={"within": math.radians(3.0)},
        statement=lambda **p: _(
            "the turns {turns}. Turn the frame `frame` with the mouse to where these turns "
            "take the body (within 3°)."
        ).format(turns=three_turns_text(turns_3(**p), "body")),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)
