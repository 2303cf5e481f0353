"""Transitional: an exercise defined the old way (one call, key and public part together),
until its assignment is laid out as scenarios. To be deleted with the last user."""

from __future__ import annotations

from rotkit.grading.exercises import Exercise, answer_key
from rotkit.grading.scenario import Scenario

_SCENARIOS: dict[str, Scenario] = {}


def legacy_exercise(
    *,
    id,
    kind,
    expected=None,
    params=None,
    factors=None,
    points=1.0,
    title="",
    options=None,
    draw=None,
    function=None,
    mistakes=None,
    statement=None,
    tools=None,
    same_numbers_as="",
    notebook="",
    generic=True,
):
    seed = same_numbers_as or id
    scenario = _SCENARIOS.get(seed)
    if scenario is None or not same_numbers_as:
        scenario = Scenario(seed, params or {}, draw)
        _SCENARIOS[seed] = scenario
    exercise = Exercise(
        id=id,
        kind=kind,
        points=points,
        title=title,
        notebook=notebook,
        scenario=scenario,
        statement=statement,
        tools=tools,
        options=dict(options or {}),
    )
    return answer_key(
        exercise,
        expected=expected,
        factors=factors,
        mistakes=mistakes,
        function=function,
        generic=generic,
    )
