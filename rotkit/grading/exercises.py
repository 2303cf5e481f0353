"""Exercises, defined once: what kind of answer, how to compute the expected one, points.

An :class:`Exercise` holds no answer, only how to compute it from its parameters, so the
same definition serves the self-check cell, the graded cell and the trusted grader, and the
parameters (angles, axes) can later be drawn per student (``draw``) with the expected answer
recomputed from them. Exercises live in the catalog modules (:mod:`rotkit.grading.catalog`)
and are found by id with :func:`get`.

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

import hashlib
import random
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from rotkit.grading import checks
from rotkit.grading.coerce import to_plain
from rotkit.grading.diagnose import compose_factors, normalize_factors
from rotkit.grading.feedback import Feedback, fail

#: The kinds of answer, and what the student gives.
KINDS: dict[str, str] = {
    "matrix": "a 3×3 rotation matrix",
    "quaternion": "a unit quaternion (λ0, λ1, λ2, λ3), scalar first",
    "axis_angle": "a tuple (axis, angle)",
    "transform": "a 4×4 homogeneous transform",
    "screw": "a tuple (axis, point, angle, translation)",
    "symbolic": "a SymPy expression or matrix",
    "number": "a single number",
    "vector": "an array of numbers (shape of the expected one)",
    "choice": "a set of names",
    "function": "a Python function, run on many inputs",
}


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
    of them (entries within ``atol``; ±q for a quaternion) gets that code and message.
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

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"{self.id}: kind must be one of {sorted(KINDS)}, got {self.kind!r}")
        if self.kind == "function":
            if self.function is None:
                raise ValueError(f"{self.id}: a function exercise needs function=FunctionSpec(...)")
        elif self.expected is None and not (self.factors and self.kind in ("matrix", "quaternion")):
            raise ValueError(f"{self.id}: give expected=, or factors= for a matrix/quaternion")
        object.__setattr__(self, "_cache", {})

    # parameters ---------------------------------------------------------------------------

    def params_for(self, student: str | None = None) -> dict[str, Any]:
        """The parameters: the defaults, or (with ``draw`` and a student id) drawn for that
        student from a seed derived from (exercise id, student id), so always the same."""
        if student is None or self.draw is None:
            return dict(self.params)
        digest = hashlib.sha256(f"{self.id}\0{student}".encode()).digest()
        drawn = dict(self.params)
        drawn.update(self.draw(random.Random(int.from_bytes(digest[:8], "big"))))
        return drawn

    def _resolve(self, params) -> dict[str, Any]:
        merged = dict(self.params)
        if params:
            merged.update(params)
        return merged

    def _cached(self, what: str, params, compute):
        merged = self._resolve(params)
        key = (what, repr(sorted(merged.items())))
        cache = self._cache
        if key not in cache:
            if len(cache) > 256:
                cache.clear()
            cache[key] = compute(merged)
        return cache[key]

    def factors_for(self, params=None):
        if self.factors is None:
            return None
        return self._cached("factors", params, lambda p: list(self.factors(**p)))

    def expected_for(self, params=None):
        """The expected answer for ``params`` (defaults if None); computed once and cached."""
        return self._cached("expected", params, self._compute_expected)

    def _compute_expected(self, p):
        if self.expected is not None:
            return self.expected(**p)
        frame = self.options.get("frame", "fixed")
        R = compose_factors(normalize_factors(self.factors(**p)), frame)
        if self.kind == "quaternion":
            import rotkit as rk

            return rk.quat_from_matrix(R)
        return R

    # checking -----------------------------------------------------------------------------

    def serialize(self, answer, params=None):
        """The student's answer as plain JSON data (runs the function, for kind "function")."""
        if self.kind == "function":
            from rotkit.grading.functions import run_function

            return run_function(self.function, answer)
        from rotkit.grading.payload import serialize_answer

        return serialize_answer(self.kind, answer)

    def _check_data(self, data, params=None) -> Feedback:
        kind, opts = self.kind, dict(self.options)
        if kind == "function":
            from rotkit.grading.functions import check_function_data

            return check_function_data(self.function, data)
        expected = self.expected_for(params)
        factors = self.factors_for(params)
        atol = opts.get("atol", checks.ATOL)
        frame = opts.get("frame", "fixed")
        if kind == "matrix":
            return checks.check_matrix_data(data, expected, factors, frame=frame, atol=atol)
        if kind == "quaternion":
            return checks.check_quaternion_data(data, expected, factors, frame=frame, atol=atol)
        if kind == "axis_angle":
            axis, angle = expected
            return checks.check_axis_angle_data(data, axis, angle, atol=atol)
        if kind == "transform":
            return checks.check_transform_data(data, expected, factors, atol=atol)
        if kind == "screw":
            return checks.check_screw_data(data, expected, atol=atol)
        if kind == "number":
            return checks.check_number_data(
                data, expected, atol=atol, angle=opts.get("angle", False)
            )
        if kind == "vector":
            return checks.check_vector_data(data, expected, atol=atol)
        if kind == "choice":
            return checks.check_choice_data(data, expected, opts.get("choices"))
        if kind == "symbolic":
            from rotkit.grading.symbolic import check_symbolic_data

            return check_symbolic_data(
                data, expected, opts.get("symbols"), factors=factors, frame=frame
            )
        return fail("error", f"no check for kind {kind!r}")

    def check_data(self, data, params=None) -> Feedback:
        """The verdict on plain data (from :meth:`serialize` or a payload)."""
        feedback = self._check_data(data, params)
        if feedback.passed or self.mistakes is None:
            return feedback
        known = self._known_mistake(data, params)
        return feedback if known is None else known

    def _known_mistake(self, data, params) -> Feedback | None:
        import numpy as np

        from rotkit.grading.coerce import Invalid, as_array, shape_of

        try:
            answer = as_array(data, shape_of(data))
        except Invalid:
            return None
        atol = self.options.get("atol", checks.ATOL)
        signs = (1.0, -1.0) if self.kind == "quaternion" else (1.0,)
        for wrong, code, message in self.mistakes(**self._resolve(params)):
            wrong = np.asarray(to_numbers(wrong), dtype=np.float64)
            if wrong.shape == answer.shape and any(
                np.all(np.abs(answer - s * wrong) <= atol) for s in signs
            ):
                return fail(code, message)
        return None

    def check(self, answer, params=None) -> Feedback:
        """Serialize, then check the data: exactly what the graded cell and the grader do."""
        return self.check_data(self.serialize(answer, params), params)


# --- the registry --------------------------------------------------------------------------------

_REGISTRY: dict[str, Exercise] = {}


def register(exercise: Exercise, *, replace: bool = False) -> Exercise:
    """Add an exercise to the catalog. Ids are unique: registering a second exercise under
    an id already taken raises ValueError, unless ``replace=True``."""
    if not isinstance(exercise, Exercise):
        raise TypeError("register() takes an Exercise")
    if exercise.id in _REGISTRY and _REGISTRY[exercise.id] is not exercise and not replace:
        raise ValueError(f"exercise id {exercise.id!r} is already in the catalog")
    _REGISTRY[exercise.id] = exercise
    return exercise


def get(exercise_id: str) -> Exercise:
    """The exercise with this id; raises KeyError with the known ids if there is none."""
    from rotkit.grading import catalog

    catalog.load()
    try:
        return _REGISTRY[exercise_id]
    except KeyError:
        raise KeyError(
            f"no exercise {exercise_id!r}; known: {', '.join(sorted(_REGISTRY))}"
        ) from None


def ids() -> list[str]:
    """All exercise ids in the catalog."""
    from rotkit.grading import catalog

    catalog.load()
    return sorted(_REGISTRY)


def to_numbers(value):
    """A trusted value (expected answer, known mistake) as nested lists of floats."""
    from rotkit.grading.coerce import raise_if_invalid

    data = to_plain(value)
    raise_if_invalid(data)
    return data


def plain_params(params: Mapping[str, Any]) -> dict:
    """Parameters as plain JSON (for display or a payload's information)."""
    return {k: (to_plain(v) if not isinstance(v, str) else v) for k, v in params.items()}


__all__ = ["Exercise", "KINDS", "register", "get", "ids", "plain_params"]
