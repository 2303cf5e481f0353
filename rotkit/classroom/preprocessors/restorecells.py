"""RestoreCells (sanitize, in place of nbgrader's ``OverwriteCells``): every known cell's
metadata reset to the instructor's, locked cells restored, deleted graded cells put back."""

from __future__ import annotations

import copy

from nbformat.notebooknode import from_dict
from nbgrader import utils
from nbgrader.api import Gradebook
from nbgrader.preprocessors import OverwriteCells

from rotkit.grading import i18n
from rotkit.grading.i18n import _

from .._nbgrader_regions import Regions
from ..judge import feedback_language
from ._metadata import nbgrader_md


class RestoreCells(OverwriteCells):
    """nbgrader's OverwriteCells, made to survive any edit of the cells' metadata: resets
    every known cell's nbgrader metadata to the instructor's (points, locked, grade/solution
    flags), restores locked cells' source (hidden tests included) and puts deleted grade cells
    back, robustly (nbgrader's own re-insertion fails when the previous source cell is a
    read-only cell), without the instructor's solution in re-added manually graded answers."""

    def preprocess(self, nb, resources):
        with i18n.using(feedback_language(self.config)):
            return self._preprocess(nb, resources)

    def _preprocess(self, nb, resources):
        self.notebook_id = resources["nbgrader"]["notebook"]
        self.assignment_id = resources["nbgrader"]["assignment"]
        with Gradebook(resources["nbgrader"]["db_url"]) as gb:
            source_nb = gb.find_notebook(self.notebook_id, self.assignment_id)
            self._canonical = {}
            grade = {c.name: c.max_score for c in source_nb.grade_cells}
            task = {c.name: c.max_score for c in source_nb.task_cells}
            solution = {c.name for c in source_nb.solution_cells}
            for sc in source_nb.source_cells:
                md = {
                    "grade_id": sc.name,
                    "grade": sc.name in grade,
                    "solution": sc.name in solution,
                    "locked": bool(sc.locked),
                    "schema_version": 3,
                }
                if sc.name in grade:
                    md["points"] = float(grade[sc.name])
                if sc.name in task:
                    md["task"] = True
                    md["points"] = float(task[sc.name])
                self._canonical[sc.name] = (md, sc.cell_type)
        known = 0
        for cell in nb.cells:
            md = nbgrader_md(cell)
            if md is None:
                continue
            gid = md.get("grade_id")
            if gid in self._canonical:
                known += 1
                canonical, _type = self._canonical[gid]
                cell.metadata.nbgrader = from_dict(copy.deepcopy(canonical))
                if "checksum" in md:
                    cell.metadata.nbgrader["checksum"] = md["checksum"]
            else:
                self.log.warning("Cell '%s' does not exist in the database", gid)
                del cell.metadata["nbgrader"]
        if self._canonical and not known:
            resources.setdefault("rotkit", {}).setdefault("notes", []).append(
                _(
                    "None of this notebook's cells belong to this assignment (is it the "
                    "notebook of another assignment?): the graded cells were put back and run "
                    "after your cells."
                )
            )
        return super().preprocess(nb, resources)

    def add_missing_grade_cells(self, nb, resources):
        source_nb = self.gradebook.find_notebook(self.notebook_id, self.assignment_id)
        source_ids = [c.name for c in source_nb.source_cells]
        by_name = {c.name: c for c in source_nb.source_cells}
        solution_ids = {c.name for c in source_nb.solution_cells}
        regions = Regions(parent=self)
        language = nb.metadata.get("kernelspec", {}).get("language", "python")
        added = []
        for gc in source_nb.grade_cells:
            present = {
                (nbgrader_md(c) or {}).get("grade_id"): i
                for i, c in enumerate(nb.cells)
                if nbgrader_md(c)
            }
            if gc.name in present:
                continue
            cell = from_dict(
                self.missing_cell_transform(
                    by_name[gc.name], gc.max_score, is_solution=gc.name in solution_ids
                )
            )
            cell["id"] = f"restored-{gc.name}"[:64]
            if gc.name in solution_ids:
                # a manually graded answer: never put the instructor's solution back
                try:
                    regions.replace_solution(cell, language)
                except Exception:
                    cell.source = ""
                cell.metadata.nbgrader["checksum"] = utils.compute_checksum(cell)
            pos = source_ids.index(gc.name)
            where = 0
            for prev in reversed(source_ids[:pos]):
                if prev in present:
                    where = present[prev] + 1
                    break
            nb.cells.insert(where, cell)
            added.append(gc.name)
        if added:
            resources.setdefault("rotkit", {}).setdefault("notes", []).append(
                _("Graded cells missing from your notebook were put back: {cells}").format(
                    cells=", ".join(added)
                )
            )
        return nb, resources
