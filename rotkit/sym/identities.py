"""Exact checks of identities that hold only under constraints (|n| = 1, |Q| = 1, cos² + sin² = 1).

``sp.simplify`` is slow and not always conclusive on the lecture's expressions; these checks
are exact and fast instead: an expression is zero under polynomial constraints iff its normal
form modulo a Gröbner basis of the constraints is zero.

Every cos(u) and sin(u) in the expression (for each distinct argument u) is treated as a
variable c_u, s_u with c_u² + s_u² = 1. Arguments are not related to one another: to compare
expressions in θ and θ/2, substitute θ = 2α and apply ``sp.expand_trig`` first.
"""

import sympy as sp


def unit_norm(vector):
    """The constraint Σ v_i² − 1 (zero when the vector or quaternion has unit norm)."""
    return sum(component**2 for component in sp.Matrix(vector)) - 1


def _trig_as_symbols(expressions):
    """Replace cos(u), sin(u) by symbols; return (expressions, extra constraints)."""
    replacements, constraints = {}, []
    arguments = set()
    for expr in expressions:
        for function in expr.atoms(sp.cos, sp.sin):
            arguments.add(function.args[0])
    for index, argument in enumerate(sorted(arguments, key=sp.default_sort_key)):
        c, s = sp.symbols(f"_c{index} _s{index}")
        replacements[sp.cos(argument)] = c
        replacements[sp.sin(argument)] = s
        constraints.append(c**2 + s**2 - 1)
    return [expr.xreplace(replacements) for expr in expressions], constraints, replacements


def is_zero_modulo(expr_or_matrix, constraints=()):
    """True if the expression (or every entry of the matrix) is zero under ``constraints``.

    ``constraints`` are expressions that vanish, e.g. ``[unit_norm(n)]``. Polynomial in the
    symbols once cos/sin are replaced (see the module docstring); for anything else (sqrt,
    atan2, division by a symbol) use a direct ``sp.simplify``.
    """
    if isinstance(expr_or_matrix, sp.MatrixBase):
        entries = list(expr_or_matrix)
    else:
        entries = [sp.sympify(expr_or_matrix)]
    entries = [sp.expand(entry) for entry in entries]
    constraints = [sp.expand(sp.sympify(c)) for c in constraints]
    replaced, trig_constraints, replacements = _trig_as_symbols(entries + constraints)
    entries, constraints = replaced[: len(entries)], replaced[len(entries) :]
    constraints += trig_constraints
    generators = sorted(
        set().union(*(e.free_symbols for e in entries + constraints)), key=sp.default_sort_key
    )
    if not generators:
        return all(entry == 0 for entry in entries)
    basis = sp.groebner(constraints, *generators, order="grevlex") if constraints else None
    for entry in entries:
        if entry == 0:
            continue
        if basis is None:
            return False
        # sp.reduced picks a coefficient domain that fits both (rationals, sqrt(3), …)
        _, remainder = sp.reduced(entry, basis.exprs, *generators, order="grevlex")
        if sp.expand(remainder) != 0:
            return False
    return True


def equal_modulo(a, b, constraints=()):
    """True if a == b (expressions or matrices of one shape) under ``constraints``."""
    if isinstance(a, sp.MatrixBase) or isinstance(b, sp.MatrixBase):
        a, b = sp.Matrix(a), sp.Matrix(b)
        if a.shape != b.shape:
            return False
    return is_zero_modulo(a - b, constraints)


def trig_reduce(expr_or_matrix):
    """The normal form of an expression (or of each matrix entry) modulo sin²u + cos²u = 1.

    Expanded, with every sin u of power 2 or more rewritten through 1 − cos²u, so two
    expressions equal under the Pythagorean identities get the same form, and an expression
    that is zero under them becomes 0: e.g. sin²θ cos φ + cos²θ cos φ → cos φ. Polynomial in
    the cos/sin of each argument (as :func:`is_zero_modulo`); arguments are not related.
    """
    if isinstance(expr_or_matrix, sp.MatrixBase):
        return expr_or_matrix.applyfunc(trig_reduce)
    expr = sp.expand(sp.sympify(expr_or_matrix))
    (replaced,), _, replacements = _trig_as_symbols([expr])
    symbols = list(replacements.values())
    for c, s in zip(symbols[0::2], symbols[1::2], strict=True):
        if replaced.has(s):
            replaced = sp.expand(sp.rem(replaced, s**2 + c**2 - 1, s))
    back = {symbol: function for function, symbol in replacements.items()}
    return sp.expand(replaced.xreplace(back))
