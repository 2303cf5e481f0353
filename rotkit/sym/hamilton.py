"""The multiplication table of the quaternion units 1, i, j, k, derived from Hamilton's rules
(11e) i² = j² = k² = ijk = −1 (slide "Parties imaginaires").

Nothing but (11e) and associativity is assumed. A product of units is a *word* such as
"ijk"; a word is reduced by cancelling a repeated letter, xx = −1. Starting from the
equation ijk = −1, both sides are multiplied on the left or on the right by a unit and
reduced, until every product of two different units stands alone on one side, e.g.

    ijk = −1  ⇒ (× k on the right)  ijkk = −k  ⇒  ij(−1) = −k  ⇒  ij = k.

The search is breadth first, so each product is reached by the shortest such chain.
"""

from collections import deque
from dataclasses import dataclass
from functools import cache

LETTERS = "ijk"


def reduce_word(word):
    """Cancel squares in a word of units: returns (sign, reduced word), e.g. "ijj" → (−1, "i")."""
    sign, letters = 1, []
    for letter in word:
        if letters and letters[-1] == letter:
            letters.pop()
            sign = -sign
        else:
            letters.append(letter)
    return sign, "".join(letters)


def format_side(sign, word):
    """Write ±word as on paper: "k", "−k", "−1", "ij"."""
    text = word or "1"
    return text if sign > 0 else "−" + text


@dataclass(frozen=True)
class UnitEquation:
    """lhs = sign · rhs, with lhs and rhs reduced words ("" is the unit 1)."""

    lhs: str
    sign: int
    rhs: str

    def __str__(self):
        return f"{format_side(1, self.lhs)} = {format_side(self.sign, self.rhs)}"


@dataclass(frozen=True)
class UnitProduct:
    """The derived product of two different imaginary units, with the steps that led to it.

    ``left`` ``right`` = ``sign`` · ``result``, e.g. i j = +1 · k. ``steps`` is a list of
    strings, one per multiplication, starting from ijk = −1.
    """

    left: str
    right: str
    sign: int
    result: str
    steps: tuple

    def __str__(self):
        return f"{self.left}{self.right} = {format_side(self.sign, self.result)}"


def _multiply(equation, letter, side):
    """Multiply both sides of ``equation`` by ``letter`` on ``side``; return (raw, reduced)."""
    if side == "left":
        raw_lhs, raw_rhs = letter + equation.lhs, letter + equation.rhs
    else:
        raw_lhs, raw_rhs = equation.lhs + letter, equation.rhs + letter
    lhs_sign, lhs = reduce_word(raw_lhs)
    rhs_sign, rhs = reduce_word(raw_rhs)
    raw = f"{raw_lhs} = {format_side(equation.sign, raw_rhs)}"
    return raw, UnitEquation(lhs, lhs_sign * rhs_sign * equation.sign, rhs)


def _as_product(equation):
    """If the equation reads xy = ±z (either way round), return (x, y, sign, z)."""
    for two, one in ((equation.lhs, equation.rhs), (equation.rhs, equation.lhs)):
        if len(two) == 2 and len(one) == 1:
            return two[0], two[1], equation.sign, one
    return None


@cache
def derive_unit_products(max_length=4):
    """Derive ij, jk, ki, ji, kj, ik from (11e): a dict {(x, y): UnitProduct}."""
    start = UnitEquation("ijk", -1, "")
    parents = {start: None}
    queue = deque([start])
    found = {}
    while queue and len(found) < 6:
        equation = queue.popleft()
        for letter in LETTERS:
            for side in ("left", "right"):
                raw, reduced = _multiply(equation, letter, side)
                if reduced in parents or max(len(reduced.lhs), len(reduced.rhs)) > max_length:
                    continue
                step = f"{equation}  | × {letter} on the {side}:  {raw}  ⇒  {reduced}"
                parents[reduced] = (equation, step)
                queue.append(reduced)
                product = _as_product(reduced)
                if product and product[:2] not in found:
                    found[product[:2]] = _with_steps(product, reduced, parents)
    return found


def _with_steps(product, equation, parents):
    steps = []
    while parents[equation] is not None:
        equation, step = parents[equation]
        steps.append(step)
    left, right, sign, result = product
    return UnitProduct(left, right, sign, result, tuple(reversed(steps)))


@cache
def unit_table():
    """Multiplication table of the units: {(u, v): (sign, w)} with u v = sign · w.

    Units are the strings "1", "i", "j", "k". Built from (11e): 1 is neutral, x x = −1 for
    an imaginary unit x, and the six products of different units come from
    :func:`derive_unit_products`.
    """
    table = {}
    for unit in "1" + LETTERS:
        table["1", unit] = (1, unit)
        table[unit, "1"] = (1, unit)
    for letter in LETTERS:
        table[letter, letter] = (-1, "1")
    for (left, right), product in derive_unit_products().items():
        table[left, right] = (product.sign, product.result)
    return table
