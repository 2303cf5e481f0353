"""The classmates' expected answers of one exercise, indexed (layer 7, beside the verdict).

:func:`rotkit.grading.verdict` tells ``other_variant`` when a wrong answer is right for a
classmate's numbers. Checking the answer against every classmate costs a full check (and a
draw of their parameters) per classmate and per answer; an :class:`Index` finds instead the
few classmates the answer *may* be right for, and the verdict confirms each of them with the
exact check (``check_data(data, theirs).passed``): the index only filters, it never decides.

How: each classmate's expected answer, as a vector of numbers, is rounded on a grid of
:func:`cell_size` (:data:`CELLS_PER_TOL` times the exercise's tolerance, far coarser than it),
and the cells' hash is stored with the classmate's position. An answer is looked up in every
cell that a vector within the tolerance of it can fall in: its own, and a neighbour for each
number closer to a cell's border than twice the tolerance, so an answer across a border from
the classmate's still hits. What is indexed, per kind (its row's
:attr:`~rotkit.grading.kinds.Kind.forms`):

- ``matrix`` (3, 3), ``transform`` (4, 4), ``number`` (), ``vector`` (the expected shape,
  classmates grouped by shape): the numbers themselves;
- ``quaternion`` (4,): q and −q, both indexed (q ≡ −q);
- ``axis_angle``: the Rodrigues matrix (10) of (n, θ), what the check compares (so (n, θ) ≡
  (−n, −θ) ≡ (n, θ + 2π) fall together), ``screw``: its 4×4 motion (eq. 12, 13);
- ``choice`` (not shuffled): the set of names.

Anything else (``symbolic``), or an answer that would need more than :data:`MAX_PROBES`
cells, or a classmate whose expected answer cannot be read, is not filtered: every such
classmate is a candidate (checked in full). An answer that cannot pass any check (not
numbers, the wrong shape, not finite, an axis that is not unit) has no candidate.

A grading run builds its indexes once, in the instructor's process (:func:`share`, from the
numbers frozen at release when there are: no draw at all), and every worker installs those
bytes (:func:`install`) before it judges. Otherwise (a verdict outside a run, an index the run
did not send) an index is built lazily, on the first wrong answer of an exercise, and kept per
(exercise, salt, classmates' ids) in a small LRU (:data:`MAX_INDEXES`): once per assignment
and worker process. The cells' keys are a hash that is the same in every process
(:func:`_key`), so that an index built in one process is looked up in another.

Building costs a draw per classmate (:meth:`Exercise.params_for`, whose check that the
variant is well posed dominates: a few ms each; nothing when the numbers are frozen), what
the old verdict paid for every answer; the draws stay in the exercises' caches, so a build
cut short by the grader's time limit resumes where it stopped. Memory: 12 bytes per indexed
answer (a sorted int64 hash and an int32 position), two per classmate for a quaternion;
1,000 classmates × the whole catalog is under 1 MB (the draws cached by the exercises weigh
more: about 1.7 KB per classmate and exercise, bounded by
:data:`rotkit.grading.exercises.CACHE_SIZE`).
"""

from __future__ import annotations

import hashlib
import itertools
import math
import pickle
import threading
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from typing import NamedTuple

import numpy as np

from rotkit.grading.catalog import get
from rotkit.grading.exercises import Exercise
from rotkit.grading.kinds import CannotPass, kind
from rotkit.grading.plain_arrays import Invalid

#: The grid's cell, in units of the exercise's tolerance: coarse, so that a vector within the
#: tolerance of a classmate's is in the same cell but for the numbers near a border.
CELLS_PER_TOL = 1000
#: An answer needing more cells than this (many numbers on borders) is compared with everyone.
MAX_PROBES = 256
#: Indexes kept per process (the catalog has about 50 exercises).
MAX_INDEXES = 128
_CANNOT_PASS = object()
_NOT_FILTERED = object()


def cell_size(atol: float) -> float:
    """The side of a cell of the grid, for an exercise of tolerance ``atol``."""
    return CELLS_PER_TOL * max(float(atol), 1e-12)


def _tolerance(exercise: Exercise) -> float:
    return float(exercise.options.atol)


# --- the grid --------------------------------------------------------------------------------


def _cell(x: float, h: float) -> int:
    return math.floor(x / h + 0.5)


def _token(group) -> bytes:
    """``group`` as bytes that are the same in every process: a choice's names sorted (the
    order of a frozenset, as Python's ``hash`` of a string, changes from process to
    process), a shape by its ``repr``."""
    if isinstance(group, frozenset):
        return b"c" + "\x1f".join(sorted(map(str, group))).encode()
    return b"s" + repr(group).encode()


def _key(group, cells: Sequence[int]) -> int:
    """The cell's key: a 64-bit BLAKE2b of the group and the cell's numbers, the same in
    every process (an index built by the instructor is looked up in the workers)."""
    text = _token(group) + b"|" + ",".join(map(str, cells)).encode()
    return int.from_bytes(hashlib.blake2b(text, digest_size=8).digest(), "little", signed=True)


def _probes(group, values: np.ndarray | None, h: float, atol: float) -> list[int] | None:
    """The keys of every cell a vector within the tolerance of ``values`` may fall in (None:
    more than MAX_PROBES). The check accepts |x − e| ≤ atol (+ 1e-9 |e| for a number): the
    slack of twice that covers it with the rounding of the arithmetic to spare."""
    if values is None:
        return [_key(group, ())]
    ranges = []
    count = 1
    for x in values.tolist():
        slack = 2.0 * atol + 2e-9 * abs(x)
        low, high = _cell(x - slack, h), _cell(x + slack, h)
        count *= high - low + 1
        if count > MAX_PROBES:
            return None
        ranges.append(range(low, high + 1))
    return [_key(group, cells) for cells in itertools.product(*ranges)]


class Found(NamedTuple):
    """The variants an answer may be right for: the lecture's numbers (``lecture``), and the
    classmates (their ids, in the order of the index's ``others``)."""

    lecture: bool
    classmates: list[str]


class Index:
    """The expected answers of one exercise for the lecture's numbers and for each of the
    classmates ``others`` under ``salt``, under rounded keys. :meth:`candidates` (data) gives
    every variant whose check the answer may pass (a superset of those it passes): usually
    none or one."""

    def __init__(self, exercise: Exercise, salt: str, others: Sequence[str]):
        self.exercise = exercise
        self.salt = salt
        self.others = tuple(others)
        self._forms = kind(exercise.kind).forms
        self.indexed = self._forms is not None
        self._h = cell_size(_tolerance(exercise))
        keys: list[int] = []
        rows: list[int] = []
        always: list[int] = []
        shapes: dict[tuple, None] = {}
        if self.indexed:
            # row 0: the lecture's numbers (params_for(None)); row k + 1: others[k]
            for row, other in enumerate((None, *self.others)):
                try:
                    params = exercise.params_for(other, salt)
                    entries = self._forms.expected(exercise.expected_for(params))
                except Exception:  # noqa: BLE001 - not indexable: compared with every answer
                    always.append(row)
                    continue
                for group, values in entries:
                    if values is not None:
                        shapes.setdefault(group)
                        keys.append(_key(group, [_cell(x, self._h) for x in values.tolist()]))
                    else:
                        keys.append(_key(group, ()))
                    rows.append(row)
        order = np.argsort(np.asarray(keys, dtype=np.int64), kind="stable")
        self._keys = np.asarray(keys, dtype=np.int64)[order]
        self._rows = np.asarray(rows, dtype=np.int32)[order]
        self._always = np.asarray(always, dtype=np.int32)
        self._shapes = tuple(shapes)

    #: what :func:`share` sends of an index (the exercise goes by its id)
    _STATE = ("indexed", "_h", "_keys", "_rows", "_always", "_shapes")

    def _state(self) -> tuple:
        return tuple(getattr(self, name) for name in self._STATE)

    @classmethod
    def _restored(cls, exercise: Exercise, salt: str, others: tuple, state: tuple) -> Index:
        """The index :func:`share` sent, in this process: nothing drawn, nothing computed."""
        index = cls.__new__(cls)
        index.exercise, index.salt, index.others = exercise, salt, others
        index._forms = kind(exercise.kind).forms
        for name, value in zip(cls._STATE, state, strict=True):
            setattr(index, name, value)
        return index

    @property
    def nbytes(self) -> int:
        """The memory of the index's arrays (the classmates' ids are the caller's)."""
        return self._keys.nbytes + self._rows.nbytes + self._always.nbytes

    def candidates(self, data) -> Found:
        """The variants ``data`` may be right for."""
        rows = self._rows_for(data)
        if rows is _NOT_FILTERED:
            return Found(True, list(self.others))
        if rows is _CANNOT_PASS:
            rows = self._always
        rows = rows.tolist()
        return Found(0 in rows, [self.others[row - 1] for row in rows if row > 0])

    def _rows_for(self, data):
        if not self.indexed:
            return _NOT_FILTERED
        atol = _tolerance(self.exercise)
        probes = []
        try:
            for group, values in self._forms.answer(data, self._shapes):
                keys = _probes(group, values, self._h, atol)
                if keys is None:
                    return _NOT_FILTERED
                probes += keys
        except (Invalid, CannotPass):
            return _CANNOT_PASS
        except Exception:  # noqa: BLE001 - an answer the index cannot read: compare with all
            return _NOT_FILTERED
        wanted = np.asarray(probes, dtype=np.int64)
        low = np.searchsorted(self._keys, wanted, "left")
        high = np.searchsorted(self._keys, wanted, "right")
        hits = [self._rows[a:b] for a, b in zip(low.tolist(), high.tolist(), strict=True) if b > a]
        return np.unique(np.concatenate([self._always, *hits]))


_INDEXES: OrderedDict[tuple, Index] = OrderedDict()
#: the indexes :func:`install` received (the instructor's, built once per run): not evicted
_SHARED: dict[tuple, Index] = {}
_LOCK = threading.Lock()


def index_for(exercise: Exercise, salt: str, others: Iterable[str]) -> Index:
    """The :class:`Index` of ``exercise``'s classmates ``others`` under ``salt``, built on
    first use (a draw and an expected answer per classmate) and kept in an LRU of
    :data:`MAX_INDEXES`. The key holds the exercise itself, so an exercise registered again
    under the same id gets its own index."""
    others = tuple(others)
    key = (exercise, salt, others)
    with _LOCK:
        index = _SHARED.get(key)
        if index is not None:
            return index
        index = _INDEXES.get(key)
        if index is not None:
            _INDEXES.move_to_end(key)
            return index
    index = Index(exercise, salt, others)  # outside the lock: a draw per classmate
    with _LOCK:
        _INDEXES[key] = index
        _INDEXES.move_to_end(key)
        while len(_INDEXES) > MAX_INDEXES:
            _INDEXES.popitem(last=False)
    return index


def forget() -> None:
    """Drop every index, those :func:`install` received too (the next wrong answer of each
    exercise builds its own again)."""
    with _LOCK:
        _INDEXES.clear()
        _SHARED.clear()


# --- built once per run, sent to the workers -------------------------------------------------

#: The format of :func:`share`'s bytes.
SHARE_FORMAT = 1


def share(parts: Iterable[tuple[Iterable[str], str, Iterable[str]]]) -> bytes:
    """The indexes of a grading run, built here once, as bytes for every worker to
    :func:`install` (pickled: they go from the instructor's process to its own workers).
    ``parts``: ``(exercise ids, salt, classmates' ids)``, one per assignment; an exercise
    without a draw has no index (:func:`~rotkit.grading.verdict` asks for none).

    Each classmate's numbers are :meth:`Exercise.params_for`'s: the numbers frozen at
    release when they were installed first
    (:func:`rotkit.grading.release_record.freeze_release`: then nothing is drawn, the cost
    is an expected answer per classmate and exercise), else a draw each. The bytes hold
    keys, not numbers: 12 bytes per indexed answer, the ids once per part."""
    sent = []
    for exercise_ids, salt, others in parts:
        others = tuple(others)
        states = {}
        for exercise_id in dict.fromkeys(exercise_ids):
            try:
                exercise = get(exercise_id)
            except KeyError:  # not an exercise of this catalog: the verdict says so itself
                continue
            if exercise.draw is not None:
                states[exercise_id] = Index(exercise, salt, others)._state()
        sent.append((salt, others, states))
    return pickle.dumps({"format": SHARE_FORMAT, "parts": sent}, pickle.HIGHEST_PROTOCOL)


def install(data: bytes | None) -> int:
    """Use the indexes of :func:`share`'s bytes in this process (a worker, once, before it
    judges): :func:`index_for` then builds none of them; returns how many. An exercise this
    catalog has not is skipped; bytes of another format install nothing (every index is
    then built here on first use, as without them). The verdicts are the same either way:
    an index only filters, the exact check decides."""
    if not data:
        return 0
    bundle = pickle.loads(data)
    if not isinstance(bundle, dict) or bundle.get("format") != SHARE_FORMAT:
        return 0
    restored = {}
    for salt, others, states in bundle["parts"]:
        for exercise_id, state in states.items():
            try:
                exercise = get(exercise_id)
            except KeyError:
                continue
            restored[(exercise, salt, others)] = Index._restored(exercise, salt, others, state)
    with _LOCK:
        _SHARED.update(restored)
    return len(restored)


__all__ = ["Index", "cell_size", "forget", "index_for", "install", "share"]
