"""The course's own settings in ``nbgrader_config.py``: ``c.RotkitCourse.…``."""

from __future__ import annotations

from traitlets import Unicode
from traitlets.config import Configurable

from rotkit.grading import variants


class RotkitCourse(Configurable):
    """The course's own settings in ``nbgrader_config.py`` (``c.RotkitCourse.…``); the
    student's kernel reads the same keys (:func:`rotkit.grading.student.course_settings`)."""

    salt = Unicode(
        variants.DEFAULT_SALT,
        help="mixed into every student's seed: a new salt gives a class new numbers",
    ).tag(config=True)
    student_id_pattern = Unicode(
        variants.ID_PATTERN, help="the form of a student id (a regular expression)"
    ).tag(config=True)
