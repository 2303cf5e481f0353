"""Exercises defined in one call for the tests (public part and key together); the catalog
keeps the two apart (``rotkit/grading/catalog/``)."""

from __future__ import annotations

from rotkit.grading.exercises import Exercise, answer_key
from rotkit.grading.scenario import Scenario


def define(*, id, kind, params=None, draw=None, expected=None, factors=None, mistakes=None,
           function=None, condition=None, **public) -> Exercise:  # fmt: skip
    """An exercise on a scenario of its own, with its key attached."""
    exercise = Exercise(id=id, kind=kind, scenario=Scenario(id, params, draw), **public)
    return answer_key(
        exercise,
        expected=expected,
        factors=factors,
        mistakes=mistakes,
        function=function,
        condition=condition,
    )
