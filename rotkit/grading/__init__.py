"""rotkit.grading: answer checks that understand rotations and name the mistake.

Notebook API (one mechanism for the self-check and the graded cell)::

    from rotkit.grading import check, grade
    check("ex3_2a", R)   # self-check: a green ✓ / red ✗ line, never raises
    grade("ex3_2a", R)   # graded cell: publishes the answer as data, AssertionError if wrong

Checks (answer in any numeric form; see each docstring for tolerances and codes):
:func:`check_matrix`, :func:`check_quaternion`, :func:`check_axis_angle`,
:func:`check_transform`, :func:`check_screw`, :func:`check_symbolic`, :func:`check_number`,
:func:`check_vector`, :func:`check_choice`. Each returns a :class:`Feedback`.

Exercises are defined once in :mod:`rotkit.grading.catalog` (:class:`Exercise`,
:func:`register`); the trusted grader recomputes a verdict from the published payload with
:func:`verdict`.

Language: every message exists in English and French (:mod:`rotkit.grading.i18n`); the
course chooses (``c.RotkitCourse.language``), a student overrides it with
``language("fr")``; :func:`how_it_works` is the notebooks' "How the exercises work" paragraph.
"""

from rotkit.grading.catalog import get, ids
from rotkit.grading.checks import (
    check_axis_angle,
    check_choice,
    check_matrix,
    check_number,
    check_quaternion,
    check_screw,
    check_transform,
    check_vector,
)
from rotkit.grading.exercises import Exercise
from rotkit.grading.feedback import CODES, Feedback
from rotkit.grading.function_answers import FunctionSpec
from rotkit.grading.i18n import language
from rotkit.grading.identity import me, preview
from rotkit.grading.kinds import KINDS
from rotkit.grading.notebook import (
    check,
    data,
    exercise,
    grade,
    how_it_works,
    params,
    practice,
    statement,
)
from rotkit.grading.payload import MIME, deserialize_answer, serialize_answer
from rotkit.grading.registry import register
from rotkit.grading.symbolic import check_symbolic
from rotkit.grading.verdict import verdict

__all__ = [
    "CODES",
    "Exercise",
    "Feedback",
    "FunctionSpec",
    "KINDS",
    "MIME",
    "check",
    "check_axis_angle",
    "check_choice",
    "check_matrix",
    "check_number",
    "check_quaternion",
    "check_screw",
    "check_symbolic",
    "check_transform",
    "check_vector",
    "data",
    "deserialize_answer",
    "exercise",
    "get",
    "grade",
    "how_it_works",
    "ids",
    "language",
    "me",
    "params",
    "practice",
    "preview",
    "register",
    "serialize_answer",
    "statement",
    "verdict",
]
