"""The inverse problem: which sequences (fixed or body axes, which first) give a matrix M?
(02-successive-rotations)

Four descriptions of the same two turns; M is the product of one of them (given to the
student, with the four options as data: ``data("ex3_3_order")["options"]``). The right set
is always one fixed and one body description (body axes = fixed axes in the reverse order).
"""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading import variants
from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import BY_REASONING, LETTERS, decode, shuffled
from rotkit.grading.catalog.rotations.two_turns import SCENARIO as TWO_TURNS_SCENARIO
from rotkit.grading.catalog.rotations.two_turns import TWO_TURNS, turns_a, turns_b, two_turns_text
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import bmatrix
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

ORDER_KINDS = ("fixed_ab", "fixed_ba", "body_ab", "body_ba")
#: the description → the (order of the turns, frame) it composes
_ORDER_OF = {
    "fixed_ab": ("ab", "fixed"),
    "fixed_ba": ("ba", "fixed"),
    "body_ab": ("ab", "body"),
    "body_ba": ("ba", "body"),
}


def order_factors(kind, p):
    """(turns in the order performed, frame) of the description ``kind``."""
    order, frame = _ORDER_OF[kind]
    return (turns_a(**p) if order == "ab" else turns_b(**p)), frame


def order_matrix(**p) -> np.ndarray:
    """M of the inverse problem: the rotation made by the description ``truth``."""
    factors, frame = order_factors(ORDER_KINDS[p["truth"]], p)
    return rk.rotation_from_factors(factors, frame)


def options(**p) -> dict:
    """Letter → (turns in the order performed, "fixed" or "body"): the options of the
    inverse problem as data (what the statement lists)."""
    kinds = decode(p["labels"], ORDER_KINDS)
    return {LETTERS[i]: order_factors(kind, p) for i, kind in enumerate(kinds)}


def _draw(rng):
    # the turns are a well-posed draw of 3.2's (every exercise of that scenario checked)
    p = TWO_TURNS_SCENARIO.draw_params(rng)
    p = {**p, "truth": rng.randrange(4), "labels": shuffled(rng)}
    return {**p, "M": variants.plain(order_matrix(**p))}


def _statement(**p):
    lines = "; ".join(
        _("**{letter}**: {sequence}").format(
            letter=LETTERS[i], sequence=two_turns_text(*order_factors(kind, p))
        )
        for i, kind in enumerate(decode(p["labels"], ORDER_KINDS))
    )
    return _(
        'the matrix $M = {matrix}$ (`params("ex3_3_order")["M"]`). Which of these sequences '
        "turn the frame by $M$? {options}. Answer the set of all the right letters, e.g. "
        '`{{"A", "C"}}`.'
    ).format(matrix=bmatrix(order_matrix(**p)), options=lines)


_LECTURE = {**TWO_TURNS, "truth": 0, "labels": "0123"}
SCENARIO = Scenario(
    "ex3_3_order",
    {**_LECTURE, "M": variants.plain(order_matrix(**_LECTURE))},
    _draw,
    families=lambda p: {"truth": ORDER_KINDS[p["truth"]], "axes": p["first"] + p["second"]},
)

ex3_3_order = register(
    Exercise(
        id="ex3_3_order",
        kind="choice",
        title=N_("Rotation autour d'axes liés au corps: which orders give this matrix?"),
        notebook="02-successive-rotations",
        scenario=SCENARIO,
        options={"choices": LETTERS, "shuffled": True},
        statement=_statement,
        data=lambda **p: {"options": options(**p)},
        tools=BY_REASONING,
        points=1,
    )
)
