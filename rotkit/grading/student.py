"""Whose notebook this is: the student's id and the course's salt, as the kernel knows them.

The first code cell of every notebook calls :func:`me` with the id the student types
(``STUDENT_ID = "123456"``). Where the identity comes from, first match wins:

1. ``ROTKIT_STUDENT``: set by the grader (``make grade``) to the id of ``submitted/<id>/``;
2. ``JUPYTERHUB_USER``: the student's account on the course's JupyterHub;
3. the id typed in the notebook, checked against the course's form of an id.

The salt (so that next year's class gets new numbers) comes from ``ROTKIT_SALT`` (the
grader), else the ``salt=`` that the release writes into :func:`me`'s call, else the
``c.RotkitCourse.salt`` of the ``nbgrader_config.py`` above the working directory (the
instructor's course folder), else :data:`~rotkit.grading.variants.DEFAULT_SALT`. None of it
is a secret and none of it is trusted: the grader recomputes every student's numbers itself.

The feedback's language (:mod:`rotkit.grading.i18n`): the ``language=`` that the release
writes into :func:`me`'s call is the course's; ``ROTKIT_LANGUAGE`` (the grader) comes before
it, the student's own ``rotkit.grading.language("fr")`` before both.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from rotkit.grading import i18n, variants
from rotkit.grading.i18n import N_, _

#: Where an identity may come from (``Identity.source``, shown translated).
SOURCES = (N_("the grader"), N_("your JupyterHub account"), N_("typed"))


@dataclass(frozen=True)
class Identity:
    """``student``: the id (None: not known yet); ``salt``; ``source``: where the id came
    from; ``typed``: the id typed in the notebook (may differ from ``student`` at grading);
    ``problem``: why there is no id, in words."""

    student: str | None
    salt: str
    source: str
    typed: str = ""
    problem: str = ""

    def _repr_markdown_(self) -> str:
        if self.student is None:
            return _("**No student id yet.** {problem}").format(problem=self.problem)
        return _(
            "Your exercises are drawn for **{student}** ({source}): the numbers in them are yours."
        ).format(student=self.student, source=_(self.source))


_current: Identity | None = None


def course_settings(start: str | os.PathLike | None = None) -> dict:
    """``RotkitCourse`` settings (``salt``, ``student_id_pattern``) of the nearest
    ``nbgrader_config.py`` at or above ``start`` (default: the working directory)."""
    folder = Path(start or os.getcwd()).resolve()
    for directory in (folder, *folder.parents):
        path = directory / "nbgrader_config.py"
        if path.is_file():
            from traitlets.config.loader import PyFileConfigLoader

            config = PyFileConfigLoader(path.name, path=str(directory)).load_config()
            section = config.get("RotkitCourse", {})
            return {key: section[key] for key in ("salt", "student_id_pattern") if key in section}
    return {}


def me(
    student_id: str = "",
    *,
    salt: str | None = None,
    pattern: str | None = None,
    language: str | None = None,
) -> Identity:
    """Set (and show) whose exercises this notebook draws; see the module docstring.
    ``language``: the course's language of the feedback ("en", "fr"), as the release stamps it."""
    global _current
    if language is not None:
        i18n.set_course_language(language)
    settings = {} if salt is not None and pattern is not None else course_settings()
    salt = os.environ.get("ROTKIT_SALT") or salt or settings.get("salt") or variants.DEFAULT_SALT
    pattern = pattern or settings.get("student_id_pattern") or variants.ID_PATTERN
    typed = student_id.strip() if isinstance(student_id, str) else ""
    if os.environ.get("ROTKIT_STUDENT"):
        _current = Identity(os.environ["ROTKIT_STUDENT"], salt, "the grader", typed)
    elif os.environ.get("JUPYTERHUB_USER"):
        _current = Identity(os.environ["JUPYTERHUB_USER"], salt, "your JupyterHub account", typed)
    elif not typed:
        _current = Identity(
            None,
            salt,
            "",
            problem=_(
                "Type your student id between the quotes of STUDENT_ID above and run the "
                "cell again: every exercise has numbers of your own."
            ),
        )
    else:
        try:
            _current = Identity(variants.check_student_id(typed, pattern), salt, "typed", typed)
        except (TypeError, ValueError) as error:
            problem = _("{error}. Check it and run again.").format(error=error)
            _current = Identity(None, salt, "", typed, problem=problem)
    return _current


def current() -> Identity:
    """The identity set by :func:`me` (or found in the environment if it was not called)."""
    return _current if _current is not None else me()


def forget() -> None:
    """Drop the identity (tests; a student who retypes the id just calls :func:`me` again)."""
    global _current
    _current = None
