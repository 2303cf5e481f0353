"""Rotation autour d'axes liés au corps: three turns about body axes (02-successive-rotations)."""

from __future__ import annotations

from rotkit.grading import variants
from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import PRODUCT_BY_HAND
from rotkit.grading.catalog.rotations.predict import (
    THREE_TURNS,
    three_axes,
    three_turns_text,
    turns_3,
)
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def _draw(rng):
    axes = three_axes(rng)
    return {
        "first": axes[0],
        "alpha": variants.angle(rng),
        "second": axes[1],
        "beta": variants.angle(rng),
        "third": axes[2],
        "gamma": variants.angle(rng),
    }


THREE_BODY = {k: THREE_TURNS[k] for k in ("first", "alpha", "second", "beta", "third", "gamma")}
SCENARIO = Scenario(
    "ex3_3_three",
    THREE_BODY,
    _draw,
    families=lambda p: {"axes": p["first"] + p["second"] + p["third"]},
)

ex3_3_three = register(
    Exercise(
        id="ex3_3_three",
        kind="matrix",
        title=N_("Rotation autour d'axes liés au corps: three turns about body axes"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        options={"frame": "body"},
        statement=lambda **p: _(
            "the turns {turns}. Give `R_three`, the matrix of the whole motion."
        ).format(turns=three_turns_text(turns_3(**p), "body")),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)
