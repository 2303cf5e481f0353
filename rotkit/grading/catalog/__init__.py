"""The catalog of exercises: one package per nbgrader assignment, one module per scenario.

``catalog/<assignment>/`` holds the exercises graded in ``solutions/<assignment>/*.ipynb``.
Its ``SCENARIOS`` names its scenario modules, each one place a person opens
(PrairieLearn's question folder, in Python):

- ``<scenario>.py``, the **public part**: the :class:`~rotkit.grading.scenario.Scenario`
  (the lecture's numbers, the draw), its exercises (id, kind, points, title, notebook,
  statement, tools rules, the question's own data), registered with the assignment's
  ``register``;
- ``<scenario>_key.py``, the **key**: the expected answers, factors, known mistakes, function
  specs and the draw's conditions that read the answer, attached with
  :func:`~rotkit.grading.exercises.answer_key`. It imports the public part; nothing public
  imports a key (``tests/test_architecture.py`` walks the imports). A copy of the course
  without the keys still loads the public parts.

Statements write their numbers with :mod:`rotkit.grading.formatting`. An assignment's ids
and total are computed from what is registered (:func:`assignment_ids`, :func:`total`), never
typed; a test checks them against the notebooks' nbgrader metadata. To add an assignment,
make its package here and add its name to :data:`MODULES`.
"""

from __future__ import annotations

from importlib import import_module

from rotkit.grading import registry
from rotkit.grading.exercises import Exercise

#: Assignment packages, in course order.
MODULES = ("rotations", "quaternions", "kinematics")

_loaded = False


def scenario_modules(assignment: str) -> tuple[str, ...]:
    """The dotted names of an assignment's scenario modules (public parts), in order."""
    package = import_module(f"{__name__}.{assignment}")
    return tuple(f"{package.__name__}.{name}" for name in getattr(package, "SCENARIOS", ()))


def load() -> None:
    """Import every scenario module (registering its exercises), then every key there is;
    idempotent."""
    global _loaded
    if _loaded:
        return
    for assignment in MODULES:
        public = [import_module(name) for name in scenario_modules(assignment)]
        for module in public:
            try:
                import_module(f"{module.__name__}_key")
            except ModuleNotFoundError as error:
                if error.name != f"{module.__name__}_key":
                    raise
        registry.set_order(assignment, _defined_order(assignment, public))
    _loaded = True


def _defined_order(assignment: str, modules) -> list[str]:
    """The assignment's ids in the order of ``SCENARIOS``, then of definition in each module
    (where the module binds the exercise to a name equal to its id, ``ex_x = register(…)``)."""
    order = [
        name
        for module in modules
        for name, value in vars(module).items()
        if isinstance(value, Exercise) and value.id == name
    ]
    missing = set(registry.registered_ids(assignment)) - set(order)
    if missing:
        raise RuntimeError(
            f"{assignment}: bind each exercise to its id in its scenario module "
            f"(ex_x = register(Exercise(id='ex_x', …))): {sorted(missing)}"
        )
    return order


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
    return registry.registered_ids(assignment)


def total(assignment: str) -> float:
    """An assignment's points: the sum of its exercises' points."""
    return sum(get(i).points for i in assignment_ids(assignment))
