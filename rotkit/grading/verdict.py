"""The verdict: a graded cell's published payload, judged on the trusted side (layer 6).

:func:`verdict` reads nothing but the payload's plain data and the catalog, so a grader
process can recompute every grade without the student's kernel.
"""

from __future__ import annotations

import json

from rotkit.grading import classmates, variants
from rotkit.grading.catalog import get
from rotkit.grading.feedback import Feedback, fail
from rotkit.grading.i18n import _
from rotkit.grading.payload import MAX_PAYLOAD


def verdict(
    exercise_id: str, payload, params=None, *, student=None, salt=None, others=()
) -> Feedback:
    """The Feedback for a published payload, recomputed from data alone (the trusted side).

    ``payload``: the dict published by ``grade`` (or its JSON text). Whose variant: the
    ``params`` given, or those of ``student`` under ``salt`` (recomputed here, never read
    from the payload), or the defaults. ``others``: other students' ids, whose variants are
    tried (with the lecture's numbers) on a wrong answer, for ``other_variant``. Points are
    filled in.

    Cost: a right answer is checked once, against the student's own numbers. Only a wrong
    one is compared with other variants, the lecture's then the classmates', and only with
    those the index of :mod:`rotkit.grading.classmates` finds it may be right for (built on
    the exercise's first wrong answer, once per process and class), each confirmed by the
    exact check: the cost of a verdict does not grow with the class.
    """
    try:
        exercise = get(exercise_id)
    except KeyError as error:
        return fail("error", str(error))
    if isinstance(payload, str):
        if len(payload) > MAX_PAYLOAD:
            return fail("error", _("The payload is too large.")).with_points(exercise.points)
        try:
            payload = json.loads(payload)
        except (ValueError, RecursionError):
            return fail("error", _("The payload is not JSON.")).with_points(exercise.points)
    if (
        type(payload) is not dict
        or payload.get("exercise") != exercise_id
        or payload.get("kind") != exercise.kind
        or "answer" not in payload
    ):
        return fail("error", _("The payload is not an answer to this exercise.")).with_points(
            exercise.points
        )
    salt = salt or variants.DEFAULT_SALT
    if params is None and student is not None:
        params = exercise.params_for(student, salt)
    alternatives = ()
    if exercise.draw is not None:
        alternatives = _other_variants(exercise, payload["answer"], student, salt, others)
    try:
        feedback = exercise.judge(payload["answer"], params, alternatives)
    except Exception as error:  # noqa: BLE001 - malformed data must give a verdict, not a crash
        feedback = fail(
            "error",
            _("The answer could not be checked ({error}).").format(error=type(error).__name__),
        )
    return feedback.with_points(exercise.points)


def _other_variants(exercise, data, student, salt, others):
    """The ``(label, params)`` alternatives :meth:`Exercise.judge` tries on a wrong answer,
    made as it asks for them (a right answer asks for none): the lecture's numbers, then the
    classmates, each only if the index finds ``data`` may be right for it."""
    found = classmates.index_for(exercise, salt, others).candidates(data)
    if found.lecture:
        yield _("the lecture's numbers"), dict(exercise.params)
    label = _("another student's numbers")
    for other in found.classmates:
        if other != student:
            yield label, exercise.params_for(other, salt)
