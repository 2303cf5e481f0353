"""The key of the products of imaginary units (:mod:`.unit_products`): the products, and the
student who lets the units commute."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.unit_products import (
    ex_unit_products,
    unit_product_factors,
)
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _fold(multiply, factors) -> np.ndarray:
    out = factors[0]
    for f in factors[1:]:
        out = multiply(out, f)
    return out


def _commuting_multiply(a, b) -> np.ndarray:
    """The product of a student who lets the units commute: ij = ji = k, jk = kj = i,
    ki = ik = j, squares −1."""
    out = np.zeros(4)
    for p in range(4):
        for q in range(4):
            c = a[p] * b[q]
            if not c:
                continue
            if p == 0 or q == 0:
                out[p + q] += c
            elif p == q:
                out[0] -= c
            else:
                out[6 - p - q] += c
    return out


def products_of(products, multiply=rk.quat_multiply) -> np.ndarray:
    """The products (4, 4), one row per product, made with ``multiply``."""
    return np.array([_fold(multiply, unit_product_factors(label)) for label in products])


_COMMUTE = N_(
    "These are the products as if the units commuted: they do not, ij = k but ji = −k "
    "(11e, non-commutativity). Keep every factor in its place."
)


def _mistakes(products):
    return [
        Mistake(products_of(products, _commuting_multiply), "wrong", _COMMUTE),
        Mistake(
            products_of(products, lambda a, b: rk.quat_multiply(b, a)), "wrong_order", _COMMUTE
        ),
        Mistake(-products_of(products), "wrong", N_("Every sign is wrong.")),
    ]


def _four_values(products) -> bool:
    """The four products differ (a row that repeats another could be guessed from it)."""
    return len({tuple(r) for r in np.round(products_of(products), 9)}) == 4


answer_key(
    ex_unit_products,
    expected=lambda products: products_of(products),
    mistakes=_mistakes,
    condition=_four_values,
)
