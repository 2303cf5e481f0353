"""Operation counts (slide "Effort de calcul"), counted from the expressions themselves.

:func:`count_ops` walks a SymPy expression tree (or every entry of a matrix):

- an ``Add`` of k terms is k − 1 additions; a subtraction is an addition of a negated term;
- a ``Mul`` of k factors is k − 1 multiplications, but a factor −1 (a sign) is free, so
  μ0λ0 − μ1λ1 counts 2 multiplications and 1 addition, as on the slide;
- a numeric coefficient other than ±1 (the 2 in 2 λ1 λ2) is a multiplication by default;
  pass ``coefficients=False`` not to count it. The slide's composition counts have no
  coefficients, so the choice does not change them;
- x**n with an integer n ≥ 2 is n − 1 multiplications; a division x/y (``x * y**-1``) is
  counted as one multiplication; a bare 1/y as one;
- function applications (sin, sqrt, sign) are not counted, only their arguments;
- nothing is shared: a subexpression that occurs twice is counted twice, as the expanded
  expression would be evaluated term by term.

The ``cost_*`` functions build the expressions of the lecture and count them.
"""

from typing import NamedTuple

import sympy as sp

from .quaternions import (
    pure,
    quat_conjugate,
    quat_product,
    quat_symbols,
    quat_to_matrix,
    quat_to_matrix_slide,
)


class OpCount(NamedTuple):
    """Multiplications, additions (subtractions included) and their sum."""

    mul: int
    add: int
    total: int

    def __add__(self, other):
        return OpCount(self.mul + other.mul, self.add + other.add, self.total + other.total)


def _count(expr, coefficients, factor_of_mul=False):
    """(multiplications, additions) in ``expr``; ``factor_of_mul``: expr is a factor of a Mul."""
    if expr.is_Atom:
        return 0, 0
    mul, add = 0, 0
    if expr.is_Add:
        add += len(expr.args) - 1
        factors_counted = expr.args
    elif expr.is_Mul:
        coefficient, factors = expr.as_coeff_mul()
        operands = len(factors)
        if coefficient not in (1, -1) and coefficients:
            operands += 1
        mul += max(operands - 1, 0)
        factors_counted = factors
    elif expr.is_Pow and expr.exp.is_Integer:
        exponent = abs(int(expr.exp))
        mul += exponent - 1
        if expr.exp < 0 and not factor_of_mul:
            mul += 1  # a bare reciprocal 1/y; inside a Mul the division is already counted
        factors_counted = (expr.base,)
    else:
        factors_counted = expr.args
    for arg in factors_counted:
        arg_mul, arg_add = _count(arg, coefficients, factor_of_mul=expr.is_Mul)
        mul, add = mul + arg_mul, add + arg_add
    return mul, add


def count_ops(expr_or_matrix, coefficients=True):
    """Count the multiplications and additions of an expression or of all entries of a matrix.

    Returns an :class:`OpCount` (mul, add, total). See the module docstring for the rules.
    """
    if isinstance(expr_or_matrix, sp.MatrixBase):
        entries = list(expr_or_matrix)
    else:
        entries = [sp.sympify(expr_or_matrix)]
    mul = add = 0
    for entry in entries:
        entry_mul, entry_add = _count(entry, coefficients)
        mul, add = mul + entry_mul, add + entry_add
    return OpCount(mul, add, mul + add)


def general_matrix(name):
    """3x3 matrix of independent symbols name11 … name33."""
    return sp.Matrix(3, 3, lambda i, j: sp.Symbol(f"{name}{i + 1}{j + 1}"))


def general_vector(name):
    """3x1 column of independent symbols name1 … name3."""
    return sp.Matrix(sp.symbols(f"{name}1:4"))


def cost_matrix_composition():
    """Product of two general 3x3 matrices, entries expanded: 27 ×, 18 + (slide: 45)."""
    return count_ops(general_matrix("a") * general_matrix("b"))


def cost_quaternion_composition():
    """Product (11g) of two general quaternions, expanded: 16 ×, 12 + (slide: 28)."""
    return count_ops(quat_product(quat_symbols("mu"), quat_symbols("lambda")))


def cost_matrix_rotate_vector():
    """R v for a general R and v: 9 ×, 6 +."""
    return count_ops(general_matrix("r") * general_vector("v"))


def cost_quaternion_rotate_vector():
    """Q {0, v} Q* done as two products, the honest way; returns (first, second, total).

    First product P = Q {0, v}: v is pure, so the terms with its zero scalar part drop out
    (12 ×, 8 +). Second product P Q*, P a general quaternion (symbols p0…p3): only its
    vector part is needed, since the scalar part of Q v Q* is known to be zero (12 ×, 9 +);
    the conjugate's signs are free. Total 24 ×, 17 + (41), against 15 for R v: hence the
    slide's "pour la rotation de vecteurs, il faut utiliser les matrices".
    """
    q = quat_symbols("lambda")
    first = count_ops(quat_product(q, pure(general_vector("v"))))
    second = count_ops(quat_product(quat_symbols("p"), quat_conjugate(q))[1:, 0])
    return first, second, first + second


def cost_quaternion_to_matrix():
    """Conversion quaternion → matrix: (slide form as SymPy holds it, derived quadratic form).

    SymPy distributes the 2 of 2(λ0² + λ1²) − 1, so the slide form is counted as
    2λ0² + 2λ1² − 1 (coefficients counted); the derived form is the homogeneous one
    (λ0² + λ1² − λ2² − λ3², …), valid without the unit norm. Products shared between
    entries are counted again in every entry.
    """
    q = quat_symbols("lambda")
    return count_ops(quat_to_matrix_slide(q)), count_ops(quat_to_matrix(q))


def cost_table():
    """The slide's table "Effort de calcul", counted: {"matrices": OpCount, "quaternions": …}."""
    return {"matrices": cost_matrix_composition(), "quaternions": cost_quaternion_composition()}
