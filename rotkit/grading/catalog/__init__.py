"""The catalog of exercises, one module per part of the course.

Each module registers its exercises with :func:`rotkit.grading.exercises.register` when
imported; :func:`load` imports them all, once, the first time an exercise is looked up.
To add a module, write it next to these and add its name to :data:`MODULES`.
"""

from __future__ import annotations

from importlib import import_module

#: Catalog modules, in course order.
MODULES = ("rotations", "quaternions", "transforms")

_loaded = False


def load() -> None:
    """Import every catalog module (registering its exercises); idempotent."""
    global _loaded
    if _loaded:
        return
    for name in MODULES:
        import_module(f"{__name__}.{name}")
    _loaded = True
