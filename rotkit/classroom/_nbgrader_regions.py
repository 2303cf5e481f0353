"""The one place that calls nbgrader's private region editors.

nbgrader removes hidden tests and replaces solution regions inside its preprocessors
(``ClearHiddenTests._remove_hidden_test_region``, ``ClearSolutions._replace_solution_region``)
and has no public function for one cell. The feedback (:class:`FeedbackSanitizer`) and the
re-inserted manually graded cells (:class:`RestoreCells`) need exactly that, on one cell, with
the course's delimiters. Both go through this adapter; ``tests/test_classroom_nbgrader_regions``
fails loudly if nbgrader renames these methods or changes what they do.
"""

from __future__ import annotations

from nbgrader.preprocessors import ClearHiddenTests, ClearSolutions


class NbgraderChanged(RuntimeError):
    """nbgrader no longer has the private method this adapter relies on."""


def _method(obj, name):
    fn = getattr(obj, name, None)
    if not callable(fn):
        import nbgrader

        raise NbgraderChanged(
            f"nbgrader {nbgrader.__version__}: {type(obj).__name__}.{name} is gone; "
            "update rotkit/classroom/_nbgrader_regions.py"
        )
    return fn


class Regions:
    """nbgrader's region editors for single cells, with the course's delimiters and stubs
    (read from ``parent``'s config)."""

    def __init__(self, parent=None):
        self._hidden = _method(ClearHiddenTests(parent=parent), "_remove_hidden_test_region")
        self._solution = _method(ClearSolutions(parent=parent), "_replace_solution_region")

    def remove_hidden_tests(self, cell) -> bool:
        """Remove the ``### BEGIN/END HIDDEN TESTS`` regions of ``cell`` in place; True if
        there was one."""
        return bool(self._hidden(cell))

    def replace_solution(self, cell, language="python") -> bool:
        """Replace the ``### BEGIN/END SOLUTION`` regions of ``cell`` in place by the stub;
        True if there was one. Raises if a region is not closed."""
        return bool(self._solution(cell, language))
