"""Effort de calcul: rotating m vectors with a matrix, v' = R v, (multiplications, additions)
(03-cost-and-transforms)."""

from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import COUNT_RULE, OPTIONS
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

ex_ops_rotate_vector = register(
    Exercise(
        id="ex_ops_rotate_vector",
        kind="vector",
        options=OPTIONS,
        title=N_("Rotating m vectors with a matrix, R v: (multiplications, additions)"),
        notebook="03-cost-and-transforms",
        scenario=Scenario(
            "ex_ops_rotate_vector",
            {"m": 1},
            lambda rng: {"m": rng.randint(2, 12)},
            families=lambda p: {"m": "2–6" if p["m"] <= 6 else "7–12"},
        ),
        statement=lambda m: _(
            "rotating $m = {m}$ vectors with one 3×3 matrix, $v' = R\\,v$ for each (general "
            "entries): (multiplications, additions) in all."
        ).format(m=m),
        tools=COUNT_RULE,
        points=1,
    )
)
