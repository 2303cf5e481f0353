"""The kinds of answer: for each, what the student gives, how it travels, how it is checked.

One row per kind in :data:`TABLE`; adding a kind is adding a row. Everything that depends
on the kind lives in its :class:`Kind`, never in ``if kind == …`` elsewhere:

- ``gives``: what the student gives, in words;
- ``serialize(answer, spec)``: the student's object → plain JSON data, never raising and never
  trusting the object (``spec``: the exercise's
  :class:`~rotkit.grading.function_answers.FunctionSpec` for kind ``function``, else None);
- ``deserialize(data)``: plain data → Python values (raises
  :class:`~rotkit.grading.plain_arrays.Invalid`);
- ``check(data, expected, factors, options)``: the :class:`~rotkit.grading.feedback.Feedback`
  on plain data (``expected``: the exercise's expected answer; for ``function`` its spec;
  ``options``: the exercise's :class:`Options`);
- ``options``: the :class:`Options` fields an exercise of this kind may set;
- ``sign_free``: q and −q are the same answer (quaternions);
- ``from_rotation(R)``: the answer of a rotation (3, 3), for an exercise defined by its factors
  (None: the kind cannot be defined so);
- ``comparable(answer)``: an answer as the float array two answers are told apart by (an
  axis/angle as its rotation matrix, a screw as its transform), for the separation of a draw's
  answers (:mod:`rotkit.grading.scenario`); None when the kind has none;
- ``generic(expected)``: the mistakes the kind's own check names from the expected answer
  alone, ``[(answer, code)]`` (the transpose of a matrix; the conjugate and the scalar-last
  reading of a quaternion), which a draw must keep apart from the exercise's own;
- ``known(data, expected, mistakes, options)``: the Feedback of the first of an exercise's
  known mistakes (``(answer, code, message)`` records) the answer is, or None (array kinds:
  entries within ``atol``, ±q when ``sign_free``, and a vector's wrong rows by name when
  ``options.rows`` names them; a choice: the same set of names); None for kinds whose
  mistakes the check names alone;
- ``runs_spec``: the answer is a function, run on the inputs of the exercise's
  :class:`~rotkit.grading.function_answers.FunctionSpec` (its key's ``function``);
- ``other_variant``: whether a wrong answer may be recognised as another variant's right one
  (not for a function, which is run on inputs of its own);
- ``forms``: how an expected answer and an answer are written as vectors of numbers for the
  classmates' index (:mod:`rotkit.grading.classmates`), a :class:`Forms`; None for the kinds
  that are not indexed (every classmate is then checked).

Layer 4 of :mod:`rotkit.grading`: uses the checks, knows nothing of exercises or payloads.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

import rotkit as rk
from rotkit._validate import UNIT_TOL
from rotkit.grading import checks
from rotkit.grading.exprtree import from_tree, to_tree
from rotkit.grading.feedback import Feedback, fail
from rotkit.grading.function_answers import check_function_data, run_function
from rotkit.grading.i18n import _
from rotkit.grading.plain_arrays import Invalid, as_array, as_parts, raise_if_invalid, shape_of
from rotkit.grading.scenario import SEPARATION
from rotkit.grading.student_objects import choice_plain, normalize_choice, plain, to_plain
from rotkit.grading.symbolic import check_symbolic_data

#: The letters an angle is written with: θ (the rotations and kinematics chapters), ϑ (the
#: quaternion chapter, as the lecture writes it there; DESIGN erratum 8).
ANGLE_SYMBOLS = ("θ", "ϑ")


@dataclass(frozen=True)
class Options:
    """How an exercise's answer is checked, beyond its kind. Each kind accepts some of them
    (:attr:`Kind.options`); an exercise that sets another is refused when it is defined.

    ``frame``: ``"fixed"`` or ``"body"``, the axes its factors turn about (matrix,
    quaternion, symbolic); ``atol``: the entry-wise tolerance (array kinds, axis/angle,
    screw); ``symbols``: symbol name → (low, high), where a symbolic answer is probed;
    ``choices``: the names a choice answer is made of; ``shuffled``: the choice's labels are
    drawn per student, so a wrong one is never "another variant's"; ``angle``: a number
    that is an angle (degrees and half angles are named); ``rows``: the names of a vector
    answer's rows, told when some are wrong; ``within``: the geodesic angle (radians) a
    frame answer may be off by; ``symbol``: the letter the messages write the angle with,
    θ, or ϑ in the quaternion chapter (as its lecture); every kind takes it.
    """

    frame: str = "fixed"
    atol: float = checks.ATOL
    symbols: Mapping[str, tuple[float, float]] | None = None
    choices: tuple[str, ...] | None = None
    shuffled: bool = False
    angle: bool = False
    rows: tuple[str, ...] | None = None
    within: float = checks.FRAME_WITHIN
    symbol: str = "θ"

    def __post_init__(self):
        if self.frame not in ("fixed", "body"):
            raise ValueError(f"Options.frame: expected 'fixed' or 'body', got {self.frame!r}")
        if self.choices is not None:
            object.__setattr__(self, "choices", tuple(self.choices))
        if self.rows is not None:
            object.__setattr__(self, "rows", tuple(self.rows))
        if not 0.0 < self.within <= FRAME_WITHIN_MAX:
            raise ValueError(
                f"Options.within: a frame's tolerance is a few degrees, at most "
                f"{math.degrees(FRAME_WITHIN_MAX):g}° (the classmates' index is cut for it), "
                f"got {math.degrees(self.within):g}°"
            )
        if self.symbol not in ANGLE_SYMBOLS:
            raise ValueError(
                f"Options.symbol: expected one of {ANGLE_SYMBOLS}, got {self.symbol!r}"
            )

    def set_fields(self) -> set[str]:
        """The fields given another value than the default."""
        default = Options()
        return {f.name for f in fields(self) if getattr(self, f.name) != getattr(default, f.name)}


def _numbers(answer, spec=None):
    return to_plain(answer)


def _array(data):
    return as_array(data, shape_of(data), finite=False)


def _axis_angle(data):
    axis, angle = as_parts(data, 2)
    return as_array(axis, (3,), finite=False), float(as_array(angle, (), finite=False))


def _screw(data, finite: bool = False):
    axis, point, angle, d = as_parts(data, 4)
    return (
        as_array(axis, (3,), finite=finite),
        as_array(point, (3,), finite=finite),
        float(as_array(angle, (), finite=finite)),
        float(as_array(d, (), finite=finite)),
    )


def _names(data):
    if type(data) is not list or not all(type(x) is str for x in data):
        raise Invalid("wrong_shape", _("a choice is a list of names"))
    return set(data)


def _records(data):
    if type(data) is not dict:
        raise Invalid("wrong_shape", _("malformed function records"))
    return data


def floats(value) -> np.ndarray:
    """A trusted value (an expected answer, a known mistake) as a float64 array."""
    data = to_plain(value)
    raise_if_invalid(data)
    return np.asarray(data, dtype=np.float64)


def _no_generic(expected) -> list:
    return []


def _known_arrays(sign_free: bool):
    def known(data, expected, mistakes, options: Options) -> Feedback | None:
        expected = floats(expected)
        try:
            answer = as_array(data, expected.shape)
        except Invalid:
            return None
        signs = (1.0, -1.0) if sign_free else (1.0,)
        for wrong, code, message in mistakes:
            wrong = floats(wrong)
            if wrong.shape == answer.shape and any(
                np.all(np.abs(answer - s * wrong) <= options.atol) for s in signs
            ):
                return fail(code, _(message))
        if options.rows and expected.ndim == 2:
            bad = [
                name
                for name, a, e in zip(options.rows, answer, expected, strict=True)
                if not np.all(np.abs(a - e) <= options.atol)
            ]
            return fail(
                "wrong",
                _("Not right: {rows} (the other rows are right).").format(
                    rows=", ".join(_(name) for name in bad)
                ),
            )
        return None

    return known


def _known_names(data, expected, mistakes, options: Options) -> Feedback | None:
    if type(data) is not list or not all(type(x) is str for x in data):
        return None
    got = {normalize_choice(x) for x in data}
    for names, code, message in mistakes:
        if got == {normalize_choice(n) for n in names}:
            return fail(code, _(message))
    return None


class CannotPass(Exception):
    """An answer that fails the kind's check whatever the variant (not numbers of the right
    shape, an axis that is not unit): it is nobody's right answer."""


@dataclass(frozen=True)
class Forms:
    """An answer as the vectors of numbers that two answers are compared by, for the
    classmates' index: ``[(group, values)]``, ``group`` a hashable (the shape; for a choice
    the set of names itself, ``values`` then None), ``values`` a flat float64 array.

    ``expected(value)``: the forms of a trusted expected answer (a quaternion: q and −q);
    ``answer(data, shapes)``: the forms of a student's plain data, read as the kind's check
    reads it, under each of the ``shapes`` the classmates' answers have; raises
    :class:`~rotkit.grading.plain_arrays.Invalid` or :class:`CannotPass`."""

    expected: Callable[[Any], list[tuple[Any, np.ndarray | None]]]
    answer: Callable[[Any, tuple], list[tuple[Any, np.ndarray | None]]]


def _array_forms(shape: tuple | None, sign_free: bool = False) -> Forms:
    """Forms of an array kind: the numbers themselves (``shape`` None: the expected answer's
    own shape, a vector), and −q beside q when ``sign_free``."""

    def expected(value):
        data = to_plain(value)
        values = (
            as_array(data, shape_of(data)) if shape is None else plain(value, shape, "expected")
        )
        group = shape_of(data) if shape is None else shape
        values = values.reshape(-1)
        return [(group, values), (group, -values)] if sign_free else [(group, values)]

    def answer(data, shapes):
        entries = []
        for group in shapes:
            try:
                entries.append((group, as_array(data, group).reshape(-1)))
            except Invalid:
                continue
        if not entries:
            raise CannotPass
        return entries

    return Forms(expected, answer)


def _unit(n: np.ndarray) -> bool:
    norm = float(np.linalg.norm(n))
    return norm >= 1e-12 and abs(norm - 1.0) <= UNIT_TOL


def _axis_angle_answer(data, shapes):
    axis, angle = as_parts(data, 2)
    n, theta = as_array(axis, (3,)), float(as_array(angle, ()))
    if not _unit(n):
        raise CannotPass
    return [((3, 3), rk.rodrigues(n, theta).reshape(-1))]


def _screw_answer(data, shapes):
    n, p, theta, d = _screw(data, finite=True)
    if not _unit(n):
        raise CannotPass
    return [((4, 4), rk.screw_to_transform(n, p, theta, d).reshape(-1))]


def _choice_answer(data, shapes):
    raise_if_invalid(data)
    if type(data) is not list or not all(type(x) is str for x in data):
        raise CannotPass
    return [(frozenset(data), None)]


#: an axis/angle by the Rodrigues matrix (10) its check compares, so that (n, θ) ≡ (−n, −θ)
#: ≡ (n, θ + 2π) fall together; a screw by its 4×4 motion (eq. 12, 13); a choice by its names
_AXIS_ANGLE_FORMS = Forms(
    lambda e: [
        (
            (3, 3),
            rk.rodrigues(
                plain(e[0], (3,), "expected axis"), float(plain(e[1], (), "expected angle"))
            ).reshape(-1),
        )
    ],
    _axis_angle_answer,
)
_SCREW_FORMS = Forms(
    lambda e: [((4, 4), rk.screw_to_transform(*_screw(to_plain(e), finite=True)).reshape(-1))],
    _screw_answer,
)
_CHOICE_FORMS = Forms(
    lambda e: [(frozenset(normalize_choice(x) for x in e), None)],
    _choice_answer,
)


def _known_frames(data, expected, mistakes, options: Options) -> Feedback | None:
    """The first known wrong frame the answer is within ``options.within`` of (the error
    rotation's angle), or None."""
    try:
        answer = as_array(data, (3, 3))
    except Invalid:
        return None
    for wrong, code, message in mistakes:
        if checks.geodesic_angle(answer, floats(wrong)) <= options.within:
            return fail(code, _(message))
    return None


#: The largest ``Options.within`` a frame exercise may set (radians): the classmates' index
#: of a frame (:data:`_FRAME_FORMS`) is cut for it, so that it finds every classmate within.
FRAME_WITHIN_MAX = 2.0 * checks.FRAME_WITHIN
#: The group of a frame's forms in the classmates' index.
_FRAME_GROUP = "frame: cells of the canonical quaternion"
#: A rotation within the check's angle of the asked one, once the answer is put onto SO(3)
#: (the check reads it as it is, orthogonal within ORTHO_TOL = 1e-5: its angle moves by less
#: than 4e-5 rad), and the rounding of the quaternions (1e-15), with room to spare.
_FRAME_SLACK = 1e-4
#: How far (each component) the quaternion of a right frame may be from the expected one's
#: (q or −q): 2 sin(φ/4) is ‖q₁ − q₂‖ for the nearer sign of two unit quaternions of rotations
#: φ apart (|q₁·q₂| = cos(φ/2)), and a component differs by at most the norm.
_FRAME_RADIUS = 2.0 * math.sin((FRAME_WITHIN_MAX + _FRAME_SLACK) / 4.0) + 1e-9
#: The side of a cell of the frames' grid (quaternion units): a component's interval of
#: 2 × _FRAME_RADIUS meets at most two cells, so an answer looks in at most 2⁴ = 16.
_FRAME_CELL = 2.0 * _FRAME_RADIUS


def _frame_cells(q: np.ndarray) -> list[float]:
    return [float(math.floor(x / _FRAME_CELL + 0.5)) for x in q.tolist()]


def _frame_expected(value):
    q = rk.quat_from_matrix(floats(value))
    return [(_FRAME_GROUP, np.asarray(_frame_cells(s * q))) for s in (1.0, -1.0)]


def _frame_answer(data, shapes):
    """The cells a right frame's quaternion may be in, read as the check reads the answer."""
    A = as_array(data, (3, 3))
    if checks.structure(A) is not None:
        raise CannotPass
    U, _s, Vt = np.linalg.svd(A)
    q = rk.quat_from_matrix(U @ Vt)
    ranges = [
        range(int(math.floor((x - _FRAME_RADIUS) / _FRAME_CELL + 0.5)),
              int(math.floor((x + _FRAME_RADIUS) / _FRAME_CELL + 0.5)) + 1)
        for x in q.tolist()
    ]  # fmt: skip
    return [
        (_FRAME_GROUP, np.asarray(cells, dtype=np.float64)) for cells in itertools.product(*ranges)
    ]


#: A frame by the cells of its canonical unit quaternion (q ≡ −q: both signs of the expected
#: one are indexed) on a grid of side :data:`_FRAME_CELL`, for the check's geodesic tolerance
#: (up to :data:`FRAME_WITHIN_MAX`); an answer gives every cell a right frame's quaternion may
#: be in. The index gets whole numbers (cell indices): equal numbers, equal keys under its own
#: rounding (and distinct ones apart, its cell being far below 1; that is only selectivity).
#: *Why every classmate the exact check says ✓ to is found*: ✓ means the answer A is a
#: rotation within ORTHO_TOL and its geodesic angle to the classmate's E is ≤ ``within`` ≤
#: FRAME_WITHIN_MAX; A's nearest rotation is then within FRAME_WITHIN_MAX + _FRAME_SLACK of
#: E, so for one sign σ every component of σq_E is within _FRAME_RADIUS of A's quaternion's,
#: hence (the rounding x ↦ ⌊x/h + ½⌋ never decreases) its cell index lies in the ranges the
#: answer enumerates: one of the answer's forms is the very vector of whole numbers the index
#: holds for σq_E, and the index looks an answer's form up in (at least) its own cell, under
#: the same rounding. It never decides: each hit is confirmed by the exact check.
_FRAME_FORMS = Forms(_frame_expected, _frame_answer)


def _frame_comparable(answer) -> np.ndarray:
    """A frame as the array two frames are told apart by, entry-wise within
    :data:`~rotkit.grading.scenario.SEPARATION`: its matrix scaled so that two
    frames stay apart when their entries differ by more than three tolerances
    (:data:`~rotkit.grading.checks.FRAME_WITHIN`); an entry differs by at most the
    geodesic angle, so such frames are more than three tolerances apart."""
    return floats(answer) * (SEPARATION / (3.0 * checks.FRAME_WITHIN))


@dataclass(frozen=True)
class Kind:
    name: str
    gives: str
    serialize: Callable[[Any, Any], Any]
    deserialize: Callable[[Any], Any]
    check: Callable[[Any, Any, Any, Options], Feedback]
    options: frozenset[str] = frozenset()
    sign_free: bool = False
    from_rotation: Callable[[np.ndarray], Any] | None = None
    comparable: Callable[[Any], np.ndarray] | None = None
    generic: Callable[[Any], list] = field(default=_no_generic)
    known: Callable[[Any, Any, list, Options], Feedback | None] | None = None
    runs_spec: bool = False
    other_variant: bool = True
    forms: Forms | None = None

    def check_options(self, options: Options, where: str) -> None:
        """ValueError if ``options`` sets a field this kind does not read (``symbol``: every
        kind reads it)."""
        extra = options.set_fields() - self.options - {"symbol"}
        if extra:
            raise ValueError(
                f"{where}: a {self.name} exercise takes the options {sorted(self.options)}, "
                f"got {sorted(extra)}"
            )


_ARRAY_OPTIONS = frozenset({"atol"})
_ROTATION_OPTIONS = frozenset({"atol", "frame"})


TABLE: dict[str, Kind] = {
    kind.name: kind
    for kind in (
        Kind(
            "matrix",
            "a 3×3 rotation matrix",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_matrix_data(d, e, f, frame=o.frame, atol=o.atol),
            _ROTATION_OPTIONS,
            known=_known_arrays(False),
            from_rotation=lambda R: R,
            comparable=floats,
            generic=lambda e: [(floats(e).T, "inverse")],
            forms=_array_forms((3, 3)),
        ),
        Kind(
            "quaternion",
            "a unit quaternion (λ0, λ1, λ2, λ3), scalar first",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_quaternion_data(
                d, e, f, frame=o.frame, atol=o.atol, symbol=o.symbol
            ),
            _ROTATION_OPTIONS,
            sign_free=True,
            known=_known_arrays(True),
            from_rotation=rk.quat_from_matrix,
            comparable=floats,
            generic=lambda e: [
                (rk.quat_conjugate(floats(e)), "inverse"),
                (np.roll(floats(e), -1), "scalar_last"),
            ],
            forms=_array_forms((4,), sign_free=True),
        ),
        Kind(
            "axis_angle",
            "a tuple (axis, angle)",
            _numbers,
            _axis_angle,
            lambda d, e, f, o: checks.check_axis_angle_data(
                d, e[0], e[1], atol=o.atol, symbol=o.symbol
            ),
            _ARRAY_OPTIONS,
            # the rotation its numbers make (an angle in degrees read as radians)
            comparable=lambda a: rk.rodrigues(floats(a[0]), float(a[1])),
            forms=_AXIS_ANGLE_FORMS,
        ),
        Kind(
            "transform",
            "a 4×4 homogeneous transform",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_transform_data(d, e, f, atol=o.atol),
            _ARRAY_OPTIONS,
            known=_known_arrays(False),
            comparable=floats,
            forms=_array_forms((4, 4)),
        ),
        Kind(
            "screw",
            "a tuple (axis, point, angle, translation)",
            _numbers,
            _screw,
            lambda d, e, f, o: checks.check_screw_data(d, e, atol=o.atol, symbol=o.symbol),
            _ARRAY_OPTIONS,
            # the motion its numbers make (an angle in degrees read as radians)
            comparable=lambda a: rk.screw_to_transform(
                floats(a[0]), floats(a[1]), float(a[2]), float(a[3])
            ),
            forms=_SCREW_FORMS,
        ),
        Kind(
            "symbolic",
            "a SymPy expression or matrix",
            lambda answer, spec=None: to_tree(answer),
            from_tree,
            lambda d, e, f, o: check_symbolic_data(d, e, o.symbols, factors=f, frame=o.frame),
            frozenset({"symbols", "frame"}),
        ),
        Kind(
            "number",
            "a single number",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_number_data(d, e, atol=o.atol, angle=o.angle),
            frozenset({"atol", "angle"}),
            known=_known_arrays(False),
            comparable=lambda a: np.atleast_1d(floats(a)),
            forms=_array_forms(()),
        ),
        Kind(
            "vector",
            "an array of numbers (shape of the expected one)",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_vector_data(d, e, atol=o.atol),
            frozenset({"atol", "rows"}),
            known=_known_arrays(False),
            comparable=lambda a: np.atleast_1d(floats(a)),
            forms=_array_forms(None),
        ),
        Kind(
            "choice",
            "a set of names",
            lambda answer, spec=None: choice_plain(answer),
            _names,
            lambda d, e, f, o: checks.check_choice_data(d, e, o.choices),
            frozenset({"choices", "shuffled"}),
            known=_known_names,
            forms=_CHOICE_FORMS,
        ),
        Kind(
            "frame",
            "a frame turned with the mouse (rp.turnable_frame(), or its 3×3 matrix)",
            checks.frame_plain,
            _array,
            lambda d, e, f, o: checks.check_frame_data(d, e, within=o.within),
            frozenset({"within"}),
            known=_known_frames,
            comparable=_frame_comparable,
            generic=lambda e: [(floats(e).T, "inverse")],
            forms=_FRAME_FORMS,
        ),
        Kind(
            "function",
            "a Python function, run on many inputs",
            lambda answer, spec: run_function(spec, answer),
            _records,
            lambda d, spec, f, o: check_function_data(spec, d),
            runs_spec=True,
            other_variant=False,
        ),
    )
}

#: kind → what the student gives (for prompts and error messages).
KINDS: dict[str, str] = {name: kind.gives for name, kind in TABLE.items()}


def kind(name: str) -> Kind:
    try:
        return TABLE[name]
    except KeyError:
        raise ValueError(f"unknown kind {name!r}; expected one of {sorted(TABLE)}") from None
