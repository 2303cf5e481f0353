"""The answer as plain data, so a trusted process can recompute the verdict without the kernel.

Every graded cell publishes ``{"exercise": id, "kind": kind, "version": VERSION, "answer": data}``
under the MIME type :data:`MIME` (see :mod:`rotkit.grading.notebook`). ``data`` is plain
JSON: for numeric kinds nested lists of floats (non-finite numbers as ``"nan"``, ``"inf"``,
``"-inf"``); for ``axis_angle`` ``[axis, angle]``; for ``screw`` ``[axis, point, angle,
translation]``; for ``symbolic`` the allow-listed tree of :mod:`rotkit.grading.exprtree`
(not ``srepr``, whose reading back needs ``eval``); for ``choice`` a sorted list of
normalised names; for ``function`` the inputs and the outputs of the student's function;
and an ``{"invalid": code, "message": ...}`` record for an answer that could not be read.

:func:`rotkit.grading.verdict.verdict` is the trusted side: it reads nothing but the data
and the catalog. Layer 5 of :mod:`rotkit.grading`, with :mod:`~rotkit.grading.notebook`.
"""

from __future__ import annotations

import json

from rotkit.grading.i18n import _
from rotkit.grading.kinds import kind
from rotkit.grading.plain_arrays import Invalid

MIME = "application/vnd.rotkit.answer+json"
VERSION = 1
#: Largest payload (characters of JSON) the trusted side reads.
MAX_PAYLOAD = 2_000_000


def serialize_answer(kind_name: str, answer, *, spec=None):
    """A student's answer as plain JSON data for its kind (:mod:`rotkit.grading.kinds`).

    Never raises and never trusts ``answer``. For kind ``function`` pass ``spec=`` (a
    :class:`rotkit.grading.function_answers.FunctionSpec`): the function is run.
    """
    return kind(kind_name).serialize(answer, spec)


def deserialize_answer(kind_name: str, data):
    """Plain data → Python values: a float64 array (numeric kinds), a tuple of arrays and
    floats (``axis_angle``, ``screw``), a SymPy object (``symbolic``), a set of names
    (``choice``), the records (``function``). Raises :class:`rotkit.grading.plain_arrays.Invalid`
    (with a Feedback code) for malformed data or an invalid record."""
    return kind(kind_name).deserialize(data)


def make_payload(exercise, data) -> dict:
    """The published payload for an exercise and the serialized answer ``data``."""
    payload = {"exercise": exercise.id, "kind": exercise.kind, "version": VERSION, "answer": data}
    try:
        json.dumps(payload, allow_nan=False)
    except (TypeError, ValueError):  # a bug of ours: publish an invalid record, never crash
        payload["answer"] = Invalid("not_numeric", _("the answer could not be recorded")).as_data()
    return payload


def blank_payload(exercise) -> dict:
    """The payload published when the checker itself failed: no answer recorded."""
    return {"exercise": exercise.id, "kind": exercise.kind, "version": VERSION, "answer": None}
