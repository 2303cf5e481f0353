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

**Variant families.** ``families(params)`` names the draw's categorical features (which
axes, which angle band, which order: a dict feature → a short string), so that the report's
item statistics (:mod:`rotkit.classroom.items`) can tell whether one kind of variant is
harder than the others. The values are a few categories shared by many students, never a
number that singles one out; :func:`angle_band`, :func:`dominant_axis`,
:func:`rotation_angle`, :func:`rotation_axis` and :func:`quaternion_angle` make them
from the drawn numbers.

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


def angle_band(theta: float, edges=(0, 90, 180), *, signed: bool = True) -> str:
    """The band of ``edges`` (degrees, increasing) that holds the angle ``theta`` (radians),
    e.g. ``"90–180°"``; with ``signed`` a negative angle is a band of its own
    (``"−90–0°"``). Outside the edges: the first or last band."""
    deg = float(np.degrees(theta))
    negative = signed and deg < 0
    deg = abs(deg) if signed else deg
    lo, hi = edges[0], edges[1]
    for a, b in zip(edges, edges[1:], strict=False):
        lo, hi = a, b
        if deg < b:
            break
    if negative:
        return f"−{hi:g}–{'−' if lo else ''}{lo:g}°"
    return f"{lo:g}–{hi:g}°"


def dominant_axis(v) -> str:
    """``"x"``, ``"y"`` or ``"z"``: the coordinate axis closest to the direction ``v`` (3,)
    (its largest component in size)."""
    return "xyz"[int(np.argmax(np.abs(np.asarray(v, dtype=np.float64)[:3])))]


def rotation_angle(R) -> float:
    """The angle (radians, in [0, π]) of the rotation matrix ``R`` (3, 3), or of the
    rotation part of a homogeneous transform (4, 4): arccos((tr R − 1)/2) (Rodrigues (11))."""
    m = np.asarray(R, dtype=np.float64)[:3, :3]
    return float(np.arccos(np.clip((np.trace(m) - 1) / 2, -1.0, 1.0)))


def rotation_axis(R) -> np.ndarray:
    """The direction (3,) of the axis of ``R`` (3, 3) or (4, 4), not normalised, from the
    antisymmetric part of R (sign: the rotation is positive about it)."""
    m = np.asarray(R, dtype=np.float64)[:3, :3]
    return np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])


def quaternion_angle(q, *, fold: bool = True) -> float:
    """The angle (radians) of the unit quaternion ``q`` (4,), scalar first: 2 arccos q₀, in
    [0, 2π]; with ``fold`` the angle of q or −q in [0, π] (the same rotation)."""
    w = float(np.clip(abs(q[0]) if fold else q[0], -1.0, 1.0))
    return 2 * float(np.arccos(w))


class Scenario:
    """The numbers a group of exercises shares.

    ``id``: the scenario's name in the seed (the id of the exercise it grew from, so that a
    student keeps the numbers that exercise drew); ``params``: the lecture's numbers, a dict
    of plain data (angles in radians, axes as names or tuples); ``draw(rng)``: one candidate
    of a student's own (a ``random.Random`` in, the parameters that differ from ``params``
    out), or None when everyone has the lecture's numbers; ``families(params)``: the
    draw's variant families, feature → category (short strings, see the module's
    docstring), for every scenario with a draw. :attr:`exercises` lists the exercises
    defined on it, in order.
    """

    def __init__(
        self,
        id: str,
        params: Mapping[str, Any] | None = None,
        draw: Callable[[random.Random], Mapping[str, Any]] | None = None,
        families: Callable[[Mapping[str, Any]], Mapping[str, str]] | None = None,
    ):
        if not isinstance(id, str) or not id:
            raise ValueError(f"Scenario: id must be a non-empty string, got {id!r}")
        self.id = id
        self.params = dict(params or {})
        self.draw = draw
        self.families = families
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

    def family(self, params) -> dict[str, str]:
        """The variant families of these numbers (feature → category); ``{}`` for a
        scenario that declares none."""
        if self.families is None:
            return {}
        return {str(k): str(v) for k, v in self.families(params).items()}

    def problems(self, params) -> list[str]:
        """Why these numbers make a poor variant for one of the scenario's exercises
        (:meth:`rotkit.grading.exercises.Exercise.ambiguities`); empty when well posed."""
        return [f"{e.id}: {why}" for e in self.exercises for why in e.ambiguities(params)]


__all__ = [
    "CACHE_SIZE",
    "MAX_DRAWS",
    "SEPARATION",
    "Scenario",
    "angle_band",
    "collisions",
    "dominant_axis",
    "quaternion_angle",
    "rotation_angle",
    "rotation_axis",
]
