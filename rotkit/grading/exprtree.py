"""Symbolic answers as plain data: the allow-listed SymPy expression tree.

A SymPy expression or matrix becomes nested JSON lists (:func:`to_tree`), e.g.
``cos(phi)/2`` → ``["Mul", ["Q", "1", "2"], ["cos", ["S", "phi"]]]``, and back
(:func:`from_tree`). Only an allow-list of SymPy classes is read (by exact type: numbers,
symbols, ``pi``, ``E``, ``I``, ``Add``, ``Mul``, ``Pow``, the trigonometric, hyperbolic,
exponential and logarithmic functions, ``Abs``, ``sign``, ``atan2``, ``Min``, ``Max``,
matrices), so nothing of a student's own classes survives, and rebuilding never calls
``eval`` (unlike ``srepr``/``sympify``, which would run code on the trusted side). Size is
bounded (``MAX_NODES``).

Layer 1 of :mod:`rotkit.grading` (see its docstring): depends on :mod:`~rotkit.grading.plain_arrays`
only.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import sympy

from rotkit.grading.i18n import _
from rotkit.grading.plain_arrays import Invalid, raise_if_invalid, read_untrusted

#: Most nodes a symbolic answer may have.
MAX_NODES = 5_000
#: Longest integer (in digits) and symbol name accepted.
MAX_DIGITS = 1_000
MAX_NAME = 64
#: Most digits of all the integers of an answer together, and the largest exponent of a
#: number raised to a number (SymPy evaluates 10**(10**999) eagerly: it would never return).
MAX_TOTAL_DIGITS = 20_000
MAX_EXPONENT = 1_000

_FUNCTIONS = {
    cls.__name__: cls
    for cls in (
        sympy.Add,
        sympy.Mul,
        sympy.Pow,
        sympy.sin,
        sympy.cos,
        sympy.tan,
        sympy.cot,
        sympy.sec,
        sympy.csc,
        sympy.asin,
        sympy.acos,
        sympy.atan,
        sympy.acot,
        sympy.atan2,
        sympy.sinh,
        sympy.cosh,
        sympy.tanh,
        sympy.exp,
        sympy.log,
        sympy.Abs,
        sympy.sign,
        sympy.re,
        sympy.im,
        sympy.conjugate,
        sympy.Min,
        sympy.Max,
    )
}
_FUNCTION_TYPES = {cls: name for name, cls in _FUNCTIONS.items()}
_CONSTANTS = {
    "pi": sympy.pi,
    "E": sympy.E,
    "I": sympy.I,
    "oo": sympy.oo,
    "-oo": -sympy.oo,
    "zoo": sympy.zoo,
    "nan": sympy.nan,
}
_CONSTANT_TYPES = {type(value): name for name, value in _CONSTANTS.items()}
_INTEGER_TYPES = {sympy.Integer, type(sympy.S.Zero), type(sympy.S.One), type(sympy.S.NegativeOne)}
_RATIONAL_TYPES = {sympy.Rational, type(sympy.S.Half)}
_SYMBOL_TYPES = {sympy.Symbol, sympy.Dummy}
_MATRIX_TYPES = {sympy.Matrix, sympy.ImmutableMatrix, sympy.MutableDenseMatrix}


class _Count:
    def __init__(self):
        self.n = 0
        self.digits = 0

    def tick(self):
        self.n += 1
        if self.n > MAX_NODES:
            raise Invalid(
                "wrong_shape",
                _("the expression is too large (over {count} terms)").format(count=MAX_NODES),
            )

    def spend_digits(self, text: str) -> str:
        self.digits += len(text)
        if self.digits > MAX_TOTAL_DIGITS:
            raise Invalid("not_numeric", _("the answer contains too many huge numbers"))
        return text


def _int_str(value: int) -> str:
    text = str(value)
    if len(text) > MAX_DIGITS:
        raise Invalid("not_numeric", _("the answer contains an absurdly large integer"))
    return text


def _tree(node, count: _Count, depth: int = 0):
    count.tick()
    if depth > 200:
        raise Invalid("wrong_shape", _("the expression is nested too deeply"))
    t = type(node)
    if t is bool:
        raise Invalid("not_numeric", _("the answer contains True/False where a number belongs"))
    if t is int:
        return ["Z", _int_str(node)]
    if isinstance(node, (float, np.floating)):
        value = float(node)
        if not math.isfinite(value):
            return ["nan"] if math.isnan(value) else (["oo"] if value > 0 else ["-oo"])
        p, q = value.as_integer_ratio()
        return ["F", str(p), str(q), 53]
    if t in _INTEGER_TYPES:
        return ["Z", _int_str(int(node.p))]
    if t in _RATIONAL_TYPES:
        return ["Q", _int_str(int(node.p)), _int_str(int(node.q))]
    if t is sympy.Float:
        p, q = sympy.Rational(node).as_numer_denom()
        return ["F", _int_str(int(p)), _int_str(int(q)), int(node._prec)]
    if t in _CONSTANT_TYPES:
        return [_CONSTANT_TYPES[t]]
    if t in _SYMBOL_TYPES:
        name = str.__str__(node.name)
        if len(name) > MAX_NAME:
            raise Invalid("not_numeric", _("a symbol name is too long"))
        return ["S", name]
    if t in _FUNCTION_TYPES:
        args = tuple.__getitem__(node.args, slice(None))
        return [_FUNCTION_TYPES[t]] + [_tree(a, count, depth + 1) for a in args]
    if t in _MATRIX_TYPES:
        rows, cols = int(node.rows), int(node.cols)
        if rows * cols > MAX_NODES:
            raise Invalid("wrong_shape", _("the matrix is too large"))
        entries = [_tree(e, count, depth + 1) for e in sympy.MatrixBase.tolist(node) for e in e]
        return ["M", rows, cols, entries]
    if isinstance(node, np.integer):
        return ["Z", _int_str(int(node))]
    if isinstance(node, (sympy.Basic, sympy.MatrixBase)):
        what = getattr(t, "__name__", "?")
        raise Invalid(
            "not_numeric",
            _(
                "the answer uses {what}, which the checker does not read; write it with "
                "sin, cos, sqrt, pi, ... and symbols"
            ).format(what=what),
        )
    if isinstance(node, str):
        raise Invalid(
            "not_numeric",
            _("the answer is text; give a SymPy expression (e.g. sympy.cos(phi)), not a string"),
        )
    raise Invalid(
        "not_numeric",
        _("the answer is a {name}, expected a SymPy expression").format(name=t.__name__),
    )


def to_tree(answer: Any):
    """A student's symbolic answer as plain JSON data, or an ``{"invalid": ...}`` record.

    Accepts SymPy expressions and matrices, Python/NumPy numbers, and nested lists/tuples or
    NumPy arrays of those (a list of rows becomes a matrix, a flat list a column).
    """
    return read_untrusted(lambda: _read_tree(answer))


def _read_tree(answer: Any):
    count = _Count()
    if isinstance(answer, np.ndarray):
        answer = np.ndarray.tolist(answer)
    if isinstance(answer, (list, tuple)):
        rows = list(answer) if isinstance(answer, list) else list(answer[:])
        if len(rows) > MAX_NODES:
            raise Invalid("wrong_shape", _("the answer is too large"))
        if rows and all(isinstance(r, (list, tuple)) for r in rows):
            widths = {len(r) for r in rows}
            if len(widths) != 1:
                raise Invalid("wrong_shape", _("the rows of the matrix have different lengths"))
            cols = widths.pop()
            entries = [_tree(e, count) for r in rows for e in list(r)]
            return ["M", len(rows), cols, entries]
        if any(isinstance(r, (list, tuple, np.ndarray)) for r in rows):
            raise Invalid("wrong_shape", _("the answer is a ragged list"))
        return ["M", len(rows), 1, [_tree(e, count) for e in rows]]
    return _tree(answer, count)


def _digits(text, count: _Count) -> int:
    if type(text) is not str or len(text) > MAX_DIGITS + 1:
        raise Invalid("not_numeric", _("malformed number in the answer"))
    return int(count.spend_digits(text))


def _build(data, count: _Count, depth: int = 0):
    count.tick()
    if depth > 200 or type(data) is not list or not data or type(data[0]) is not str:
        raise Invalid("not_numeric", _("malformed symbolic answer"))
    head, args = data[0], data[1:]
    if head == "Z" and len(args) == 1:
        return sympy.Integer(_digits(args[0], count))
    if head == "Q" and len(args) == 2:
        return sympy.Rational(_digits(args[0], count), _digits(args[1], count))
    if head == "F" and len(args) == 3 and type(args[2]) is int and 2 <= args[2] <= 4000:
        value = sympy.Rational(_digits(args[0], count), _digits(args[1], count))
        return sympy.Float(value, precision=args[2])
    if head == "S" and len(args) == 1 and type(args[0]) is str and 0 < len(args[0]) <= MAX_NAME:
        return sympy.Symbol(args[0])
    if head in _CONSTANTS and not args:
        return _CONSTANTS[head]
    if head in _FUNCTIONS and args:
        built = [_build(a, count, depth + 1) for a in args]
        if head == "Pow" and len(built) == 2 and built[1].is_Number:
            exponent = built[1]
            if isinstance(exponent, sympy.Rational) and (
                abs(exponent.p) > MAX_EXPONENT or exponent.q > MAX_EXPONENT
            ):
                raise Invalid("not_numeric", _("the answer has an absurdly large exponent"))
        return _FUNCTIONS[head](*built)
    if head == "M" and len(args) == 3:
        rows, cols, entries = args
        if (
            type(rows) is int
            and type(cols) is int
            and type(entries) is list
            and rows >= 0
            and cols >= 0
            and rows * cols == len(entries)
        ):
            return sympy.ImmutableMatrix(rows, cols, [_build(e, count, depth + 1) for e in entries])
    raise Invalid("not_numeric", _("malformed symbolic answer"))


def from_tree(data):
    """Plain data (from :func:`to_tree` or a JSON payload) → a SymPy expression or
    ``ImmutableMatrix``; raises :class:`Invalid` for malformed data or invalid records."""
    raise_if_invalid(data)
    try:
        return _build(data, _Count())
    except Invalid:
        raise
    except RecursionError:
        raise Invalid("wrong_shape", _("the expression is nested too deeply")) from None
    except Exception as error:  # noqa: BLE001 - malformed data may make SymPy raise anything
        raise Invalid(
            "not_numeric",
            _("malformed symbolic answer ({error})").format(error=type(error).__name__),
        ) from None


def rebuild(answer):
    """An allow-listed copy of a SymPy object (see :func:`to_tree`); raises :class:`Invalid`."""
    return from_tree(to_tree(answer))
