"""nbgrader configuration of the course (the course directory is this repository).

Layout: source notebooks (with solutions and hidden tests) in solutions/<assignment>/,
the student release in notebooks/<assignment>/, submissions in submitted/<student>/<assignment>/.
"""

c = get_config()  # noqa: F821 (provided by nbgrader when it loads this file)

c.CourseDirectory.root = "."
c.CourseDirectory.source_directory = "solutions"
c.CourseDirectory.release_directory = "notebooks"
c.CourseDirectory.submitted_directory = "submitted"
c.CourseDirectory.autograded_directory = "autograded"
c.CourseDirectory.feedback_directory = "feedback"

# Released notebooks are committed clean: no outputs, no execution counts.
c.ClearOutput.enabled = True

# In the release an answer region becomes this comment alone, without nbgrader's default
# `raise NotImplementedError()`: every answer cell assigns a placeholder (`R_a = None`, or
# `return None` in a function) before its region, so a blank notebook still runs to the end,
# its self-checks say "no answer yet", and only the graded cells fail.
c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE"}
c.ClearSolutions.text_stub = "YOUR ANSWER HERE"

# Limits of a grading run (rotkit.classroom): a cell may run 30 s, a whole notebook 900 s;
# past that the kernel is interrupted (then killed) and the rest of the notebook still counts.
c.ExecutePreprocessor.timeout = 30
c.StudentExecute.notebook_timeout = 900

# Per-student variants (rotkit.grading.variants): every exercise's numbers are drawn from
# (salt, exercise id, student id). A new class gets a new salt; keep it for the whole term,
# since changing it changes every student's numbers. `make release` writes both values into
# the notebooks' identity cell, so a student's kernel draws what the grader draws.
c.RotkitCourse.salt = "epfl-rotations-2026"
# The form of a student id typed in a notebook: the 6-digit SCIPER number of EPFL.
c.RotkitCourse.student_id_pattern = r"\d{6}"
