"""Symbolic answers: the equivalence check (the plain-data form is :mod:`~rotkit.grading.exprtree`).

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

import numpy as np
import sympy

from rotkit.grading.diagnose import diagnose_matrix, structure
from rotkit.grading.exprtree import from_tree, to_tree
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.i18n import _, ngettext
from rotkit.grading.plain_arrays import Invalid

#: Exact simplification is only tried on expressions with at most this many operations.
MAX_EXACT_OPS = 200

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
        raise Invalid("not_numeric", _("the answer cannot be evaluated to a number"))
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
    for _point in range(count):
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
                    _("The answer has shape {shape}, expected {expected}.").format(
                        shape=f"{A.shape[0]}×{A.shape[1]}", expected=f"{E.shape[0]}×{E.shape[1]}"
                    ),
                )
    else:
        A, E = _as_matrix(answer), _as_matrix(expected)
    ranges = _symbol_ranges(expected, symbols)
    by_name = {str(s): s for s in expected.free_symbols}
    rename = {s: by_name[str(s)] for s in A.free_symbols if str(s) in by_name}
    A = A.xreplace(rename) if rename else A
    if A == E:
        return ok()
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
        return ok()
    if valid < 2 and not mismatch:
        if _exact_zero(sympy.ImmutableMatrix(A - E)) if A.shape == E.shape else False:
            return ok()
        return fail("not_equivalent", _("The answer could not be shown equal to the expected one."))
    if undefined_answer == valid:
        return fail(
            "not_finite", _("The answer is undefined (division by zero?) where it should not be.")
        )
    if factors is not None and E.shape == (3, 3):
        diagnosis = _diagnose_rotation(points, factors, frame, names)
        if diagnosis is not None:
            return diagnosis
    if E.shape == (3, 3) and A.shape == (3, 3):
        diagnosis = _diagnose_structure(points)
        if diagnosis is not None:
            return diagnosis
    message = _("Not equivalent to the expected expression.")
    if E.free_symbols and not A.free_symbols:
        names_e = ", ".join(sorted(str(s) for s in E.free_symbols))
        message += " " + _("Your answer does not depend on {names}: keep it as a symbol.").format(
            names=names_e
        )
    elif extra:
        message += " " + _("It uses {names}, which the exercise does not have.").format(
            names=", ".join(extra)
        )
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
            message += " " + ngettext(
                "{wrong} of the {size} entries differ.",
                "{wrong} of the {size} entries differ.",
                wrong,
            ).format(wrong=wrong, size=len(E))
    return fail("not_equivalent", message)


def _diagnose_structure(points) -> Feedback | None:
    """Not a rotation (not orthogonal, a reflection) at every probe point, when the expected
    answer is one: that, rather than "not equivalent"."""
    found = []
    for _point, answer_values, expected_values in points[:3]:
        if any(v is None for v in answer_values):
            return None
        E = np.array([v.real for v in expected_values]).reshape(3, 3)
        if structure(E) is not None:
            return None  # the expected matrix is no rotation: nothing to say of the answer's
        found.append(structure(np.array([v.real for v in answer_values]).reshape(3, 3)))
    if found and all(f is not None for f in found) and len({f.code for f in found}) == 1:
        return found[0]
    return None


def _diagnose_rotation(points, factors, frame, names) -> Feedback | None:
    """The numeric matrix diagnosis at each probe point; its code if all points agree."""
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
