"""The preprocessors this pipeline adds to nbgrader's autograde and feedback steps.

- :class:`ScrubMetadata` (sanitize, first): drops nbgrader metadata that is malformed or names
  a cell the gradebook does not know, so that a hand-edited notebook never stops the class.
- :class:`RestoreCells` (sanitize, in place of nbgrader's ``OverwriteCells``): resets every
  known cell's nbgrader metadata to the instructor's (points, locked, grade/solution flags),
  restores locked cells' source (hidden tests included) and puts deleted grade cells back,
  robustly (nbgrader's own re-insertion fails when the previous source cell is a read-only
  cell), without the instructor's solution in re-added manually graded answers.
- :class:`StudentExecute` (autograde, in place of nbgrader's ``Execute``): runs the kernel as
  the student (:mod:`rotkit.classroom.sandbox`), caps each cell's output, keeps the outputs of
  the cells that ran when the kernel dies, hangs or exits, and records where it stopped.
- :class:`RecomputeVerdicts` (autograde, right before ``SaveAutoGrades``): replaces each graded
  test cell's outputs by the verdict the grader computes itself from the answer payloads that
  cell published (see README.md beside this file).
- :class:`FeedbackSanitizer` (feedback): removes hidden tests, solution regions and every
  output of the student's own cells, and puts a per-exercise summary at the top.
"""

from __future__ import annotations

import ast
import copy
import html
import importlib
import json
import os
import re
import signal
import threading
import time
from contextlib import contextmanager
from pathlib import Path

from nbclient.exceptions import CellTimeoutError, DeadKernelError
from nbconvert.preprocessors import Preprocessor
from nbformat.notebooknode import NotebookNode, from_dict
from nbgrader import utils
from nbgrader.api import Gradebook
from nbgrader.preprocessors import Execute, OverwriteCells
from nbgrader.preprocessors.base import NbGraderPreprocessor
from traitlets import Any as AnyTrait
from traitlets import Enum, Float, Integer, List, Unicode

from rotkit.grading.payload import MAX_PAYLOAD, MIME

from ._kernel_client import SteadyKernelClient
from ._nbgrader_regions import Regions
from .sandbox import SandboxKernelManager, kill_user_processes

NBGRADER_KEYS = ("grade", "solution", "locked", "task")


def _nbgrader_md(cell):
    md = cell.get("metadata", {}).get("nbgrader")
    return md if isinstance(md, dict) else None


class ScrubMetadata(NbGraderPreprocessor):
    """Remove nbgrader metadata that is not a dict, lacks a string grade_id while flagging the
    cell, or flags a cell as grade/solution/task without an id. Keeps everything else."""

    def preprocess_cell(self, cell, resources, index):
        md = cell.get("metadata", {})
        if "nbgrader" not in md:
            return cell, resources
        nb = md["nbgrader"]
        flagged = isinstance(nb, dict) and any(nb.get(k) for k in NBGRADER_KEYS)
        if not isinstance(nb, dict) or (flagged and not isinstance(nb.get("grade_id"), str)):
            self.log.warning("Dropping malformed nbgrader metadata of cell %d", index)
            resources.setdefault("rotkit", {}).setdefault("notes", []).append(
                "A cell's grading metadata was damaged: it was ignored."
            )
            del md["nbgrader"]
        return cell, resources


def exercises_in(source: str, functions=("grade",)) -> list[str]:
    """The exercise ids a graded cell's (trusted) source checks: the literal first argument of
    each call ``grade("id", ...)`` (or ``x.grade("id", ...)``), in order, without repeats."""
    found = []
    try:
        tree = ast.parse(source)
    except SyntaxError:
        # IPython magics and the like: fall back on a pattern
        names = "|".join(map(re.escape, functions))
        found = re.findall(rf"\b(?:{names})\(\s*['\"]([^'\"]+)['\"]", source)
    else:
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call) or not node.args:
                continue
            f = node.func
            name = getattr(f, "id", None) or getattr(f, "attr", None)
            arg = node.args[0]
            if name in functions and isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                found.append((node.lineno, node.col_offset, arg.value))
        found = [v for _, _, v in sorted(found)]
    return list(dict.fromkeys(found))


class RestoreCells(OverwriteCells):
    """nbgrader's OverwriteCells, made to survive any edit of the cells' metadata."""

    def preprocess(self, nb, resources):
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
            md = _nbgrader_md(cell)
            if md is None:
                continue
            gid = md.get("grade_id")
            if gid in self._canonical:
                known += 1
                canonical, _ = self._canonical[gid]
                cell.metadata.nbgrader = from_dict(copy.deepcopy(canonical))
                if "checksum" in md:
                    cell.metadata.nbgrader["checksum"] = md["checksum"]
            else:
                self.log.warning("Cell '%s' does not exist in the database", gid)
                del cell.metadata["nbgrader"]
        if self._canonical and not known:
            resources.setdefault("rotkit", {}).setdefault("notes", []).append(
                "None of this notebook's cells belong to this assignment (is it the notebook of "
                "another assignment?): the graded cells were put back and run after your cells."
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
                (_nbgrader_md(c) or {}).get("grade_id"): i
                for i, c in enumerate(nb.cells)
                if _nbgrader_md(c)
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
                "Graded cells missing from your notebook were put back: " + ", ".join(added)
            )
        return nb, resources


def variant_env(config, nbgrader_info: dict) -> dict:
    """The kernel's ``ROTKIT_STUDENT``, ``ROTKIT_SALT`` and ``ROTKIT_LANGUAGE``: the student's
    id from the folder being graded (``submitted/<id>/``), so that their notebook draws their
    own numbers, and the course's language for the feedback."""
    from .settings import RotkitCourse

    course = RotkitCourse(config=config)
    env = {"ROTKIT_SALT": course.salt, "ROTKIT_LANGUAGE": course.language}
    if nbgrader_info.get("student"):
        env["ROTKIT_STUDENT"] = str(nbgrader_info["student"])
    return env


class StudentExecute(SteadyKernelClient, Execute):
    """nbgrader's Execute, with the kernel started as the student and the run never lost
    (and without nbclient's widget stall, see :mod:`rotkit.classroom._kernel_client`)."""

    kernel_manager_class = SandboxKernelManager
    sandbox = AnyTrait(None, allow_none=True, help="a rotkit.classroom.sandbox.Sandbox")
    support_files = List([], help="(path, name) pairs copied into the kernel's directory")
    max_output_bytes = Integer(
        2_000_000, help="stream and display bytes kept per cell while it runs (the rest dropped)"
    ).tag(config=True)
    max_answer_payloads = Integer(200, help="answer payloads kept per cell").tag(config=True)
    shutdown_kernel = Enum(
        ["graceful", "immediate"],
        default_value="immediate",
        help="how the kernel stops after the last cell: every output has arrived by then, "
        "and nothing the student's kernel would do on a graceful exit matters to the grade "
        "(its directory is thrown away), so it is killed rather than waited for (1-2 s a "
        "notebook)",
    ).tag(config=True)
    notebook_timeout = Integer(
        900, help="seconds for a whole notebook; past that the kernel is killed"
    ).tag(config=True)

    def create_kernel_manager(self):
        km = super().create_kernel_manager()
        km.extra_env = self._variant_env
        if self.sandbox is not None and self.sandbox.isolated:
            km.sandbox_spec = self._spec
        return km

    def preprocess(self, nb, resources=None, km=None):
        from .sandbox import Sandbox

        box = self.sandbox or Sandbox()
        workdir = box.make_workdir(self.support_files)
        self._variant_env = variant_env(self.config, (resources or {}).get("nbgrader", {}))
        self._spec = box.spec(workdir)
        self._spec["env"] = {**self._spec["env"], **self._variant_env}
        resources = resources if resources is not None else {}
        resources.setdefault("metadata", {})["path"] = workdir
        info = resources.setdefault("rotkit", {})
        self._index = -1
        self._bytes = {}
        self._payloads = {}
        self._out_of_time = False
        watchdog = threading.Timer(self.notebook_timeout, self._kill, args=(box,))
        watchdog.daemon = True
        watchdog.start()
        start = time.monotonic()
        try:
            nb, resources = super().preprocess(nb, resources, km=km)
        except (DeadKernelError, CellTimeoutError, RuntimeError, TimeoutError, OSError) as exc:
            reason = type(exc).__name__
            if self._out_of_time:
                reason = f"the notebook ran longer than {self.notebook_timeout} s"
            elif isinstance(exc, DeadKernelError):
                reason = "the kernel died (the code crashed, exited, or was killed)"
            elif isinstance(exc, CellTimeoutError):
                reason = "a cell kept running after its time limit and would not be interrupted"
            elif self._index < 0:
                reason = f"the kernel could not be started ({exc})"
            info["aborted"] = {"cell_index": self._index, "reason": reason}
            self.log.warning("Execution stopped at cell %d: %s", self._index, reason)
        finally:
            watchdog.cancel()
            box.cleanup(workdir)
        info["seconds"] = round(time.monotonic() - start, 3)
        return nb, resources

    def _kill(self, box):
        self._out_of_time = True
        if box.isolated:
            kill_user_processes(box.uid)
        elif self.km is not None and getattr(self.km, "provisioner", None) is not None:
            proc = getattr(self.km.provisioner, "process", None)
            if proc is not None:
                try:
                    os.killpg(proc.pid, signal.SIGKILL)
                except OSError:
                    proc.kill()

    def preprocess_cell(self, cell, resources, index):
        self._index = index
        return super().preprocess_cell(cell, resources, index)

    def output(self, outs, msg, display_id, cell_index):
        content = msg.get("content", {})
        data = content.get("data") or {}
        if msg["msg_type"] in ("display_data", "execute_result") and MIME in data:
            n = self._payloads.get(cell_index, 0) + 1
            self._payloads[cell_index] = n
            if n > self.max_answer_payloads:
                return None
            return super().output(outs, msg, display_id, cell_index)
        size = len(content.get("text", "")) + sum(len(str(v)) for v in data.values())
        used = self._bytes.get(cell_index, 0)
        self._bytes[cell_index] = used + size
        if used + size > self.max_output_bytes:
            if used <= self.max_output_bytes:
                outs.append(
                    NotebookNode(
                        output_type="stream",
                        name="stdout",
                        text=f"\n... output truncated by the grader "
                        f"(over {self.max_output_bytes} bytes) ...\n",
                    )
                )
            return None
        return super().output(outs, msg, display_id, cell_index)


@contextmanager
def _time_limit(seconds):
    """Raise TimeoutError in the main thread after ``seconds`` (no-op off the main thread)."""
    if threading.current_thread() is not threading.main_thread() or not seconds:
        yield
        return

    def _raise(signum, frame):
        raise TimeoutError(f"the check took longer than {seconds} s")

    old = signal.signal(signal.SIGALRM, _raise)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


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


def load_function(spec: str):
    """``"package.module:function"`` (or dotted) to the function."""
    module, _, name = spec.replace(":", ".").rpartition(".")
    return getattr(importlib.import_module(module), name)


class RecomputeVerdicts(NbGraderPreprocessor):
    """Write the grader's own verdict as each graded test cell's outputs.

    For a graded code cell whose trusted source calls ``grade("id", answer)``, the answers are
    taken from that cell's outputs of MIME type :data:`rotkit.grading.payload.MIME` as the
    executing client recorded them, and judged here, in the grader's process, by
    ``verdict_function``. The cell's outputs become one line per exercise (✓/✗ and the check's
    message), plus an error output if any exercise failed, so nbgrader's ``SaveAutoGrades``
    gives full points exactly when every exercise of the cell passed. No answer for an
    exercise fails it.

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
        from .settings import RotkitCourse

        info = resources.setdefault("rotkit", {})
        self._manifest = info.get("manifest") or {}
        self._aborted = info.get("aborted")
        self._judge = self.judge or load_function(self.verdict_function)
        nbgrader_info = resources.get("nbgrader", {})
        self._student = nbgrader_info.get("student")
        self._salt = RotkitCourse(config=self.config).salt
        self._classmates = classmates(self.config, nbgrader_info.get("assignment"))
        self._cells = [c.source if c.cell_type == "code" else "" for c in nb.cells]
        info["verdicts"] = {}
        info.setdefault("identity", [])
        return super().preprocess(nb, resources)

    def _forbidden(self, exercise_id, index):
        """The tools rule, on the submitted cells that made the answer (never the kernel's
        word): a forbidden call scores zero even when the numbers are right."""
        from rotkit.grading import get

        try:
            return get(exercise_id).forbidden(self._cells, index)
        except Exception as exc:  # noqa: BLE001 - an unparsable notebook is judged on its answers
            self.log.error("tools rule of %r failed: %r", exercise_id, exc)
            return None

    def _not_run_reason(self, index):
        if self._aborted is None:
            return None
        stop = self._aborted["cell_index"]
        if index > stop:
            return f"this cell was not run: {self._aborted['reason']} (at an earlier cell)"
        if index == stop:
            return f"this cell did not finish: {self._aborted['reason']}"
        return None

    def _judge_one(self, exercise, payload):
        try:
            text = json.dumps(payload)
            size = len(text)
            payload = json.loads(text)  # plain dicts and lists, a copy of what was observed
        except (TypeError, ValueError):
            return False, "error", "The answer could not be read as plain data.", 0.0
        if size > self.max_payload_bytes:
            return False, "wrong_shape", "The answer is far too large to be checked.", 0.0
        try:
            with _time_limit(self.verdict_timeout):
                fb = self._judge(
                    exercise, payload, student=self._student, salt=self._salt,
                    others=self._classmates,
                )  # fmt: skip
            earned = 0.0 if fb.points is None else float(fb.points)
            return bool(fb.passed), str(fb.code), str(fb.message), earned
        except TimeoutError:
            return False, "error", "The answer took too long to check.", 0.0
        except Exception as exc:  # the checker failed on this answer: not the student's fault
            self.log.error("verdict(%r) failed: %r", exercise, exc)
            why = type(exc).__name__
            return (
                False, "error", f"The checker failed on this answer ({why}): tell the teacher.", 0.0
            )  # fmt: skip

    def preprocess_cell(self, cell, resources, index):
        if cell.cell_type != "code" or not utils.is_grade(cell) or utils.is_solution(cell):
            return cell, resources
        gid = cell.metadata.nbgrader["grade_id"]
        expected = self._manifest.get(gid)
        if expected is None:
            expected = exercises_in(cell.source, tuple(self.grade_functions))
        if not expected:
            # not a rotkit check: nbgrader's rule, without stderr counting as an error
            for out in cell.get("outputs", []):
                if out.get("output_type") == "stream" and out.get("name") == "stderr":
                    out["name"] = "stdout"
            return cell, resources

        payloads = []
        error_name = None
        for out in cell.get("outputs", []):
            kind = out.get("output_type")
            if kind in ("display_data", "execute_result") and MIME in out.get("data", {}):
                payloads.append(out["data"][MIME])
            elif kind == "error" and error_name is None:
                error_name = re.sub(r"[^A-Za-z0-9_.]", "", str(out.get("ename", "")))[:40]
        not_run = self._not_run_reason(index)

        verdicts = []
        for ex in expected:
            mine = [p for p in payloads if isinstance(p, dict) and p.get("exercise") == ex]
            if not mine:
                why = not_run or (
                    f"the cell stopped with {error_name} before the check" if error_name else
                    "the check did not run"
                )  # fmt: skip
                verdicts.append(
                    {"exercise": ex, "passed": False, "code": "no_answer",
                     "message": f"No answer reached the grader: {why}."}
                )  # fmt: skip
                continue
            results = [self._judge_one(ex, p) for p in mine]
            failed = [r for r in results if not r[0]]
            passed, code, message, earned = failed[0] if failed else results[0]
            refused = self._forbidden(ex, index)
            if refused is not None:
                passed, code, message, earned = False, refused.code, refused.message, 0.0
            typed = next((p.get("typed_student") for p in mine if isinstance(p, dict)), "")
            if typed and self._student and str(typed) != str(self._student):
                note = f"the notebook names student {str(typed)[:64]!r}"
                if note not in resources["rotkit"]["identity"]:
                    resources["rotkit"]["identity"].append(note)
            verdicts.append(
                {"exercise": ex, "passed": passed, "code": code, "message": message,
                 "partial": earned}
            )  # fmt: skip

        lines = [f"{'✓' if v['passed'] else '✗'} {v['exercise']}: {v['message']}" for v in verdicts]
        outputs = [NotebookNode(output_type="stream", name="stdout", text="\n".join(lines) + "\n")]
        failed = [v for v in verdicts if not v["passed"]]
        partial = min(
            sum(v.get("partial", 0.0) for v in verdicts), float(cell.metadata.nbgrader["points"])
        )
        if failed and partial > 0:
            # nbgrader's partial credit: a graded cell without an error whose result is a
            # number scores that number (nbgrader.utils.determine_grade): the exercises of
            # the cell that are right, and the share a function earns by kinds of input
            outputs.append(
                NotebookNode(
                    output_type="execute_result", execution_count=None, metadata={},
                    data={"text/plain": f"{partial:g}"},
                )
            )  # fmt: skip
        elif failed:
            outputs.append(
                NotebookNode(
                    output_type="error",
                    ename="AssertionError",
                    evalue="; ".join(f"{v['exercise']}: {v['message']}" for v in failed),
                    traceback=[f"AssertionError: {v['exercise']}: {v['message']}" for v in failed],
                )
            )
        cell.outputs = outputs
        cell.metadata["rotkit"] = {"verdicts": verdicts}
        resources["rotkit"]["verdicts"][gid] = verdicts
        return cell, resources


class FeedbackSanitizer(Preprocessor):
    """Make an autograded notebook safe to hand back, and say per exercise what happened."""

    notes = List([])

    def preprocess(self, nb, resources):
        language = nb.metadata.get("kernelspec", {}).get("language", "python")
        regions = Regions(parent=self)
        rows = []
        for cell in nb.cells:
            md = _nbgrader_md(cell) or {}
            instructor = bool(md.get("locked") or md.get("grade") or md.get("task"))
            if instructor and not (md.get("solution") and not md.get("locked")):
                try:
                    regions.remove_hidden_tests(cell)
                    regions.replace_solution(cell, language)
                except Exception:
                    cell.source = "# (test code not shown)"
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
                ) or ("answer graded by hand" if md.get("solution") else "")
                rows.append((md["grade_id"], score, md.get("points"), words))
            # the grader's bookkeeping stays out of the handed-back file
            cell.get("metadata", {}).pop("rotkit", None)
        total = resources.get("nbgrader", {})
        head = [
            "## Feedback",
            "",
            f"**Score: {_fmt(total.get('score'))} / {_fmt(total.get('max_score'))}**",
            "",
        ]
        for note in self.notes + resources.get("rotkit_notes", []):
            head.append(f"> {html.escape(note)}\n")
        head += ["| cell | points | result |", "|---|---|---|"]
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
