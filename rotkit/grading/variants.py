"""Variants: each student's own parameters, drawn from (course salt, exercise id, student id).

The seed is the SHA-256 of the three, so a student's numbers are the same in the self-check,
the graded cell and the trusted grader, and change with the salt (next year's class) and
with the student. The seed is not a secret: the grader never takes the parameters from the
kernel, it recomputes them from the student id it trusts (the folder ``submitted/<id>/``).

Layer 4 of :mod:`rotkit.grading` (beside :mod:`~rotkit.grading.exercises`), plus the
helpers the catalog's ``draw`` functions share: angles in whole degrees, away from the
values that make two mistakes look alike.
"""

from __future__ import annotations

import hashlib
import math
import random
import re

import numpy as np

from rotkit.grading.i18n import _

#: The salt of a course that sets none (the release and the grader must agree on one).
DEFAULT_SALT = "rotkit"
#: What a student id may look like: letters, digits and ``._@-``, 1 to 64 of them.
ID_PATTERN = r"[A-Za-z0-9][A-Za-z0-9._@-]{0,63}"
#: How many times a draw is retried to find parameters whose mistakes stay distinct.
MAX_REDRAWS = 64


def seed(salt: str, exercise_id: str, student: str) -> int:
    """The 64-bit seed of one student's variant of one exercise."""
    digest = hashlib.sha256(f"{salt}\0{exercise_id}\0{student}".encode()).digest()
    return int.from_bytes(digest[:8], "big")


def rng_for(salt: str, exercise_id: str, student: str) -> random.Random:
    return random.Random(seed(salt, exercise_id, student))


def check_student_id(student, pattern: str = ID_PATTERN) -> str:
    """``student`` stripped, if it has the course's form; ValueError saying what came."""
    if not isinstance(student, str):
        raise TypeError(
            _("a student id is a string, e.g. '123456'; got {name}").format(
                name=type(student).__name__
            )
        )
    text = student.strip()
    if not re.fullmatch(pattern, text):
        raise ValueError(
            _(
                "{student} does not look like a student id of this course "
                "(expected the form {pattern})"
            ).format(student=repr(student), pattern=pattern)
        )
    return text


# --- what draw functions share -------------------------------------------------------------------


def angle_deg(rng: random.Random, low: int = 20, high: int = 160, *, signed: bool = True) -> int:
    """A whole number of degrees with low ≤ |a| ≤ high, not a multiple of 45° (quarter and
    half turns give permutation matrices that can be guessed, and make mistakes coincide)."""
    while True:
        a = rng.randint(low, high)
        if a % 45:
            return -a if signed and rng.random() < 0.5 else a


def radians(degrees: float) -> float:
    return math.radians(degrees)


def angle(rng: random.Random, low: int = 20, high: int = 160, *, signed: bool = True) -> float:
    """:func:`angle_deg` in radians."""
    return math.radians(angle_deg(rng, low, high, signed=signed))


def plain(a):
    """An array as nested tuples of floats (a float for a scalar): parameters stay plain,
    hashable data that a student cannot alter in place by mistake."""
    a = np.asarray(a, dtype=np.float64)
    if a.ndim == 0:
        return float(a)
    return tuple(plain(x) for x in a)


def two_axes(rng: random.Random) -> tuple[str, str]:
    """Two different coordinate axes, in random order."""
    first, second = rng.sample(("x", "y", "z"), 2)
    return first, second


def unit_axis(rng: random.Random, *, off_planes: float = 0.25) -> tuple[float, float, float]:
    """A random unit axis whose components are all at least ``off_planes`` in size (off
    the coordinate planes, so that no swap of components or signs gives it back), rounded
    to three decimals before normalising so that it prints exactly."""
    while True:
        v = [rng.choice((-1, 1)) * rng.uniform(off_planes, 1.0) for _ in range(3)]
        v = [round(c, 3) for c in v]
        n = math.sqrt(sum(c * c for c in v))
        u = tuple(c / n for c in v)
        if min(abs(c) for c in u) >= off_planes * 0.8 and len({round(abs(c), 2) for c in u}) == 3:
            return u
