"""Plain data into arrays, and the error every reader raises (layer 0 of :mod:`rotkit.grading`).

Reading an answer takes two steps, kept apart so that a trusted process can run the second
one alone:

1. :func:`rotkit.grading.student_objects.to_plain` walks the student's object (never trusting it)
   and returns plain JSON data, or an ``{"invalid": code, "message": ...}`` record.
2. :func:`as_array` checks plain data (from step 1 or from a JSON payload) and returns a
   float64 array of the expected shape, or raises :class:`Invalid` with the code
   (``not_numeric``, ``wrong_shape``, ``not_finite``) and a message for the student.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from rotkit.grading.feedback import CODES
from rotkit.grading.i18n import N_, _

#: Most numbers an answer may hold (a 4×4 matrix holds 16).
MAX_LEAVES = 10_000
#: Deepest nesting of lists accepted.
MAX_DEPTH = 8

_NONFINITE = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}


class Invalid(Exception):
    """An answer that cannot be checked: ``code`` (a Feedback code) and ``message``."""

    def __init__(self, code: str, message: str):
        super().__init__(message)
        self.code = code
        self.message = message

    def as_data(self) -> dict:
        return {"invalid": self.code, "message": self.message}


def read_untrusted(read: Callable[[], Any], what: str | None = None):
    """``read()``, with whatever a student's object raises on the way turned into an
    ``{"invalid": code, "message": ...}`` record: never raises. ``what``: the answer's name
    in the message (default "the answer", in the current language)."""
    what = _("the answer") if what is None else what
    try:
        return read()
    except Invalid as invalid:
        return invalid.as_data()
    except RecursionError:
        return Invalid("wrong_shape", _("{what} is nested too deeply").format(what=what)).as_data()
    except Exception as error:  # noqa: BLE001 - a student's object may raise anything
        return Invalid(
            "not_numeric",
            _("{what} could not be read ({error})").format(what=what, error=type(error).__name__),
        ).as_data()


# ---------------------------------------------------------------------------------------------
# plain data -> arrays (the trusted side: the data may come from a JSON payload)


def is_invalid(data) -> bool:
    return type(data) is dict and "invalid" in data


def raise_if_invalid(data) -> None:
    """Raise :class:`Invalid` if ``data`` is an ``{"invalid": code, ...}`` record."""
    if type(data) is dict and "invalid" in data:
        code = data.get("invalid")
        message = data.get("message")
        if type(code) is not str or code not in CODES or code in ("ok", "error"):
            code = "not_numeric"
        if type(message) is not str:
            message = _("the answer could not be read")
        raise Invalid(code, message[:300])


def _shape_of(data, depth=0):
    """Shape of nested lists, or None if ragged. Leaves are floats/ints/non-finite strings."""
    if depth > MAX_DEPTH:
        raise Invalid("wrong_shape", _("the answer is nested too deeply"))
    if type(data) is list:
        shapes = [_shape_of(item, depth + 1) for item in data]
        if any(s is None for s in shapes) or len(set(shapes)) > 1:
            return None
        return (len(data),) + (shapes[0] if shapes else ())
    return ()


def _leaf(x) -> float:
    t = type(x)
    if t is float or t is int:
        return float(x)
    if t is str and x in _NONFINITE:
        return _NONFINITE[x]
    raise_if_invalid(x)
    raise Invalid("not_numeric", _("the answer contains something that is not a number"))


def shape_of(data) -> tuple[int, ...]:
    """The shape of plain nested-list data; raises :class:`Invalid` if ragged."""
    raise_if_invalid(data)
    shape = _shape_of(data)
    if shape is None:
        raise Invalid("wrong_shape", _("the answer is a ragged list (rows of different lengths)"))
    return shape


def _fill(data):
    if type(data) is list:
        return [_fill(item) for item in data]
    return _leaf(data)


def as_array(data, shape: tuple[int, ...], what: str | None = None, *, finite: bool = True):
    """Plain data → float64 array of ``shape``, or :class:`Invalid`.

    A shape that equals ``shape`` once axes of length 1 are dropped is accepted (a (4, 1)
    column for a quaternion, a 1-element list for a number). Raises ``Invalid`` with
    ``not_numeric``, ``wrong_shape`` or (if ``finite``) ``not_finite``. ``what``: the
    answer's name in the messages (default "the answer", in the current language).
    """
    raise_if_invalid(data)
    what = _("the answer") if what is None else what
    got = _shape_of(data)
    if got is None:
        raise Invalid(
            "wrong_shape",
            _("{what} is a ragged list (rows of different lengths)").format(what=what),
        )
    array = np.array(_fill(data), dtype=np.float64)
    if array.shape != shape:
        squeezed = tuple(n for n in array.shape if n != 1)
        if squeezed == tuple(n for n in shape if n != 1) and array.size == math.prod(shape):
            array = array.reshape(shape)
        else:
            raise Invalid(
                "wrong_shape",
                _("{what} has shape {shape}, {expected}").format(
                    what=what, shape=_fmt(array.shape), expected=_want(shape)
                ),
            )
    if finite and not np.all(np.isfinite(array)):
        raise Invalid("not_finite", _("{what} contains NaN or infinity").format(what=what))
    return array


def as_parts(data, count: int, what: str | None = None) -> list:
    """Plain data holding ``count`` parts (e.g. axis and angle) → the list of parts' data."""
    raise_if_invalid(data)
    if type(data) is not list or len(data) != count:
        what = _("the answer") if what is None else what
        raise Invalid(
            "wrong_shape",
            _("{what} should be {count} things, as a tuple").format(what=what, count=count),
        )
    return data


def _fmt(shape) -> str:
    if shape == ():
        return _("() (a single number)")
    return "(" + ", ".join(str(n) for n in shape) + ")"


def _want(shape) -> str:
    known = {
        (3, 3): N_("expected a 3×3 matrix"),
        (4, 4): N_("expected a 4×4 homogeneous transform (eq. 12)"),
        (4,): N_("expected a quaternion of 4 numbers (λ0, λ1, λ2, λ3)"),
        (3,): N_("expected a vector of 3 numbers"),
        (): N_("expected a single number"),
    }.get(tuple(shape))
    if known is not None:
        return _(known)
    return _("expected shape {shape}").format(shape=_fmt(shape))
