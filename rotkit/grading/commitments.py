"""The self-check without the key: one-way commitments of the answers, made by the
instructor, looked up by the student.

:func:`commit` (instructor side, needs the key) turns one exercise and one draw into plain
JSON: salted one-way hashes of the right answer, of each mistake the trusted grader names
(the factors' mistakes, the kind's generic ones, the key's known mistakes, the right answers
of ``others``: other variants), each with the verdict :meth:`Exercise.judge` gives it (its
code and its message in every language of :data:`rotkit.grading.i18n.LANGUAGES`: a message
names a mistake and is no answer). :func:`judge` (student side, no key) hashes the student's
answer the same way and looks it up. It reads only the exercise's public part (its kind's
row, options, id) and the commitment.

**The grid.** An answer is a point ``x`` of a feature space, one or more *blocks* of
``d ≥ 3`` numbers in which the trusted check compares entry by entry with the absolute
tolerance ``atol``: a matrix's 9 entries; a quaternion's 4 components (±q both committed);
an axis–angle as its Rodrigues matrix (eq. 10, exactly what the check compares); a transform
as its rotation block (9) and its last column with its last row (7), a screw as its
transform; a vector's entries; a symbolic answer as its values at fixed sample points. Space
is cut in cubes of side ``h = r / k``, cell ``j = floor(x / h)``; the commitment holds
``H(key, block, j)`` of each candidate's own cell, ``key`` = SHA-256 of the salt and the
exercise id. The student's side enumerates **only the cells lying wholly inside the ball
max_i |y_i − x_i| ≤ r** (``r = atol (1 − 10⁻⁷)``, the margin covers the rounding of
``floor``) around the student's answer ``x`` — ``2k − 1`` cells per number — and hashes each.

*Proof that a match never says ✓ where the grader says ✗.* A match means the expected
answer's cell ``c`` is among the enumerated ones, so ``E ∈ c ⊂ {y : ‖y − x‖_∞ ≤ r}``, so every
entry of ``x`` is within ``r < atol`` of ``E``'s: that is the trusted check's first test
(``max |A − E| ≤ atol``, :func:`~rotkit.grading.diagnose.diagnose_matrix` and its twins for
quaternions ±q, Rodrigues matrices, transforms and vectors), which then says ✓. The metric
of the grid *is* the grader's metric, so no bound is lost (a matrix matched as a rotation
vector or a quaternion would have needed ‖A − E‖_max ≤ ‖A − E‖_F = 2√2 sin(δ/2), and a smaller
ball). A candidate the grader says ✓ to is only the expected answer itself: another one
within ``atol`` of it (a degenerate mistake) is dropped, else a match at it would be ✓ up
to 2 atol away. *Conversely* every answer with ``max_i |x_i − E_i| ≤ r − h`` matches
(``E``'s cell then lies inside the ball): ``k`` is the largest of 8, 4, 2 with
``(2k − 1)^d`` ≤ :data:`BUDGET` cells, so k = 8 for ``d`` = 3 (a vector), 4 for ``d`` = 4, 5 (a
quaternion), 2 for ``d`` = 6…9 (a matrix, a transform's last column and row): every answer
within ``7 atol/8``, ``3 atol/4`` or ``atol/2`` is accepted, and a right answer computed in
floating point (10⁻¹⁵ away) always is. Between that and ``atol`` a
false ✗ is possible, and told as a mismatch: the trusted grader decides. An answer of more
than :data:`MAX_BLOCK` numbers (a table of 16, a symbolic answer's 27 values) is split into
blocks of at most 9 (:func:`_split`), each with its ball (k = 2): a block of 16 would have
``k = 1``, one cell and no neighbour, and an entry that is 0 in exact arithmetic (a face of the
grid), computed as −10⁻¹⁷ on another machine, would fall out of it.

*Close, but rounded.* For the kinds whose check says so (matrix, quaternion, axis–angle), the
right answer is also committed as its unit quaternion (±q) on a grid of side ``NEAR_TOL / 4``,
looked up (cells wholly inside ``NEAR_TOL / 2`` of the quaternion of the rotation nearest to
the answer) when no fine cell matched: a hint, never a ✓, so its chart need not be the
grader's metric (‖ΔR‖ ≈ 2‖Δq‖ for nearby rotations).

*Two stages.* A lookup first hashes the cells a rounding away from the answer
(:func:`_rounding_cells`: its own cell, and its neighbour across each face within
:data:`ROUNDING` of it, those inside the ball: as sound): an answer computed in floating
point, on this machine or another (another BLAS, CPU or NumPy gives other last bits), matches
there in one hash or a few; only an answer that does not pays for the whole ball. The forms
(degrees, halved…) are looked up the same way.

*The other forms.* The kind's forms that the check names from the student's answer rather
than from a fixed wrong rotation (an axis–angle or a screw angle in degrees, a halved or
doubled axis–angle angle) are tried on the student's side, the student's answer turned back
(``radians(θ)``, ``2θ``, ``θ/2``) and looked up among the right answer's cells; the verdict
told is the one the grader gives that form of the right answer, committed.

**What is never committed, and the cost of inverting what is.** No part of an answer with
fewer than three degrees of freedom is committed alone (no entry, no row: a grid search over
one number at ``h`` = 2.5·10⁻⁷ is 10⁷ hashes). Every block of a rotation kind has 3 dof; its
fine cells on the 3-dimensional set of rotations number about vol(SO(3)) / h³ ≈ 2·10²¹
(h = 5·10⁻⁷, vol = 16√2 π² in the entries' metric): out of reach. The coarse grid
(quaternions at 5·10⁻⁴) is the weak point: 2π² / h³ ≈ 10¹¹ cells, a few CPU-hours of keyed
BLAKE2b (GPU: minutes) to find the rotation to 10⁻³, then a fine search around it of
≈ 6·10¹⁰ more: about a CPU-day per exercise and student — more work than
the exercise, but not out of reach; a course that wants none of it commits with
``near=False``. A vector of three numbers in [−10, 10] at 1.25·10⁻⁷: ≈ 10²⁶ cells. Answers
whose whole has fewer than three numbers (a number, two operation counts) are hashed with a
key-stretched hash (PBKDF2-HMAC-SHA-256, :data:`STRETCH` iterations, ≈ 10 ms): a lookup pays
it for ``(2k − 1)^d`` ≤ 9 cells, an attacker for each candidate cell: a number in [0, 10] at
2.5·10⁻⁷ is 4·10⁷ cells ≈ 5 CPU-days (GPU: hours). Nothing hides an answer with few possible
values whatever the hash: two operation counts below 200 are 4·10⁴ guesses (minutes), a
16-entry table of small integers likewise falls to a guided search; they are the same for
every student and in the lecture anyway.

*A choice and a frame are never committed* (:data:`FORMS`): no commitment can hide them. A
choice among a few names is enumerated by anyone: n ≤ 6 options are 2ⁿ ≤ 64 subsets, 2⁴ = 16
for four letters, each one lookup of the self-check itself, whatever the hash. A frame is
judged within 3° geodesic (``Options.within``): its ball holds (δ − sin δ)/π ≈ δ³/6π ≈
7.6·10⁻⁶ of SO(3) (δ = 0.052 rad), so the whole rotation group is ~1.3·10⁵ such balls; a
grid fine enough for a sound lookup inside one (side h = r/k, k = 2…8, on the rotation
vector's ball of radius π, volume 4π⁴/3 ≈ 130) has 130/h³ ≈ 7·10⁶ … 5·10⁸ cells: 7 s to 8
min of keyed BLAKE2b (1 µs a hash) to find the one that matches. The stretched hash (≈ 10
ms) would make that a CPU-day for an attacker (k = 2), but 0.3 s for every self-check of the
student (27 cells; 34 s at k = 8), and a GPU computes PBKDF2 some 10³ times faster, which
takes the attacker back to minutes: an orientation within 3° is not a secret a lookup can
keep. So their self-check checks the form only, without the key, as the trusted check
words it (a choice: a list of names, each among the options; a frame: a 3×3 rotation matrix,
turned from the identity that a fresh ``rp.turnable_frame()`` starts at), and says that the
answer itself is checked at grading (:class:`Unchecked`, neither ✓ nor ✗): a malformed
answer is ✗, a well-formed one, right or wrong, never ✓. The number of names asked is no
public datum of the exercise (only its statement's words), so it is not checked.

**A function exercise** (:data:`OUTPUTS`, by the rotkit function re-implemented) is
committed by its outputs on the spec's fixed inputs, which are public and shipped in the
commitment: per input, the cells of the reference's output and of each wrong output the
spec's comparison names and a fixed wrong output gives (the factor's and the generic
mistakes of a matrix: transposed, degrees, half and double angle; the product in the other
order, its conjugate, its negative), each block under its own case (``"<k>/R"``), on the
output's own kind of grid at the comparison's tolerance (a matrix as a block of 9, a
product as 4 numbers, not ±: −q is a mistake there; an axis–angle as its Rodrigues matrix;
ZYX angles as the matrix R_z(ψ) R_y(θ) R_x(φ) they make, compared with the input R itself,
which is what the comparison compares, so any split of the angles at the lock matches). The
mistakes the comparison names from the output as given (an angle in degrees, halved,
doubled, the angles in reverse order or read about the fixed axes, the inverse of an
axis–angle) are *forms*: the student's output turned back and looked up among the right
output's cells, in the comparison's order; a pitch outside [−90°, 90°] is a public side
condition checked on the student's side. Each case's verdicts are the comparison's own, in
every language; the report is :func:`~rotkit.grading.function_answers.check_function_data`
run on the lookups (which inputs fail, the first mistake named, partial credit per
category, as the lab says it), and says that the :data:`FRESH_COUNT
<rotkit.grading.function_answers.FRESH_COUNT>` inputs drawn at random are checked at
grading. The proof above holds per case: a ✓ for an input means the output's blocks are
within ``r < atol`` of the comparison's expected blocks, its first test. The forbidden-call
tripwire runs in the student's kernel as in the lab (``run_function``). Not expressible as
lookups, so told by the comparison's generic words (never ✓): the diagnoses that read the
answer itself rather than a fixed wrong output — an axis–angle whose angle alone is right
(one number), a rotation matrix "right angle, other axis". What the commitment hides: nothing
a student could not compute, since the reference is rotkit's own public function run on
public inputs — its guard is the tripwire and the fresh inputs at grading, not the hash; an
output of fewer than three numbers would still be hashed stretched (none of the catalog's
four is: 9, 4, 9, 9 numbers), which costs an attacker what a number costs above, and buys
nothing here.

**Cost of a commitment** (``benchmarks/bench_commitments.py``): the trusted check's
verdict on every candidate, in every language, dominates; :func:`commit` makes the same
verdicts cheaper — the factors' rotations and the generic wrong rotations remembered while
it runs (:func:`rotkit.grading.diagnose.remembering`), the other variants judged once
rather than per language (their test does not depend on it) and skipped for a candidate
:data:`FAR` from every other variant's right answer, the exercises whose numbers are
everyone's (the function exercises) committed once per salt — and the commitments are
byte for byte those of the plain path.

**Cost of a lookup** (``benchmarks/bench_commitments.py``): one hash for an answer that
matches in its own cell, at most :data:`BUDGET` keyed BLAKE2b per block otherwise, 81 more
for the coarse grid, one per form: tens of milliseconds, a tenth of a second for a wrong
matrix (the numbers are in the report of the benchmark).

What depends on the kind of answer is its row of :data:`FEATURES` (how it is read as
blocks, which wrong rotations apply, its forms, its local diagnosis), never ``if kind ==``.

Layer 5 of :mod:`rotkit.grading`: imports the exercises and the kinds' checks, nothing of a
key; the student's side runs with the ``*_key`` modules absent (``tests/test_commitments.py``).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

import rotkit as rk
from rotkit._validate import UNIT_TOL
from rotkit.grading import diagnose, i18n
from rotkit.grading.checks import ATOL, read_frame
from rotkit.grading.diagnose import (
    NEAR_TOL,
    factor_candidates,
    generic_candidates,
    near_miss,
    normalize_factors,
    structure,
)
from rotkit.grading.exercises import Exercise
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.i18n import N_, _
from rotkit.grading.plain_arrays import Invalid, as_array, as_parts, raise_if_invalid, shape_of
from rotkit.grading.student_objects import normalize_choice, to_plain

#: The format of a commitment (a reader refuses another). 2: answers of more than
#: :data:`MAX_BLOCK` numbers split into blocks, lookups that hash the cells a rounding away.
VERSION = 2
#: How close to the identity a frame is "not turned yet" (a fresh frame's matrix, as the
#: widget computes it on the student's machine, is the identity to a few ulps).
UNTURNED = 1e-9
#: Most cells a lookup hashes per block (keyed BLAKE2b).
BUDGET = 20000
#: Most numbers in one block (a longer answer is split, :func:`_split`): (2·2 − 1)^9 cells
#: are within :data:`BUDGET`, so every block has a ball of neighbours.
MAX_BLOCK = 9
#: Most cells a stretched lookup hashes per block.
STRETCHED_BUDGET = 9
#: PBKDF2 iterations of a stretched hash (answers of fewer than three numbers).
STRETCH = 10000
#: Safety margin on the ball's radius (covers the rounding of a cell's index).
MARGIN = 1e-7
#: How far (per number, absolute plus relative) an answer computed on another machine (its
#: BLAS, its NumPy, its CPU) may be from the same answer computed where the commitment was
#: made: the first stage of a lookup hashes the cells that far around the answer
#: (:func:`_rounding_cells`), not only its own cell.
ROUNDING = 1e-9
#: Where a symbolic answer is evaluated: fractions of each symbol's range.
SAMPLES = (0.2137, 0.5411, 0.8263)
#: The tolerance of a symbolic answer's values (the trusted check's rtol is 1e-9).
SYMBOLIC_TOL = 1e-9

CHECKED_AT_GRADING = N_(
    "This answer is checked at grading only: the self-check cannot tell it without the key."
)
CHOICE_AT_GRADING = N_(
    "Your choice is well formed (names among the options); whether it is the right one is "
    "checked at grading: a choice among a few names cannot be hidden from this self-check."
)
FRAME_AT_GRADING = N_(
    "Your frame is a rotation, turned from where it started; whether it is the asked "
    "orientation is checked at grading: a frame within 3° cannot be hidden from this "
    "self-check."
)
FRAME_NOT_TURNED = N_(
    "The frame is still as it started (the identity): turn it to the asked orientation."
)
NO_MATCH = N_("This is not the answer asked for.")
MISSING = N_(
    "The self-check has no record for this exercise and these numbers: it is checked at grading."
)


@dataclass(frozen=True)
class Unchecked(Feedback):
    """A verdict the self-check does not give (a choice, a frame, no record): neither ✓
    nor ✗; ``passed`` is False, so nothing counts it as right."""

    @property
    def symbol(self) -> str:
        return "…"

    def with_points(self, max_points: float | None) -> Unchecked:
        if max_points is None:
            return self
        return Unchecked(False, self.code, self.message, 0.0, max_points)


def _unchecked(message: str) -> Unchecked:
    return Unchecked(False, "wrong", message)


# --- the grid -------------------------------------------------------------------------------


def _k(d: int, stretched: bool) -> int:
    """Cells per tolerance: the largest k with (2k − 1)^d within the budget."""
    budget = STRETCHED_BUDGET if stretched else BUDGET
    for k in (8, 4, 2):
        if (2 * k - 1) ** d <= budget:
            return k
    return 1


def _key(salt: str, exercise_id: str) -> bytes:
    return hashlib.sha256(f"rotkit-commitments-{VERSION}\0{salt}\0{exercise_id}".encode()).digest()


class _Hasher:
    def __init__(self, key: bytes, block: str, stretched: bool):
        self.base = hashlib.blake2b(key=key, digest_size=16, person=b"rotkit-cells")
        self.base.update(block.encode() + b"\0")
        self.key = key
        self.stretched = stretched

    def __call__(self, cell: bytes) -> str:
        h = self.base.copy()
        h.update(cell)
        digest = h.digest()
        if self.stretched:
            digest = hashlib.pbkdf2_hmac("sha256", digest, self.key, STRETCH, dklen=16)
        return digest.hex()


def _cell(x: np.ndarray, h: float) -> bytes:
    with np.errstate(all="ignore"):  # an answer of 1e308: some cell, which matches nothing
        return np.floor(np.asarray(x, dtype=np.float64) / h).astype(np.int64).tobytes()


def _rounding_cells(x: np.ndarray, h: float, r: float) -> list[bytes]:
    """The answer's own cell and those it falls in when moved by up to :data:`ROUNDING` (per
    number, absolute and relative), kept where wholly inside the ball (as sound as the whole
    ball): an answer computed on another machine is that far from the committed one, and an
    entry that is 0 in exact arithmetic (a face of the grid) is ±1e-17 on one side or the
    other. One hash, or 2^m for the m numbers that near a face."""
    x = np.asarray(x, dtype=np.float64)
    slack = ROUNDING * (1.0 + np.abs(x))
    with np.errstate(all="ignore"):
        lo, hi = np.floor((x - slack) / h), np.floor((x + slack) / h)
        inside_lo, inside_hi = np.ceil((x - r) / h), np.floor((x + r) / h) - 1
    lo, hi = np.maximum(lo, inside_lo), np.minimum(hi, inside_hi)
    if np.any(hi < lo) or not np.all(np.isfinite(lo)) or np.prod(hi - lo + 1) > 2**x.size:
        return [_cell(x, h)]
    return _box(lo, hi)


def _box(lo: np.ndarray, hi: np.ndarray) -> list[bytes]:
    """Every cell index from ``lo`` to ``hi`` (inclusive, per number), as bytes."""
    axes = [np.arange(a, b + 1, dtype=np.int64) for a, b in zip(lo, hi, strict=True)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, lo.size)
    raw = np.ascontiguousarray(grid).tobytes()
    step = 8 * lo.size
    return [raw[i : i + step] for i in range(0, len(raw), step)]


def _inside(x: np.ndarray, h: float, r: float) -> list[bytes]:
    """The cells wholly inside max_i |y_i − x_i| ≤ r, as bytes (the order of :func:`_cell`)."""
    x = np.asarray(x, dtype=np.float64)
    with np.errstate(all="ignore"):
        lo = np.ceil((x - r) / h)
        hi = np.floor((x + r) / h) - 1
    if np.any(hi < lo) or not np.all(np.isfinite(lo)):
        return []
    return _box(lo, hi)


# --- features: an answer as blocks of numbers compared entry-wise ----------------------------


class _Bad(Exception):
    """The student's answer is not of a form the feature reads; ``feedback`` says why (None:
    no more than "not the answer")."""

    def __init__(self, feedback: Feedback | None):
        self.feedback = feedback


def _invalid(invalid: Invalid) -> Feedback:
    return fail(invalid.code, invalid.message[0].upper() + invalid.message[1:] + ".")


def _floats(x) -> np.ndarray:
    return np.asarray(x, dtype=np.float64)


def _matrix_blocks(M) -> dict:
    return {"R": _floats(M).reshape(9)}


def _transform_blocks(T) -> dict:
    T = _floats(T)
    return {"R": T[:3, :3].reshape(9), "t": np.concatenate([T[:3, 3], T[3]])}


# --- the features of each kind: what depends on the kind, in one table -------------------------


def _split(name: str, x: np.ndarray) -> dict:
    """A block of more than :data:`MAX_BLOCK` numbers as several of about equal size (``v0``,
    ``v1``, …), each with a ball of neighbours (k ≥ 2): the check's max-norm is the largest
    of the blocks', so a match in every block is as sound; a single block of 16 numbers
    would have k = 1, one cell and no neighbour, and an entry that is 0 computed as −1e-17
    would fall out of it."""
    if x.size <= MAX_BLOCK:
        return {name: x}
    parts = np.array_split(x, -(-x.size // MAX_BLOCK))
    return {f"{name}{k}": part for k, part in enumerate(parts)}


def _read_matrix(data, shape, symbols):
    return _matrix_blocks(as_array(data, (3, 3), _("the matrix"))), None


def _read_quaternion(data, shape, symbols):
    return {"q": as_array(data, (4,), _("the quaternion"))}, None


def _read_axis_angle(data, shape, symbols):
    axis, angle = as_parts(data, 2, _("the answer (axis, angle)"))
    n = as_array(axis, (3,), _("the axis"))
    theta = float(as_array(angle, (), _("the angle")))
    if float(np.linalg.norm(n)) < 1e-12:
        raise _Bad(_not_unit_axis(0.0, False))
    return _matrix_blocks(rk.rodrigues(n, theta)), (n, theta)


def _read_transform(data, shape, symbols):
    return _transform_blocks(as_array(data, (4, 4), _("the transform"))), None


def _read_screw(data, shape, symbols):
    parts = as_parts(data, 4, _("the answer (axis, point, angle, translation)"))
    n = as_array(parts[0], (3,), _("the axis"))
    p = as_array(parts[1], (3,), _("the point"))
    theta = float(as_array(parts[2], (), _("the angle")))
    d = float(as_array(parts[3], (), _("the translation")))
    if float(np.linalg.norm(n)) < 1e-12:
        raise _Bad(_not_unit_screw(0.0, False))
    return _transform_blocks(rk.screw_to_transform(n, p, theta, d)), (n, p, theta, d)


def _read_numbers(data, shape, symbols):
    shape = shape_of(data) if shape is None else tuple(shape)
    return _split("v", np.atleast_1d(as_array(data, shape, _("the answer"))).reshape(-1)), None


def _read_symbolic(data, shape, symbols):
    from rotkit.grading.exprtree import from_tree

    return _split("s", _sample(from_tree(data), symbols)), None


def _sample(expr, symbols) -> np.ndarray:
    """A symbolic answer's values at the fixed sample points (_Bad where one is not real)."""
    import sympy

    M = sympy.Matrix(expr) if isinstance(expr, sympy.MatrixBase) else sympy.Matrix([expr])
    by_name = {str(s): s for s in M.free_symbols}
    if set(by_name) - set(symbols):
        raise _Bad(None)
    values = []
    for f in SAMPLES:
        subs = {by_name[n]: lo + f * (hi - lo) for n, (lo, hi) in sorted(symbols.items())
                if n in by_name}  # fmt: skip
        for entry in M:
            try:
                v = complex(sympy.N(entry.subs(subs), 17))
            except (TypeError, ValueError):
                raise _Bad(None) from None
            if not math.isfinite(v.real) or abs(v.imag) > 1e-12:
                raise _Bad(None)
            values.append(v.real)
    return np.array(values, dtype=np.float64)


def _no_extra(ex, expected, factors):
    return ()


def _extra_numbers(ex, expected, factors):
    e = _floats(expected)
    yield -e
    if ex.options.angle:
        yield np.degrees(e)
        yield e / 2
        yield 2 * e


def _extra_transform(ex, expected, factors):
    E = _floats(expected)
    yield np.linalg.inv(E)
    yield E.T
    if factors:
        mats = [_floats(F) for F in factors]
        reverse = mats[0]
        for M in mats[1:]:
            reverse = reverse @ M
        yield reverse


def _extra_screw(ex, expected, factors):
    n, point, theta, d = expected
    yield _screw_of(np.linalg.inv(rk.screw_to_transform(n, point, theta, d)))
    yield (n, point, -float(theta), d)
    yield (n, point, float(theta), -float(d))


def _screw_of(T):
    n, point, theta, d = rk.screw_from_transform(T)
    return (n, point, float(theta), float(d))


def _same(M):
    return M


def _is_rotation(M) -> bool:
    return bool(np.abs(M.T @ M - np.eye(3)).max() <= 1e-9 and np.linalg.det(M) > 0)


def _angle_forms(turn):
    """The forms of an angle the check names from the answer itself: ``{form: (the right
    answer written so, the student's answer turned back)}``; ``turn(parts, f)`` applies
    ``f`` to the angle of the answer's parts."""
    forms = {"degrees": (np.degrees, np.radians), "halved": (lambda t: t / 2, lambda t: 2 * t),
             "doubled": (lambda t: 2 * t, lambda t: t / 2)}  # fmt: skip
    return {name: (lambda parts, f=f: turn(parts, f), lambda parts, g=g: turn(parts, g))
            for name, (f, g) in forms.items()}  # fmt: skip


def _turn_axis_angle(parts, f):
    n, theta = parts
    return (n, float(f(float(theta))))


def _turn_screw(parts, f):
    n, point, theta, d = parts
    return (n, point, float(f(float(theta))), d)


def _not_unit_axis(norm: float, right_way: bool) -> Feedback:
    shown = f"{norm:.4g}"
    if norm < 1e-12:
        return fail("not_unit", _("The axis is the zero vector: a rotation axis has length 1."))
    if right_way:
        return fail(
            "not_unit",
            _("The axis points the right way but has length {norm}: normalise it.").format(
                norm=shown
            ),
        )
    return fail(
        "not_unit",
        _("The axis has length {norm}, not 1 (and is not the right rotation either).").format(
            norm=shown
        ),
    )


def _not_unit_screw(norm: float, right_way: bool) -> Feedback:
    return fail(
        "not_unit",
        _("The screw axis has length {norm}; it must be a unit vector.").format(norm=f"{norm:.4g}"),
    )


def _local_matrix(blocks, atol) -> Feedback | None:
    return structure(blocks["R"].reshape(3, 3))


def _local_quaternion(blocks, atol) -> Feedback | None:
    norm = float(np.linalg.norm(blocks["q"]))
    if abs(norm - 1.0) <= atol:
        return None
    return fail(
        "not_unit",
        _("This quaternion has norm {norm}; a rotation quaternion has norm 1 (eq. 11c).").format(
            norm=f"{norm:.4g}"
        ),
    )


def _no_local(blocks, atol) -> Feedback | None:
    return None


@dataclass(frozen=True)
class _Feature:
    """How one kind of answer is committed and looked up.

    ``read(data, shape, symbols)``: the student's plain data → ``(blocks, parts)`` (parts:
    the axis–angle or screw numbers the forms turn back, else None; raises Invalid or _Bad);
    ``rotation(answer)``: the rotation an answer makes (the kinds the factors' and generic
    rotation mistakes apply to), ``answer_of(M)``: a rotation as an answer of the kind;
    ``rep``: how :func:`factor_candidates` words its messages; ``extra(ex, expected,
    factors)``: more wrong answers the check names; ``forms``: see :func:`_angle_forms`;
    ``near``: the check says "close, but rounded"; ``axis``: the not-unit verdict of an axis
    (axis–angle, screw); ``local(blocks, atol)``: the verdict of the answer's own form when
    it matched nothing; ``mismatch``: the code of that; ``local_first``: that diagnosis comes
    before "close, but rounded" (a quaternion not of norm 1, as the check orders them);
    ``tol(ex)``: the tolerance of the blocks."""

    read: Callable
    rotation: Callable | None = None
    answer_of: Callable | None = None
    rep: str = "matrix"
    extra: Callable = _no_extra
    forms: dict = field(default_factory=dict)
    near: bool = False
    axis: Callable | None = None
    local: Callable = _no_local
    mismatch: str = "wrong"
    local_first: bool = False
    tol: Callable = lambda ex: ex.options.atol  # noqa: E731


FEATURES: dict[str, _Feature] = {
    "matrix": _Feature(
        _read_matrix,
        rotation=_floats,
        answer_of=_same,
        near=True,
        local=_local_matrix,
    ),
    "quaternion": _Feature(
        _read_quaternion,
        rotation=lambda q: rk.quat_to_matrix(_floats(q)),
        answer_of=rk.quat_from_matrix,
        rep="quaternion",
        near=True,
        local=_local_quaternion,
        local_first=True,
    ),
    "axis_angle": _Feature(
        _read_axis_angle,
        rotation=lambda a: rk.rodrigues(_floats(a[0]), float(a[1])),
        answer_of=rk.axis_angle,
        forms=_angle_forms(_turn_axis_angle),
        near=True,
        axis=_not_unit_axis,
    ),
    "transform": _Feature(_read_transform, extra=_extra_transform),
    "screw": _Feature(
        _read_screw,
        extra=_extra_screw,
        forms={"degrees": _angle_forms(_turn_screw)["degrees"]},
        axis=_not_unit_screw,
    ),
    "number": _Feature(_read_numbers, extra=_extra_numbers),
    "vector": _Feature(_read_numbers, extra=_extra_numbers),
    "symbolic": _Feature(_read_symbolic, mismatch="not_equivalent", tol=lambda ex: SYMBOLIC_TOL),
}

#: The kinds committed (a function by its outputs on the fixed inputs, :data:`OUTPUTS`); the
#: others (a choice, a frame) are checked at grading only.
KINDS_COMMITTED = (*FEATURES, "function")


def _symbols(ex: Exercise, expected) -> dict | None:
    """Where a symbolic answer is sampled: the exercise's symbols' ranges (None: not symbolic)."""
    if FEATURES[ex.kind].read is not _read_symbolic:
        return None
    symbols = ex.options.symbols
    if symbols is None:
        symbols = {str(s): (-3.0, 3.0) for s in expected.free_symbols}
    return {str(k): (float(v[0]), float(v[1])) for k, v in symbols.items()}


def _grid(ex: Exercise, d: int, stretched: bool, near: bool = False):
    """(h, r): the cell's side and the ball's radius of one block of ``d`` numbers."""
    # the coarse grid is on the quaternion: ‖ΔR‖ ≈ 2 ‖Δq‖ for nearby rotations
    tol = NEAR_TOL / 2 if near else FEATURES[ex.kind].tol(ex)
    return _grid_of(tol, 2 if near else _k(d, stretched))


def _grid_of(tol: float, k: int):
    r = tol * (1.0 - MARGIN)
    return r / k, r


# --- instructor side --------------------------------------------------------------------------


def _verdict(ex: Exercise, data, params, others) -> dict:
    """The trusted verdict on ``data``, its message in every language. :meth:`Exercise.judge`
    is :meth:`Exercise.check_data` unless the answer is right for one of the ``others`` (then
    ``other_variant``), which does not depend on the language: judged once, in the first
    language; the others only re-word ``check_data``'s verdict."""
    messages = {}
    first: Feedback | None = None
    for lang in i18n.LANGUAGES:
        with i18n.using(lang):
            if first is None or first.code == "other_variant":
                feedback = ex.judge(data, params, others)
            else:
                feedback = ex.check_data(data, params)
        if first is None:
            first = feedback
        elif (feedback.passed, feedback.code) != (first.passed, first.code):
            raise RuntimeError(f"{ex.id}: the verdict depends on the language")
        messages[lang] = feedback.message
    return {"passed": bool(first.passed), "code": first.code, "messages": messages}


def _message(verdict: dict) -> Feedback:
    lang = i18n.current()
    message = verdict["messages"].get(lang, verdict["messages"][i18n.SOURCE])
    return ok(message) if verdict["passed"] else fail(verdict["code"], message)


#: Where the candidates made from the expected answer start (after the right answers of
#: the others and the key's own mistakes, which the trusted check tells before any form).
_DERIVED = object()


def _candidates(ex: Exercise, p: dict, expected, others):
    """Every answer the trusted check names, as the student would give it: the right one,
    the others' right ones, the key's mistakes, then (after :data:`_DERIVED`) those made
    from the expected answer: the factors' mistakes, the kind's generic ones, the kind's
    extras. The order is only a tie-break: a well-posed draw keeps them 10⁻³ apart."""
    feature = FEATURES[ex.kind]
    yield expected
    if ex.tells_other_variants():
        for _label, other in others:
            if other != p:
                yield ex.expected_for(other)
    for m in ex.mistakes_for(p):
        yield m.answer
    yield _DERIVED
    if feature.rotation is not None:
        rotations = []
        factors = ex.factors_for(p)
        if factors is not None:
            rotations += [M for _c, _m, M in factor_candidates(normalize_factors(factors),
                                                               ex.options.frame,
                                                               feature.rep)]  # fmt: skip
        rotations += [M for _c, _m, M in generic_candidates(feature.rotation(expected))]
        for M in rotations:
            M = _floats(M)
            if feature.answer_of is _same:
                yield M  # a matrix answer may be no rotation (an axis not normalised)
            elif _is_rotation(M):
                yield feature.answer_of(M)
    for answer, _code in ex.rule.generic(expected):
        yield answer
    yield from feature.extra(ex, expected, ex.factors_for(p))


def commit(ex: Exercise, params: dict, *, salt: str, others=(), near: bool = True) -> dict:
    """Instructor side (needs the key): JSON-able commitments for one exercise and one draw.

    ``params``: the draw; ``salt``: the secret of this commitment (e.g. course salt and
    student id: a commitment is meaningful only with the same salt); ``others``: ``(label,
    params)`` of other variants (the lecture's numbers), whose right answers are committed
    with the verdict ``other_variant``; ``near``: also commit the right answer's coarse cell
    ("close, but rounded"). Returns ``{"version", "exercise", "kind", "labels", "cells",
    "blocks", "derived", "shape", "symbols", "near", "forms"}``: ``labels`` the verdicts
    (passed, code, messages by language), ``cells`` block → hash → label indices,
    ``derived`` the first label made from the expected answer. A function exercise is
    committed per fixed input (``{"reference", "verdicts", "cases", "weights", "fresh"}``,
    see :func:`_commit_function`), a choice or a frame as ``{"checked": "grading"}`` (see
    the module docstring). Made once per salt where everyone has the same numbers."""
    same = ex.draw is None  # everyone's numbers: one commitment per salt, made once
    memo = (ex.id, repr(sorted(ex._resolve(params).items())), salt, repr(list(others)), near)
    if same and memo in _SAME:
        return json.loads(_SAME[memo])
    with diagnose.remembering():
        made = _commit(ex, params, salt=salt, others=others, near=near)
    if same:
        _SAME[memo] = json.dumps(made)
        while len(_SAME) > 64:
            del _SAME[next(iter(_SAME))]
    return made


#: The commitments of the exercises whose numbers are everyone's, by exercise, numbers,
#: salt, others (JSON: each call gets its own copy).
_SAME: dict = {}


#: A candidate this many tolerances (relative to the numbers' size) from every other
#: variant's right answer, in every block, is right for none of them: its verdict skips the
#: other-variant test (the trusted check never says ✓ a thousand tolerances away).
FAR = 1000.0


def _others_blocks(ex: Exercise, p: dict, others, shape, symbols) -> list | None:
    """The blocks of the other variants' right answers (None: not known, judge them all)."""
    if not ex.tells_other_variants() or FEATURES[ex.kind].read is _read_symbolic:
        return None
    found = []
    for _label, other in others:
        if other == p:
            continue
        try:
            data = ex.rule.serialize(ex.expected_for(other), None)
            found.append(FEATURES[ex.kind].read(data, shape, symbols)[0])
        except (_Bad, Invalid, ValueError, TypeError):
            return None
    return found


def _far(blocks: dict, theirs: dict, ex: Exercise, signs) -> bool:
    """Some block of ``blocks`` is :data:`FAR` tolerances from ``theirs``, whatever the sign."""
    tol = FEATURES[ex.kind].tol(ex)
    for name, x in blocks.items():
        y = theirs.get(name)
        if y is None or y.shape != x.shape:
            return False
        bound = FAR * tol * (1.0 + float(np.abs(y).max(initial=0.0)))
        if all(float(np.abs(s * x - y).max(initial=0.0)) > bound for s in signs):
            return True
    return False


def _commit(ex: Exercise, params: dict, *, salt: str, others=(), near: bool = True) -> dict:
    p = ex._resolve(params)
    base = {"version": VERSION, "exercise": ex.id, "kind": ex.kind}
    if ex.rule.runs_spec:
        return _commit_function(ex, base, salt)
    feature = FEATURES.get(ex.kind)
    if feature is None:
        return {**base, "checked": "grading"}
    others = list(others)
    expected = ex.expected_for(p)
    symbols = _symbols(ex, expected)
    shape = list(shape_of(ex.rule.serialize(expected, None))) if feature.read is _read_numbers \
        else None  # fmt: skip
    key = _key(salt, ex.id)
    labels: list[dict] = []
    cells: dict[str, dict[str, list[int]]] = {}
    seen: list[dict] = []
    derived = None
    signs = (1.0, -1.0) if ex.rule.sign_free else (1.0,)
    theirs = _others_blocks(ex, p, others, shape, symbols)
    for candidate in _candidates(ex, p, expected, others):
        if candidate is _DERIVED:
            derived = len(labels)
            continue
        try:
            data = ex.rule.serialize(candidate, None)
            blocks, _parts = feature.read(data, shape, symbols)
        except (_Bad, Invalid, ValueError, TypeError):
            continue
        if any(b.keys() == blocks.keys() and all(
            b[n].shape == blocks[n].shape and np.abs(b[n] - blocks[n]).max() == 0
            for n in blocks) for b in seen):  # fmt: skip
            continue
        seen.append(blocks)
        far = theirs is not None and all(_far(blocks, b, ex, signs) for b in theirs)
        verdict = _verdict(ex, data, p, () if far else others)
        if verdict["passed"] and labels:
            continue  # only the expected answer itself says ✓ (see the module docstring)
        if not labels and not verdict["passed"]:
            raise RuntimeError(f"{ex.id}: the trusted check refuses its own expected answer")
        index = len(labels)
        labels.append(verdict)
        for name, x in blocks.items():
            stretched = x.size < 3
            h, _r = _grid(ex, x.size, stretched)
            hasher = _Hasher(key, name, stretched)
            for s in signs:
                listed = cells.setdefault(name, {}).setdefault(hasher(_cell(s * x, h)), [])
                if index not in listed:
                    listed.append(index)
    commitment = {
        **base,
        "labels": labels,
        "cells": cells,
        "blocks": sorted(seen[0]),
        "derived": len(labels) if derived is None else derived,
        "shape": shape,
        "symbols": symbols,
    }
    if near and feature.near:
        q = _chart(seen[0])
        h, _r = _grid(ex, 4, False, near=True)
        hasher = _Hasher(key, "near q", False)
        commitment["near"] = sorted({hasher(_cell(s * q, h)) for s in (1.0, -1.0)})
    forms = {}
    for form, (written, _back) in feature.forms.items():
        verdict = _verdict(ex, ex.rule.serialize(written(expected), None), p, others)
        if not verdict["passed"]:
            forms[form] = verdict
    commitment["forms"] = forms
    return commitment


# --- student side -----------------------------------------------------------------------------


def _lookup(ex: Exercise, blocks: dict, commitment: dict, key: bytes, whole=True) -> set[int]:
    """The labels whose cells in every block lie wholly inside the answer's ball (±q are
    both committed: the student's own sign suffices); ``whole=False``: only the cells a
    rounding away from the answer (:func:`_rounding_cells`, inside the ball too: as sound,
    one hash or a few instead of thousands, and enough for an answer computed in floating
    point on any machine)."""
    tol = FEATURES[ex.kind].tol(ex)
    return _lookup_in(blocks, commitment["blocks"], commitment["cells"], key, tol, whole)


def _lookup_in(blocks: dict, names, table: dict, key: bytes, tol: float, whole=True,
               prefix: str = "") -> set[int]:  # fmt: skip
    """:func:`_lookup` in ``table`` (block → hash → labels), the blocks hashed under
    ``prefix + name`` at the tolerance ``tol``."""
    found = None
    for name in names:
        x = blocks[name]
        stretched = x.size < 3
        h, r = _grid_of(tol, _k(x.size, stretched))
        hasher = _Hasher(key, prefix + name, stretched)
        cells = _inside(x, h, r) if whole else _rounding_cells(x, h, r)
        here = _matches(hasher, cells, table.get(name, {}))
        found = here if found is None else found & here
        if not found:
            return set()
    return found or set()


def _matches(hasher: _Hasher, cells: list[bytes], table: dict) -> set[int]:
    here: set[int] = set()
    if hasher.stretched:
        for cell in cells:
            here.update(table.get(hasher(cell), ()))
        return here
    wanted = {bytes.fromhex(d): labels for d, labels in table.items()}
    base = hasher.base
    for cell in cells:  # the hot loop of a lookup: keyed BLAKE2b, no hex
        h = base.copy()
        h.update(cell)
        labels = wanted.get(h.digest())
        if labels is not None:
            here.update(labels)
    return here


def _chart(blocks: dict) -> np.ndarray | None:
    """The unit quaternion of the rotation nearest to the answer (the coarse grid's chart:
    4 numbers, 81 cells, instead of a matrix's 9 and 3⁹), None for no rotation."""
    if "q" in blocks:
        norm = float(np.linalg.norm(blocks["q"]))
        return blocks["q"] / norm if norm > 1e-12 else None
    U, _s, Vt = np.linalg.svd(blocks["R"].reshape(3, 3))
    R = U @ Vt
    return rk.quat_from_matrix(R) if np.linalg.det(R) > 0 else None


def _near(ex: Exercise, blocks: dict, commitment: dict, key: bytes) -> bool:
    near = commitment.get("near")
    q = _chart(blocks) if near else None
    if q is None:
        return False
    h, r = _grid(ex, 4, False, near=True)
    hasher = _Hasher(key, "near q", False)
    return bool(_matches(hasher, _inside(q, h, r), {d: (0,) for d in near}))


def judge(ex: Exercise, answer_data, params: dict, commitment: dict, *, salt: str) -> Feedback:
    """Student side (no key): the Feedback the self-check shows for ``answer_data`` (what
    ``ex.serialize(answer)`` returns) against ``commitment`` (:func:`commit` of the same
    exercise, draw and ``salt``). Never ✓ where the trusted grader says ✗ (the module
    docstring's proof); a mistake the grader names is named with the grader's code and
    message, in the current language; an answer that matches nothing is ✗ with a generic
    message, or the local diagnosis of its form (not a rotation, not unit, wrong shape).
    A function: per fixed input, reported as the lab reports it. A choice or a frame: its
    form checked (✗ when malformed), else :class:`Unchecked`; no commitment: Unchecked."""
    ok_record = commitment and commitment.get("version") == VERSION
    if not ok_record or commitment.get("exercise") != ex.id:
        return _unchecked(_(MISSING))
    feature = FEATURES.get(ex.kind)
    if commitment.get("checked") == "grading":
        form = FORMS.get(ex.kind)
        return form(ex, answer_data) if form is not None else _unchecked(_(CHECKED_AT_GRADING))
    key = _key(salt, ex.id)
    if ex.rule.runs_spec:
        return _judge_function(ex, answer_data, commitment, key)
    if feature is None:
        return _unchecked(_(CHECKED_AT_GRADING))
    try:
        got, parts = feature.read(answer_data, commitment.get("shape"), commitment.get("symbols"))
    except Invalid as invalid:
        return _invalid(invalid)
    except _Bad as bad:
        return bad.feedback or fail(feature.mismatch, _(NO_MATCH))
    labels = commitment["labels"]
    if feature.axis is not None:
        norm = float(np.linalg.norm(parts[0]))
        if norm < 1e-12 or abs(norm - 1.0) > UNIT_TOL:
            return feature.axis(norm, 0 in _lookup(ex, got, commitment, key))
    found = _lookup(ex, got, commitment, key, whole=False) or _lookup(ex, got, commitment, key)
    # the right answer, another variant's, the key's own mistakes; then the forms of the
    # right answer (degrees…); then the mistakes made from the expected answer: the
    # trusted check's order
    if found and min(found) < commitment["derived"]:
        return _message(labels[min(found)])
    for form, verdict in commitment.get("forms", {}).items():
        _written, back = feature.forms[form]
        turned, _parts = feature.read(ex.rule.serialize(back(parts), None), None, None)
        if 0 in _lookup(ex, turned, commitment, key, whole=False):
            return _message(verdict)
    if found:
        return _message(labels[min(found)])
    local = feature.local(got, ex.options.atol)
    if local is not None and feature.local_first:
        return local
    if feature.near and _near(ex, got, commitment, key):
        return near_miss()
    return local or fail(feature.mismatch, _(NO_MATCH))


# --- never committed: a choice, a frame; their form is checked --------------------------------


def _choice_form(ex: Exercise, data) -> Feedback:
    """A choice key-less: a list of names, each among the exercise's options (public), told
    as the trusted check tells a malformed one; the choice itself: :class:`Unchecked`."""
    try:
        raise_if_invalid(data)
        if type(data) is not list or not all(type(x) is str for x in data):
            raise Invalid("wrong_shape", _("give your choice as a set of names"))
    except Invalid as invalid:
        return _invalid(invalid)
    if ex.options.choices is not None:
        valid = {normalize_choice(x) for x in ex.options.choices}
        unknown = sorted(set(data) - valid)
        if unknown:
            return fail(
                "wrong",
                _("Not among the options: {unknown}. The options are: {options}.").format(
                    unknown=", ".join(unknown), options=", ".join(sorted(valid))
                ),
            )
    return _unchecked(_(CHOICE_AT_GRADING))


def _frame_form(ex: Exercise, data) -> Feedback:
    """A frame key-less: a 3×3 rotation matrix (the trusted check's own diagnosis of one that
    is not), turned from the identity a fresh ``rp.turnable_frame()`` starts at; the
    orientation itself: :class:`Unchecked`."""
    A, bad = read_frame(data)
    if bad is not None:
        return bad
    if np.abs(A - np.eye(3)).max() <= UNTURNED:
        return fail("wrong", _(FRAME_NOT_TURNED))
    return _unchecked(_(FRAME_AT_GRADING))


#: The kinds never committed (see the module docstring), by the check of their form.
FORMS: dict[str, Callable[[Exercise, object], Feedback]] = {
    "choice": _choice_form,
    "frame": _frame_form,
}


# --- a function exercise: its outputs on the fixed inputs, per case -----------------------------


@dataclass(frozen=True)
class _Output:
    """How a function's output on one fixed input is committed and looked up: as an answer
    read by a row of :data:`FEATURES` (``feature``: its blocks, its axis check, its local
    diagnosis), or by ``read`` of its own (then no local diagnosis: the comparison's own
    words when nothing matches are ``nothing``'s).

    ``expected(args)``: the right output (the reference's); ``truth(args)``: the blocks the
    comparison compares an output's blocks with, where they are not the right output's own
    (the ZYX angles' matrix with the input R itself); ``factors(args)``: the factors of the
    rotation whose mistakes the comparison names (:func:`factor_candidates`, the kind's
    generic ones); ``wrong(args, E)``: more wrong outputs it names; ``forms``: ``(form,
    written, back)`` in the comparison's order, ``written(args, E)`` the right output
    written so (None: not this input), ``back(data)`` the student's output turned back, as
    blocks looked up among the right output's cells; ``veto(parts)``: a form whose verdict
    is told where the blocks match the right ones but a public side condition of the
    comparison fails (a pitch outside [−90°, 90°]); ``nothing(args, E)``: an output that
    matches none, whose verdict is told when nothing matched (the comparison's last word,
    where it depends on the input only)."""

    feature: str
    expected: Callable
    read: Callable | None = None
    truth: Callable | None = None
    factors: Callable | None = None
    mistakes: bool = True
    wrong: Callable = lambda args, E: ()  # noqa: E731
    forms: tuple = ()
    veto: Callable = lambda parts: None  # noqa: E731
    nothing: Callable | None = None
    atol: float = ATOL


def _read_product(data, shape, symbols):
    return {"q": as_array(data, (4,), _("the product"))}, None


def _read_angles(data, shape, symbols):
    a = as_array(data, (3,), _("the angles"))
    return {"R": rk.euler_to_matrix(a, "ZYX").reshape(9)}, a


def _angles_back(convention: str, turn: Callable):
    def back(data):
        a = turn(as_array(data, (3,), _("the angles")))
        return {"R": rk.euler_to_matrix(a, convention).reshape(9)}

    return back


def _extrinsic(args, E):
    """Angles a with R_x(a₃) R_y(a₂) R_z(a₁) = R (the angles of the fixed-axes reading): the
    ZYX angles of Rᵀ, negated."""
    return -_floats(rk.matrix_to_euler(_floats(args[0]).T))


def _outside(args, E):
    """The same rotation with the pitch outside [−90°, 90°]: (ψ + π, ±π − θ, φ + π)."""
    psi, theta, phi = (float(x) for x in E)
    return np.array([psi + math.pi, math.copysign(math.pi, theta) - theta, phi + math.pi])


def _axis_angle_plain(parts) -> list:
    n, theta = parts
    return [_floats(n).tolist(), float(theta)]


def _axis_angle_back(back):
    def turned(data):
        read = FEATURES["axis_angle"].read
        return read(_axis_angle_plain(back(read(data, None, None)[1])), None, None)[0]

    return turned


def _axis_angle_forms() -> tuple:
    """The forms of (axis, angle) in :func:`~rotkit.grading.checks.check_axis_angle_data`'s
    order: degrees, the inverse (Rᵀ: the transposed blocks, looked up among the right
    ones), the halved and the doubled angle. The check reads the angle as given, so these
    are forms of the student's output, not wrong rotations committed (the rotation of 90 as
    radians is not "degrees" to it)."""
    written = FEATURES["axis_angle"].forms
    forms = []
    for name in ("degrees", "inverse", "halved", "doubled"):
        if name == "inverse":
            forms.append(("inverse", lambda args, E: (-_floats(E[0]), float(E[1])),
                          _transposed(FEATURES["axis_angle"].read)))  # fmt: skip
            continue
        w, back = written[name]
        forms.append((name, lambda args, E, w=w: _axis_angle_plain(w(E)), _axis_angle_back(back)))
    return tuple(forms)


def _transposed(read):
    def turned(data):
        R = read(data, None, None)[0]["R"]
        return {"R": R.reshape(3, 3).T.reshape(9)}

    return turned


def _far_rotation(args, E):
    """A rotation 2 rad from the right one (matches no mistake)."""
    return rk.rodrigues([0.6, 0.0, 0.8], 2.0) @ _floats(E)


def _far_angles(args, E):
    """ZYX angles of a rotation 2 rad from the input's (matches no mistake)."""
    return _floats(rk.matrix_to_euler(rk.rodrigues([0.6, 0.0, 0.8], 2.0) @ _floats(args[0])))


def _pitch_outside(a) -> str | None:
    return "outside" if abs(float(a[1])) > math.pi / 2 + ATOL else None


#: The outputs of the catalog's function exercises, by the rotkit function the student
#: re-implements (public: the record names it). A function whose reference is not here is
#: checked at grading only.
OUTPUTS: dict[str, _Output] = {
    "rodrigues": _Output(
        "matrix",
        expected=lambda args: rk.rodrigues(*args),
        factors=lambda args: [(args[0], args[1])],
        nothing=_far_rotation,
    ),
    "axis_angle": _Output(
        "axis_angle",
        expected=lambda args: rk.axis_angle(_floats(args[0])),
        mistakes=False,
        forms=_axis_angle_forms(),
        nothing=lambda args, E: rk.axis_angle(_far_rotation(args, _floats(args[0]))),
    ),
    "quat_multiply": _Output(
        "vector",
        read=_read_product,
        expected=lambda args: rk.quat_multiply(*args),
        wrong=lambda args, E: (rk.quat_multiply(args[1], args[0]), rk.quat_conjugate(E), -E),
        nothing=lambda args, E: _floats(E) + 10.0,
    ),
    "matrix_to_euler": _Output(
        "vector",
        read=_read_angles,
        expected=lambda args: rk.matrix_to_euler(_floats(args[0])),
        truth=lambda args: {"R": _floats(args[0]).reshape(9)},
        forms=(
            ("outside", _outside, None),
            ("degrees", lambda args, E: np.degrees(E), _angles_back("ZYX", np.radians)),
            ("order", lambda args, E: _floats(E)[::-1], _angles_back("ZYX", lambda a: a[::-1])),
            ("extrinsic", _extrinsic, _angles_back("zyx", lambda a: a)),
        ),
        veto=_pitch_outside,
        nothing=_far_angles,
    ),
}

#: The message added to a function's self-check: what only the grader checks.
FRESH_AT_GRADING = N_("The {count} inputs drawn at random are checked at grading.")
ALL_FIXED = N_("Correct on all {total} fixed inputs, edge cases included.")


def _verdicts(make: Callable[[], Feedback]) -> dict:
    """The trusted verdict ``make()`` gives, its message in every language."""
    messages = {}
    for lang in i18n.LANGUAGES:
        with i18n.using(lang):
            feedback = make()
        messages[lang] = feedback.message
    return {"passed": bool(feedback.passed), "code": feedback.code, "messages": messages}


def _rotation_mistakes(feature: _Feature, expected, factors) -> list:
    """The factors' and the kind's generic wrong rotations, as answers of ``feature``."""
    rotations = []
    if factors is not None:
        rotations += [M for _c, _m, M in factor_candidates(normalize_factors(factors), "fixed",
                                                           feature.rep)]  # fmt: skip
    rotations += [M for _c, _m, M in generic_candidates(feature.rotation(expected))]
    out = []
    for M in rotations:
        M = _floats(M)
        if feature.answer_of is _same:
            out.append(M)
        elif _is_rotation(M):
            out.append(feature.answer_of(M))
    return out


def _commit_case(spec, output: _Output, key: bytes, index: int, args, table: list) -> dict:
    """One fixed input's commitment: cells of the right output and of each wrong one the
    comparison names (verdicts as indices into ``table``, shared by the cases), its forms."""
    feature = FEATURES[output.feature]
    read = output.read or feature.read

    def verdict(data) -> int:
        found = _verdicts(lambda: spec.compare(data, args, diagnose=True))
        if found not in table:
            table.append(found)
        return table.index(found)

    E = output.expected(args)
    candidates = [E]
    if feature.rotation is not None and output.mistakes:
        candidates += _rotation_mistakes(feature, E, output.factors and output.factors(args))
    candidates += list(output.wrong(args, E))
    labels: list[int] = []
    cells: dict[str, dict[str, list[int]]] = {}
    seen: list[dict] = []
    for n, candidate in enumerate(candidates):
        data = to_plain(candidate)
        try:
            blocks, _parts = read(data, None, None)
        except (_Bad, Invalid, ValueError, TypeError):
            continue
        if n == 0 and output.truth is not None:
            blocks = output.truth(args)
        if any(b.keys() == blocks.keys() and all(
            np.abs(b[k] - blocks[k]).max() == 0 for k in blocks) for b in seen):  # fmt: skip
            continue
        v = verdict(data)
        if n == 0 and not table[v]["passed"]:
            raise RuntimeError(f"{spec.reference}: the comparison refuses the reference's output")
        if table[v]["passed"] and labels:
            continue  # only the right output itself says ✓
        seen.append(blocks)
        label = len(labels)
        labels.append(v)
        for name, x in blocks.items():
            stretched = x.size < 3
            h, _r = _grid_of(output.atol, _k(x.size, stretched))
            digest = _Hasher(key, f"{index}/{name}", stretched)(_cell(x, h))
            listed = cells.setdefault(name, {}).setdefault(digest, [])
            if label not in listed:
                listed.append(label)
    forms = {}
    for form, written, _back in output.forms:
        wrong = written(args, E)
        if wrong is not None:
            v = verdict(to_plain(wrong))
            if not table[v]["passed"]:
                forms[form] = v
    case = {"labels": labels, "cells": cells, "blocks": sorted(seen[0]), "forms": forms}
    h, _r = _grid_of(NEAR_TOL / 2, 2)
    q = _chart(seen[0]) if feature.near and output.read is None else None
    if q is not None:
        hasher = _Hasher(key, f"{index}/near q", False)
        case["near"] = sorted({hasher(_cell(s * q, h)) for s in (1.0, -1.0)})
    # every label's coarse cell, where each is a rotation matrix: the lookup's pre-filter
    if all(set(b) == {"R"} and _is_rotation(b["R"].reshape(3, 3)) for b in seen):
        hasher = _Hasher(key, f"{index}/coarse q", False)
        case["coarse"] = sorted({hasher(_cell(s * _chart(b), h))
                                 for b in seen for s in (1.0, -1.0)})  # fmt: skip
    if output.nothing is not None:
        v = verdict(to_plain(output.nothing(args, E)))
        if not table[v]["passed"]:
            case["nothing"] = v
    return case


def _commit_function(ex: Exercise, base: dict, salt: str) -> dict:
    """A function exercise's commitment: per fixed input (public, shipped here), the cells
    of the outputs its comparison names, its category and its label as shown."""
    from rotkit.grading.function_answers import FRESH_COUNT, _shown

    spec = ex.key.function
    output = OUTPUTS.get(spec.reference)
    if output is None:
        return {**base, "checked": "grading"}
    key = _key(salt, ex.id)
    table: list[dict] = []
    cases = []
    for index, (label, args) in enumerate(spec.cases()):
        case = _commit_case(spec, output, key, index, args, table)
        shown = {}
        for lang in i18n.LANGUAGES:
            with i18n.using(lang):
                shown[lang] = _shown(spec, label)
        case.update(label=label, args=args, shown=shown,
                    category=spec.category(label, args) if spec.category else None)  # fmt: skip
        cases.append(case)
    return {
        **base,
        "reference": spec.reference,
        "verdicts": table,
        "cases": cases,
        "weights": {k: list(v) for k, v in (spec.weights or {}).items()} or None,
        "fresh": FRESH_COUNT if spec.fresh is not None else 0,
    }


def _judge_case(output: _Output, case: dict, table: list, key: bytes, index: int, data,
                diagnose: bool = True):  # fmt: skip
    """The verdict on one output of the student's function, by the case's commitment (never
    ✓ where the comparison says ✗: the module docstring's proof, per case); ``diagnose=False``
    (a failure after the first, of which only ``passed`` counts): the right output's cells
    only, no mistake named."""
    feature = FEATURES[output.feature]
    try:
        blocks, parts = (output.read or feature.read)(data, None, None)
    except Invalid as invalid:
        return _invalid(invalid)
    except _Bad as bad:
        return bad.feedback or fail("wrong", _(NO_MATCH))
    prefix = f"{index}/"

    def near(b, name="near") -> bool:
        q = _chart(b)
        if q is None:
            return False
        h, r = _grid_of(NEAR_TOL / 2, 2)
        hasher = _Hasher(key, f"{index}/{name} q", False)
        return bool(_matches(hasher, _inside(q, h, r), {d: (0,) for d in case[name]}))

    def lookup(b) -> set[int]:
        names, cells = case["blocks"], case["cells"]
        found = _lookup_in(b, names, cells, key, output.atol, False, prefix)
        if found:
            return found
        # an output within atol (10⁻⁶) of a committed rotation has its quaternion chart within
        # ~10⁻⁵ ≪ NEAR_TOL / 4 of that one's: where no coarse cell (81 hashes) is found, the
        # whole ball (3⁹ hashes) would find nothing either
        if "coarse" in case and not near(b, "coarse"):
            return set()
        return _lookup_in(b, names, cells, key, output.atol, True, prefix)

    labels = case["labels"]
    if output.read is None and feature.axis is not None:
        norm = float(np.linalg.norm(parts[0]))
        if norm < 1e-12 or abs(norm - 1.0) > UNIT_TOL:
            return feature.axis(norm, 0 in lookup(blocks))
    found = lookup(blocks)
    if not diagnose and 0 not in found:
        return fail("wrong", _(NO_MATCH))
    if 0 in found:
        vetoed = output.veto(parts)
        if vetoed is None:
            return _message(table[labels[0]])
        if vetoed in case["forms"]:
            return _message(table[case["forms"][vetoed]])
        return fail("wrong", _(NO_MATCH))
    if found:
        return _message(table[labels[min(found)]])
    for form, _written, back in output.forms:
        if form in case["forms"] and back is not None:
            try:
                turned = back(data)
            except (_Bad, Invalid, ValueError, TypeError):
                continue
            if 0 in lookup(turned):
                return _message(table[case["forms"][form]])
    if "near" in case and near(blocks):
        return near_miss()
    local = feature.local(blocks, output.atol) if output.read is None else None
    if local is not None:
        return local
    if "nothing" in case:
        return _message(table[case["nothing"]])
    return fail("wrong", _(NO_MATCH))


def _judge_function(ex: Exercise, data, commitment: dict, key: bytes) -> Feedback:
    """The self-check of a function exercise: the student's function, run on the fixed
    inputs (:func:`~rotkit.grading.function_answers.run_function`, the tripwires set), each
    output looked up in its case's cells; reported per category as the trusted check reports
    (:func:`~rotkit.grading.function_answers.check_function_data`, the same code), the fresh
    inputs left to the grader."""
    from rotkit.grading.function_answers import FunctionSpec, check_function_data

    output = OUTPUTS.get(commitment.get("reference"))
    if output is None:
        return _unchecked(_(CHECKED_AT_GRADING))
    cases = commitment["cases"]
    table = commitment["verdicts"]
    where = {json.dumps(c["args"]): k for k, c in enumerate(cases)}
    categories = {c["label"]: c["category"] for c in cases}
    lang = i18n.current()
    shown = {c["label"]: c["shown"].get(lang, c["shown"][i18n.SOURCE]) for c in cases}

    def compare(out, args, diagnose=True):
        k = where.get(json.dumps(args))
        if k is None:
            raise ValueError("not a fixed input")
        return _judge_case(output, cases[k], table, key, k, out, diagnose)

    weights = commitment.get("weights")
    spec = FunctionSpec(
        reference=commitment["reference"],
        cases=lambda: [(c["label"], c["args"]) for c in cases],
        compare=compare,
        category=(lambda label, args: categories[label]) if weights else None,
        weights={k: tuple(v) for k, v in weights.items()} if weights else None,
        shown=shown.get,
    )
    feedback = check_function_data(spec, data)
    fresh = commitment.get("fresh", 0)
    if not fresh or feedback.code in ("forbidden", "error", "not_numeric"):
        return feedback
    later = _(FRESH_AT_GRADING).format(count=fresh)
    if feedback.passed:
        return ok(_(ALL_FIXED).format(total=len(cases)) + " " + later)
    return Feedback(False, feedback.code, f"{feedback.message} {later}", fraction=feedback.fraction)


__all__ = ["FEATURES", "KINDS_COMMITTED", "OUTPUTS", "Unchecked", "commit", "judge"]
