"""The catalog of exercises: one module per nbgrader assignment, named like it.

``catalog/rotations.py`` holds the exercises graded in ``solutions/rotations/*.ipynb``,
``catalog/quaternions.py`` those of ``solutions/quaternions/*.ipynb``, registered in the
order of the notebooks, each with the ``registrar`` of its assignment
(:func:`rotkit.grading.registry.registrar`). An assignment's ids and total are computed from
what is registered (:func:`assignment_ids`, :func:`total`), never typed; a test checks them
against the notebooks' nbgrader metadata. To add an assignment, write its module here and add
its name to :data:`MODULES`.
"""

from __future__ import annotations

from importlib import import_module

from rotkit.grading import registry
from rotkit.grading.exercises import Exercise

#: Catalog modules (= assignments), in course order.
MODULES = ("rotations", "quaternions", "kinematics")

_loaded = False


def load() -> None:
    """Import every catalog module (registering its exercises); idempotent."""
    global _loaded
    if _loaded:
        return
    for name in MODULES:
        import_module(f"{__name__}.{name}")
    _loaded = True


def get(exercise_id: str) -> Exercise:
    """The exercise with this id; raises KeyError with the known ids if there is none."""
    load()
    return registry.lookup(exercise_id)


def ids() -> list[str]:
    """All exercise ids in the catalog, sorted."""
    load()
    return registry.all_ids()


def assignment_ids(assignment: str) -> tuple[str, ...]:
    """The ids graded in an assignment's notebooks, in notebook order."""
    load()
    return registry.assignment_ids(assignment)


def total(assignment: str) -> float:
    """An assignment's points: the sum of its exercises' points."""
    return sum(get(i).points for i in assignment_ids(assignment))
