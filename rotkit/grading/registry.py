"""The registry of exercises: ids → :class:`~rotkit.grading.exercises.Exercise`, by assignment.

The scenario modules of the catalog (:mod:`rotkit.grading.catalog`) fill it as they are
imported, each with the :func:`registrar` of its assignment; lookups go through
:mod:`rotkit.grading.catalog`, which imports those modules first. This module imports no
catalog, so nothing here is circular.
"""

from __future__ import annotations

from rotkit.grading.exercises import Exercise

_REGISTRY: dict[str, Exercise] = {}
#: assignment → exercise ids, in the order registered (the order of the notebooks)
_BY_ASSIGNMENT: dict[str, list[str]] = {}


def register(exercise: Exercise, *, replace: bool = False, assignment: str = "") -> Exercise:
    """Add an exercise. Ids are unique: registering a second exercise under an id already
    taken raises ValueError, unless ``replace=True``. ``assignment``: the nbgrader assignment
    whose notebooks grade it ("" for an exercise of no assignment, e.g. in a test)."""
    if not isinstance(exercise, Exercise):
        raise TypeError(f"register() takes an Exercise, got {type(exercise).__name__}")
    if exercise.id in _REGISTRY and _REGISTRY[exercise.id] is not exercise and not replace:
        raise ValueError(f"exercise id {exercise.id!r} is already in the catalog")
    _REGISTRY[exercise.id] = exercise
    if assignment:
        ids = _BY_ASSIGNMENT.setdefault(assignment, [])
        if exercise.id not in ids:
            ids.append(exercise.id)
    return exercise


def registrar(assignment: str):
    """``register`` for the exercises of one assignment (what a catalog module uses)."""

    def register_in_assignment(exercise: Exercise, *, replace: bool = False) -> Exercise:
        return register(exercise, replace=replace, assignment=assignment)

    return register_in_assignment


def lookup(exercise_id: str) -> Exercise:
    """The registered exercise; KeyError naming the known ids if there is none."""
    try:
        return _REGISTRY[exercise_id]
    except KeyError:
        known = ", ".join(sorted(_REGISTRY))
        raise KeyError(f"no exercise {exercise_id!r}; known: {known}") from None


def all_ids() -> list[str]:
    return sorted(_REGISTRY)


def set_order(assignment: str, ids) -> None:
    """The order of an assignment's exercises within a notebook (the catalog's, by module
    and definition), instead of the order they happened to be registered in."""
    rank = {exercise_id: k for k, exercise_id in enumerate(ids)}
    _BY_ASSIGNMENT[assignment] = sorted(
        _BY_ASSIGNMENT.get(assignment, ()), key=lambda i: rank.get(i, len(rank))
    )


def registered_ids(assignment: str) -> tuple[str, ...]:
    """The ids registered so far for an assignment, in the order of its notebooks: by
    :attr:`~rotkit.grading.exercises.Exercise.notebook`, then in the catalog's order
    (:func:`set_order`). The public lookup, which loads the catalog first, is
    :func:`rotkit.grading.catalog.assignment_ids`."""
    ids = _BY_ASSIGNMENT.get(assignment, ())
    return tuple(sorted(ids, key=lambda i: _REGISTRY[i].notebook))


def assignments() -> tuple[str, ...]:
    return tuple(_BY_ASSIGNMENT)
