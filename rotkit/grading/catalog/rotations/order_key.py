"""The key of the inverse problem (:mod:`.order`): the right letters, and the wrong sets."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.rotations.common import LETTERS, decode
from rotkit.grading.catalog.rotations.order import (
    ORDER_KINDS,
    ex3_3_order,
    order_factors,
    order_matrix,
)
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _right(p) -> set:
    M = order_matrix(**p)
    return {
        LETTERS[i]
        for i, kind in enumerate(decode(p["labels"], ORDER_KINDS))
        if np.allclose(rk.rotation_from_factors(*order_factors(kind, p)), M, atol=1e-9)
    }


def _mistakes(**p):
    right = sorted(_right(p))
    wrong = sorted(set(LETTERS) - set(right))
    kinds = dict(zip(LETTERS, decode(p["labels"], ORDER_KINDS), strict=True))
    fixed_right = [x for x in right if kinds[x].startswith("fixed")]
    body_right = [x for x in right if kinds[x].startswith("body")]
    same_order = {x for x in LETTERS if kinds[x].endswith(kinds[fixed_right[0]][-2:])}
    return [
        Mistake(
            set(fixed_right),
            "wrong",
            N_(
                "One is missing: a sequence about the body's own axes (*axes liés au corps*) "
                "gives M too, with the turns in the reverse order (R = R₁R₂ about body axes)."
            ),
        ),
        Mistake(
            set(body_right),
            "wrong",
            N_(
                "One is missing: a sequence about fixed axes gives M too, with the turns in the "
                "reverse order (R = R₂R₁ about fixed axes)."
            ),
        ),
        Mistake(
            same_order,
            "wrong_order",
            N_(
                "The same turns in the same order do not give the same matrix about fixed and "
                "about body axes: about body axes the product reverses (R = R₁R₂ instead of "
                "R₂R₁)."
            ),
        ),
        Mistake(
            set(wrong),
            "inverse",
            N_(
                "These give M's turns in the other order: about fixed axes the last turn stands "
                "on the left, R = R₂R₁; about body axes the first, R = R₁R₂."
            ),
        ),
    ]


answer_key(
    ex3_3_order,
    expected=lambda **p: _right(p),
    mistakes=_mistakes,
    # exactly one fixed and one body description give M (no coincidence of the two turns)
    condition=lambda **p: len(_right(p)) == 2,
)
