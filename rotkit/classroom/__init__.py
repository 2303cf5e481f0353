"""rotkit.classroom: grade a whole class on nbgrader's machinery, fast, lossless, unforgeable.

``python -m rotkit.classroom grade`` (``make grade``) autogrades every submission in
``submitted/<student>/<assignment>/`` in parallel sandboxed kernels, recomputes every verdict in
the grader's own process from the answers the cells published, writes nbgrader's gradebook
(SQLite or PostgreSQL) from one writer, the feedback HTML per student, ``grades.csv`` and a
summary. See README.md beside this file for the design.
"""

import sys

# jsonschema (which nbformat and nbgrader import) imports rfc3987_syntax when it is installed
# (jupyter-events requires jsonschema[format-nongpl]), which compiles a Lark grammar as it is
# imported: 1.9 s of CPU in every grader process (the run's, each worker's), only to check
# the "iri" string format, which no schema the grader validates uses (nbformat's, nbgrader's
# cell metadata). Left out of the grader's processes; jsonschema then has no "iri" check.
sys.modules.setdefault("rfc3987_syntax", None)

from .pipeline import Options, format_summary, grade  # noqa: E402

__all__ = ["Options", "format_summary", "grade"]
