"""RecomputeVerdicts (autograde, right before ``SaveAutoGrades``): each graded test cell's
outputs replaced by the verdict the grader computes itself (:func:`~rotkit.classroom.judge.
judge_cell`) from the answer payloads that cell published."""

from __future__ import annotations

import importlib
from pathlib import Path

from nbgrader import utils
from nbgrader.preprocessors.base import NbGraderPreprocessor
from traitlets import Any as AnyTrait
from traitlets import Float, Integer, List, Unicode

from rotkit.grading.payload import MAX_PAYLOAD, MIME

from ..judge import Context, feedback_language, judge_cell


def classmates(config, assignment) -> list[str]:
    """The ids of every student with a submission of ``assignment`` (whose variants an
    answer may have been copied from)."""
    if not assignment:
        return []
    from nbgrader.coursedir import CourseDirectory

    cd = CourseDirectory(config=config)
    root = Path(cd.root, cd.submitted_directory)
    if not root.is_dir():
        return []
    return sorted(p.name for p in root.iterdir() if (p / assignment).is_dir())


def freeze_release(config, assignment) -> None:
    """The numbers the release recorded for its roster (``releases/<assignment>.json``) win
    over the draw functions in this process's verdicts, so that a later change to rotkit
    cannot change a released student's numbers (:mod:`rotkit.grading.release_record`)."""
    if not assignment:
        return
    from nbgrader.coursedir import CourseDirectory

    from rotkit.grading import release_record

    release_record.freeze_release(CourseDirectory(config=config).root, str(assignment))


def load_function(spec: str):
    """``"package.module:function"`` (or dotted) to the function."""
    module, _sep, name = spec.replace(":", ".").rpartition(".")
    return getattr(importlib.import_module(module), name)


class RecomputeVerdicts(NbGraderPreprocessor):
    """Write the grader's own verdict as each graded test cell's outputs.

    For a graded code cell whose trusted source calls ``grade("id", answer)``, the answers are
    taken from that cell's outputs of MIME type :data:`rotkit.grading.payload.MIME` as the
    executing client recorded them, and judged here, in the grader's process, by
    ``verdict_function`` (:func:`rotkit.classroom.judge.judge_cell`). The cell's outputs become
    one line per exercise (✓/✗ and the check's message), plus an error output if any exercise
    failed, so nbgrader's ``SaveAutoGrades`` gives full points exactly when every exercise of
    the cell passed. No answer for an exercise fails it.

    A graded cell that calls no ``grade`` is left to nbgrader's rule (an error output scores
    zero), except that stderr no longer does: a warning is not a failure.
    """

    verdict_function = Unicode("rotkit.grading:verdict", help="the trusted judge").tag(config=True)
    grade_functions = List(["grade"], help="names of the graded check in test cells").tag(
        config=True
    )
    verdict_timeout = Float(30.0, help="seconds for one verdict").tag(config=True)
    max_payload_bytes = Integer(MAX_PAYLOAD, help="larger answers are refused").tag(config=True)
    judge = AnyTrait(None, allow_none=True, help="a callable used instead of verdict_function")

    def preprocess(self, nb, resources):
        from ..settings import RotkitCourse

        info = resources.setdefault("rotkit", {})
        self._manifest = info.get("manifest") or {}
        nbgrader_info = resources.get("nbgrader", {})
        freeze_release(self.config, nbgrader_info.get("assignment"))
        self._context = Context(
            student=nbgrader_info.get("student"),
            salt=RotkitCourse(config=self.config).salt,
            classmates=tuple(classmates(self.config, nbgrader_info.get("assignment"))),
            cells=tuple(c.source if c.cell_type == "code" else "" for c in nb.cells),
            aborted=info.get("aborted"),
            language=feedback_language(self.config),
            verdict=self.judge or load_function(self.verdict_function),
            verdict_timeout=self.verdict_timeout,
            max_payload_bytes=self.max_payload_bytes,
            grade_functions=tuple(self.grade_functions),
        )
        info["verdicts"] = {}
        info.setdefault("identity", [])
        return super().preprocess(nb, resources)

    def preprocess_cell(self, cell, resources, index):
        if cell.cell_type != "code" or not utils.is_grade(cell) or utils.is_solution(cell):
            return cell, resources
        gid = cell.metadata.nbgrader["grade_id"]
        payloads = [
            out["data"][MIME]
            for out in cell.get("outputs", [])
            if out.get("output_type") in ("display_data", "execute_result")
            and MIME in out.get("data", {})
        ]
        judged = judge_cell(
            cell.source,
            cell.get("outputs", []),
            index=index,
            points=float(cell.metadata.nbgrader["points"]),
            context=self._context,
            expected=self._manifest.get(gid),
        )
        cell.outputs = judged.outputs
        if judged.verdicts is None:
            return cell, resources
        info = resources["rotkit"]
        for note in judged.identity:
            if note not in info["identity"]:
                info["identity"].append(note)
        # the answers kept beside their verdicts: make regrade-diff judges them again
        cell.metadata["rotkit"] = {"verdicts": judged.verdicts, "payloads": payloads}
        info["verdicts"][gid] = judged.verdicts
        return cell, resources
