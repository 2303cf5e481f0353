"""Whose notebook this is: the student's id and the course's salt, as the kernel knows them.

The first code cell of every notebook calls :func:`me` with the id the student types
(``STUDENT_ID = "123456"``). Where the identity comes from, first match wins:

1. ``ROTKIT_STUDENT``: set by the grader (``make grade``) to the id of ``submitted/<id>/``;
2. ``JUPYTERHUB_USER``: the student's account on the course's JupyterHub;
3. with ``c.RotkitCourse.student_id_source = "unix-user"`` (a shared server whose students
   submit through nbgrader's exchange, which files each submission under the Unix account
   that made it): the Unix account running the kernel (:func:`getpass.getuser`);
4. the id typed in the notebook, checked against the course's form of an id.

The salt (so that next year's class gets new numbers) comes from ``ROTKIT_SALT`` (the
grader), else the ``salt=`` that the release writes into :func:`me`'s call, else the
``c.RotkitCourse.salt`` of the course's ``nbgrader_config.py``, else
:data:`~rotkit.grading.variants.DEFAULT_SALT`. The course's config is the nearest
``nbgrader_config.py`` above the working directory (the instructor's course folder) over the
ones in Jupyter's config path (``/etc/jupyter/nbgrader_config.py``, where a shared server
configures the exchange for everyone), as nbgrader reads them. None of it
is a secret and none of it is trusted: the grader recomputes every student's numbers itself.

The feedback's language (:mod:`rotkit.grading.i18n`): the ``language=`` that the release
writes into :func:`me`'s call is the course's; ``ROTKIT_LANGUAGE`` (the grader) comes before
it, the student's own ``rotkit.grading.language("fr")`` before both.
"""

from __future__ import annotations

import getpass
import json
import os
from dataclasses import dataclass, replace
from pathlib import Path

from rotkit.grading import i18n, variants
from rotkit.grading.i18n import N_, _, nearest_config

#: Where an identity may come from (``Identity.source``, shown translated).
SOURCES = (N_("the grader"), N_("your JupyterHub account"), N_("typed"))

NOT_ON_LIST = N_(
    "{student} is not on this course's list: check it (a typo gives you someone else's "
    "numbers), then run the cell again."
)
DREW_OTHERWISE = N_(
    "Your rotkit draws other numbers than your course ({exercises}): update it. Your "
    "exercises use the course's numbers."
)
SELF_STUDY = N_(
    "This is a self-study release: it ships the answer key (the self-check computes the "
    "answers in your kernel)."
)


@dataclass(frozen=True)
class Identity:
    """``student``: the id (None: not known yet); ``salt``; ``source``: where the id came
    from; ``typed``: the id typed in the notebook (may differ from ``student`` at grading);
    ``problem``: why there is no id, in words; ``lecture``: a preview with the lecture's
    numbers (:func:`preview`), not a student's variant."""

    student: str | None
    salt: str
    source: str
    typed: str = ""
    problem: str = ""
    lecture: bool = False
    #: lines shown under the identity (translated already): a self-study release, a rotkit
    #: that draws other numbers than the release
    notes: tuple[str, ...] = ()
    #: the exercises whose numbers this kernel's rotkit draws otherwise than the release's
    drew_otherwise: tuple[str, ...] = ()

    def _repr_markdown_(self) -> str:
        text = self._identity_markdown()
        return "\n\n".join([text, *(f"*{note}*" for note in self.notes)])

    def _identity_markdown(self) -> str:
        if self.lecture:
            return _(
                "**Preview with the lecture's numbers**: not a student's variant (an "
                "instructor's view; a student runs me(STUDENT_ID))."
            )
        if self.student is None:
            return _("**No student id yet.** {problem}").format(problem=self.problem)
        return _(
            "Your exercises are drawn for **{student}** ({source}): the numbers in them are yours."
        ).format(student=self.student, source=_(self.source))


_current: Identity | None = None

#: The keys of ``c.RotkitCourse`` that the kernel reads.
KEYS = ("salt", "student_id_pattern", "student_id_source")
#: Where the student id comes from when neither the grader nor JupyterHub gives it.
ID_SOURCES = ("typed", "unix-user")


def _config_files(start: str | os.PathLike | None) -> list[Path]:
    """The ``nbgrader_config.py`` files that apply, lowest priority first: Jupyter's config
    path (last entry first, as Jupyter reads it), then the nearest one at or above ``start``."""
    from jupyter_core.paths import jupyter_config_path

    files = [Path(d, "nbgrader_config.py") for d in reversed(jupyter_config_path())]
    nearest = nearest_config(str(Path(start or os.getcwd()).resolve()))
    found = [*files, Path(nearest) if nearest else None]
    return [p for p in dict.fromkeys(found) if p is not None and p.is_file()]


def course_settings(start: str | os.PathLike | None = None) -> dict:
    """``RotkitCourse`` settings (``salt``, ``student_id_pattern``, ``student_id_source``) of
    the course's ``nbgrader_config.py``: the nearest at or above ``start`` (default: the
    working directory) over those in Jupyter's config path. An unreadable file is skipped."""
    from traitlets.config.loader import PyFileConfigLoader

    found: dict = {}
    for path in _config_files(start):
        try:
            config = PyFileConfigLoader(path.name, path=str(path.parent)).load_config()
        except Exception:  # noqa: BLE001 - a broken or closed file says nothing here
            continue
        section = config.get("RotkitCourse", {})
        found.update({key: section[key] for key in KEYS if key in section})
    return found


def me(
    student_id: str = "",
    *,
    salt: str | None = None,
    pattern: str | None = None,
    language: str | None = None,
    id_source: str | None = None,
) -> Identity:
    """Set (and show) whose exercises this notebook draws; see the module docstring.
    ``salt``, ``pattern`` and ``id_source`` (``"typed"`` or ``"unix-user"``), when given,
    win over the course's config (the release writes them into the call); ``language``: the
    course's language of the feedback ("en", "fr"), as the release stamps it."""
    global _current
    if language is not None:
        i18n.set_course_language(language)
    given = salt is not None and pattern is not None and id_source is not None
    settings = {} if given else course_settings()
    salt = os.environ.get("ROTKIT_SALT") or salt or settings.get("salt") or variants.DEFAULT_SALT
    pattern = pattern or settings.get("student_id_pattern") or variants.ID_PATTERN
    id_source = id_source or settings.get("student_id_source") or "typed"
    typed = student_id.strip() if isinstance(student_id, str) else ""
    if os.environ.get("ROTKIT_STUDENT"):
        _current = Identity(os.environ["ROTKIT_STUDENT"], salt, "the grader", typed)
    elif os.environ.get("JUPYTERHUB_USER"):
        _current = Identity(os.environ["JUPYTERHUB_USER"], salt, "your JupyterHub account", typed)
    elif id_source == "unix-user":
        _current = Identity(getpass.getuser(), salt, "your account on this server", typed)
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
    _current = _with_release(_current)
    return _current


def _with_release(who: Identity) -> Identity:
    """The identity as the release's record sees it (:mod:`rotkit.grading.release_record`):
    at grading, the recorded numbers the grader passed (``ROTKIT_FROZEN``); elsewhere the
    student record beside the notebook, if any: an id off its roster has no numbers, one on
    it gets the recorded numbers (and, key-less, the commitments its self-checks judge by).
    Either way, a rotkit with the key that draws otherwise than the record says so."""
    from rotkit.grading import release_record as rr

    notes: list[str] = []
    if who.source == "the grader":
        given = os.environ.get(rr.FROZEN_ENV)
        if not given:
            return who
        recorded = {i: rr.decode(p) for i, p in json.loads(given).items()}
    else:
        path = rr.find_record()
        rr.use_record(None, None)
        if path is None:
            return who
        record = rr.load_record(path)
        rr.use_record(record, None)  # the practice pool, whoever the student
        if record.get("self_study"):
            notes.append(_(SELF_STUDY))
        if who.student is None:
            return replace(who, notes=tuple(notes))
        entry = rr.roster_entry(record, who.student)
        if entry is None:
            problem = _(NOT_ON_LIST).format(student=repr(who.student))
            return Identity(None, who.salt, "", who.typed, problem=problem, notes=tuple(notes))
        recorded = {i: rr.decode(e["params"]) for i, e in entry.items()}
        rr.use_record(record, entry)
    drew = tuple(rr.differs(recorded, who.student, who.salt))
    rr.freeze(recorded, who.student, who.salt)
    if drew:
        notes.append(_(DREW_OTHERWISE).format(exercises=", ".join(drew[:3])))
    return replace(who, notes=tuple(notes), drew_otherwise=drew)


def preview() -> Identity:
    """Run the notebook with the lecture's numbers instead of a student's (the instructor
    reading the course, the package's own tests). Never used by grading: the grader sets
    the student (``ROTKIT_STUDENT``), which wins over a preview."""
    global _current
    if os.environ.get("ROTKIT_STUDENT"):
        return me()
    _current = Identity(None, variants.DEFAULT_SALT, "lecture", lecture=True)
    return _current


def current() -> Identity:
    """The identity set by :func:`me` (or found in the environment if it was not called)."""
    return _current if _current is not None else me()


def forget() -> None:
    """Drop the identity (tests; a student who retypes the id just calls :func:`me` again)."""
    global _current
    _current = None
