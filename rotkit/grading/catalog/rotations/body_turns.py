"""Exercice 3.3: the turns of 3.2 about the body's own axes, R = R_1 R_2 ⋯ R_n
(02-successive-rotations). cas a: α about the first axis, then β about the body's new second
axis; cas b: the turns in the other order."""

from __future__ import annotations

from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import PRODUCT_BY_HAND
from rotkit.grading.catalog.rotations.two_turns import (
    TWO_TURNS,
    draw_two_turns,
    turns_a,
    turns_b,
    two_turns_families,
    two_turns_text,
)
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

SCENARIO = Scenario(
    "ex3_3a",
    TWO_TURNS,
    draw_two_turns,
    families=two_turns_families,
)

ex3_3a = register(
    Exercise(
        id="ex3_3a",
        kind="matrix",
        title=N_("Exercice 3.3 cas a: two turns about body axes"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        options={"frame": "body"},
        statement=lambda **p: _("cas a: {turns}. Give `R_body_a`.").format(
            turns=two_turns_text(turns_a(**p), "body")
        ),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)
ex3_3b = register(
    Exercise(
        id="ex3_3b",
        kind="matrix",
        title=N_("Exercice 3.3 cas b: the same turns about body axes, in the other order"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        options={"frame": "body"},
        statement=lambda **p: _(
            "cas b: the same two turns in the other order, {turns}. Give `R_body_b`."
        ).format(turns=two_turns_text(turns_b(**p), "body")),
        tools=PRODUCT_BY_HAND,
        points=1,
    )
)
