"""FeedbackSanitizer (feedback): an autograded notebook made safe to hand back, with a
per-exercise summary at the top."""

from __future__ import annotations

import html

from nbconvert.preprocessors import Preprocessor
from nbformat.notebooknode import NotebookNode
from traitlets import List

from rotkit.grading import i18n
from rotkit.grading.i18n import _

from .._nbgrader_regions import Regions
from ..judge import feedback_language
from ._metadata import nbgrader_md


class FeedbackSanitizer(Preprocessor):
    """Make an autograded notebook safe to hand back, and say per exercise what happened:
    removes hidden tests, solution regions and every output of the student's own cells, and
    puts a table of the graded cells (points, the grader's messages) at the top, in the
    course's language."""

    notes = List([])

    def preprocess(self, nb, resources):
        with i18n.using(feedback_language(self.config)):
            return self._preprocess(nb, resources)

    def _preprocess(self, nb, resources):
        language = nb.metadata.get("kernelspec", {}).get("language", "python")
        regions = Regions(parent=self)
        rows = []
        for cell in nb.cells:
            md = nbgrader_md(cell) or {}
            instructor = bool(md.get("locked") or md.get("grade") or md.get("task"))
            if instructor and not (md.get("solution") and not md.get("locked")):
                try:
                    regions.remove_hidden_tests(cell)
                    regions.replace_solution(cell, language)
                except Exception:
                    cell.source = "# " + _("(test code not shown)")
            if cell.cell_type == "code":
                if not (md.get("grade") and not md.get("solution")):
                    cell.outputs = []
                cell.execution_count = None
            if md.get("grade"):
                score = md.get("score")
                verdicts = cell.get("metadata", {}).get("rotkit", {}).get("verdicts", [])
                words = "; ".join(
                    f"{'✓' if v['passed'] else '✗'} {v['exercise']}: {v['message']}"
                    for v in verdicts
                ) or (_("answer graded by hand") if md.get("solution") else "")
                rows.append((md["grade_id"], score, md.get("points"), words))
            # the grader's bookkeeping stays out of the handed-back file
            cell.get("metadata", {}).pop("rotkit", None)
        total = resources.get("nbgrader", {})
        score = _("Score: {score} / {max_score}").format(
            score=_fmt(total.get("score")), max_score=_fmt(total.get("max_score"))
        )
        head = ["## " + _("Feedback"), "", f"**{score}**", ""]
        for note in self.notes + resources.get("rotkit_notes", []):
            head.append(f"> {html.escape(note)}\n")
        head += [_("| cell | points | result |"), "|---|---|---|"]
        for gid, score, points, words in rows:
            head.append(
                f"| {html.escape(gid)} | {_fmt(score)} / {_fmt(points)} | "
                f"{html.escape(words).replace('|', '&#124;')} |"
            )
        summary = NotebookNode(
            cell_type="markdown", metadata={}, source="\n".join(head), id="rotkit-feedback"
        )
        nb.cells.insert(0, summary)
        return nb, resources


def _fmt(x):
    if x is None:
        return "–"
    return f"{float(x):g}"
