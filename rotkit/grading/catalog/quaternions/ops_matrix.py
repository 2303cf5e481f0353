"""Effort de calcul: composing k rotations as 3×3 matrices, (multiplications, additions)
(03-cost-and-transforms)."""

from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import (
    COUNT_RULE,
    OPTIONS,
    chain_statement,
    draw_chain,
)
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_
from rotkit.grading.scenario import Scenario

ex_ops_matrix = register(
    Exercise(
        id="ex_ops_matrix",
        kind="vector",
        options=OPTIONS,
        title=N_("Composing k rotations as matrices: (multiplications, additions)"),
        notebook="03-cost-and-transforms",
        scenario=Scenario(
            "ex_ops_matrix",
            {"k": 2},
            draw_chain,
            families=lambda p: {"k": "3–5" if p["k"] <= 5 else "6–9"},
        ),
        statement=chain_statement(N_("3×3 matrices, $R_k \\cdots R_2 R_1$")),
        tools=COUNT_RULE,
        points=1,
    )
)
