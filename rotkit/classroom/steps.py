"""The preprocessor lists of each grading step, as configurable traits.

The way nbgrader's own ``Autograde`` declares ``sanitize_preprocessors`` and
``autograde_preprocessors``: a course changes a step in ``nbgrader_config.py``, e.g.
``c.GradingSteps.autograde_preprocessors = [...]`` (classes or ``"module.Class"`` names).

Each preprocessor is made with the course's config; the keyword arguments a step passes
(the worker's sandbox, the feedback's notes, ...) go only to the preprocessors that declare
a trait of that name.
"""

from __future__ import annotations

from nbconvert.preprocessors import CSSHTMLHeaderPreprocessor
from nbgrader.preprocessors import (
    AssignLatePenalties,
    ClearOutput,
    DeduplicateIds,
    IgnorePattern,
    LimitOutput,
    OverwriteKernelspec,
    SaveAutoGrades,
)
from traitlets import List
from traitlets.config import Configurable
from traitlets.utils.importstring import import_item

from .preprocessors import (
    CheckMetadata,
    FeedbackSanitizer,
    RecomputeVerdicts,
    RestoreCells,
    ScrubMetadata,
    StudentExecute,
)


class GradingSteps(Configurable):
    """Which preprocessors run at each step of ``make grade``, in order."""

    sanitize_preprocessors = List(
        [ClearOutput, ScrubMetadata, DeduplicateIds, OverwriteKernelspec, RestoreCells,
         CheckMetadata],
        help="prepare (the gradebook writer): the submitted notebook before it runs",
    ).tag(config=True)  # fmt: skip
    autograde_preprocessors = List(
        [StudentExecute, IgnorePattern, LimitOutput],
        help="execute (a worker): skipped for a notebook that could not be read",
    ).tag(config=True)
    verdict_preprocessors = List(
        [RecomputeVerdicts],
        help="execute (a worker), after autograde: always run, also when grading failed",
    ).tag(config=True)
    save_preprocessors = List(
        [SaveAutoGrades, AssignLatePenalties, CheckMetadata],
        help="save (the gradebook writer): the scores into the gradebook",
    ).tag(config=True)
    feedback_preprocessors = List(
        [FeedbackSanitizer, CSSHTMLHeaderPreprocessor],
        help="feedback (a worker): the autograded notebook before nbgrader's feedback template",
    ).tag(config=True)

    def build(self, step: str, **kwargs) -> list:
        """The preprocessors of ``step`` (e.g. ``"sanitize"``), made with the config."""
        made = []
        for cls in getattr(self, f"{step}_preprocessors"):
            if isinstance(cls, str):
                cls = import_item(cls)
            names = cls.class_trait_names()
            own = {k: v for k, v in kwargs.items() if k in names}
            made.append(cls(config=self.config, **own))
        return made

    def run(self, step: str, nb, resources, **kwargs):
        for pp in self.build(step, **kwargs):
            nb, resources = pp(nb, resources)
        return nb, resources
