"""Exercises, in two parts a reader sees: the public :class:`Exercise` and its :class:`Key`.

The **public part** is what a student may know: the id, the kind of answer, the points, the
title, the notebook it is graded in, the :class:`~rotkit.grading.scenario.Scenario` whose
numbers it works on, the statement, the tools rules and the question's own data (``data``:
e.g. the candidate frames of "predict the frame"). The **key** is what computes the answer:
the expected answer, the factors (the elementary rotations in the order performed), the known
mistakes, a function exercise's :class:`~rotkit.grading.function_answers.FunctionSpec`, and the
conditions a draw must meet that read the answer. A catalog keeps the two in separate modules
(``catalog/<assignment>/<scenario>.py`` and ``<scenario>_key.py``); the key module imports the
public one and attaches the key with :func:`answer_key`, never the other way round.

Defining one (the public module, then its key)::

    TWO_TURNS = Scenario("ex3_2a", {"alpha": pi / 2, "beta": pi / 2}, draw=draw_two_turns)
    ex3_2a = register(Exercise(
        id="ex3_2a", kind="matrix", points=1, title=N_("Exercice 3.2 a)"),
        notebook="02-successive-rotations", scenario=TWO_TURNS, statement=statement_a,
    ))
    # …_key.py
    answer_key(ex3_2a, factors=lambda alpha, beta, **_: [("z", alpha), ("y", beta)])

With ``factors`` and no ``expected``, the expected rotation is their composition
(``Options(frame="body")`` for body axes). Otherwise ``expected(**params)`` returns it. How
each kind of answer travels and is checked is the table of :mod:`rotkit.grading.kinds`.
"""

from __future__ import annotations

import random
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from rotkit.grading import variants
from rotkit.grading.diagnose import (
    ambiguous_mistakes,
    compose_factors,
    factor_candidates,
    normalize_factors,
)
from rotkit.grading.feedback import Feedback, fail
from rotkit.grading.function_answers import FunctionSpec
from rotkit.grading.i18n import N_, _
from rotkit.grading.kinds import KINDS, Kind, Options, kind
from rotkit.grading.plain_arrays import raise_if_invalid
from rotkit.grading.scenario import SEPARATION, Scenario, collisions
from rotkit.grading.student_objects import to_plain
from rotkit.grading.tools import (
    GRADER,
    GRADER_WHY,
    NOTEBOOK_API,
    Tools,
    forbidden_in_answer,
    typed_digits,
    unreadable_in_answer,
)

#: How many answers per exercise are kept computed (least recently used dropped).
CACHE_SIZE = 4096

UNREADABLE = N_(
    "The grader reads how an answer was made, and cannot read this one ({shown}: code built "
    "or names bound at run time): write it as plain statements in the cell."
)
TYPED = N_(
    "This answer has digits typed in ({shown}): compute it in the cell, the grader reads how "
    "the answer was made."
)


class Mistake(NamedTuple):
    """A known wrong answer of one exercise. ``answer``: what the mistake gives (for a
    choice, the names picked); ``code``: a key of :data:`rotkit.grading.feedback.CODES`;
    ``message``: what the student is told (a constant marked with ``N_``, or made with
    ``_("… {x} …").format(x=…)`` when the key is called; translated when shown), or None for
    a mistake the kind's own check names (listed so that a draw keeps it apart and the tests
    check that it gets ``code``)."""

    answer: Any
    code: str
    message: str | None = None


class KeyMissing(LookupError):
    """The exercise's answer key is not installed here (a student's copy of the course)."""


@dataclass(frozen=True)
class Key:
    """What computes an exercise's answer (never shown to the student).

    ``expected(**params)``: the expected answer (for ``axis_angle``: ``(axis, angle)``; for
    ``screw``: ``(axis, point, angle, translation)``; for ``choice``: a set of names);
    ``factors(**params)``: the elementary rotations ``[(axis, angle), …]`` in the order
    performed, for the diagnosis (and the expected rotation when ``expected`` is None);
    ``mistakes(**params)``: the exercise's known mistakes, a list of :class:`Mistake` (for an
    array kind an answer within ``atol`` of one, ±q for a quaternion, gets its code and
    message; for a choice, the same set of names); ``function``: a function exercise's
    :class:`FunctionSpec`; ``condition(**params)``: False for numbers that make a poor
    variant for a reason the separation of the answers does not see (the answer's angle too
    close to 0 or π; numbers printed to three decimals that must differ by more);
    ``generic``: False when the kind's generic mistakes are the right answer by the
    exercise's nature (a half turn is its own inverse), so a draw need not keep them apart.
    """

    expected: Callable[..., Any] | None = None
    factors: Callable[..., Sequence] | None = None
    mistakes: Callable[..., Sequence[Mistake]] | None = None
    function: FunctionSpec | None = None
    condition: Callable[..., bool] | None = None
    generic: bool = True


@dataclass(frozen=True, eq=False)
class Exercise:
    """One exercise, its public part. ``id``: the name used in ``check(id, answer)``;
    ``kind``: a key of :data:`KINDS`; ``points``: its points (the notebook's cell metadata is
    made from them by ``make release``); ``title``: marked with ``N_``, shown translated
    (:meth:`shown_title`); ``notebook``: the notebook whose graded cell grades it (its name
    without ``.ipynb``, e.g. ``"02-successive-rotations"``); ``scenario``: the numbers it
    works on (None: the lecture's numbers ``params`` for everyone, a scenario of its own);
    ``statement(**params)``: the exercise as the student reads it, with their numbers
    (Markdown with ``$…$`` LaTeX), made in the current language when it is called;
    ``tools``: what the answer may not use (:meth:`forbidden`); ``options``: how the answer
    is checked beyond its kind (:class:`~rotkit.grading.kinds.Options`, or a dict of its
    fields); ``data(**params)``: the question's own data a notebook may show or compute with
    (``rotkit.grading.data(id)``), never the answer.
    """

    id: str
    kind: str
    points: float = 1.0
    title: str = ""
    notebook: str = ""
    scenario: Scenario | None = None
    params: Mapping[str, Any] = field(default_factory=dict)
    statement: Callable[..., str] | None = None
    tools: Tools | None = None
    options: Options = field(default_factory=Options)
    data: Callable[..., dict] | None = None
    typed: bool = False

    def __post_init__(self):
        try:
            kind(self.kind)
        except ValueError:
            raise ValueError(
                f"{self.id}: kind must be one of {sorted(KINDS)}, got {self.kind!r}"
            ) from None
        if isinstance(self.options, Mapping):
            object.__setattr__(self, "options", Options(**self.options))
        self.rule.check_options(self.options, self.id)
        if self.scenario is None:
            object.__setattr__(self, "scenario", Scenario(self.id, self.params))
        elif self.params:
            raise ValueError(f"{self.id}: the lecture's numbers are the scenario's, not params=")
        object.__setattr__(self, "params", self.scenario.params)
        object.__setattr__(self, "_key", None)
        object.__setattr__(self, "_cache", OrderedDict())
        self.scenario.join(self)

    # the two parts -------------------------------------------------------------------------

    @property
    def rule(self) -> Kind:
        """The row of :data:`rotkit.grading.kinds.TABLE` for this exercise's kind."""
        return kind(self.kind)

    @property
    def key(self) -> Key:
        """The answer key; :class:`KeyMissing` where it is not installed."""
        if self._key is None:
            raise KeyMissing(_("The answer key of {id} is not installed here.").format(id=self.id))
        return self._key

    @property
    def has_key(self) -> bool:
        return self._key is not None

    # parameters ---------------------------------------------------------------------------

    @property
    def draw(self):
        """The scenario's draw (None: everyone has the lecture's numbers)."""
        return self.scenario.draw

    def params_for(self, student: str | None = None, salt: str = variants.DEFAULT_SALT):
        """The parameters of ``student``'s variant (:meth:`Scenario.params_for`)."""
        return self.scenario.params_for(student, salt)

    def draw_params(self, rng: random.Random) -> dict[str, Any]:
        """Parameters drawn with ``rng`` (a practice variant's), well posed."""
        return self.scenario.draw_params(rng)

    def ambiguities(self, params) -> list[str]:
        """Why these parameters make a poor variant of this exercise (empty when they are
        fine): two answers its check tells apart are within
        :data:`~rotkit.grading.scenario.SEPARATION` (the right one, the factors' mistakes,
        the kind's generic mistakes, the known mistakes, two known mistakes of one code with
        other messages; ±q for a quaternion), or the key's condition fails
        (:mod:`rotkit.grading.scenario`)."""
        key, rule = self.key, self.rule
        p = self._resolve(params)
        if key.condition is not None and not key.condition(**p):
            return ["the key's condition on the draw fails"]
        found = []
        factors = self.factors_for(p)
        if factors is not None and rule.from_rotation is not None:
            found += ambiguous_mistakes(factors, self.options.frame, self.kind, SEPARATION)
        if rule.comparable is None:
            return found
        expected = self.expected_for(p)
        named = [(rule.comparable(expected), "ok")]
        if factors is None and key.generic:
            named += [(rule.comparable(a), code) for a, code in rule.generic(expected)]
        known = self.mistakes_for(p)
        mistakes = [(rule.comparable(m.answer), m.code) for m in known]
        named += mistakes
        found += collisions(named, sign_free=rule.sign_free)
        # two known mistakes of one code with other messages: the first would hide the second
        told = [m for m in known if m.message is not None]
        for code in dict.fromkeys(m.code for m in told):
            same = [(rule.comparable(m.answer), m.message) for m in told if m.code == code]
            found += [f"{code}: {why}" for why in collisions(same, sign_free=rule.sign_free)]
        if mistakes and factors is not None and rule.from_rotation is not None:
            candidates = []
            for code, _message, M in factor_candidates(
                normalize_factors(factors), self.options.frame
            ):
                try:
                    candidates.append((rule.comparable(rule.from_rotation(M)), code))
                except ValueError:
                    # not a rotation (a factor's axis not of unit length): no answer of this
                    # kind is that candidate
                    continue
            found += collisions(mistakes, candidates, sign_free=rule.sign_free)
        return found

    def statement_for(self, params=None) -> str:
        """The student's statement (Markdown), or the title when there is no template."""
        if self.statement is None:
            return _(self.title)
        return self.statement(**self._resolve(params))

    def shown_title(self) -> str:
        """The title in the current language."""
        return _(self.title)

    def data_for(self, params=None) -> dict:
        """The question's own data for these parameters (``{}`` when it has none)."""
        return {} if self.data is None else dict(self.data(**self._resolve(params)))

    def _resolve(self, params) -> dict[str, Any]:
        merged = dict(self.params)
        if params:
            merged.update(params)
        return merged

    def _cached(self, what: str, params, compute):
        """``compute(params)``, kept in an LRU of :data:`CACHE_SIZE` entries (a class's
        draws, expected answers and factors, so a grader worker does not redraw them)."""
        merged = self._resolve(params)
        key = (what, repr(sorted(merged.items())))
        cache = self._cache
        if key in cache:
            cache.move_to_end(key)
        else:
            cache[key] = compute(merged)
            if len(cache) > CACHE_SIZE:
                cache.popitem(last=False)
        return cache[key]

    # the key, for these parameters -----------------------------------------------------------

    def factors_for(self, params=None):
        """The factors ``[(axis, angle), …]`` in the order performed, or None."""
        if self.key.factors is None:
            return None
        return self._cached("factors", params, lambda p: list(self.key.factors(**p)))

    def expected_for(self, params=None):
        """The expected answer for ``params`` (defaults if None); computed once and cached."""
        return self._cached("expected", params, self._compute_expected)

    def mistakes_for(self, params=None) -> list[Mistake]:
        """The known mistakes for ``params``, as :class:`Mistake` records."""
        if self.key.mistakes is None:
            return []
        return [Mistake(*m) for m in self.key.mistakes(**self._resolve(params))]

    def _compute_expected(self, p):
        key = self.key
        if key.function is not None:
            return key.function
        if key.expected is not None:
            return key.expected(**p)
        frame = self.options.frame
        return self.rule.from_rotation(compose_factors(normalize_factors(key.factors(**p)), frame))

    # checking -----------------------------------------------------------------------------

    def serialize(self, answer):
        """The student's answer as plain JSON data (runs the function, for kind "function")."""
        return self.rule.serialize(answer, self.key.function)

    def check_data(self, data, params=None) -> Feedback:
        """The verdict on plain data (from :meth:`serialize` or a payload)."""
        expected = self.expected_for(params)
        feedback = self.rule.check(data, expected, self.factors_for(params), self.options)
        if feedback.passed:
            return feedback
        known = self._known_mistake(data, expected, params)
        return feedback if known is None else known

    def _known_mistake(self, data, expected, params) -> Feedback | None:
        """The exercise's own diagnosis of a wrong answer: a known mistake (told by the
        kind's :attr:`~rotkit.grading.kinds.Kind.known`), or the rows that are wrong."""
        known = [m for m in self.mistakes_for(params) if m.message is not None]
        if self.rule.known is None or (not known and not self.options.rows):
            return None
        return self.rule.known(data, expected, known, self.options)

    def check(self, answer, params=None) -> Feedback:
        """Serialize, then check the data: exactly what the graded cell and the grader do."""
        return self.check_data(self.serialize(answer), params)

    def forbidden(self, cells: list[str], current: int) -> Feedback | None:
        """The ``forbidden`` Feedback if the answer checked in ``cells[current]`` was made in
        a way the grader cannot read (:func:`~rotkit.grading.tools.unreadable_in_answer`),
        has digits typed in (unless ``typed``), or uses a tool this exercise does not allow,
        or the grader itself (every exercise refuses that:
        :data:`rotkit.grading.tools.GRADER`, beyond the notebook's API and what
        ``tools.allow`` names); None otherwise."""
        given = self.tools.allow if self.tools is not None else NOTEBOOK_API
        rules = [(GRADER, given, _(GRADER_WHY))]
        if self.tools is not None:
            rules.insert(0, (self.tools.forbid, self.tools.allow, self.tools.reason()))
        used = unreadable_in_answer(cells, current, self.id)
        for forbid, allow, _why in rules:
            used += [u for u in forbidden_in_answer(cells, current, self.id, forbid, allow)
                     if u.startswith("<")]  # fmt: skip
        if used:
            return fail("forbidden", _(UNREADABLE).format(shown=_shown(dict.fromkeys(used))))
        if not self.typed:
            digits = typed_digits(cells, current, self.id)
            if digits:
                return fail("forbidden", _(TYPED).format(shown=_shown(dict.fromkeys(digits))))
        for forbid, allow, why in rules:
            used = forbidden_in_answer(cells, current, self.id, forbid, allow)
            if used:
                return fail(
                    "forbidden",
                    _("{why} (your answer uses {shown}.)").format(why=why, shown=_shown(used)),
                )
        return None

    def tells_other_variants(self) -> bool:
        """Whether a wrong answer may be told ``other_variant``: not for a function (run on
        inputs of its own), nor for a choice whose labels are shuffled per student (a wrong
        letter may be another variant's right one by chance, which says nothing)."""
        return self.rule.other_variant and not self.options.shuffled

    def judge(self, data, params=None, others=()) -> Feedback:
        """:meth:`check_data`, and for a wrong answer whether it is right for one of the
        ``others``, ``(label, params)`` pairs of other variants (the lecture's numbers, other
        students'): then the code is ``other_variant``, and the answer still scores zero."""
        feedback = self.check_data(data, params)
        if feedback.passed or not self.tells_other_variants():
            return feedback
        for label, other in others:
            if other != params and self.check_data(data, other).passed:
                return fail(
                    "other_variant",
                    _(
                        "This is the right answer for {label}, not for your own numbers: "
                        "work with the numbers of your exercise statement."
                    ).format(label=_(label)),
                )
        return feedback


def _shown(used) -> str:
    return ", ".join(f"`{u.strip('<>')}`" for u in list(used)[:3])


def answer_key(
    exercise: Exercise,
    *,
    expected: Callable[..., Any] | None = None,
    factors: Callable[..., Sequence] | None = None,
    mistakes: Callable[..., Sequence] | None = None,
    function: FunctionSpec | None = None,
    condition: Callable[..., bool] | None = None,
    generic: bool = True,
) -> Exercise:
    """Attach the key to a public exercise (what a ``<scenario>_key.py`` module does, once
    per exercise). A function exercise needs ``function``; any other ``expected``, or
    ``factors`` for a kind defined by a rotation (matrix, quaternion)."""
    if not isinstance(exercise, Exercise):
        raise TypeError(f"answer_key() takes an Exercise, got {type(exercise).__name__}")
    rule = exercise.rule
    if rule.runs_spec or function is not None:
        if not rule.runs_spec or function is None:
            raise ValueError(f"{exercise.id}: function= goes with kind 'function', and back")
    elif expected is None and not (factors is not None and rule.from_rotation is not None):
        raise ValueError(
            f"{exercise.id}: give expected=, or factors= for a matrix or quaternion exercise"
        )
    if exercise._key is not None:
        raise ValueError(f"{exercise.id}: its answer key is already attached")
    key = Key(expected, factors, mistakes, function, condition, generic)
    object.__setattr__(exercise, "_key", key)
    exercise._cache.clear()
    return exercise


def to_numbers(value):
    """A trusted value (expected answer, known mistake) as plain data: nested lists of floats
    (ragged for an axis/angle or a screw)."""
    data = to_plain(value)
    raise_if_invalid(data)
    return data


def plain_params(params: Mapping[str, Any]) -> dict:
    """Parameters as plain JSON (for display or a payload's information)."""
    return {k: (to_plain(v) if not isinstance(v, str) else v) for k, v in params.items()}


__all__ = [
    "Exercise",
    "KINDS",
    "Key",
    "KeyMissing",
    "Mistake",
    "answer_key",
    "plain_params",
    "to_numbers",
]
