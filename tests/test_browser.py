"""The student's JupyterLab in a real browser.

A private JupyterLab (free loopback port, random token, temporary config and runtime
folders; tests/browser/lab.py) serves a copy of the course; headless Chromium, driven by
Playwright, opens one notebook of each assignment, solution and release, runs all cells as
a student does, and checks what the page shows:

- solution: no error output; formulas typeset by MathJax; at least one figure, the 3D ones
  live canvases (ipympl); the slider's 3D figure, dragged with the mouse, turns (its pixels
  on the page and its view angles in the kernel change); the slider, moved with the
  keyboard, redraws that same canvas and keeps the view; every self-check line green;
- release: the student types their id first; the notebook then says whose numbers its
  exercises use and shows the student's own statements; the only errors are the graded
  cells' AssertionErrors; formulas typeset; an answer typed in as digits on purpose (the
  inverse rotation of the student's own variant) gets a red self-check line that says why.

A full-page screenshot of each is saved in artifacts/screenshots/ (git-ignored). Every wait
is bounded and says what it waited for; the server is stopped, kernels included, even on
failure. Needs Debian's Chromium (/usr/bin/chromium, or $ROTKIT_CHROMIUM) and the
`playwright` Python package (never a downloaded browser): without them the test fails
under CI=true and is skipped otherwise.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import importlib.util
import os
import shutil
import time
import urllib.request
from pathlib import Path

import pytest

from tests.browser import course

pytestmark = pytest.mark.browser

CHROMIUM = os.environ.get("ROTKIT_CHROMIUM", "/usr/bin/chromium")
# What Chromium needs on these machines (as root, no network, no GPU).
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
SCREENSHOTS = course.ROOT / "artifacts" / "screenshots"
VIEWPORT = {"width": 1280, "height": 900}
STDERR = '[data-mime-type="application/vnd.jupyter.stderr"]'  # errors and stderr, in Lab

# ROTKIT_BROWSER_SAMPLE=1: the machinery alone, on tests/browser/sample.py's notebook.
ASSIGNMENTS = (
    ["sample"] if os.environ.get("ROTKIT_BROWSER_SAMPLE") == "1" else course.assignments()
) or ["sample"]


def _missing() -> str | None:
    problems = []
    if importlib.util.find_spec("playwright") is None:
        problems.append(
            "the Python package playwright is not installed (it is pinned in environment.txt;"
            " `make test` installs it)"
        )
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        problems.append(
            f"no Chromium at {CHROMIUM} (install Debian's: `apt-get install -y chromium`,"
            " as .ci/run does; or set ROTKIT_CHROMIUM)"
        )
    return "; ".join(problems) or None


@pytest.fixture(scope="module")
def course_copy(tmp_path_factory) -> Path:
    """A copy of the course (or of a sample notebook if it has none yet): the browser runs
    and edits notebooks, and must not touch the repository's."""
    root = tmp_path_factory.mktemp("course")
    # nbgrader's server extensions (Validate) read the course's config from the root.
    shutil.copy(course.ROOT / "nbgrader_config.py", root / "nbgrader_config.py")
    if ASSIGNMENTS == ["sample"]:
        from tests.browser import sample

        sample.write(root)
        return root
    for folder in ("solutions", "notebooks"):
        for assignment in ASSIGNMENTS:
            source = course.ROOT / folder / assignment
            if source.is_dir():
                shutil.copytree(
                    source,
                    root / folder / assignment,
                    ignore=shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__"),
                )
    return root


@pytest.fixture(scope="module")
def lab(course_copy, tmp_path_factory):
    missing = _missing()
    if missing:
        message = f"browser test not run: {missing}"
        if os.environ.get("CI") == "true":
            pytest.fail(message + " (CI=true: the browser test is required in CI)")
        pytest.skip(message)
    from tests.browser.lab import jupyterlab

    # Choosing the notebooks imports rotkit.grading (SymPy): done while the server starts.
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        picks = pool.submit(lambda: {a: course.pick(a, course_copy) for a in ASSIGNMENTS})
        with jupyterlab(course_copy, tmp_path_factory.mktemp("jupyter-home")) as server:
            server.picks = picks.result(timeout=120)
            yield server


@pytest.fixture(scope="module")
def browser(lab, tmp_path_factory):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        context = playwright.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("chromium-profile")),  # a fresh --user-data-dir
            executable_path=CHROMIUM,
            headless=True,
            args=CHROMIUM_ARGS,
            viewport=VIEWPORT,
            timeout=60_000,
        )
        try:
            yield context
        finally:
            context.close()


@pytest.fixture(scope="module")
def tab(lab, browser):
    """One JupyterLab tab for the module: each test opens its notebook in it and closes it."""
    from tests.browser.page import Student

    page = browser.new_page()
    page.set_default_timeout(30_000)
    try:
        yield Student(page, lab)
    finally:
        with contextlib.suppress(Exception):
            page.close()


@pytest.fixture
def student(lab, tab):
    try:
        yield tab
    finally:
        tab.close()
        _stop_kernels(lab)


def _stop_kernels(lab) -> None:
    with contextlib.suppress(Exception):
        for session in lab.api("api/sessions"):
            request = urllib.request.Request(
                f"{lab.url}/api/sessions/{session['id']}",
                method="DELETE",
                headers={"Authorization": f"token {lab.token}"},
            )
            urllib.request.urlopen(request, timeout=10).close()


def _screenshot(student, pick_path: Path, kind: str) -> Path:
    name = f"{pick_path.parent.name}-{pick_path.stem}-{kind}.png"
    path = SCREENSHOTS / name
    with contextlib.suppress(Exception):  # a failing screenshot must not hide the failure
        student.screenshot(path)
    return path


def _type_id(student, path: Path) -> None:
    """The student types their id into the identity cell (every course notebook has one)."""
    index = course.identity_cell(course._read(course.ROOT / path))
    assert index is not None, f"{path}: no identity cell (me(STUDENT_ID)) to type the id into"
    student.type_student_id(index, course.STUDENT)


def _cells_with(student, locator_css: str) -> list[int]:
    return student.page.evaluate(
        """([sel, css]) => Array.from(document.querySelectorAll(sel + ' .jp-Notebook .jp-Cell'))
            .map((c, i) => c.querySelector(css) ? i : -1).filter(i => i >= 0)""",
        [student.panel_selector(), locator_css],
    )


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_solution_notebook_in_the_browser(assignment, lab, student):
    pick = lab.picks[assignment]
    start = time.monotonic()
    try:
        student.open(pick.solution.as_posix())
        _type_id(student, pick.solution)
        ran_through = student.run_all()
        student.wait_rendered()

        errors = student.error_outputs()
        assert not errors, (
            f"{pick.solution}: error output on the page after Run All, in cells "
            f"{_cells_with(student, STDERR)}:\n" + "\n---\n".join(e[:1500] for e in errors)
        )
        assert ran_through, f"{pick.solution}: Run All stopped before the end"
        counts = student.execution_counts()
        assert None not in counts, f"{pick.solution}: cells never ran: {counts}"

        assert student.math_count() > 0, f"{pick.solution}: no formula typeset by MathJax"
        assert not student.math_errors(), (
            f"{pick.solution}: MathJax could not typeset: {student.math_errors()}"
        )

        figures, canvases = student.figures(), student.canvases()
        assert figures.count() + canvases.count() > 0, f"{pick.solution}: no figure at all"
        sizes = figures.evaluate_all("els => els.map(e => [e.naturalWidth, e.naturalHeight])")
        assert all(w > 0 and h > 0 for w, h in sizes), f"{pick.solution}: broken figures {sizes}"
        assert canvases.count() > 0, (
            f"{pick.solution}: no live canvas on the page: the 3D figures are static images "
            "(the set-up cell's rp.lab_figures() selects ipympl in JupyterLab)"
        )

        lines = student.page.locator(f"{student.panel_selector()} [data-rotkit-code]")
        codes = lines.evaluate_all("els => els.map(e => e.dataset.rotkitCode + ': ' + e.innerText)")
        assert all(c.startswith("ok:") for c in codes), (
            f"{pick.solution}: self-check lines not all ✓ in the solution: {codes}"
        )

        sliders = student.slider_cells()
        assert pick.solution_has_slider, f"no notebook of {assignment} has a slider"
        assert sliders, f"{pick.solution}: the slider's code ran but no slider is on the page"
        _turn_and_slide(student, pick.solution, sliders[0])
    finally:
        shot = _screenshot(student, pick.solution, "solution")
        print(f"{pick.solution}: {time.monotonic() - start:.1f} s {student.timings}; {shot}")


# The views of the live figures, asked of the kernel: per figure (rp.live_figures(), in the
# order shown), per 3D axes [title, elev, azim, roll].
VIEWS = (
    "print(__import__('json').dumps([[[ax.get_title(), ax.elev, ax.azim, ax.roll]"
    " for ax in f.axes if ax.name == '3d']"
    " for f in __import__('rotkit.plot', fromlist=['plot']).live_figures()]))"
)


def _views(student, what: str) -> list:
    import json

    return json.loads(student.kernel_output(VIEWS, f"the kernel to tell the views {what}"))


# ipympl sends mouse moves at most every 33 ms (its pan_zoom_throttle), the last one of a
# drag up to 33 ms after the mouse stopped: the views are read until two answers, at least
# this far apart, agree.
SETTLE = 0.1


def _settled_views(student, what: str, timeout: float = 10.0) -> list:
    deadline = time.monotonic() + timeout
    last = _views(student, what)
    while True:
        time.sleep(SETTLE)
        now = _views(student, what)
        if now == last:
            return now
        assert time.monotonic() < deadline, (
            f"the views {what} were still changing after {timeout:.0f} s: {last} → {now}"
        )
        last = now


def _angles(view) -> list:
    return [axes[1:] for axes in view]


def _turn_and_slide(student, path: Path, cell: int) -> None:
    """The student turns the slider's 3D figure with the mouse, then moves the slider: the
    drag changes the figure's view (on the page and in the kernel); the slider redraws the
    same canvas and keeps the view the student turned it to."""
    from tests.browser.page import LIVE_CANVAS  # Playwright: imported once the test runs

    assert student.cell(cell).locator(LIVE_CANVAS).count() == 1, (
        f"{path}: the slider of cell {cell} has no live canvas (a static image is redrawn)"
    )
    start = _views(student, "before the drag")
    before, dragged = student.drag_canvas(cell)
    assert before != dragged, f"{path}: the canvas of cell {cell} did not change when dragged"
    turned = _settled_views(student, "after the drag")
    changed = [k for k, (a, b) in enumerate(zip(start, turned, strict=True)) if a != b]
    assert len(turned) == len(start) and len(changed) == 1, (
        f"{path}: dragging across cell {cell} should turn one figure's view; views before "
        f"{start}, after {turned}"
    )
    (k,) = changed
    assert _angles(turned[k]) != _angles(start[k]), f"{path}: the drag left the angles alone"

    value_before, value_after, _, _ = student.move_slider(cell)
    assert value_before != value_after, (
        f"{path}: the slider did not move ({value_before} → {value_after})"
    )
    student.wait_idle(f"moving the slider of cell {cell}", timeout=30.0)
    slid = _settled_views(student, "after the slider moved")
    assert len(slid) == len(turned), f"{path}: the slider made a new figure: {turned} → {slid}"
    assert _angles(slid[k]) == _angles(turned[k]), (
        f"{path}: moving the slider reset the view the student turned to: "
        f"{_angles(turned[k])} → {_angles(slid[k])}"
    )


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_released_notebook_answers_a_wrong_answer(assignment, lab, student):
    pick = lab.picks[assignment]
    assert pick.release is not None, f"no released notebook in notebooks/{assignment}/"
    assert pick.wrong is not None, (
        f'no released notebook of {assignment} has a self-check `check("id", name)` of a '
        "matrix or quaternion exercise after an answer cell assigning `name`"
    )
    wrong = pick.wrong
    start = time.monotonic()
    try:
        student.open(pick.release.as_posix())
        _type_id(student, pick.release)
        student.run_all()  # the answers are blank: the graded cells fail, Run All goes on
        student.wait_rendered()
        own = student.page.locator(f"{student.panel_selector()} .jp-RenderedMarkdown")
        shown = " ".join(own.all_inner_texts())
        assert f"drawn for {course.STUDENT}" in shown and "Your numbers" in shown, (
            f"{pick.release}: after typing the id, the notebook does not say whose numbers "
            "these are, or shows no statement with the student's own numbers"
        )

        failing = _cells_with(student, STDERR)
        texts = student.error_outputs()
        unexpected = [i for i in failing if i not in pick.graded]
        assert not unexpected, (
            f"{pick.release}: error output outside the graded cells, in cells {unexpected}:\n"
            + "\n---\n".join(t[:1500] for t in texts)
        )
        assert all("AssertionError" in t for t in texts), (
            f"{pick.release}: a graded cell failed otherwise than by AssertionError:\n"
            + "\n---\n".join(t[:1500] for t in texts)
        )
        assert student.math_count() > 0, f"{pick.release}: no formula typeset by MathJax"
        # nbgrader's Lab extension for students: the notebook's Validate button.
        assert student.toolbar_button("Validate").count() == 1, (
            f"{pick.release}: no Validate button (nbgrader's Lab extension) on the toolbar"
        )

        # The student types the inverse rotation into the answer cell and runs it and the
        # self-check below it.
        student.run_cells_before(wrong.answer_cell, skip=set(pick.graded))
        student.type_answer(wrong.answer_cell, wrong.text)
        student.run_cell_and_next(wrong.answer_cell)
        student.run_cell_and_next(wrong.check_cell)
        lines = student.feedback_lines(wrong.check_cell)
        assert len(lines) == 1, (
            f"{pick.release}: expected one self-check line in cell {wrong.check_cell} after "
            f"typing `{wrong.text}` into cell {wrong.answer_cell}; the page shows {lines}"
        )
        line = lines[0]
        assert line["code"] == wrong.code and wrong.words in line["text"], (
            f"{pick.release}: {wrong.exercise} answered with typed digits should be refused "
            f"{wrong.code!r} in words ({wrong.words!r}); the page shows {line}"
        )
        assert line["text"].startswith("✗"), f"{pick.release}: not marked ✗: {line['text']!r}"
        assert line["colour"] == "rgb(207, 34, 46)", f"not shown in red: {line['colour']}"
        student.cell(wrong.check_cell).scroll_into_view_if_needed()
    finally:
        shot = _screenshot(student, pick.release, "release")
        print(f"{pick.release}: {time.monotonic() - start:.1f} s {student.timings}; {shot}")


# --- a frame the student turns with the mouse ------------------------------------------------

FRAME_NOTEBOOK = Path("notebooks/rotations/02-successive-rotations.ipynb")
FRAME_EXERCISE, FRAME_NAME = "ex3_3_turn_frame", "frame"


def _frame_state(student, what: str) -> dict:
    import json

    from tests.browser.frame import STATE

    return json.loads(student.kernel_output(STATE.format(name=FRAME_NAME), what))


def _settled_frame(student, what: str, timeout: float = 10.0) -> dict:
    deadline = time.monotonic() + timeout
    last = _frame_state(student, what)
    while True:
        time.sleep(SETTLE)
        now = _frame_state(student, what)
        if now["R"] == last["R"]:
            return now
        assert time.monotonic() < deadline, f"the frame {what} was still turning"
        last = now


def _drag_once(student, canvas, state: dict, p0, p1) -> dict:
    """One drag from the sphere point p0 to p1; the frame's state once the kernel has
    turned it (a drag is made again, once, if the kernel saw none of it)."""
    from tests.browser import frame as plan

    mouse = student.page.mouse
    for _attempt in range(2):
        box = canvas.bounding_box()
        assert box, "the frame's canvas has no box on the page"
        x0, y0 = plan.on_page(state, box, plan.pixel(state, p0))
        x1, y1 = plan.on_page(state, box, plan.pixel(state, p1))
        mouse.move(x0, y0)
        mouse.down()
        mouse.move(x1, y1, steps=8)
        time.sleep(0.1)  # ipympl's last throttled move reaches the kernel
        mouse.up()
        time.sleep(0.4)  # the next press is no double click
        now = _settled_frame(student, "after a drag")
        if now["R"] != state["R"]:
            return now
    return now


def _turn_by_hand(student, cell: int, target, what: str, rounds: int = 6) -> float:
    """Drag the frame of cell ``cell`` with the mouse until it is within 0.5° of
    ``target``, reading its orientation back from the kernel after each round (a hand looks
    and corrects); returns the angle left (radians)."""
    import math

    from tests.browser import frame as plan
    from tests.browser.page import LIVE_CANVAS

    canvas = student.cell(cell).locator(LIVE_CANVAS).first
    canvas.scroll_into_view_if_needed()
    state = _settled_frame(student, f"before turning it to {what}")
    for _round in range(rounds):
        left = plan.angle_between(state["R"], target)
        if left < math.radians(0.5):
            return left
        for p0, p1 in plan.plan(state, target):
            state = _drag_once(student, canvas, state, p0, p1)
    return plan.angle_between(state["R"], target)


def test_the_student_turns_the_frame_by_hand(lab, student):
    """In the released rotations/02: the student turns the frame of the body-axes exercise
    with the mouse to their answer, and the self-check passes; then to the same turns about
    fixed axes, and the self-check names that mistake."""
    import math

    import numpy as np

    from rotkit.elementary import rotation_from_factors
    from rotkit.grading import get

    nb = course._read(course.ROOT / FRAME_NOTEBOOK)
    ids = [c.get("id") for c in nb.cells]
    answer, check = ids.index("turn-frame-answer"), ids.index("turn-frame-check")
    assert f'check("{FRAME_EXERCISE}", {FRAME_NAME})' in nb.cells[check].source
    exercise = get(FRAME_EXERCISE)
    p = course._variant(exercise)
    right = np.asarray(exercise.expected_for(p))
    turns = [(p["first"], p["alpha"]), (p["second"], p["beta"]), (p["third"], p["gamma"])]
    fixed = rotation_from_factors(turns, "fixed")
    start = time.monotonic()
    try:
        student.open(FRAME_NOTEBOOK.as_posix())
        _type_id(student, FRAME_NOTEBOOK)
        student.run_all()  # the graded cells fail, blank
        # Run All runs every cell (graded cells are tagged raises-exception), but Lab clears
        # the "*" of the queued cells after the first failure, so the wait above may end
        # before the kernel is done: run what has not run yet
        student.run_cells_before(check, skip=course.graded_cells(nb))
        assert student.cell(answer).locator(".jupyter-matplotlib-canvas-div canvas").count(), (
            f"{FRAME_NOTEBOOK}: the frame of cell {answer} is no live canvas; the cell shows "
            + student.cell(answer).inner_text()[:1500]
        )
        ax_view = _views(student, "before turning the frame")

        for target, code, words, what in (
            (right, "ok", "Correct", "the right orientation"),
            (fixed, "wrong_order", "fixed axes", "the fixed-axes product"),
        ):
            left = _turn_by_hand(student, answer, target, what)
            assert left < math.radians(1.5), (
                f"the mouse did not turn the frame to {what}: {math.degrees(left):.2f}° left"
            )
            student.run_cell_and_next(check)
            lines = student.feedback_lines(check)
            assert len(lines) == 1, f"one self-check line expected in cell {check}: {lines}"
            assert lines[0]["code"] == code and words in lines[0]["text"], (
                f"turned to {what}, the self-check should say {code!r} ({words!r}): {lines[0]}"
            )
        assert _views(student, "after turning the frame") == ax_view, (
            "turning the frame moved a camera: the mouse must turn the body, not the view"
        )
    finally:
        shot = _screenshot(student, FRAME_NOTEBOOK, "frame")
        print(f"{FRAME_NOTEBOOK} (frame): {time.monotonic() - start:.1f} s; {shot}")
