"""Symbolic answers: a safe plain-data form of SymPy expressions, and the equivalence check.

Plain-data form (:func:`to_tree` / :func:`from_tree`): a SymPy expression or matrix becomes
nested JSON lists, e.g. ``cos(phi)/2`` → ``["Mul", ["Q", "1", "2"], ["cos", ["S", "phi"]]]``.
Only an allow-list of SymPy classes is read (by exact type: numbers, symbols, ``pi``, ``E``,
``I``, ``Add``, ``Mul``, ``Pow``, the trigonometric, hyperbolic, exponential and logarithmic
functions, ``Abs``, ``sign``, ``atan2``, ``Min``, ``Max``, matrices), so nothing of a student's
own classes survives, and rebuilding never calls ``eval`` (unlike ``srepr``/``sympify``, which
would run code on the trusted side). Size is bounded (``MAX_NODES``).

Equivalence (:func:`check_symbolic`): the answer and the expected expression are evaluated
at random points (``probes`` points, 30 significant digits, a fixed seed so that the verdict
is reproducible) and must agree to a relative 1e-9 at every point where the expected
expression is finite. Probes decide; exact simplification is used only where it is cheap and
bounded: structural equality first, and, when the probes cannot decide (the expression is
undefined at most random points), ``expand``/``expand_trig``/``cancel``/``trigsimp`` on
expressions of at most ``MAX_EXACT_OPS`` operations. ``simplify()`` is never called, so a
check never hangs a kernel; no thread or signal is needed. ``sin(phi + pi/2)`` and
``cos(phi)`` are equivalent; so are ``sin(phi)**2 + cos(phi)**2`` and ``1``.
"""

from __future__ import annotations

import math
import random
from typing import Any

import numpy as np
import sympy

from rotkit.grading.coerce import Invalid, read_untrusted
from rotkit.grading.feedback import Feedback, fail, ok

#: Most nodes a symbolic answer may have.
MAX_NODES = 5_000
#: Longest integer (in digits) and symbol name accepted.
MAX_DIGITS = 1_000
MAX_NAME = 64
#: Most digits of all the integers of an answer together, and the largest exponent of a
#: number raised to a number (SymPy evaluates 10**(10**999) eagerly: it would never return).
MAX_TOTAL_DIGITS = 20_000
MAX_EXPONENT = 1_000
#: Exact simplification is only tried on expressions with at most this many operations.
MAX_EXACT_OPS = 200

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
            raise Invalid("wrong_shape", f"the expression is too large (over {MAX_NODES} terms)")

    def spend_digits(self, text: str) -> str:
        self.digits += len(text)
        if self.digits > MAX_TOTAL_DIGITS:
            raise Invalid("not_numeric", "the answer contains too many huge numbers")
        return text


def _int_str(value: int) -> str:
    text = str(value)
    if len(text) > MAX_DIGITS:
        raise Invalid("not_numeric", "the answer contains an absurdly large integer")
    return text


def _tree(node, count: _Count, depth: int = 0):
    count.tick()
    if depth > 200:
        raise Invalid("wrong_shape", "the expression is nested too deeply")
    t = type(node)
    if t is bool:
        raise Invalid("not_numeric", "the answer contains True/False where a number belongs")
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
            raise Invalid("not_numeric", "a symbol name is too long")
        return ["S", name]
    if t in _FUNCTION_TYPES:
        args = tuple.__getitem__(node.args, slice(None))
        return [_FUNCTION_TYPES[t]] + [_tree(a, count, depth + 1) for a in args]
    if t in _MATRIX_TYPES:
        rows, cols = int(node.rows), int(node.cols)
        if rows * cols > MAX_NODES:
            raise Invalid("wrong_shape", "the matrix is too large")
        entries = [_tree(e, count, depth + 1) for e in sympy.MatrixBase.tolist(node) for e in e]
        return ["M", rows, cols, entries]
    if isinstance(node, np.integer):
        return ["Z", _int_str(int(node))]
    if isinstance(node, (sympy.Basic, sympy.MatrixBase)):
        what = getattr(t, "__name__", "?")
        raise Invalid(
            "not_numeric",
            f"the answer uses {what}, which the checker does not read; write it with "
            "sin, cos, sqrt, pi, ... and symbols",
        )
    if isinstance(node, str):
        raise Invalid(
            "not_numeric",
            "the answer is text; give a SymPy expression (e.g. sympy.cos(phi)), not a string",
        )
    raise Invalid("not_numeric", f"the answer is a {t.__name__}, expected a SymPy expression")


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
            raise Invalid("wrong_shape", "the answer is too large")
        if rows and all(isinstance(r, (list, tuple)) for r in rows):
            widths = {len(r) for r in rows}
            if len(widths) != 1:
                raise Invalid("wrong_shape", "the rows of the matrix have different lengths")
            cols = widths.pop()
            entries = [_tree(e, count) for r in rows for e in list(r)]
            return ["M", len(rows), cols, entries]
        if any(isinstance(r, (list, tuple, np.ndarray)) for r in rows):
            raise Invalid("wrong_shape", "the answer is a ragged list")
        return ["M", len(rows), 1, [_tree(e, count) for e in rows]]
    return _tree(answer, count)


def _digits(text, count: _Count) -> int:
    if type(text) is not str or len(text) > MAX_DIGITS + 1:
        raise Invalid("not_numeric", "malformed number in the answer")
    return int(count.spend_digits(text))


def _build(data, count: _Count, depth: int = 0):
    count.tick()
    if depth > 200 or type(data) is not list or not data or type(data[0]) is not str:
        raise Invalid("not_numeric", "malformed symbolic answer")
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
                raise Invalid("not_numeric", "the answer has an absurdly large exponent")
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
    raise Invalid("not_numeric", "malformed symbolic answer")


def from_tree(data):
    """Plain data (from :func:`to_tree` or a JSON payload) → a SymPy expression or
    ``ImmutableMatrix``; raises :class:`Invalid` for malformed data or invalid records."""
    from rotkit.grading.coerce import raise_if_invalid

    raise_if_invalid(data)
    try:
        return _build(data, _Count())
    except Invalid:
        raise
    except RecursionError:
        raise Invalid("wrong_shape", "the expression is nested too deeply") from None
    except Exception as error:  # noqa: BLE001 - malformed data may make SymPy raise anything
        raise Invalid(
            "not_numeric", f"malformed symbolic answer ({type(error).__name__})"
        ) from None


def rebuild(answer):
    """An allow-listed copy of a SymPy object (see :func:`to_tree`); raises :class:`Invalid`."""
    return from_tree(to_tree(answer))


# ---------------------------------------------------------------------------------------------
# the check

_DEFAULT_RANGE = (-3.0, 3.0)


def _as_matrix(expr):
    if isinstance(expr, sympy.MatrixBase):
        return sympy.ImmutableMatrix(expr)
    return sympy.ImmutableMatrix([[expr]])


def _symbol_ranges(expected, symbols) -> dict[str, tuple[float, float]]:
    if symbols is None:
        names = sorted(str(s) for s in expected.free_symbols)
        return {name: _DEFAULT_RANGE for name in names}
    if isinstance(symbols, dict):
        return {str(k): (float(v[0]), float(v[1])) for k, v in symbols.items()}
    return {str(s): _DEFAULT_RANGE for s in symbols}


def _value(expr, subs) -> complex | None:
    """expr at the point, as a complex; None where undefined (nan, zoo, oo)."""
    value = expr.evalf(30, subs=subs) if subs else expr.evalf(30)
    if value.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
        return None
    if not value.is_number:
        raise Invalid("not_numeric", "the answer cannot be evaluated to a number")
    z = complex(value)
    if not (math.isfinite(z.real) and math.isfinite(z.imag)):
        return None
    return z


def _exact_zero(difference) -> bool:
    """Bounded exact test that ``difference`` is 0 (never calls simplify)."""
    if difference == 0:
        return True
    if sympy.count_ops(difference) > MAX_EXACT_OPS:
        return False
    for step in (sympy.expand, lambda e: sympy.expand(sympy.expand_trig(e)), sympy.cancel):
        try:
            if step(difference) == 0:
                return True
        except Exception:  # noqa: BLE001
            continue
    if sympy.count_ops(difference) <= 40:
        try:
            return sympy.trigsimp(difference) == 0
        except Exception:  # noqa: BLE001
            return False
    return False


def _probe_points(ranges: dict, extra: list[str], count: int, seed: int):
    rng = random.Random(seed)
    for _ in range(count):
        point = {}
        for name in list(ranges) + extra:
            lo, hi = ranges.get(name, _DEFAULT_RANGE)
            point[name] = sympy.Rational(round(rng.uniform(lo, hi) * 2**20), 2**20)
        yield point


def check_symbolic(
    answer,
    expected,
    symbols=None,
    *,
    factors=None,
    frame: str = "fixed",
    probes: int = 6,
    rtol: float = 1e-9,
    seed: int = 20240101,
) -> Feedback:
    """Is the SymPy ``answer`` equivalent to ``expected`` (an expression or a matrix)?

    ``symbols``: the free variables and where to probe them: ``None`` (the free symbols of
    ``expected``, probed in [−3, 3]), a list of symbols or names, or a dict
    ``{name: (low, high)}``. Symbols are matched by name, so ``Symbol("phi", real=True)``
    in the answer is the exercise's ``phi``. Equivalence: relative difference below ``rtol``
    (1e-9) at ``probes`` random points (see the module docstring for how time is bounded).
    ``factors`` (a list of ``(axis, angle_expression)``, as for
    :func:`rotkit.grading.check_matrix`): for a rotation matrix, a non-equivalent answer is
    diagnosed at the probe points (sign of R_y → ``inverse``, another axis → ``wrong_axis``).

    Codes: ok, wrong_shape, not_numeric, not_finite, not_equivalent, or a rotation diagnosis.
    """
    return check_symbolic_data(
        to_tree(answer),
        expected,
        symbols,
        factors=factors,
        frame=frame,
        probes=probes,
        rtol=rtol,
        seed=seed,
    )


def check_symbolic_data(
    data,
    expected,
    symbols=None,
    *,
    factors=None,
    frame="fixed",
    probes=6,
    rtol=1e-9,
    seed=20240101,
) -> Feedback:
    """:func:`check_symbolic` on the plain data of :func:`to_tree` (a payload's answer)."""
    try:
        clean = from_tree(data)
    except Invalid as invalid:
        return fail(invalid.code, invalid.message[0].upper() + invalid.message[1:] + ".")
    expected = sympy.sympify(expected)
    return _check_clean(clean, expected, symbols, factors, frame, probes, rtol, seed)


def _check_clean(answer, expected, symbols, factors, frame, probes, rtol, seed) -> Feedback:
    if isinstance(answer, sympy.MatrixBase) or isinstance(expected, sympy.MatrixBase):
        A, E = _as_matrix(answer), _as_matrix(expected)
        if A.shape != E.shape:
            if A.shape == (E.shape[1], E.shape[0]) and 1 in A.shape:
                A = A.T  # a row given for a column, or the reverse
            else:
                return fail(
                    "wrong_shape",
                    f"The answer has shape {A.shape[0]}×{A.shape[1]}, "
                    f"expected {E.shape[0]}×{E.shape[1]}.",
                )
    else:
        A, E = _as_matrix(answer), _as_matrix(expected)
    ranges = _symbol_ranges(expected, symbols)
    by_name = {str(s): s for s in expected.free_symbols}
    rename = {s: by_name[str(s)] for s in A.free_symbols if str(s) in by_name}
    A = A.xreplace(rename) if rename else A
    if A == E:
        return ok("Correct.")
    extra = sorted(str(s) for s in A.free_symbols if str(s) not in ranges)
    names = {str(s): s for s in A.free_symbols | E.free_symbols}

    valid = 0
    mismatch = False
    undefined_answer = 0
    points = []
    for point in _probe_points(ranges, extra, 4 * probes, seed):
        subs = {names[n]: v for n, v in point.items() if n in names}
        expected_values = [_value(e, subs) for e in E]
        if any(v is None for v in expected_values):
            continue
        try:
            answer_values = [_value(a, subs) for a in A]
        except Invalid as invalid:
            return fail(invalid.code, invalid.message)
        if any(v is None for v in answer_values):
            undefined_answer += 1
            mismatch = True
        elif any(
            abs(a - e) > rtol * max(1.0, abs(e))
            for a, e in zip(answer_values, expected_values, strict=True)
        ):
            mismatch = True
        points.append((point, answer_values, expected_values))
        valid += 1
        if valid >= probes:
            break

    if valid >= 2 and not mismatch:
        return ok("Correct.")
    if valid < 2 and not mismatch:
        if _exact_zero(sympy.ImmutableMatrix(A - E)) if A.shape == E.shape else False:
            return ok("Correct.")
        return fail("not_equivalent", "The answer could not be shown equal to the expected one.")
    if undefined_answer == valid:
        return fail(
            "not_finite", "The answer is undefined (division by zero?) where it should not be."
        )
    if factors is not None and E.shape == (3, 3):
        diagnosis = _diagnose_rotation(points, factors, frame, names)
        if diagnosis is not None:
            return diagnosis
    message = "Not equivalent to the expected expression."
    if E.free_symbols and not A.free_symbols:
        names_e = ", ".join(sorted(str(s) for s in E.free_symbols))
        message += f" Your answer does not depend on {names_e}: keep it as a symbol."
    elif extra:
        message += f" It uses {', '.join(extra)}, which the exercise does not have."
    elif E.shape != (1, 1):
        wrong = sum(
            1
            for k in range(len(E))
            if any(
                abs(p[1][k] - p[2][k]) > rtol * max(1.0, abs(p[2][k]))
                for p in points
                if p[1][k] is not None
            )
        )
        if wrong:
            message += f" {wrong} of the {len(E)} entries differ."
    return fail("not_equivalent", message)


def _diagnose_rotation(points, factors, frame, names) -> Feedback | None:
    """The numeric matrix diagnosis at each probe point; its code if all points agree."""
    from rotkit.grading.diagnose import diagnose_matrix

    found = []
    for point, answer_values, expected_values in points[:3]:
        if any(v is None for v in answer_values):
            return None
        A = np.array([v.real for v in answer_values]).reshape(3, 3)
        E = np.array([v.real for v in expected_values]).reshape(3, 3)
        subs = {names[n]: v for n, v in point.items() if n in names}
        numeric = []
        for axis, angle in factors:
            numeric.append((axis, float(sympy.sympify(angle).evalf(30, subs=subs))))
        found.append(diagnose_matrix(A, E, numeric, frame=frame))
    codes = {f.code for f in found}
    if len(codes) == 1 and found[0].code not in ("wrong", "ok"):
        return found[0]
    return None
