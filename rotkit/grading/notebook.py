"""The notebook-facing API: the student's own variant, self-checks, graded cells, practice.

- ``me(STUDENT_ID)`` (first cell, :mod:`rotkit.grading.identity`): whose numbers to draw.
- ``statement(id)`` shows the exercise with the student's numbers; ``params(id)`` gives them
  (a dict, angles in radians) to compute with; ``data(id)`` the question's own data (the
  candidate frames of a choice, the options listed).
- ``check(id, answer)`` returns the :class:`Feedback` (a green ✓ or red ✗ line), never raises.
- ``grade(id, answer)`` publishes the payload (MIME :data:`~rotkit.grading.payload.MIME`, with
  the ✓/✗ line as its text and HTML forms) and raises ``AssertionError(message)`` if the
  answer is wrong, so nbgrader's feedback says what was wrong. Outside IPython nothing is
  published; the ✓ line is printed.
- ``practice(id)``: a fresh variant to practise on, as many as wanted, never graded.
- ``how_it_works()``: the paragraph that tells how the exercises work, in the current
  language (Markdown), for a notebook to display.

``check`` and ``grade`` run the same path as the trusted grader: the answer is serialized to
plain data and the verdict computed from that data (:meth:`Exercise.judge`), so the
self-check, the graded cell and the class grading agree. An answer that is right for the
lecture's numbers but not for the student's own is told so (``other_variant``).

**Key-less** (a student's install, without the catalog's ``*_key.py``): the numbers are the
release's record for the student (:mod:`rotkit.grading.release_record`, installed by
``me(...)``), ``check``/``grade`` judge by the record's commitments
(:func:`rotkit.grading.commitments.judge`), ``practice`` picks from the record's pool; the
graded cell still publishes the answer, and the trusted grader judges it with the key.
"""

from __future__ import annotations

import random
import sys

from rotkit.grading import identity as _identity
from rotkit.grading import release_record as _record
from rotkit.grading.catalog import get
from rotkit.grading.exercises import Exercise
from rotkit.grading.feedback import Feedback, fail
from rotkit.grading.i18n import N_, _
from rotkit.grading.payload import MIME, blank_payload, make_payload

#: The lecture's numbers, as the other variant a wrong answer may be right for (translated
#: when shown).
LECTURE = N_("the lecture's numbers")

HOW_IT_WORKS = N_(
    "**How the exercises work.** Each exercise has an *answer cell* (write your answer where "
    "it says `# YOUR CODE HERE`), a *self-check* cell (run it: a green ✓ or a red ✗ with what "
    'is wrong, e.g. "composed in the wrong order" or "an angle in degrees"), and a *graded* '
    "cell, which runs the same check and counts the points stated in it. Answers may be "
    "lists, NumPy arrays or SymPy matrices, exact or float; keep all the digits "
    "(`np.sqrt(2) / 2`, not `0.707`). Angles are in **radians** everywhere (`np.radians(90)` "
    "or `np.pi / 2`). Until it is answered, a graded cell fails with one red line (the words "
    "of its self-check), and JupyterLab's *Run › Run All Cells* goes on past it: the whole "
    "notebook runs at once, figures included."
)


def exercise(exercise_id: str) -> Exercise:
    """The exercise (``.params``: the lecture's numbers, ``.points``, ``.title``, ``.kind``)."""
    return get(exercise_id)


class NoIdentity(RuntimeError):
    """The exercise has numbers per student and the notebook does not know the student yet."""


def _params_or_problem(ex: Exercise):
    """(params, None), or (None, the no-identity Feedback) for a drawn exercise without id."""
    if ex.draw is None:
        return dict(ex.params), None
    who = _identity.current()
    if who.lecture:
        return dict(ex.params), None
    if who.student is None:
        return None, fail(
            "no_identity",
            _("No student id yet, so no numbers of yours. {problem}").format(problem=who.problem),
        )
    if not ex.has_key and (who.salt, who.student) not in ex.scenario.frozen:
        return None, fail("no_identity", _(NO_RECORD))
    return ex.params_for(who.student, who.salt), None


NO_RECORD = N_(
    "This copy of the course has no numbers of yours for this exercise: open the notebook "
    "in its assignment folder of the course's release, and run its first cell."
)
NO_COMMITMENT = N_(
    "This copy of the course cannot check these numbers here (they are not the release's): "
    "the grader will."
)


def _serialize(ex: Exercise, answer):
    """The answer as plain data; key-less, a function exercise runs on the record's inputs."""
    if ex.has_key:
        return ex.serialize(answer)
    return ex.rule.serialize(answer, _record.function_spec(ex.id))


def _judge(ex: Exercise, answer_data, values, commitment=None) -> Feedback:
    """The self-check's verdict: with the key, the exercise's own; key-less, by the
    commitment of these numbers (the record's for the student, or a pool draw's)."""
    if ex.has_key:
        return ex.judge(answer_data, values, _others(ex))
    from rotkit.grading import commitments

    if commitment is None:
        ours = ex.draw is None or values == _student_params(ex)
        commitment = _record.commitment(ex.id) if ours else None
    if commitment is None:
        return fail("error", _(NO_COMMITMENT))
    return commitments.judge(ex, answer_data, values, commitment, salt=_identity.current().salt)


def _student_params(ex: Exercise):
    who = _identity.current()
    return ex.scenario.frozen.get((who.salt, who.student))


def params(exercise_id: str) -> dict:
    """The student's own parameters of an exercise (angles in radians, axes as names or
    tuples), to compute the answer from. Raises :class:`NoIdentity` before ``me(...)``."""
    ex = get(exercise_id)
    values, problem = _params_or_problem(ex)
    if problem is not None:
        raise NoIdentity(problem.message)
    return values


def data(exercise_id: str) -> dict:
    """The question's own data for the student's numbers (e.g. ``"frames"``, the candidate
    end frames of "predict the frame"; ``"options"``, the four sequences of the inverse
    problem): what the notebook draws or lists, never the answer. Raises
    :class:`NoIdentity` before ``me(...)``."""
    return get(exercise_id).data_for(params(exercise_id))


class Statement:
    """The exercise as the student reads it; displays as Markdown (LaTeX in ``$…$``)."""

    def __init__(self, text: str):
        self.text = text

    def _repr_markdown_(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return self.text


def statement(exercise_id: str) -> Statement:
    """The student's statement of the exercise, with their numbers."""
    ex = get(exercise_id)
    values, problem = _params_or_problem(ex)
    if problem is not None:
        return Statement(f"**{ex.shown_title()}**: *{problem.message}*")
    if ex.draw is not None and _identity.current().lecture:
        return Statement(
            _("**The lecture's numbers** ({title}): {statement}").format(
                title=ex.shown_title(), statement=ex.statement_for(values)
            )
        )
    return Statement(
        _("**Your numbers** ({title}): {statement}").format(
            title=ex.shown_title(), statement=ex.statement_for(values)
        )
    )


def how_it_works() -> Statement:
    """How the exercises work (answer cell, self-check, graded cell, radians, running the
    cells), in the current language: a notebook shows it with ``how_it_works()``."""
    return Statement(_(HOW_IT_WORKS))


def _kernel_forbidden(ex: Exercise) -> Feedback | None:
    """The tools rules (the exercise's, and no answer from the grader itself), on the cells
    this kernel ran (IPython's ``In``): the self-check's early word; the grader decides
    again on the submitted notebook."""
    shell = _ipython()
    if shell is None:
        return None
    cells = [c for c in list(shell.user_ns.get("In", []))[1:] if isinstance(c, str)]
    return ex.forbidden(cells, len(cells) - 1) if cells else None


def _others(ex: Exercise) -> list:
    return [(_(LECTURE), dict(ex.params))] if ex.draw is not None else []


def check(exercise_id: str, answer, *, params=None) -> Feedback:
    """Self-check: the Feedback on ``answer`` for exercise ``exercise_id``. Never raises."""
    try:
        ex = get(exercise_id)
    except KeyError as error:
        return fail("error", str(error.args[0]))
    try:
        values, problem = (params, None) if params is not None else _params_or_problem(ex)
        if problem is not None:
            return problem.with_points(ex.points)
        answer_data = _serialize(ex, answer)
        refused = _kernel_forbidden(ex)
        feedback = refused if refused is not None else _judge(ex, answer_data, values)
        return feedback.with_points(ex.points)
    except Exception as error:  # noqa: BLE001 - a checker bug must not look like the student's
        return fail("error", _checker_failed(error)).with_points(ex.points)


def _checker_failed(error: Exception) -> str:
    return _("The checker failed ({error}); tell the instructor.").format(
        error=f"{type(error).__name__}: {error}"
    )


def _ipython():
    module = sys.modules.get("IPython")
    if module is None:
        return None
    try:
        return module.get_ipython()
    except Exception:  # noqa: BLE001
        return None


def publish(payload: dict, feedback: Feedback) -> bool:
    """Display the payload (with the verdict line) in IPython; False outside IPython."""
    shell = _ipython()
    if shell is None:
        return False
    from IPython.display import display

    bundle = {
        "text/plain": str(feedback),
        "text/html": feedback._repr_html_(),
        MIME: payload,
    }
    display(bundle, raw=True)
    return True


def grade(exercise_id: str, answer, *, params=None) -> None:
    """Graded check: publish the answer as data, then pass or raise AssertionError(message)."""
    __tracebackhide__ = True  # IPython and pytest show the student the message, not our frames
    ex = get(exercise_id)  # an unknown id is the author's error: let it raise
    try:
        values, problem = (params, None) if params is not None else _params_or_problem(ex)
        if problem is not None:
            payload, feedback = blank_payload(ex), problem
        else:
            payload = make_payload(ex, _serialize(ex, answer))
            refused = _kernel_forbidden(ex)
            if refused is not None:
                feedback = refused
            else:
                feedback = _judge(ex, payload["answer"], values)
        who = _identity.current()
        payload["typed_student"] = who.typed  # information for the instructor, never trusted
        if who.drew_otherwise:
            payload["drew_otherwise"] = list(who.drew_otherwise)  # a course problem, told
        feedback = feedback.with_points(ex.points)
    except Exception as error:  # noqa: BLE001
        payload = blank_payload(ex)
        feedback = fail("error", _checker_failed(error))
    shown = publish(payload, feedback)
    if not feedback.passed:
        raise _graded_failure(feedback.message)
    if not shown:
        print(str(feedback))
    return None


def _graded_failure(message: str) -> AssertionError:
    """The graded cell's failure: a plain ``AssertionError`` (nbgrader scores the cell zero
    and its feedback keeps the message) that IPython shows as one red line,
    ``AssertionError: message``, through ``_render_traceback_``: the ✗ line above it has
    said what is wrong, and the frames of this module would say nothing more."""
    error = AssertionError(message)
    error._render_traceback_ = lambda: [f"\x1b[31mAssertionError: {message}\x1b[39m"]
    return error


class Practice:
    """A practice variant: its own numbers (``.params``), the question's own data
    (``.data``, as :func:`data` gives), statement and :meth:`check`;
    never graded, and never the student's graded variant."""

    def __init__(self, ex: Exercise, values: dict, commitment: dict | None = None):
        self.exercise, self.params, self.commitment = ex, values, commitment
        self.data = ex.data_for(values)

    def check(self, answer) -> Feedback:
        try:
            ex = self.exercise
            answer_data = _serialize(ex, answer)
            if ex.has_key:
                feedback = ex.check_data(answer_data, self.params)
            else:
                feedback = _judge(ex, answer_data, self.params, self.commitment)
        except Exception as error:  # noqa: BLE001
            return fail(
                "error",
                _("The checker failed ({error}).").format(error=f"{type(error).__name__}: {error}"),
            )
        message = _("Practice: {message}").format(message=feedback.message)
        return type(feedback)(feedback.passed, feedback.code, message)

    def _repr_markdown_(self) -> str:
        return _("**Practice variant** ({title}, not graded): {statement}").format(
            title=self.exercise.shown_title(), statement=self.exercise.statement_for(self.params)
        )


def practice(exercise_id: str) -> Practice:
    """A fresh variant of a drawn exercise to practise on (new numbers at every call)."""
    ex = get(exercise_id)
    if ex.draw is None:
        raise ValueError(
            _("{id} has the same numbers for everyone: nothing to draw").format(id=exercise_id)
        )
    rng = random.Random(random.SystemRandom().getrandbits(64))
    if ex.has_key:
        return Practice(ex, ex.draw_params(rng))
    pool = (_record.record_in_use() or {}).get("pool", {}).get(exercise_id) or []
    if not pool:
        raise ValueError(_(NO_RECORD))
    entry = rng.choice(pool)
    return Practice(ex, _record.decode(entry["params"]), entry["commitment"])
