import os

import pytest
from hypothesis import settings

os.environ.setdefault("MPLBACKEND", "Agg")
# The tests read the feedback in English, whatever language the course's nbgrader_config.py
# sets for the class (tests/test_i18n.py switches it where it tests the switching).
os.environ["ROTKIT_LANGUAGE"] = "en"

# No per-example deadline: on a loaded 2-core CI machine a slow example is not a failure.
# A failing example is printed with its reproduction blob.
settings.register_profile("course", deadline=None, print_blob=True)
settings.load_profile("course")


@pytest.fixture
def lecture_numbers():
    """Run with the lecture's numbers, the worked example of the text (a preview, as an
    instructor reading the course would): for the tests of the checks themselves;
    tests/test_variants.py checks the students' own numbers."""
    from rotkit.grading import student

    student.preview()
    yield
    student.forget()
