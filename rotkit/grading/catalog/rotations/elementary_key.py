"""The key of Exercice 3.1 (:mod:`.elementary`)."""

from __future__ import annotations

import sympy

from rotkit.grading.catalog.rotations.elementary import ex3_1, ex3_1_angles
from rotkit.grading.exercises import answer_key

phi = sympy.Symbol("phi")


def _sym():
    # rotkit.sym is imported on first use, so that a self-check stays fast to import
    from rotkit import sym

    return sym


def _turn(k):
    return sympy.Integer(k) * phi


def _angles(axis="y", k=1):
    table = _sym().angle_table(axis, _turn(k))
    # the geometric angle between two axes is in [0, π]: |k| φ on the diagonal of the plane
    return table.applyfunc(lambda e: sympy.Abs(k) * phi if e == _turn(k) else e)


answer_key(ex3_1_angles, expected=_angles)
answer_key(
    ex3_1,
    expected=lambda axis="y", k=1: _sym().rot(axis, _turn(k)),
    factors=lambda axis="y", k=1: [(axis, _turn(k))],
)
