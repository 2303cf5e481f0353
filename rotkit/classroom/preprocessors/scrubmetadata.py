"""ScrubMetadata (sanitize, first): damaged nbgrader metadata dropped."""

from __future__ import annotations

from nbgrader.preprocessors.base import NbGraderPreprocessor

from rotkit.grading import i18n
from rotkit.grading.i18n import _

from ..judge import feedback_language
from ._metadata import NBGRADER_KEYS


class ScrubMetadata(NbGraderPreprocessor):
    """Remove nbgrader metadata that is not a dict, lacks a string grade_id while flagging the
    cell, or flags a cell as grade/solution/task without an id. Keeps everything else."""

    def preprocess(self, nb, resources):
        with i18n.using(feedback_language(self.config)):
            return super().preprocess(nb, resources)

    def preprocess_cell(self, cell, resources, index):
        md = cell.get("metadata", {})
        if "nbgrader" not in md:
            return cell, resources
        nb = md["nbgrader"]
        flagged = isinstance(nb, dict) and any(nb.get(k) for k in NBGRADER_KEYS)
        if not isinstance(nb, dict) or (flagged and not isinstance(nb.get("grade_id"), str)):
            self.log.warning("Dropping malformed nbgrader metadata of cell %d", index)
            resources.setdefault("rotkit", {}).setdefault("notes", []).append(
                _("A cell's grading metadata was damaged: it was ignored.")
            )
            del md["nbgrader"]
        return cell, resources
