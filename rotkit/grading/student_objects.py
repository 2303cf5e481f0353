"""Untrusted objects into plain data: what a student's kernel hands the grader (layer 2).

:func:`to_plain` walks the student's object and returns plain JSON data: nested lists of
Python floats, non-finite numbers as the strings ``"nan"``, ``"inf"``, ``"-inf"``, or an
``{"invalid": code, "message": ...}`` record when the answer cannot be read. It accepts ints,
floats, lists, tuples, NumPy arrays and scalars, SymPy numbers and matrices (exact values
such as ``sqrt(2)/2`` are evaluated to float64), and objects with ``__float__`` (``Fraction``,
``Decimal``). It never calls a method the student's class may override on containers: NumPy
arrays are read with the unbound ``np.ndarray.tolist``, lists and tuples with the unbound
``list.copy`` / tuple slicing, SymPy objects are first rebuilt from the allow-list of
:mod:`rotkit.grading.exprtree`. ``__eq__``, ``__array__``, ``__iter__`` of the answer are never
used. Size is bounded (``MAX_LEAVES`` numbers, ``MAX_DEPTH`` levels).
:func:`choice_plain` does the same for a set of names.
"""

from __future__ import annotations

import math
import sys
import unicodedata
from typing import Any

import numpy as np

from rotkit.grading.exprtree import rebuild
from rotkit.grading.i18n import N_, _
from rotkit.grading.plain_arrays import MAX_DEPTH, MAX_LEAVES, Invalid, as_array, read_untrusted

#: What a blank answer cell's placeholder gives (recognised in every language).
NO_ANSWER = N_("no answer yet: the answer is still None (replace the placeholder)")


def _describe(obj) -> str:
    name = type(obj).__name__
    known = {"str": N_("text (a string)"), "NoneType": "None", "dict": N_("a dict")}.get(name)
    return _(known) if known is not None else _("a {name}").format(name=name)


def _float_leaf(x: float):
    if math.isfinite(x):
        return x
    return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")


def _complex_leaf(z: complex):
    if z.imag != 0.0 and abs(z.imag) > 1e-12 * max(1.0, abs(z.real)):
        raise Invalid(
            "not_numeric", _("the answer contains a complex number; expected real numbers")
        )
    return _float_leaf(float(z.real))


class _Budget:
    def __init__(self):
        self.leaves = 0

    def spend(self):
        self.leaves += 1
        if self.leaves > MAX_LEAVES:
            raise Invalid(
                "wrong_shape",
                _("the answer holds more than {count} numbers").format(count=MAX_LEAVES),
            )


def _sympy_leaf(obj):
    expr = rebuild(obj)  # allow-listed copy: no student class survives
    free = getattr(expr, "free_symbols", set())
    if free:
        names = ", ".join(sorted(str(s) for s in free))
        raise Invalid(
            "not_numeric",
            _(
                "the answer still contains the symbol(s) {names}: substitute numbers for them"
            ).format(names=names),
        )
    value = complex(expr.evalf(20))
    if not (math.isfinite(value.real) and math.isfinite(value.imag)):
        return "nan" if value != value else "inf"
    return _complex_leaf(value)


def _walk(obj, depth: int, budget: _Budget):
    if depth > MAX_DEPTH:
        raise Invalid(
            "wrong_shape",
            _("the answer is nested more than {depth} levels deep").format(depth=MAX_DEPTH),
        )
    t = type(obj)
    if t is bool or isinstance(obj, np.bool_):
        raise Invalid("not_numeric", _("the answer contains True/False where a number belongs"))
    if t is float:
        budget.spend()
        return _float_leaf(obj)
    if t is int:
        budget.spend()
        try:
            return float(obj)
        except OverflowError:
            return "inf" if obj > 0 else "-inf"
    if t is complex:
        budget.spend()
        return _complex_leaf(obj)
    if isinstance(obj, np.ndarray):
        size = np.ndarray.size.__get__(obj)
        if size > MAX_LEAVES:
            raise Invalid(
                "wrong_shape",
                _("the answer holds more than {count} numbers").format(count=MAX_LEAVES),
            )
        if np.ndarray.dtype.__get__(obj).kind in "US":
            raise Invalid("not_numeric", _("the array holds text, expected numbers"))
        return _walk(np.ndarray.tolist(obj), depth, budget)
    if isinstance(obj, np.generic):
        budget.spend()
        if isinstance(obj, np.integer):
            return float(int(np.int64(obj)) if isinstance(obj, np.signedinteger) else int(obj))
        if isinstance(obj, np.floating):
            return _float_leaf(float(np.float64(obj)))
        if isinstance(obj, np.complexfloating):
            return _complex_leaf(complex(np.complex128(obj)))
        raise Invalid(
            "not_numeric",
            _("the answer contains {what}, expected numbers").format(what=_describe(obj)),
        )
    if isinstance(obj, list):
        items = list.copy(obj)
        return [_walk(item, depth + 1, budget) for item in items]
    if isinstance(obj, tuple):
        items = tuple.__getitem__(obj, slice(None))
        return [_walk(item, depth + 1, budget) for item in items]
    sympy = sys.modules.get("sympy")
    if sympy is not None:
        if isinstance(obj, sympy.MatrixBase):
            budget.leaves += 0
            rows = sympy.MatrixBase.tolist(obj)
            return _walk(rows, depth, budget)
        if isinstance(obj, sympy.Basic):
            budget.spend()
            return _sympy_leaf(obj)
    if isinstance(obj, (str, bytes, dict, set, frozenset)) or obj is None:
        raise Invalid(
            "not_numeric",
            _("the answer contains {what}, expected numbers").format(what=_describe(obj)),
        )
    if callable(obj) and not hasattr(t, "__float__"):
        raise Invalid("not_numeric", _("the answer is a function: call it and give its result"))
    if hasattr(t, "__float__"):  # Fraction, Decimal, mpmath numbers, ...
        budget.spend()
        try:
            value = float(obj)
        except Exception as error:  # noqa: BLE001 - a student's __float__ may raise anything
            raise Invalid(
                "not_numeric",
                _("{what} could not be read as a number ({error})").format(
                    what=_describe(obj), error=f"{error!r:.80}"
                ),
            ) from None
        if type(value) is not float:
            value = float.__float__(value)
        return _float_leaf(value)
    raise Invalid(
        "not_numeric",
        _(
            "the answer is {what}; expected numbers (a list, tuple, NumPy array, or SymPy matrix)"
        ).format(what=_describe(obj)),
    )


def to_plain(obj: Any):
    """The student's answer as plain JSON data (see the module docstring); never raises."""
    if obj is None:  # the placeholder of a blank answer cell
        return Invalid("not_numeric", _(NO_ANSWER)).as_data()
    return read_untrusted(lambda: _walk(obj, 0, _Budget()))


def plain(obj, shape: tuple[int, ...], what: str | None = None) -> np.ndarray:
    """:func:`to_plain` then :func:`as_array` (for expected values, computed by us)."""
    if type(obj) is np.ndarray and obj.dtype == np.float64 and obj.shape == shape:
        return obj
    return as_array(to_plain(obj), shape, what)


def normalize_choice(name: str) -> str:
    """Case, accents, spaces and hyphens do not matter: "Angular velocity" → "angular_velocity"."""
    text = unicodedata.normalize("NFKD", name).encode("ascii", "ignore").decode()
    return "_".join(text.casefold().replace("-", " ").replace("_", " ").split())


def choice_plain(answer):
    """A set/list/tuple of names (or one name) as a sorted list of normalised names."""
    try:
        if isinstance(answer, str):
            items = [str.__str__(answer)]
        elif isinstance(answer, (set, frozenset)):
            items = list(
                set.__iter__(answer) if isinstance(answer, set) else frozenset.__iter__(answer)
            )
        elif isinstance(answer, list):
            items = list.copy(answer)
        elif isinstance(answer, tuple):
            items = list(tuple.__getitem__(answer, slice(None)))
        else:
            raise Invalid(
                "wrong_shape", _("give your choice as a set of names, e.g. {'force', 'moment'}")
            )
        if len(items) > 1000:
            raise Invalid("wrong_shape", _("too many names"))
        out = set()
        for item in items:
            if not isinstance(item, str):
                raise Invalid("wrong_shape", _("each choice must be a name, as a string"))
            out.add(normalize_choice(str.__str__(item))[:200])
        return sorted(out)
    except Invalid as invalid:
        return invalid.as_data()
