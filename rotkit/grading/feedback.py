"""The verdict of a check: :class:`Feedback`, and the list of its codes.

A Feedback says whether an answer passed, why not in one code from :data:`CODES`, and in
words for the student. It never contains the expected answer: messages describe the
mistake ("composed in the wrong order"), not the solution.
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from dataclasses import dataclass

from rotkit.grading.i18n import N_, _

_ENGLISH: dict[str, str] = {
    "ok": N_("the answer is right"),
    "wrong_shape": N_("not the shape asked for (e.g. a 2×2 matrix, 3 numbers for a quaternion)"),
    "not_numeric": N_("something that is not a number (a string, None, a free symbol, ...)"),
    "not_finite": N_("NaN or infinity in the answer"),
    "reflection": N_("orthogonal but det = −1: a reflection, not a rotation"),
    "not_orthogonal": N_("a matrix meant as a rotation that is not orthogonal"),
    "scalar_last": N_("a quaternion written (λ1, λ2, λ3, λ0), scalar last"),
    "half_angle": N_("θ where θ/2 belongs, or θ/2 (or θ/4) where θ belongs"),
    "degrees": N_("an angle in degrees used as radians"),
    "wrong_order": N_("the right rotations composed in the other order (fixed vs body axes)"),
    "inverse": N_("the inverse: transposed matrix, conjugate quaternion, reversed axis or angle"),
    "wrong_axis": N_("a rotation about another axis"),
    "not_unit": N_("an axis or quaternion that is not of unit length"),
    "not_equivalent": N_("a symbolic answer not equal to the expected expression"),
    "forbidden": N_(
        "a tool the exercise does not allow (the function it asks you to write, a "
        "library call that does the work)"
    ),
    "other_variant": N_(
        "the right answer to another variant (the lecture's numbers, another "
        "student's), not to the student's own"
    ),
    "no_identity": N_("no student id yet, so the exercise does not know the student's numbers"),
    "wrong": N_("wrong, with no more specific diagnosis"),
    "error": N_("the checker itself failed (not the student's fault): tell the instructor"),
}


class _Described(Mapping):
    """code → what it means, read in the current language (:mod:`rotkit.grading.i18n`)."""

    def __init__(self, english: dict[str, str]):
        self.english = dict(english)

    def __getitem__(self, code: str) -> str:
        return _(self.english[code])

    def __contains__(self, code) -> bool:
        return code in self.english

    def __iter__(self):
        return iter(self.english)

    def __len__(self) -> int:
        return len(self.english)

    def __repr__(self) -> str:
        return repr(dict(self))


#: Every code a check may return, most specific diagnoses first, with what it means (in the
#: current language; ``CODES.english``: the English descriptions, the catalog's message ids).
CODES: Mapping[str, str] = _Described(_ENGLISH)


@dataclass(frozen=True)
class Feedback:
    """The verdict on one answer.

    ``passed``: whether the answer is accepted; ``code``: one key of :data:`CODES`;
    ``message``: plain words for the student, never the expected answer; ``points`` and
    ``max_points``: filled in by :func:`rotkit.grading.check` from the exercise (``None``
    when a bare check function is called).

    ``str(feedback)`` is a one-line plain-text verdict ("✓ ..." or "✗ ..."); in Jupyter
    the object displays as the same line, green or red.
    """

    passed: bool
    code: str
    message: str
    points: float | None = None
    max_points: float | None = None
    #: for a wrong answer that is partly right (a function right on some kinds of input):
    #: the share of the points it earns, in (0, 1); None for all or nothing
    fraction: float | None = None

    def __post_init__(self):
        if self.code not in CODES:
            raise ValueError(f"Feedback code must be one of {sorted(CODES)}, got {self.code!r}")
        if self.fraction is not None and not 0.0 <= self.fraction <= 1.0:
            raise ValueError(f"Feedback fraction must be in [0, 1], got {self.fraction!r}")

    def __bool__(self) -> bool:
        return bool(self.passed)

    @property
    def symbol(self) -> str:
        return "✓" if self.passed else "✗"

    def _score(self) -> str:
        if self.max_points is None:
            return ""
        points = self.points if self.points is not None else 0
        return f" [{points:g}/{self.max_points:g}]"

    def __str__(self) -> str:
        return f"{self.symbol} {self.message}{self._score()}"

    def _repr_html_(self) -> str:
        colour = "#1a7f37" if self.passed else "#cf222e"
        return (
            f'<div style="color:{colour};font-weight:600" '
            f'data-rotkit-code="{html.escape(self.code)}">'
            f"{html.escape(str(self))}</div>"
        )

    def _repr_pretty_(self, printer, cycle) -> None:  # IPython's plain-text display
        printer.text(str(self))

    def with_points(self, max_points: float | None) -> Feedback:
        """A copy with ``points`` = ``max_points`` if passed, ``fraction`` × ``max_points``
        if partly right, else 0."""
        if max_points is None:
            return self
        earned = max_points if self.passed else round((self.fraction or 0.0) * max_points, 6)
        return type(self)(self.passed, self.code, self.message, earned, max_points, self.fraction)


def ok(message: str | None = None) -> Feedback:
    """A passed Feedback; the message "Correct." (in the current language) by default."""
    return Feedback(True, "ok", _("Correct.") if message is None else message)


def fail(code: str, message: str) -> Feedback:
    return Feedback(False, code, message)
