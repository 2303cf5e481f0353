"""Parties imaginaires (11e): products of the imaginary units, worked out from Hamilton's
rules (01-quaternions).

Each student gets two products of three units and two products of two sums; the lecture's
k·j·i and (i + j)·(i − j) are the worked example. The factors of each product (each a
quaternion, scalar first) are the question's own data (``data("ex_unit_products")["factors"]``,
product as printed → its factors), for the student's own NumPy code.
"""

from __future__ import annotations

import re

import numpy as np

from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import OPTIONS, not_allowed, rk_names
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

#: The lecture's products (the worked example), scalar first.
UNIT_PRODUCTS = ("j·i", "i·k", "k·j·i", "(i + j)·(i − j)")
#: How the rows of a products answer are named in a diagnosis (the products are drawn).
PRODUCT_ROWS = (
    N_("the 1st product"),
    N_("the 2nd product"),
    N_("the 3rd product"),
    N_("the 4th product"),
)

_TERM = re.compile(r"([+−-]?)\s*([1ijk])")


def _unit(name: str) -> np.ndarray:
    return np.eye(4)["1ijk".index(name)]


def unit_product_factors(label: str) -> list[np.ndarray]:
    """The factors of a product such as ``"(i + j)·(i − j)"``, each a quaternion (4,),
    scalar first: ``[array([0, 1, 1, 0]), array([0, 1, -1, 0])]``."""
    factors = []
    for text in label.split("·"):
        q = np.zeros(4)
        for sign, name in _TERM.findall(text.strip().strip("()")):
            q += (-1.0 if sign in ("−", "-") else 1.0) * _unit(name)
        factors.append(q)
    return factors


def _triples() -> list[str]:
    units = "ijk"
    triples = [f"{a}·{b}·{c}" for a in units for b in units for c in units]
    triples.remove("i·j·k")  # printed in the notebook
    triples.remove("k·j·i")  # the lecture's worked example
    return triples


def _sums() -> list[str]:
    units = "ijk"
    sums = [
        f"({a} {s} {b})·({c} {t} {d})"
        for a in units
        for b in units
        for c in units
        for d in units
        if a != b and c != d
        for s in "+−"
        for t in "+−"
    ]
    sums.remove("(i + j)·(i − j)")  # the lecture's worked example
    return sums


TRIPLES, SUMS = _triples(), _sums()


def _draw(rng):
    # four products whose values differ (the key's condition)
    return {"products": tuple(rng.sample(TRIPLES, 2) + rng.sample(SUMS, 2))}


def _statement(products) -> str:
    latex = [p.replace("·", r" \cdot ").replace("−", "-") for p in products]
    items = "; ".join(f"{n + 1}. ${p}$" for n, p in enumerate(latex))
    return _("the products {items}, in this order, one row (λ0, λ1, λ2, λ3) each.").format(
        items=items
    )


SCENARIO = Scenario(
    "ex_unit_products",
    {"products": UNIT_PRODUCTS},
    _draw,
    families=lambda p: {
        "triples": f"{sum(len(set(t.split('·'))) < 3 for t in p['products'][:2])} with a repeat"
    },
)

ex_unit_products = register(
    Exercise(
        id="ex_unit_products",
        kind="vector",
        title=N_("Products of imaginary units (11e)"),
        notebook="01-quaternions",
        scenario=SCENARIO,
        options={**OPTIONS, "rows": PRODUCT_ROWS},
        statement=_statement,
        data=lambda products: {
            "factors": {label: variants.plain(unit_product_factors(label)) for label in products}
        },
        tools=not_allowed(
            *rk_names("quat_multiply", "quat_conjugate", "quat_rotate"),
            why=N_(
                "These products are to be worked out from Hamilton's rules (11e), "
                "associativity and distributivity, by hand or with your own NumPy code: not "
                "with rk.quat_multiply, rotkit.sym's unit table or SymPy's Quaternion."
            ),
        ),
        points=1,
    )
)
