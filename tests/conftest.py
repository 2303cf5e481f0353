import os

import pytest
from hypothesis import settings

os.environ.setdefault("MPLBACKEND", "Agg")
# Every kernel the tests start imports this repository's rotkit, whatever the venv has
# installed (an editable install from another checkout would otherwise win).
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.environ["PYTHONPATH"] = os.pathsep.join(
    [ROOT, *(p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p and p != ROOT)]
)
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
    from rotkit.grading import identity

    identity.preview()
    yield
    identity.forget()


@pytest.fixture
def recomputations(monkeypatch):
    """Counts of the draws (``Scenario.draw_params``) and expected answers
    (``Exercise._compute_expected``) computed while the test runs, in a dict the test may
    reset: what a repeated self-check must not do again."""
    from rotkit.grading.exercises import Exercise
    from rotkit.grading.scenario import Scenario

    counts = {"draws": 0, "expected": 0}
    draw, compute = Scenario.draw_params, Exercise._compute_expected

    def counting_draw(self, rng):
        counts["draws"] += 1
        return draw(self, rng)

    def counting_compute(self, p):
        counts["expected"] += 1
        return compute(self, p)

    monkeypatch.setattr(Scenario, "draw_params", counting_draw)
    monkeypatch.setattr(Exercise, "_compute_expected", counting_compute)
    return counts


#: The tests marked ``slow`` (``make test`` runs them, ``make test-fast`` leaves them out), by
#: file name (fnmatch patterns) or ``file::test``: what executes the course's notebooks, starts
#: kernels or other processes to grade, grades a class through the pipeline, needs bubblewrap,
#: PostgreSQL, a browser or Dask; and the sweeps over every exercise and many students' numbers.
#: A new test file of that kind goes here (or its slow tests take ``@pytest.mark.slow``).
SLOW = (
    # notebooks, kernels, class grading, services
    "test_*_notebooks.py", "test_notebooks.py", "test_run_all.py", "test_quaternions_release.py",
    "test_course_rotkit.py", "test_plot_live.py", "test_any_machine.py", "test_browser.py",
    "test_lab_views.py", "test_canary.py", "test_classroom_course.py",
    "test_classroom_cpu_time.py", "test_classroom_fork_server.py", "test_classroom_french.py",
    "test_classroom_grading.py", "test_classroom_interrupted.py", "test_classroom_network.py",
    "test_classroom_postgres.py", "test_classroom_report.py", "test_classroom_widget_stall.py",
    "test_classroom_gradebook_scale.py", "test_dask_grading.py", "test_exchange.py",
    "test_frozen_numbers.py", "test_regrade_diff.py", "test_shared_index.py",
    "test_student_dist.py", "test_classroom_lms.py::test_lms_download_to_upload_files_end_to_end",
    # every exercise, many students' numbers
    "test_*_variants.py", "test_commitments.py", "test_verdict_classmates.py",
    "test_pinned_draws.py", "test_items.py",
)  # fmt: skip


def pytest_itemcollected(item):
    from fnmatch import fnmatch

    name = item.path.name
    if any(fnmatch(name, p) or f"{name}::{item.originalname}" == p for p in SLOW):
        item.add_marker(pytest.mark.slow)


def pytest_addoption(parser):
    parser.addoption(
        "--assignment",
        default="",
        help="only the tests of one assignment (make test ASSIGNMENT=quaternions): those whose "
        "name or parameters name the assignment, one of its notebooks or one of its exercises",
    )


def pytest_collection_modifyitems(config, items):
    assignment = config.getoption("--assignment")
    if not assignment:
        return
    from rotkit.grading import catalog

    if assignment not in catalog.MODULES:
        raise pytest.UsageError(
            f"--assignment: expected one of {', '.join(catalog.MODULES)}, got {assignment!r}"
        )
    words = {assignment, *catalog.assignment_ids(assignment)}
    words |= {catalog.get(i).notebook for i in catalog.assignment_ids(assignment)} - {""}
    kept = [item for item in items if any(word in item.nodeid for word in words)]
    config.hook.pytest_deselected(items=[item for item in items if item not in kept])
    items[:] = kept
