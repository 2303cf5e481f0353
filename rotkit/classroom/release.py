"""The release step of our own: the course's settings written into the student notebooks.

A student on the course's JupyterHub gets the released notebook alone, without
``nbgrader_config.py``; yet their kernel must draw the same numbers as the grader. So
``make release`` runs nbgrader's ``generate_assignment`` with one more preprocessor,
:class:`StampCourse`, which turns the identity cell's ``me(STUDENT_ID)`` into
``me(STUDENT_ID, salt="…", pattern="…")`` with the values of ``c.RotkitCourse``, plus
``language="…"`` when the course's feedback is not in English (the default) and
``id_source="unix-user"`` when the course takes the id from the Unix account. The salt is
not a secret (the grader recomputes every variant from the student id it trusts).
"""

from __future__ import annotations

import re

from nbconvert.preprocessors import Preprocessor
from nbgrader.converters import GenerateAssignment
from traitlets import Bool
from traitlets.config import Config

from .settings import RotkitCourse

#: The call the identity cell makes, as ``solutions/README.md`` prescribes it.
CALL = re.compile(r"^me\(STUDENT_ID\)\s*$", re.M)


class StampCourse(Preprocessor):
    """Write the course's salt and id pattern (and language) into the ``me(STUDENT_ID)`` call."""

    enabled = Bool(True)  # nbconvert's preprocessors are off unless enabled

    def preprocess_cell(self, cell, resources, index):
        if cell.cell_type == "code" and CALL.search(cell.source):
            course = RotkitCourse(config=self.config)
            call = f"me(STUDENT_ID, salt={course.salt!r}, pattern={course.student_id_pattern!r}"
            if course.language != RotkitCourse.language.default_value:
                call += f", language={course.language!r}"
            if course.student_id_source != "typed":
                call += f", id_source={course.student_id_source!r}"
            call += ")"
            cell.source = CALL.sub(lambda _: call, cell.source)
        return cell, resources


def with_stamp(cfg: Config) -> Config:
    """``cfg`` with :class:`StampCourse` appended to nbgrader's release preprocessors."""
    steps = list(GenerateAssignment.class_traits()["preprocessors"].default())
    out = Config(cfg)
    out.merge(Config({"GenerateAssignment": {"preprocessors": [*steps, StampCourse]}}))
    return out
