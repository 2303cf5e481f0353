"""Exercises, defined once: what kind of answer, how to compute the expected one, points.

An :class:`Exercise` holds no answer, only how to compute it from its parameters, so the
same definition serves the self-check cell, the graded cell and the trusted grader, and the
parameters (angles, axes) can later be drawn per student (``draw``) with the expected answer
recomputed from them. Exercises live in the catalog modules (:mod:`rotkit.grading.catalog`),
one per assignment, and are found by id with :func:`rotkit.grading.catalog.get`. How each
kind of answer travels and is checked is the table of :mod:`rotkit.grading.kinds`.

Adding one (in a catalog module)::

    register(Exercise(
        id="ex3_2a", kind="matrix", points=1, title="Exercice 3.2 a)",
        params={"alpha": pi / 2, "beta": pi / 2},
        factors=lambda alpha, beta: [("z", alpha), ("y", beta)],  # in the order performed
    ))

With ``factors`` and no ``expected``, the expected rotation is their composition
(``options={"frame": "body"}`` for body axes). Otherwise ``expected(**params)`` returns it.
"""

from __future__ import annotations

import random
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rotkit.grading import checks, variants
from rotkit.grading.coerce import Invalid, as_array, raise_if_invalid
from rotkit.grading.diagnose import ambiguous_mistakes, compose_factors, normalize_factors
from rotkit.grading.feedback import Feedback, fail
from rotkit.grading.i18n import _
from rotkit.grading.kinds import KINDS, kind
from rotkit.grading.reading import normalize_choice, to_plain
from rotkit.grading.tools import GRADER, GRADER_WHY, NOTEBOOK_API, forbidden_in_answer
from rotkit.quaternions import quat_from_matrix

#: Entries kept by each exercise's cache of draws, expected answers and factors (about three
#: per student): a class of 1,000 stays cached.
CACHE_SIZE = 4096


@dataclass(frozen=True, eq=False)
class Exercise:
    """One exercise.

    ``id``: the name used in ``check(id, answer)``; ``kind``: a key of :data:`KINDS`;
    ``expected(**params)``: the expected answer (for ``axis_angle``: ``(axis, angle)``; for
    ``screw``: ``(axis, point, angle, translation)``; for ``choice``: a set of names);
    ``params``: default parameters; ``factors(**params)``: the elementary rotations in the
    order performed, for the diagnosis (and the expected rotation if ``expected`` is None);
    ``points``: the exercise's points (also in the nbgrader cell metadata);
    ``options``: passed to the check (``frame``, ``atol``, ``symbols``, ``choices``,
    ``angle``); ``draw(rng)``: per-student parameters (a ``random.Random`` in, a dict out);
    ``function``: for kind ``function``, a :class:`rotkit.grading.functions.FunctionSpec`;
    ``mistakes(**params)``: known wrong answers specific to this exercise, a list of
    ``(wrong_answer, code, message)``: an answer that fails the generic check and equals one
    of them (entries within ``atol``; ±q for a quaternion) gets that code and message (the
    message is translated when it is shown, ``_(message)``: a constant is marked with ``N_``,
    one with numbers is made with ``_("… {x} …").format(x=…)`` when ``mistakes`` is called). For
    kind ``vector``, ``options["rows"]`` names the rows of the expected array, and an answer
    of the right shape matching no known mistake is told which rows are wrong.
    ``statement(**params)``: the exercise as the student reads it, with their numbers
    (Markdown with ``$…$`` LaTeX), e.g. "a rotation by 35° about z, then by −70° about y",
    made in the current language when it is called (``_("… {angle} …").format(…)``).
    ``title``: marked with ``N_``, shown translated (:meth:`shown_title`); the data (reports)
    keep the English.
    ``tools``: a :class:`rotkit.grading.tools.Tools`, what the answer may not use (checked
    on the answer's source by the self-check and by the grader: :meth:`forbidden`).
    ``same_numbers_as``: the id of an exercise whose variant this one shares (3.2 b is 3.2 a's
    turns in the other order): the seed is drawn from that id, so with the same ``draw``
    the student's numbers are the same. For kind ``choice``, ``mistakes`` lists wrong sets
    of names: ``(names, code, message)``, and ``options["shuffled"]`` says the labels are
    shuffled per student (then no answer is told ``other_variant``).
    """

    id: str
    kind: str
    expected: Callable[..., Any] | None = None
    params: Mapping[str, Any] = field(default_factory=dict)
    factors: Callable[..., Sequence] | None = None
    points: float = 1.0
    title: str = ""
    options: Mapping[str, Any] = field(default_factory=dict)
    draw: Callable[[random.Random], Mapping[str, Any]] | None = None
    function: Any = None
    mistakes: Callable[..., Sequence] | None = None
    statement: Callable[..., str] | None = None
    tools: Any = None
    same_numbers_as: str = ""

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"{self.id}: kind must be one of {sorted(KINDS)}, got {self.kind!r}")
        if self.kind == "function":
            if self.function is None:
                raise ValueError(f"{self.id}: a function exercise needs function=FunctionSpec(...)")
        elif self.expected is None and not (self.factors and self.kind in ("matrix", "quaternion")):
            raise ValueError(f"{self.id}: give expected=, or factors= for a matrix/quaternion")
        object.__setattr__(self, "_cache", OrderedDict())

    # parameters ---------------------------------------------------------------------------

    def params_for(self, student: str | None = None, salt: str = variants.DEFAULT_SALT):
        """The parameters of ``student``'s variant: the defaults (the lecture's numbers) for
        ``student=None`` or an exercise without ``draw``; otherwise drawn from the seed of
        (salt, exercise id — or ``same_numbers_as`` —, student id), so always the same for
        the same three. A draw whose diagnosable mistakes would look alike
        (:meth:`ambiguities`) is drawn again. Computed once per student and salt."""
        if student is None or self.draw is None:
            return dict(self.params)
        seed_id = self.same_numbers_as or self.id
        drawn = self._cached(
            f"draw:{seed_id}:{salt}:{student}",
            None,
            lambda _: self.draw_params(variants.rng_for(salt, seed_id, student)),
        )
        return dict(drawn)

    def draw_params(self, rng: random.Random) -> dict[str, Any]:
        """Parameters drawn with ``rng`` (also a practice variant's), well posed."""
        for _attempt in range(variants.MAX_REDRAWS):
            drawn = dict(self.params)
            drawn.update(self.draw(rng))
            if not self.ambiguities(drawn):
                return drawn
        raise RuntimeError(f"{self.id}: no well-posed variant in {variants.MAX_REDRAWS} draws")

    def ambiguities(self, params) -> list[str]:
        """Why these parameters make a poor variant (empty when they are fine): two of the
        diagnosable mistakes give the same answer, or one gives the right answer."""
        found = []
        if self.factors is not None and self.kind in ("matrix", "quaternion"):
            frame = self.options.get("frame", "fixed")
            found += ambiguous_mistakes(self.factors(**params), frame, self.kind)
        if self.mistakes is not None and kind(self.kind).arrays:
            expected = np.asarray(to_numbers(self.expected_for(params)), dtype=np.float64)
            for wrong, code, _message in self.mistakes(**params):
                wrong = np.asarray(to_numbers(wrong), dtype=np.float64)
                if wrong.shape == expected.shape and np.allclose(wrong, expected, atol=1e-3):
                    found.append(f"the known mistake {code!r} gives the right answer")
        return found

    def statement_for(self, params=None) -> str:
        """The student's statement (Markdown), or the title when there is no template."""
        if self.statement is None:
            return _(self.title)
        return self.statement(**self._resolve(params))

    def shown_title(self) -> str:
        """The title in the current language."""
        return _(self.title)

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
        try:
            value = cache[key]
        except KeyError:
            value = cache[key] = compute(merged)
            if len(cache) > CACHE_SIZE:
                cache.popitem(last=False)
        else:
            cache.move_to_end(key)
        return value

    def factors_for(self, params=None):
        if self.factors is None:
            return None
        return self._cached("factors", params, lambda p: list(self.factors(**p)))

    def expected_for(self, params=None):
        """The expected answer for ``params`` (defaults if None); computed once and cached."""
        return self._cached("expected", params, self._compute_expected)

    def _compute_expected(self, p):
        if self.kind == "function":
            return self.function
        if self.expected is not None:
            return self.expected(**p)
        frame = self.options.get("frame", "fixed")
        R = compose_factors(normalize_factors(self.factors(**p)), frame)
        return quat_from_matrix(R) if self.kind == "quaternion" else R

    # checking -----------------------------------------------------------------------------

    def serialize(self, answer, params=None):
        """The student's answer as plain JSON data (runs the function, for kind "function")."""
        return kind(self.kind).serialize(answer, self.function)

    def check_data(self, data, params=None) -> Feedback:
        """The verdict on plain data (from :meth:`serialize` or a payload)."""
        expected = self.expected_for(params)
        feedback = kind(self.kind).check(
            data, expected, self.factors_for(params), dict(self.options)
        )
        if feedback.passed or self.kind == "function":
            return feedback
        known = self._known_mistake(data, expected, params)
        return feedback if known is None else known

    def _known_mistake(self, data, expected, params) -> Feedback | None:
        """The exercise's own diagnosis of a wrong answer: a listed mistake, or wrong rows."""
        rows = self.options.get("rows")
        if self.kind == "choice" and self.mistakes is not None:
            return self._known_choice(data, params)
        if not kind(self.kind).arrays or (self.mistakes is None and not rows):
            return None
        expected = np.asarray(to_numbers(expected), dtype=np.float64)
        shape = kind(self.kind).shape
        try:
            answer = as_array(data, expected.shape if shape is None else shape)
        except Invalid:
            return None
        atol = self.options.get("atol", checks.ATOL)
        signs = (1.0, -1.0) if self.kind == "quaternion" else (1.0,)
        known = self.mistakes(**self._resolve(params)) if self.mistakes else ()
        for wrong, code, message in known:
            wrong = np.asarray(to_numbers(wrong), dtype=np.float64)
            if wrong.shape == answer.shape and any(
                np.all(np.abs(answer - s * wrong) <= atol) for s in signs
            ):
                return fail(code, _(message))
        if rows and self.kind == "vector" and expected.ndim == 2:
            bad = [
                name
                for name, a, e in zip(rows, answer, expected, strict=True)
                if not np.all(np.abs(a - e) <= atol)
            ]
            return fail(
                "wrong",
                _("Not right: {rows} (the other rows are right).").format(
                    rows=", ".join(_(name) for name in bad)
                ),
            )
        return None

    def _known_choice(self, data, params) -> Feedback | None:
        if type(data) is not list or not all(type(x) is str for x in data):
            return None
        got = {normalize_choice(x) for x in data}
        for names, code, message in self.mistakes(**self._resolve(params)):
            if got == {normalize_choice(n) for n in names}:
                return fail(code, _(message))
        return None

    def check(self, answer, params=None) -> Feedback:
        """Serialize, then check the data: exactly what the graded cell and the grader do."""
        return self.check_data(self.serialize(answer, params), params)

    def forbidden(self, cells: list[str], current: int) -> Feedback | None:
        """The ``forbidden`` Feedback if the cells that made the answer checked in
        ``cells[current]`` use a tool this exercise does not allow, or the grader itself
        (every exercise refuses that: :data:`rotkit.grading.tools.GRADER`, beyond the
        notebook's API and what ``tools.allow`` names, e.g. the question's own data); None
        otherwise."""
        given = self.tools.allow if self.tools is not None else NOTEBOOK_API
        rules = [(GRADER, given, _(GRADER_WHY))]
        if self.tools is not None:
            rules.insert(0, (self.tools.forbid, self.tools.allow, self.tools.reason()))
        for forbid, allow, why in rules:
            used = forbidden_in_answer(cells, current, self.id, forbid, allow)
            if used:
                shown = ", ".join(f"`{u.strip('<>')}`" for u in used[:3])
                return fail(
                    "forbidden", _("{why} (your answer uses {shown}.)").format(why=why, shown=shown)
                )
        return None

    def judge(self, data, params=None, others=()) -> Feedback:
        """:meth:`check_data`, and for a wrong answer whether it is right for one of the
        ``others``, ``(label, params)`` pairs of other variants (the lecture's numbers, other
        students'): then the code is ``other_variant``, and the answer still scores zero."""
        feedback = self.check_data(data, params)
        # a choice whose labels are shuffled per student (options["shuffled"]): a wrong letter
        # may be another variant's right one by chance, so it says nothing
        if feedback.passed or self.kind == "function" or self.options.get("shuffled"):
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


def to_numbers(value):
    """A trusted value (expected answer, known mistake) as nested lists of floats."""
    data = to_plain(value)
    raise_if_invalid(data)
    return data


def plain_params(params: Mapping[str, Any]) -> dict:
    """Parameters as plain JSON (for display or a payload's information)."""
    return {k: (to_plain(v) if not isinstance(v, str) else v) for k, v in params.items()}


__all__ = ["Exercise", "KINDS", "plain_params", "to_numbers"]
