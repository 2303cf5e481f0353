"""Exercice 3.3, predict the frame: which of four drawn end frames is right?
(02-successive-rotations)

Three turns about fixed axes; the candidates: the right end frame, the turns about body axes
instead (R1 R2 R3), the first two turns swapped (R3 R1 R2), one turn with its sign wrong. The
candidates are the question's own data (``data("ex3_3_predict")["frames"]``, drawn below the
statement); which one is right is the key's.
"""

from __future__ import annotations

from math import pi

import rotkit as rk
from rotkit.grading import variants
from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import BY_REASONING, LETTERS, decode, shuffled
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

#: The candidates of "predict the frame", and what picking a wrong one means.
PREDICT_KINDS = ("right", "body", "order", "sign")
THREE_TURNS = {
    "first": "z",
    "alpha": pi / 2,
    "second": "y",
    "beta": pi / 2,
    "third": "x",
    "gamma": pi / 2,
    "labels": "0123",
    "sign_turn": 2,
}


def turns_3(first, alpha, second, beta, third, gamma, **_):
    """Three turns in the order performed."""
    return [(first, alpha), (second, beta), (third, gamma)]


def candidates(**p) -> dict:
    """Letter → the 3×3 end frame of each candidate of "predict the frame" (composed by
    :func:`rotkit.rotation_from_factors`), in the student's order of letters."""
    turns = turns_3(**p)
    wrong_sign = list(turns)
    k = p["sign_turn"]
    wrong_sign[k] = (turns[k][0], -turns[k][1])
    frames = {
        "right": rk.rotation_from_factors(turns, "fixed"),
        "body": rk.rotation_from_factors(turns, "body"),
        "order": rk.rotation_from_factors([turns[1], turns[0], turns[2]], "fixed"),
        "sign": rk.rotation_from_factors(wrong_sign, "fixed"),
    }
    kinds = decode(p["labels"], PREDICT_KINDS)
    return {letter: frames[kind] for letter, kind in zip(LETTERS, kinds, strict=True)}


def three_axes(rng) -> list[str]:
    """Three axes, no two in a row the same."""
    axes = [rng.choice("xyz")]
    for _turn in range(2):
        axes.append(rng.choice([a for a in "xyz" if a != axes[-1]]))
    return axes


def _draw(rng):
    axes = three_axes(rng)
    return {
        "first": axes[0],
        "alpha": variants.angle(rng, 30, 120),
        "second": axes[1],
        "beta": variants.angle(rng, 30, 120),
        "third": axes[2],
        "gamma": variants.angle(rng, 30, 120),
        "labels": shuffled(rng),
        "sign_turn": rng.randrange(3),
    }


def three_turns_text(turns, frame="fixed"):
    """Three turns in words, about fixed or body axes."""
    (a1, t1), (a2, t2), (a3, t3) = turns
    if frame == "fixed":
        text = _(
            "{angle1} about ${axis1}$, then {angle2} about the fixed ${axis2}$, "
            "then {angle3} about the fixed ${axis3}$"
        )
    else:
        text = _(
            "{angle1} about ${axis1}$, then {angle2} about the body's new ${axis2}'$, "
            "then {angle3} about the body's ${axis3}''$ (*axes liés au corps*)"
        )
    return text.format(angle1=deg(t1), axis1=a1, angle2=deg(t2), axis2=a2, angle3=deg(t3), axis3=a3)


SCENARIO = Scenario(
    "ex3_3_predict",
    THREE_TURNS,
    _draw,
    families=lambda p: {
        "axes": p["first"] + p["second"] + p["third"],
        "sign_turn": f"turn {p['sign_turn'] + 1}",
    },
)

ex3_3_predict = register(
    Exercise(
        id="ex3_3_predict",
        kind="choice",
        title=N_("Exercice 3.3: predict the end frame of three turns about fixed axes"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        options={"choices": LETTERS, "shuffled": True},
        statement=lambda **p: _(
            "the turns {turns} (fixed axes of the *repère*). Which of the frames A, B, C, D "
            'drawn below is the end frame? Answer one letter, e.g. `{{"A"}}`.'
        ).format(turns=three_turns_text(turns_3(**p))),
        data=lambda **p: {"frames": candidates(**p)},
        tools=BY_REASONING,
        points=1,
    )
)
