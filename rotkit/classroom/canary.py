"""The canary: before ``make grade`` grades anyone, it grades the instructor's own solutions.

An environment fault (the kernel importing another rotkit than the grader, a package missing
in the kernel, a sandbox that cannot read the venv, the release made with another salt) does
not look like one: every notebook of every student scores zero and the summary says "0
failures". So for each assignment it is about to grade, the run first executes the source
notebooks (``solutions/<assignment>/``, the instructor's, with the solutions in them) as a
student, through the same worker pool, sandbox slots, kernel and verdicts as the students'
(:meth:`rotkit.classroom.jobs.Worker.execute`); anything short of full marks stops the run
(:class:`CanaryFailed`, with the notebook, the cell and what it printed) before the gradebook
is opened for writing. The canary's results are never saved: no student, submission, grade,
autograded notebook or feedback of it exists anywhere.

The canary student is the first student to be graded (an id of the class, so that an id
rule of the course holds for it), else :data:`CANARY_ID`. Its notebooks start with one cell
more, :data:`PROBE`, where the kernel checks that it imported the grader's own rotkit
(``ROTKIT_GRADER_ROTKIT``, see :func:`rotkit.classroom.sandbox.grader_path_env`).
"""

from __future__ import annotations

import re
import time
from concurrent.futures import wait
from dataclasses import replace
from pathlib import Path

import nbformat
from nbgrader import utils as nbutils

from . import submissions
from .jobs import ExecuteJob, NotebookJob
from .judge import exercises_in, stop_reason
from .records import POINTS_TOL
from .settings import RotkitCourse

#: The canary's student id when no student is to be graded.
CANARY_ID = "000000"

#: The first cell of every canary notebook: the kernel checks whose rotkit it imported.
PROBE = (
    "import os as _os\n"
    "import rotkit as _rk\n"
    "_here = _os.path.dirname(_os.path.realpath(_rk.__file__))\n"
    "_want = _os.environ.get('ROTKIT_GRADER_ROTKIT')\n"
    "if _here != _want:\n"
    "    raise ImportError(f'the kernel imported rotkit from {_here}, the grader runs {_want}')\n"
    "del _os, _rk, _here, _want"
)

#: The salt the release wrote into a notebook's identity cell (release.StampCourse).
_STAMPED_SALT = re.compile(r"\bme\(STUDENT_ID,\s*salt=(['\"])(.*?)\1")


class CanaryFailed(SystemExit):
    """The instructor's solutions did not get full marks: the run stops, nothing is graded."""


def student_for(todo) -> str:
    """The canary's student id: the first of those to be graded, else :data:`CANARY_ID`."""
    return sorted(s for _, s in todo)[0] if todo else CANARY_ID


def released_salts(cd, assignment: str) -> dict[str, str]:
    """notebook -> the salt its release stamped in the identity cell (none: not stamped)."""
    found = {}
    for path in sorted(Path(cd.root, cd.release_directory, assignment).glob("*.ipynb")):
        try:
            nb = nbformat.read(path, as_version=4)
        except Exception:  # noqa: BLE001 - an unreadable release is not the canary's to judge
            continue
        for cell in nb.cells:
            m = _STAMPED_SALT.search(cell.source) if cell.cell_type == "code" else None
            if m:
                found[path.stem] = m.group(2)
                break
    return found


def job(cfg, cd, assignment: str, student: str) -> ExecuteJob:
    """The canary's submission of ``assignment``: the source notebooks, outputs cleared, the
    :data:`PROBE` cell first; the manifests read from the same source."""
    notebooks = []
    for path in sorted(Path(cd.root, cd.source_directory, assignment).glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        manifest = {}
        for cell in nb.cells:
            cell.pop("id", None)
            if cell.cell_type == "code":
                cell.outputs, cell.execution_count = [], None
                if nbutils.is_grade(cell) and not nbutils.is_solution(cell):
                    manifest[cell.metadata.nbgrader["grade_id"]] = exercises_in(cell.source)
        nb.cells.insert(0, nbformat.v4.new_code_cell(PROBE))
        notebooks.append(NotebookJob(path.stem, nb, True, manifest))
    missing = Path(cd.root, ".rotkit-canary-has-no-files")  # no student files
    support = submissions.support_files(cfg, cd, assignment, missing)
    return ExecuteJob(assignment, student, notebooks, support)


def _text(outputs) -> str:
    parts = []
    for out in outputs:
        if out.get("output_type") == "stream":
            parts.append(out.get("text", ""))
        elif out.get("output_type") == "error":
            parts.append(f"{out.get('ename', '')}: {out.get('evalue', '')}")
    return " ".join(" ".join(parts).split())[:600]


def problems(results) -> tuple[float, float, list[str]]:
    """(score, max score, what fell short) of the canary's executed notebooks: each graded
    cell short of its points and each other cell that raised, numbered from 1 as in the
    source notebook (the :data:`PROBE` cell, first, is cell 0)."""
    score = total = 0.0
    found = []
    for item in results:
        aborted = item.info.get("aborted")
        if aborted:
            cell = aborted["cell_index"]
            where = "before any cell" if cell < 0 else f"at cell {cell}"
            found.append(f"{item.name}.ipynb: the run stopped {where}: {stop_reason(aborted)}")
        for index, cell in enumerate(item.nb["cells"]):
            cell = nbformat.from_dict(cell)
            if cell.cell_type != "code":
                continue
            if index == 0:
                if any(o.get("output_type") == "error" for o in cell.outputs):
                    found.append(f"{item.name}.ipynb, the canary's check: {_text(cell.outputs)}")
                continue
            if not nbutils.is_grade(cell):
                if any(o.get("output_type") == "error" for o in cell.outputs):
                    found.append(f"{item.name}.ipynb, cell {index}: {_text(cell.outputs)}")
                continue
            if nbutils.is_solution(cell):  # an answer graded by hand: not the canary's
                continue
            got, most = nbutils.determine_grade(cell)
            score, total = score + got, total + most
            if got < most - POINTS_TOL:
                gid = cell.metadata.nbgrader["grade_id"]
                found.append(
                    f"{item.name}.ipynb, cell {index} ({gid}, {got:g}/{most:g}): "
                    f"{_text(cell.outputs) or 'no output'}"
                )
    return score, total, found


def run(pool, cfg, cd, assignments, student: str, progress: bool = True) -> dict:
    """Grade the solutions of each of ``assignments`` as ``student`` on ``pool`` (the run's
    own workers); raise :class:`CanaryFailed` unless every one scores full marks. Returns
    ``{"student", "seconds", "scores": {assignment: (score, max)}}``."""
    start = time.monotonic()
    salt = RotkitCourse(config=cfg).salt
    refused = []
    for a in assignments:
        for name, stamped in released_salts(cd, a).items():
            if stamped != salt:
                refused.append(
                    f"{a}/{name}.ipynb was released with the salt {stamped!r}, the grader's is "
                    f"{salt!r} (c.RotkitCourse.salt): every student's numbers would differ "
                    "from the ones they answered"
                )
    if refused:
        raise CanaryFailed(_refusal(student, refused))
    # one job per notebook, so that the canary's notebooks share the workers evenly (one
    # job per assignment left the longest assignment's notebooks to one worker, in a row)
    futures = {}
    for a in assignments:
        whole = job(cfg, cd, a, student)
        for item in whole.notebooks:
            futures[pool.submit(replace(whole, notebooks=[item]))] = a
    wait(list(futures))
    scores = {}
    results = {a: [] for a in assignments}
    failed = set()
    for fut, a in futures.items():
        try:
            results[a] += fut.result()
        except Exception as exc:  # noqa: BLE001 - a crashed worker is a failed canary
            refused.append(f"{a}: the grader failed ({type(exc).__name__}: {exc})")
            failed.add(a)
    for a in assignments:
        if a in failed:
            continue
        score, total, found = problems(results[a])
        scores[a] = (score, total)
        if found or score < total - POINTS_TOL:
            refused.append(f"{a}: {score:g}/{total:g}")
            refused += [f"  {line}" for line in found]
    seconds = time.monotonic() - start
    if refused:
        raise CanaryFailed(_refusal(student, refused))
    return {"student": student, "seconds": seconds, "scores": scores}


def _refusal(student: str, lines) -> str:
    return (
        "make grade: the canary failed: the instructor's solutions, graded as student "
        f"{student} in the students' sandbox and kernel, did not get full marks:\n"
        + "\n".join(f"  {line}" for line in lines)
        + "\nNothing was graded and the gradebook is untouched. This is the grading "
        "environment's fault, not the students' (the kernel's rotkit and packages, the "
        "sandbox, the salt): fix it and run make grade again."
    )
