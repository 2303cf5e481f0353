"""The course's own settings in ``nbgrader_config.py``: ``c.RotkitCourse.…``."""

from __future__ import annotations

from traitlets import Bool, Dict, Enum, Unicode
from traitlets.config import Configurable

from rotkit.grading import i18n, identity, variants


class RotkitCourse(Configurable):
    """The course's own settings in ``nbgrader_config.py`` (``c.RotkitCourse.…``); the
    student's kernel reads the same keys (:func:`rotkit.grading.identity.course_settings`)."""

    salt = Unicode(
        variants.DEFAULT_SALT,
        help="mixed into every student's seed: a new salt gives a class new numbers",
    ).tag(config=True)
    student_id_pattern = Unicode(
        variants.ID_PATTERN, help="the form of a student id (a regular expression)"
    ).tag(config=True)
    language = Enum(
        list(i18n.LANGUAGES),
        default_value=i18n.SOURCE,
        help="the language of the feedback (rotkit.grading's messages): 'en' (the language "
        "of the notebooks' text) or 'fr'; a student may choose otherwise with "
        "rotkit.grading.language(...)",
    ).tag(config=True)
    student_id_source = Enum(
        list(identity.ID_SOURCES),
        "typed",
        help="where a student's kernel takes the student id from when neither the grader "
        "(ROTKIT_STUDENT) nor JupyterHub (JUPYTERHUB_USER) gives it: 'typed', the id typed in "
        "the notebook; 'unix-user', the Unix account running the kernel (a shared server "
        "whose students submit through nbgrader's exchange, which files each submission "
        "under that account)",
    ).tag(config=True)
    self_study_release = Bool(
        False,
        help="make student-dist ships the answer key (a deliberate self-study release: the "
        "self-check computes the answers in the student's kernel); every notebook then says "
        "so at its identity cell",
    ).tag(config=True)
    fork_server = Bool(
        True,
        help="as root with bubblewrap, each worker slot starts its kernels from a template "
        "started once (the interpreter and the imports paid once per slot, not per notebook; "
        "rotkit.classroom.sandbox.fork_server); False: a new sandbox and interpreter for each "
        "notebook. The environment variable ROTKIT_FORK_SERVER=0 or 1 overrides it",
    ).tag(config=True)
    kernel_env = Dict(
        {},
        help="variables set in every student kernel's environment (e.g. "
        "{'OPENBLAS_CORETYPE': 'Haswell'} where this machine's OpenBLAS detects a broken "
        "kernel), over those the grader passes on "
        "(rotkit.classroom.sandbox.cmdline.NUMERIC_ENV); no grade depends on them: nothing "
        "the kernel computes is compared with the grader's numbers to the last bit",
    ).tag(config=True)
