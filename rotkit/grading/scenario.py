"""Scenarios: what is drawn once for a group of exercises, and when a draw is well posed.

A :class:`Scenario` holds the lecture's numbers (``params``, the worked example of the text)
and how a student's own are drawn (``draw``); every exercise that works on those numbers
names it (3.2 a), 3.2 b) and their (11) exercises share one: the same turns, asked four ways).
A student's numbers are drawn once per scenario from the seed of (course salt, scenario id,
student id) (:mod:`rotkit.grading.variants`), so the exercises of one scenario always agree.

**Well posed.** A draw is kept only if, for every exercise of the scenario, the answers that
its check tells apart stay apart: the right answer, each mistake its factors make
(:func:`rotkit.grading.diagnose.ambiguous_mistakes`), the mistakes its kind names from the
answer alone (:attr:`rotkit.grading.kinds.Kind.generic`) and its own known mistakes, pairwise
by more than :data:`SEPARATION` entry-wise (q ≡ −q), and every condition its key adds
(:attr:`rotkit.grading.exercises.Key.condition`). Otherwise the same generator draws again.
This is the one check of the course; no catalog module carries its own.

Layer 4 of :mod:`rotkit.grading`, beside :mod:`~rotkit.grading.exercises` (whose exercises
join a scenario when they are defined).
"""

from __future__ import annotations

import random
from collections import OrderedDict
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from rotkit.grading import variants

#: Two answers a draw must tell apart are "the same" when no entry differs by more than this.
SEPARATION = 1e-3
#: How many draws a scenario tries before it gives up (a draw generator that needs more is
#: a catalog bug: it says so).
MAX_DRAWS = 1000
#: How many students' numbers a scenario keeps (per salt), least recently used dropped.
CACHE_SIZE = 4096


def collisions(
    named, against=None, *, sign_free: bool = False, separation: float = SEPARATION
) -> list[str]:
    """Why these answers cannot all be told apart: the pairs of ``named``, a list of
    ``(array, code)`` (the right answer has code ``"ok"``), closer than ``separation``
    entry-wise (also as −q when ``sign_free``) with different codes; with ``against``, only
    the pairs of one of ``named`` and one of ``against``. Arrays of different shapes are
    different answers."""
    arrays = [(np.asarray(a, dtype=np.float64), code) for a, code in named]
    others = None if against is None else [(np.asarray(a, np.float64), c) for a, c in against]
    found = []
    for i, (a, code_a) in enumerate(arrays):
        for b, code_b in arrays[:i] if others is None else others:
            if a.shape != b.shape or code_a == code_b:
                continue
            gap = np.max(np.abs(a - b), initial=0.0)
            if sign_free:
                gap = min(gap, np.max(np.abs(a + b), initial=0.0))
            if gap <= separation:
                what = "the right answer" if "ok" in (code_a, code_b) else code_b
                found.append(f"{code_a} gives the same answer as {what}")
    return found


class Scenario:
    """The numbers a group of exercises shares.

    ``id``: the scenario's name in the seed (the id of the exercise it grew from, so that a
    student keeps the numbers that exercise drew); ``params``: the lecture's numbers, a dict
    of plain data (angles in radians, axes as names or tuples); ``draw(rng)``: one candidate
    of a student's own (a ``random.Random`` in, the parameters that differ from ``params``
    out), or None when everyone has the lecture's numbers. :attr:`exercises` lists the
    exercises defined on it, in order.
    """

    def __init__(
        self,
        id: str,
        params: Mapping[str, Any] | None = None,
        draw: Callable[[random.Random], Mapping[str, Any]] | None = None,
    ):
        if not isinstance(id, str) or not id:
            raise ValueError(f"Scenario: id must be a non-empty string, got {id!r}")
        self.id = id
        self.params = dict(params or {})
        self.draw = draw
        self.exercises: list = []
        self._drawn: OrderedDict = OrderedDict()
        #: recorded numbers, ``(salt, student)`` → params, which win over the draw
        #: (:mod:`rotkit.grading.release_record`: the numbers a release froze)
        self.frozen: dict = {}

    def __repr__(self) -> str:
        return f"Scenario({self.id!r}, {[e.id for e in self.exercises]})"

    def join(self, exercise) -> None:
        """Add an exercise (called when it is defined)."""
        if any(e.id == exercise.id for e in self.exercises):
            self.exercises = [e for e in self.exercises if e.id != exercise.id]
        self.exercises.append(exercise)

    def params_for(self, student: str | None = None, salt: str = variants.DEFAULT_SALT) -> dict:
        """``student``'s numbers: the lecture's for ``student=None`` or a scenario without a
        draw; otherwise drawn from the seed of (salt, :attr:`id`, student), well posed, so
        always the same for the same three. Kept for the :data:`CACHE_SIZE` students last
        asked for."""
        if student is None or self.draw is None:
            return dict(self.params)
        key = (salt, student)
        if key in self.frozen:
            return dict(self.frozen[key])
        if key in self._drawn:
            self._drawn.move_to_end(key)
        else:
            self._drawn[key] = self.draw_params(variants.rng_for(salt, self.id, student))
            if len(self._drawn) > CACHE_SIZE:
                self._drawn.popitem(last=False)
        return dict(self._drawn[key])

    def draw_params(self, rng: random.Random) -> dict:
        """The first well-posed candidate of ``draw`` with ``rng`` (also a practice
        variant's): the lecture's numbers updated with the draw."""
        if self.draw is None:
            return dict(self.params)
        for _attempt in range(MAX_DRAWS):
            drawn = dict(self.params)
            drawn.update(self.draw(rng))
            if not any(e.ambiguities(drawn) for e in self.exercises):
                return drawn
        raise RuntimeError(f"scenario {self.id}: no well-posed variant in {MAX_DRAWS} draws")

    def problems(self, params) -> list[str]:
        """Why these numbers make a poor variant for one of the scenario's exercises
        (:meth:`rotkit.grading.exercises.Exercise.ambiguities`); empty when well posed."""
        return [f"{e.id}: {why}" for e in self.exercises for why in e.ambiguities(params)]


__all__ = ["CACHE_SIZE", "MAX_DRAWS", "SEPARATION", "Scenario", "collisions"]
