"""rotkit.classroom: grade a whole class on nbgrader's machinery, fast, lossless, unforgeable.

``python -m rotkit.classroom grade`` (``make grade``) autogrades every submission in
``submitted/<student>/<assignment>/`` in parallel sandboxed kernels, recomputes every verdict in
the grader's own process from the answers the cells published, writes nbgrader's gradebook
(SQLite or PostgreSQL) from one writer, the feedback HTML per student, ``grades.csv`` and a
summary. See README.md beside this file for the design.
"""

from .pipeline import Options, format_summary, grade

__all__ = ["Options", "format_summary", "grade"]
