"""The notebook-facing API: ``check`` for self-check cells, ``grade`` for graded cells.

Both run the same path: the answer is serialized to plain data
(:func:`rotkit.grading.payload.serialize_answer`) and the verdict computed from that data
(:meth:`Exercise.check_data`), exactly what the trusted grader does with the published
payload, so the self-check, the graded cell and the class grading agree.

- ``check(id, answer)`` returns the :class:`Feedback` (shown as a green ✓ or red ✗ line),
  never raises.
- ``grade(id, answer)`` publishes the payload (MIME ``application/vnd.rotkit.answer+json``,
  with the ✓/✗ line as its text and HTML forms) and raises ``AssertionError(message)`` if the
  answer is wrong, so nbgrader's feedback says what was wrong; it returns None. Outside
  IPython nothing is published; the ✓ line is printed.
"""

from __future__ import annotations

import sys

from rotkit.grading.catalog import get
from rotkit.grading.exercises import Exercise
from rotkit.grading.feedback import Feedback, fail
from rotkit.grading.payload import MIME, blank_payload, make_payload


def exercise(exercise_id: str) -> Exercise:
    """The exercise (``.params``, ``.points``, ``.title``, ``.kind``), e.g. to word a prompt."""
    return get(exercise_id)


def check(exercise_id: str, answer, *, params=None) -> Feedback:
    """Self-check: the Feedback on ``answer`` for exercise ``exercise_id``. Never raises."""
    try:
        ex = get(exercise_id)
    except KeyError as error:
        return fail("error", str(error.args[0]))
    try:
        return ex.check(answer, params).with_points(ex.points)
    except Exception as error:  # noqa: BLE001 - a checker bug must not look like the student's
        return fail(
            "error", f"The checker failed ({type(error).__name__}: {error}); tell the instructor."
        ).with_points(ex.points)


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
        data = ex.serialize(answer, params)
        payload = make_payload(ex, data)
        feedback = ex.check_data(payload["answer"], params).with_points(ex.points)
    except Exception as error:  # noqa: BLE001
        payload = blank_payload(ex)
        feedback = fail(
            "error", f"The checker failed ({type(error).__name__}: {error}); tell the instructor."
        )
    shown = publish(payload, feedback)
    if not feedback.passed:
        raise AssertionError(feedback.message)
    if not shown:
        print(str(feedback))
    return None
