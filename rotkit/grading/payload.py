"""The answer as plain data, so a trusted process can recompute the verdict without the kernel.

Every graded cell publishes ``{"exercise": id, "kind": kind, "version": 1, "answer": data}``
under the MIME type :data:`MIME` (see :mod:`rotkit.grading.notebook`). ``data`` is plain
JSON: for numeric kinds nested lists of floats (non-finite numbers as ``"nan"``, ``"inf"``,
``"-inf"``); for ``axis_angle`` ``[axis, angle]``; for ``screw`` ``[axis, point, angle,
translation]``; for ``symbolic`` the allow-listed tree of :mod:`rotkit.grading.symbolic`
(not ``srepr``, whose reading back needs ``eval``); for ``choice`` a sorted list of
normalised names; for ``function`` the inputs and the outputs of the student's function;
and an ``{"invalid": code, "message": ...}`` record for an answer that could not be read.

:func:`verdict` is the trusted side: it reads nothing but the data and the catalog.
"""

from __future__ import annotations

import json

from rotkit.grading.coerce import Invalid, as_array, as_parts, shape_of, to_plain
from rotkit.grading.feedback import Feedback, fail

MIME = "application/vnd.rotkit.answer+json"
VERSION = 1
#: Largest payload (characters of JSON) the trusted side reads.
MAX_PAYLOAD = 2_000_000

_NUMERIC = {"matrix", "quaternion", "transform", "vector", "number", "axis_angle", "screw"}


def serialize_answer(kind: str, answer, **options):
    """A student's answer as plain JSON data for ``kind`` (see the module docstring).

    Never raises and never trusts ``answer``: containers are read with the base classes'
    own methods and every number goes through ``float``. For kind ``function`` pass
    ``spec=`` (a :class:`rotkit.grading.functions.FunctionSpec`): the function is run.
    """
    if kind in _NUMERIC:
        return to_plain(answer)
    if kind == "symbolic":
        from rotkit.grading.symbolic import to_tree

        return to_tree(answer)
    if kind == "choice":
        from rotkit.grading.checks import choice_plain

        return choice_plain(answer)
    if kind == "function":
        from rotkit.grading.functions import run_function

        return run_function(options["spec"], answer)
    raise ValueError(f"unknown kind {kind!r}")


def deserialize_answer(kind: str, data):
    """Plain data → Python values: a float64 array (numeric kinds), a tuple of arrays and
    floats (``axis_angle``, ``screw``), a SymPy object (``symbolic``), a set of names
    (``choice``), the records (``function``). Raises :class:`rotkit.grading.coerce.Invalid`
    (with a Feedback code) for malformed data or an invalid record."""
    if kind in ("matrix", "quaternion", "transform", "vector", "number"):
        return as_array(data, shape_of(data), finite=False)
    if kind == "axis_angle":
        axis, angle = as_parts(data, 2)
        return as_array(axis, (3,), finite=False), float(as_array(angle, (), finite=False))
    if kind == "screw":
        axis, point, angle, d = as_parts(data, 4)
        return (
            as_array(axis, (3,), finite=False),
            as_array(point, (3,), finite=False),
            float(as_array(angle, (), finite=False)),
            float(as_array(d, (), finite=False)),
        )
    if kind == "symbolic":
        from rotkit.grading.symbolic import from_tree

        return from_tree(data)
    if kind == "choice":
        if type(data) is not list or not all(type(x) is str for x in data):
            raise Invalid("wrong_shape", "a choice is a list of names")
        return set(data)
    if kind == "function":
        if type(data) is not dict:
            raise Invalid("wrong_shape", "malformed function records")
        return data
    raise ValueError(f"unknown kind {kind!r}")


def make_payload(exercise, data) -> dict:
    """The published payload for an exercise and the serialized answer ``data``."""
    payload = {"exercise": exercise.id, "kind": exercise.kind, "version": VERSION, "answer": data}
    try:
        json.dumps(payload, allow_nan=False)
    except (TypeError, ValueError):  # a bug of ours: publish an invalid record, never crash
        payload["answer"] = Invalid("not_numeric", "the answer could not be recorded").as_data()
    return payload


def verdict(exercise_id: str, payload, params=None) -> Feedback:
    """The Feedback for a published payload, recomputed from data alone (the trusted side).

    ``payload``: the dict published by ``grade`` (or its JSON text). ``params``: the
    exercise's parameters for this student (defaults if None). Points are filled in.
    """
    from rotkit.grading.exercises import get

    try:
        exercise = get(exercise_id)
    except KeyError as error:
        return fail("error", str(error))
    if isinstance(payload, str):
        if len(payload) > MAX_PAYLOAD:
            return fail("error", "The payload is too large.").with_points(exercise.points)
        try:
            payload = json.loads(payload)
        except (ValueError, RecursionError):
            return fail("error", "The payload is not JSON.").with_points(exercise.points)
    if (
        type(payload) is not dict
        or payload.get("exercise") != exercise_id
        or payload.get("kind") != exercise.kind
        or "answer" not in payload
    ):
        return fail("error", "The payload is not an answer to this exercise.").with_points(
            exercise.points
        )
    try:
        feedback = exercise.check_data(payload["answer"], params)
    except Exception as error:  # noqa: BLE001 - malformed data must give a verdict, not a crash
        feedback = fail("error", f"The answer could not be checked ({type(error).__name__}).")
    return feedback.with_points(exercise.points)
