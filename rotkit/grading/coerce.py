"""Turn whatever a student typed into plain data, without trusting it; and plain data into arrays.

Two steps, kept apart so that a trusted process can run the second one alone:

1. :func:`to_plain` walks the student's object and returns plain JSON data: nested lists of
   Python floats, non-finite numbers as the strings ``"nan"``, ``"inf"``, ``"-inf"``, or an
   ``{"invalid": code, "message": ...}`` record when the answer cannot be read. It accepts
   ints, floats, lists, tuples, NumPy arrays and scalars, SymPy numbers and matrices (exact
   values such as ``sqrt(2)/2`` are evaluated to float64), and objects with ``__float__``
   (``Fraction``, ``Decimal``). It never calls a method the student's class may override on
   containers: NumPy arrays are read with the unbound ``np.ndarray.tolist``, lists and tuples
   with the unbound ``list.copy`` / tuple slicing, SymPy objects are first rebuilt from an
   allow-list of SymPy classes (:mod:`rotkit.grading.symbolic`). ``__eq__``, ``__array__``,
   ``__iter__`` of the answer are never used. Size is bounded (``MAX_LEAVES`` numbers,
   ``MAX_DEPTH`` levels).
2. :func:`as_array` checks plain data (from step 1 or from a JSON payload) and returns a
   float64 array of the expected shape, or raises :class:`Invalid` with the code
   (``not_numeric``, ``wrong_shape``, ``not_finite``) and a message for the student.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from typing import Any

import numpy as np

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


def _describe(obj) -> str:
    name = type(obj).__name__
    return {"str": "text (a string)", "NoneType": "None", "dict": "a dict"}.get(name, f"a {name}")


def _float_leaf(x: float):
    if math.isfinite(x):
        return x
    return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")


def _complex_leaf(z: complex):
    if z.imag != 0.0 and abs(z.imag) > 1e-12 * max(1.0, abs(z.real)):
        raise Invalid("not_numeric", "the answer contains a complex number; expected real numbers")
    return _float_leaf(float(z.real))


class _Budget:
    def __init__(self):
        self.leaves = 0

    def spend(self):
        self.leaves += 1
        if self.leaves > MAX_LEAVES:
            raise Invalid("wrong_shape", f"the answer holds more than {MAX_LEAVES} numbers")


def _sympy_leaf(obj):
    from rotkit.grading.symbolic import rebuild

    expr = rebuild(obj)  # allow-listed copy: no student class survives
    free = getattr(expr, "free_symbols", set())
    if free:
        names = ", ".join(sorted(str(s) for s in free))
        raise Invalid(
            "not_numeric",
            f"the answer still contains the symbol(s) {names}: substitute numbers for them",
        )
    value = complex(expr.evalf(20))
    if not (math.isfinite(value.real) and math.isfinite(value.imag)):
        return "nan" if value != value else "inf"
    return _complex_leaf(value)


def _walk(obj, depth: int, budget: _Budget):
    if depth > MAX_DEPTH:
        raise Invalid("wrong_shape", f"the answer is nested more than {MAX_DEPTH} levels deep")
    t = type(obj)
    if t is bool or isinstance(obj, np.bool_):
        raise Invalid("not_numeric", "the answer contains True/False where a number belongs")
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
            raise Invalid("wrong_shape", f"the answer holds more than {MAX_LEAVES} numbers")
        if np.ndarray.dtype.__get__(obj).kind in "US":
            raise Invalid("not_numeric", "the array holds text, expected numbers")
        return _walk(np.ndarray.tolist(obj), depth, budget)
    if isinstance(obj, np.generic):
        budget.spend()
        if isinstance(obj, np.integer):
            return float(int(np.int64(obj)) if isinstance(obj, np.signedinteger) else int(obj))
        if isinstance(obj, np.floating):
            return _float_leaf(float(np.float64(obj)))
        if isinstance(obj, np.complexfloating):
            return _complex_leaf(complex(np.complex128(obj)))
        raise Invalid("not_numeric", f"the answer contains {_describe(obj)}, expected numbers")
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
        raise Invalid("not_numeric", f"the answer contains {_describe(obj)}, expected numbers")
    if callable(obj) and not hasattr(t, "__float__"):
        raise Invalid("not_numeric", "the answer is a function: call it and give its result")
    if hasattr(t, "__float__"):  # Fraction, Decimal, mpmath numbers, ...
        budget.spend()
        try:
            value = float(obj)
        except Exception as error:  # noqa: BLE001 - a student's __float__ may raise anything
            raise Invalid(
                "not_numeric", f"{_describe(obj)} could not be read as a number ({error!r:.80})"
            ) from None
        if type(value) is not float:
            value = float.__float__(value)
        return _float_leaf(value)
    raise Invalid(
        "not_numeric",
        f"the answer is {_describe(obj)}; expected numbers (a list, tuple, NumPy array, "
        "or SymPy matrix)",
    )


def to_plain(obj: Any):
    """The student's answer as plain JSON data (see the module docstring); never raises."""
    if obj is None:  # the placeholder of a blank answer cell
        return Invalid(
            "not_numeric", "no answer yet: the answer is still None (replace the placeholder)"
        ).as_data()
    return read_untrusted(lambda: _walk(obj, 0, _Budget()))


def read_untrusted(read: Callable[[], Any], what: str = "the answer"):
    """``read()``, with whatever a student's object raises on the way turned into an
    ``{"invalid": code, "message": ...}`` record: never raises."""
    try:
        return read()
    except Invalid as invalid:
        return invalid.as_data()
    except RecursionError:
        return Invalid("wrong_shape", f"{what} is nested too deeply").as_data()
    except Exception as error:  # noqa: BLE001 - a student's object may raise anything
        return Invalid(
            "not_numeric", f"{what} could not be read ({type(error).__name__})"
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
        from rotkit.grading.feedback import CODES

        if type(code) is not str or code not in CODES or code in ("ok", "error"):
            code = "not_numeric"
        if type(message) is not str:
            message = "the answer could not be read"
        raise Invalid(code, message[:300])


def _shape_of(data, depth=0):
    """Shape of nested lists, or None if ragged. Leaves are floats/ints/non-finite strings."""
    if depth > MAX_DEPTH:
        raise Invalid("wrong_shape", "the answer is nested too deeply")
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
    raise Invalid("not_numeric", "the answer contains something that is not a number")


def shape_of(data) -> tuple[int, ...]:
    """The shape of plain nested-list data; raises :class:`Invalid` if ragged."""
    raise_if_invalid(data)
    shape = _shape_of(data)
    if shape is None:
        raise Invalid("wrong_shape", "the answer is a ragged list (rows of different lengths)")
    return shape


def _fill(data):
    if type(data) is list:
        return [_fill(item) for item in data]
    return _leaf(data)


def as_array(data, shape: tuple[int, ...], what: str = "the answer", *, finite: bool = True):
    """Plain data → float64 array of ``shape``, or :class:`Invalid`.

    A shape that equals ``shape`` once axes of length 1 are dropped is accepted (a (4, 1)
    column for a quaternion, a 1-element list for a number). Raises ``Invalid`` with
    ``not_numeric``, ``wrong_shape`` or (if ``finite``) ``not_finite``.
    """
    raise_if_invalid(data)
    got = _shape_of(data)
    if got is None:
        raise Invalid("wrong_shape", f"{what} is a ragged list (rows of different lengths)")
    array = np.array(_fill(data), dtype=np.float64)
    if array.shape != shape:
        squeezed = tuple(n for n in array.shape if n != 1)
        if squeezed == tuple(n for n in shape if n != 1) and array.size == math.prod(shape):
            array = array.reshape(shape)
        else:
            raise Invalid("wrong_shape", f"{what} has shape {_fmt(array.shape)}, {_want(shape)}")
    if finite and not np.all(np.isfinite(array)):
        raise Invalid("not_finite", f"{what} contains NaN or infinity")
    return array


def as_parts(data, count: int, what: str = "the answer") -> list:
    """Plain data holding ``count`` parts (e.g. axis and angle) → the list of parts' data."""
    raise_if_invalid(data)
    if type(data) is not list or len(data) != count:
        raise Invalid("wrong_shape", f"{what} should be {count} things, as a tuple")
    return data


def _fmt(shape) -> str:
    if shape == ():
        return "() (a single number)"
    return "(" + ", ".join(str(n) for n in shape) + ")"


def _want(shape) -> str:
    return {
        (3, 3): "expected a 3×3 matrix",
        (4, 4): "expected a 4×4 homogeneous transform (eq. 12)",
        (4,): "expected a quaternion of 4 numbers (λ0, λ1, λ2, λ3)",
        (3,): "expected a vector of 3 numbers",
        (): "expected a single number",
    }.get(tuple(shape), f"expected shape {_fmt(shape)}")


def plain(obj, shape: tuple[int, ...], what: str = "the answer") -> np.ndarray:
    """:func:`to_plain` then :func:`as_array` (for expected values, computed by us)."""
    if type(obj) is np.ndarray and obj.dtype == np.float64 and obj.shape == shape:
        return obj
    return as_array(to_plain(obj), shape, what)
