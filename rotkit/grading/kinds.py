"""The kinds of answer: for each, what the student gives, how it travels, how it is checked.

One row per kind in :data:`TABLE`; adding a kind is adding a row. Each :class:`Kind` has

- ``gives``: what the student gives, in words;
- ``serialize(answer, spec)``: the student's object → plain JSON data, never raising and never
  trusting the object (``spec``: the exercise's :class:`~rotkit.grading.functions.FunctionSpec`
  for kind ``function``, else None);
- ``deserialize(data)``: plain data → Python values (raises
  :class:`~rotkit.grading.coerce.Invalid`);
- ``check(data, expected, factors, options)``: the :class:`~rotkit.grading.feedback.Feedback`
  on plain data (``expected``: the exercise's expected answer; for ``function`` its spec);
- ``arrays``: whether answers are arrays that an exercise's known mistakes can be compared
  with, and ``shape`` the shape they are read in (None: the expected answer's).

Layer 4 of :mod:`rotkit.grading`: uses the checks, knows nothing of exercises or payloads.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rotkit.grading import checks
from rotkit.grading.coerce import Invalid, as_array, as_parts, shape_of
from rotkit.grading.exprtree import from_tree, to_tree
from rotkit.grading.feedback import Feedback
from rotkit.grading.functions import check_function_data, run_function
from rotkit.grading.i18n import _
from rotkit.grading.reading import choice_plain, to_plain
from rotkit.grading.symbolic import check_symbolic_data


@dataclass(frozen=True)
class Kind:
    name: str
    gives: str
    serialize: Callable[[Any, Any], Any]
    deserialize: Callable[[Any], Any]
    check: Callable[[Any, Any, Any, dict], Feedback]
    arrays: bool = False
    shape: tuple[int, ...] | None = None


def _numbers(answer, spec=None):
    return to_plain(answer)


def _array(data):
    return as_array(data, shape_of(data), finite=False)


def _axis_angle(data):
    axis, angle = as_parts(data, 2)
    return as_array(axis, (3,), finite=False), float(as_array(angle, (), finite=False))


def _screw(data):
    axis, point, angle, d = as_parts(data, 4)
    return (
        as_array(axis, (3,), finite=False),
        as_array(point, (3,), finite=False),
        float(as_array(angle, (), finite=False)),
        float(as_array(d, (), finite=False)),
    )


def _names(data):
    if type(data) is not list or not all(type(x) is str for x in data):
        raise Invalid("wrong_shape", _("a choice is a list of names"))
    return set(data)


def _records(data):
    if type(data) is not dict:
        raise Invalid("wrong_shape", _("malformed function records"))
    return data


def _atol(options) -> float:
    return options.get("atol", checks.ATOL)


def _frame(options) -> str:
    return options.get("frame", "fixed")


TABLE: dict[str, Kind] = {
    kind.name: kind
    for kind in (
        Kind(
            "matrix",
            "a 3×3 rotation matrix",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_matrix_data(d, e, f, frame=_frame(o), atol=_atol(o)),
            True,
            (3, 3),
        ),
        Kind(
            "quaternion",
            "a unit quaternion (λ0, λ1, λ2, λ3), scalar first",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_quaternion_data(
                d, e, f, frame=_frame(o), atol=_atol(o)
            ),
            True,
            (4,),
        ),
        Kind(
            "axis_angle",
            "a tuple (axis, angle)",
            _numbers,
            _axis_angle,
            lambda d, e, f, o: checks.check_axis_angle_data(d, e[0], e[1], atol=_atol(o)),
        ),
        Kind(
            "transform",
            "a 4×4 homogeneous transform",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_transform_data(d, e, f, atol=_atol(o)),
            True,
            (4, 4),
        ),
        Kind(
            "screw",
            "a tuple (axis, point, angle, translation)",
            _numbers,
            _screw,
            lambda d, e, f, o: checks.check_screw_data(d, e, atol=_atol(o)),
        ),
        Kind(
            "symbolic",
            "a SymPy expression or matrix",
            lambda answer, spec=None: to_tree(answer),
            from_tree,
            lambda d, e, f, o: check_symbolic_data(
                d, e, o.get("symbols"), factors=f, frame=_frame(o)
            ),
        ),
        Kind(
            "number",
            "a single number",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_number_data(
                d, e, atol=_atol(o), angle=o.get("angle", False)
            ),
            True,
            (),
        ),
        Kind(
            "vector",
            "an array of numbers (shape of the expected one)",
            _numbers,
            _array,
            lambda d, e, f, o: checks.check_vector_data(d, e, atol=_atol(o)),
            True,
        ),
        Kind(
            "choice",
            "a set of names",
            lambda answer, spec=None: choice_plain(answer),
            _names,
            lambda d, e, f, o: checks.check_choice_data(d, e, o.get("choices")),
        ),
        Kind(
            "function",
            "a Python function, run on many inputs",
            lambda answer, spec: run_function(spec, answer),
            _records,
            lambda d, spec, f, o: check_function_data(spec, d),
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
