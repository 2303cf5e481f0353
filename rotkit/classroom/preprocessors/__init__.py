"""The preprocessors this pipeline adds to nbgrader's autograde and feedback steps, one per
module as nbgrader's own:

- :class:`ScrubMetadata` (:mod:`.scrubmetadata`; sanitize, first): drops nbgrader metadata
  that is malformed or names a cell the gradebook does not know, so that a hand-edited
  notebook never stops the class.
- :class:`RestoreCells` (:mod:`.restorecells`; sanitize, in place of nbgrader's
  ``OverwriteCells``): resets every known cell's nbgrader metadata to the instructor's
  (points, locked, grade/solution flags), restores locked cells' source (hidden tests
  included) and puts deleted grade cells back, robustly (nbgrader's own re-insertion fails
  when the previous source cell is a read-only cell), without the instructor's solution in
  re-added manually graded answers.
- :class:`StudentExecute` (:mod:`.studentexecute`; autograde, in place of nbgrader's
  ``Execute``): runs the kernel as the student (:mod:`rotkit.classroom.sandbox`), counts the
  time-outs in the kernel's CPU seconds, caps each cell's output, keeps the outputs of the
  cells that ran when the kernel dies, hangs or exits, and records where it stopped.
- :class:`RecomputeVerdicts` (:mod:`.recomputeverdicts`; autograde, right before
  ``SaveAutoGrades``): replaces each graded test cell's outputs by the verdict the grader
  computes itself, :func:`rotkit.classroom.judge.judge_cell`, from the answer payloads that
  cell published (see README.md beside this package).
- :class:`CheckMetadata` (:mod:`.checkmetadata`; sanitize and save, last, in place of
  nbgrader's ``CheckCellMetadata``): the same checks, the JSON schema compiled once.
- :class:`FeedbackSanitizer` (:mod:`.feedbacksanitizer`; feedback): removes hidden tests,
  solution regions and every output of the student's own cells, and puts a per-exercise
  summary at the top.

Every message they write for the student is made in the course's language
(:func:`rotkit.classroom.judge.feedback_language`).
"""

from ..judge import exercises_in
from ._metadata import NBGRADER_KEYS
from .checkmetadata import CheckMetadata
from .feedbacksanitizer import FeedbackSanitizer
from .recomputeverdicts import RecomputeVerdicts, classmates, load_function
from .restorecells import RestoreCells
from .scrubmetadata import ScrubMetadata
from .studentexecute import StudentExecute, variant_env

__all__ = [
    "NBGRADER_KEYS",
    "CheckMetadata",
    "FeedbackSanitizer",
    "RecomputeVerdicts",
    "RestoreCells",
    "ScrubMetadata",
    "StudentExecute",
    "classmates",
    "exercises_in",
    "load_function",
    "variant_env",
]
