"""The grader's judgement of one graded cell, away from nbgrader and the kernel.

:func:`judge_cell` is what :class:`~rotkit.classroom.preprocessors.RecomputeVerdicts` calls for
each graded test cell: from the cell's trusted source (the exercises it checks), the outputs
the executing client recorded (the answer payloads of MIME type
:data:`rotkit.grading.payload.MIME`, an error if the cell stopped), the submitted notebook's
code (the tools rule) and who is graded (the student, the course's salt, the classmates whose
variants a copied answer may come from), it returns the verdict of each exercise and the
outputs to write in place of the kernel's: one line per exercise, and an error output or
nbgrader's partial-credit number when one failed. A pure function: nothing of nbgrader, no
kernel, no file; the messages are made in ``context.language``.

Also here: the exercises a trusted source checks (:func:`exercises_in`), why a run stopped, as
recorded (:func:`stopped`) and as told to the student (:func:`stop_reason`), and the language
of what the grader writes (:func:`feedback_language`).
"""

from __future__ import annotations

import ast
import json
import logging
import os
import re
import signal
import threading
from collections.abc import Callable
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass, field

from nbformat.notebooknode import NotebookNode

from rotkit.grading import i18n
from rotkit.grading.i18n import N_, _
from rotkit.grading.payload import MAX_PAYLOAD, MIME

log = logging.getLogger(__name__)

#: Why a notebook's run stopped: a code (kept in the grading record beside the English
#: reason) and its message, formatted with the record's ``args``.
STOPS = {
    "notebook_timeout": N_("the notebook ran longer than {seconds} s"),
    "dead": N_("the kernel died (the code crashed, exited, or was killed)"),
    "cell_timeout": N_("a cell kept running after its time limit and would not be interrupted"),
    "no_start": N_("the kernel could not be started ({error})"),
    "unreadable": N_("there was no readable notebook to run"),
    "grader_failed": N_("the grader failed on this notebook"),
    "grader_crashed": N_("the grader crashed"),
}
#: The stops that are time-outs (a notebook stopped so is run once more).
TIMEOUT_STOPS = ("notebook_timeout", "cell_timeout")


def stopped(code: str | None, cell_index: int, reason: str | None = None, **args) -> dict:
    """The grading record's ``aborted``: where the run stopped, and why (``code`` one of
    :data:`STOPS`, or None with ``reason`` the name of an unexpected error). ``reason`` is
    the English sentence (the record is the instructor's, read by ``make report``)."""
    if code is not None:
        reason = STOPS[code].format(**args)
    return {"cell_index": cell_index, "reason": reason, "code": code, "args": args}


def stop_reason(aborted: dict) -> str:
    """Why the run stopped, in the current language."""
    code = aborted.get("code")
    if code in STOPS:
        return _(STOPS[code]).format(**aborted.get("args", {}))
    return str(aborted.get("reason", ""))


def feedback_language(config=None) -> str:
    """The language of what the grader writes for the student: ``ROTKIT_LANGUAGE`` when the
    grader's environment sets one (as the tests do), else the course's
    ``c.RotkitCourse.language``."""
    from .settings import RotkitCourse

    env = os.environ.get(i18n.ENV)
    if env:
        try:
            return i18n.normalize(env)
        except (TypeError, ValueError):
            pass
    return RotkitCourse(config=config).language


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


@contextmanager
def time_limit(seconds):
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


def _verdict(*args, **kwargs):
    from rotkit.grading import verdict

    return verdict(*args, **kwargs)


@dataclass(frozen=True)
class Context:
    """What a graded cell is judged against, the same for every cell of a notebook."""

    student: str | None = None
    salt: str | None = None
    classmates: tuple[str, ...] = ()
    #: the submitted notebook's cells, the source of each code cell ("" for the others):
    #: the tools rule traces an answer back through them
    cells: tuple[str, ...] = ()
    #: where and why the run stopped (:func:`stopped`), or None
    aborted: dict | None = None
    #: the language of the messages; None: the current one
    language: str | None = None
    #: the trusted judge, ``verdict(exercise, payload, student=, salt=, others=)``
    verdict: Callable = _verdict
    verdict_timeout: float = 30.0
    max_payload_bytes: int = MAX_PAYLOAD
    grade_functions: tuple[str, ...] = ("grade",)
    #: a tools rule, ``forbidden(exercise, cells, index)`` → a Feedback or None
    forbidden: Callable | None = None


@dataclass
class CellJudgement:
    """What :func:`judge_cell` decided for one cell."""

    #: the cell's new outputs
    outputs: list
    #: one per exercise: ``{"exercise", "passed", "code", "message"[, "partial"]}``; None for
    #: a graded cell that is not a rotkit check (left to nbgrader's rule)
    verdicts: list[dict] | None
    #: notes for the instructor: the notebook names another student
    identity: list[str] = field(default_factory=list)


def _forbidden(exercise_id, cells, index):
    """The tools rule, on the submitted cells that made the answer (never the kernel's
    word): a forbidden call scores zero even when the numbers are right."""
    from rotkit.grading import get

    try:
        return get(exercise_id).forbidden(list(cells), index)
    except Exception as exc:  # noqa: BLE001 - an unparsable notebook is judged on its answers
        log.error("tools rule of %r failed: %r", exercise_id, exc)
        return None


def _not_run_reason(aborted, index):
    if aborted is None:
        return None
    stop = aborted["cell_index"]
    if index > stop:
        return _("this cell was not run: {reason} (at an earlier cell)").format(
            reason=stop_reason(aborted)
        )
    if index == stop:
        return _("this cell did not finish: {reason}").format(reason=stop_reason(aborted))
    return None


def _judge_one(exercise, payload, context: Context):
    try:
        text = json.dumps(payload)
        size = len(text)
        payload = json.loads(text)  # plain dicts and lists, a copy of what was observed
    except (TypeError, ValueError):
        return False, "error", _("The answer could not be read as plain data."), 0.0
    if size > context.max_payload_bytes:
        return False, "wrong_shape", _("The answer is far too large to be checked."), 0.0
    try:
        with time_limit(context.verdict_timeout):
            fb = context.verdict(
                exercise, payload, student=context.student, salt=context.salt,
                others=list(context.classmates),
            )  # fmt: skip
        earned = 0.0 if fb.points is None else float(fb.points)
        return bool(fb.passed), str(fb.code), str(fb.message), earned
    except TimeoutError:
        return False, "error", _("The answer took too long to check."), 0.0
    except Exception as exc:  # the checker failed on this answer: not the student's fault
        log.error("verdict(%r) failed: %r", exercise, exc)
        why = type(exc).__name__
        message = _("The checker failed on this answer ({error}): tell the teacher.")
        return False, "error", message.format(error=why), 0.0


#: The note of a submission whose kernel drew other numbers than the release recorded (its
#: rotkit differs from the course's: a course problem, counted apart in the summary).
DREW_OTHERWISE = "the kernel's rotkit drew other numbers than the release"


def _note_drew_otherwise(payloads, identity: list) -> None:
    if any(isinstance(p, dict) and p.get("drew_otherwise") for p in payloads):
        if DREW_OTHERWISE not in identity:
            identity.append(DREW_OTHERWISE)


def judge_cell(
    source: str,
    outputs: list,
    *,
    index: int,
    points: float,
    context: Context,
    expected: list[str] | None = None,
) -> CellJudgement:
    """Judge graded cell number ``index`` of a notebook.

    ``source``: the cell's trusted source; ``expected``: the exercises it checks, from the
    instructor's source in the gradebook (default: read from ``source``, :func:`exercises_in`);
    ``outputs``: the outputs the executing client recorded for it; ``points``: its points.
    Every payload of an exercise must pass (a wrong one beside a right one fails it); an
    exercise without one fails with ``no_answer``; the tools rule can only take points away.
    Nothing given is changed.
    """
    language = i18n.using(context.language) if context.language else nullcontext()
    with language:
        return _judge_cell(source, outputs, index, points, context, expected)


def _judge_cell(source, outputs, index, points, context, expected):
    if expected is None:
        expected = exercises_in(source, tuple(context.grade_functions))
    if not expected:
        # not a rotkit check: nbgrader's rule, without stderr counting as an error
        kept = []
        for out in outputs:
            out = NotebookNode(out)
            if out.get("output_type") == "stream" and out.get("name") == "stderr":
                out = NotebookNode({**out, "name": "stdout"})
            kept.append(out)
        return CellJudgement(outputs=kept, verdicts=None)

    payloads = []
    error_name = None
    for out in outputs:
        kind = out.get("output_type")
        if kind in ("display_data", "execute_result") and MIME in out.get("data", {}):
            payloads.append(out["data"][MIME])
        elif kind == "error" and error_name is None:
            error_name = re.sub(r"[^A-Za-z0-9_.]", "", str(out.get("ename", "")))[:40]
    not_run = _not_run_reason(context.aborted, index)
    forbidden = context.forbidden or _forbidden

    verdicts, identity = [], []
    for ex in expected:
        mine = [p for p in payloads if isinstance(p, dict) and p.get("exercise") == ex]
        if not mine:
            why = not_run or (
                _("the cell stopped with {error} before the check").format(error=error_name)
                if error_name else _("the check did not run")
            )  # fmt: skip
            verdicts.append(
                {"exercise": ex, "passed": False, "code": "no_answer",
                 "message": _("No answer reached the grader: {why}.").format(why=why)}
            )  # fmt: skip
            continue
        results = [_judge_one(ex, p, context) for p in mine]
        failed = [r for r in results if not r[0]]
        passed, code, message, earned = failed[0] if failed else results[0]
        refused = forbidden(ex, context.cells, index)
        if refused is not None:
            passed, code, message, earned = False, refused.code, refused.message, 0.0
        typed = next((p.get("typed_student") for p in mine if isinstance(p, dict)), "")
        if typed and context.student and str(typed) != str(context.student):
            note = f"the notebook names student {str(typed)[:64]!r}"
            if note not in identity:
                identity.append(note)
        _note_drew_otherwise(mine, identity)
        verdicts.append(
            {"exercise": ex, "passed": passed, "code": code, "message": message,
             "partial": earned}
        )  # fmt: skip

    lines = [f"{'✓' if v['passed'] else '✗'} {v['exercise']}: {v['message']}" for v in verdicts]
    new = [NotebookNode(output_type="stream", name="stdout", text="\n".join(lines) + "\n")]
    failed = [v for v in verdicts if not v["passed"]]
    partial = min(sum(v.get("partial", 0.0) for v in verdicts), float(points))
    if failed and partial > 0:
        # nbgrader's partial credit: a graded cell without an error whose result is a
        # number scores that number (nbgrader.utils.determine_grade): the exercises of
        # the cell that are right, and the share a function earns by kinds of input
        new.append(
            NotebookNode(
                output_type="execute_result", execution_count=None, metadata={},
                data={"text/plain": f"{partial:g}"},
            )
        )  # fmt: skip
    elif failed:
        new.append(
            NotebookNode(
                output_type="error",
                ename="AssertionError",
                evalue="; ".join(f"{v['exercise']}: {v['message']}" for v in failed),
                traceback=[f"AssertionError: {v['exercise']}: {v['message']}" for v in failed],
            )
        )
    return CellJudgement(outputs=new, verdicts=verdicts, identity=identity)
