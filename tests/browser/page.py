"""Playwright helpers that use a JupyterLab notebook as a student does: open it, run it,
move a slider, type an answer, read what the page shows.

Every wait is bounded and raises :class:`WaitError` naming what it waited for, with what
the page showed meanwhile (JavaScript errors, the kernel's state).

JupyterLab is started with ``expose_app_in_browser`` (see :mod:`tests.browser.lab`), so
``window.jupyterapp`` is there to run commands and read the kernel's state, as JupyterLab's
own UI tests do; every assertion is on the rendered page.
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path

from playwright.sync_api import Error as PlaywrightError
from playwright.sync_api import Page

# Budgets, in seconds.
LOAD_TIMEOUT = 60.0  # JupyterLab's page, the notebook and its kernel ready
RUN_TIMEOUT = 90.0  # "Run all" of one notebook (the course asks < 15 s outside the browser)
CELL_TIMEOUT = 30.0  # one cell, a widget's redraw, a self-check's line

# A live figure's canvas (ipympl): the one it paints the kernel's image on (another canvas
# above it takes the mouse).
LIVE_CANVAS = ".jupyter-matplotlib-canvas-div canvas:first-child"
# What the first figure of a cell element shows, in JS: a live canvas's pixels, else an
# image's src; false while nothing is painted yet.
_FIGURE_PIXELS = """((el) => {
    const canvas = el.querySelector('.jupyter-matplotlib-canvas-div canvas');
    if (canvas) {
        if (!canvas.width || !canvas.height) return false;
        const pixels = canvas.toDataURL();
        const blank = document.createElement('canvas');
        blank.width = canvas.width; blank.height = canvas.height;
        return pixels !== blank.toDataURL() ? pixels : false;
    }
    const img = el.querySelector('.jp-OutputArea-output img');
    return img && img.complete && img.naturalWidth > 0 ? img.src : false;
})"""

# The current notebook panel, and one of its cells, in JS.
_PANEL = "window.jupyterapp.shell.currentWidget"
_CELLS = f"{_PANEL}.content.widgets"


class WaitError(AssertionError):
    """A bounded wait ran out; the message says what was waited for."""


class Student:
    """A Playwright page on a private JupyterLab, with the actions of a student."""

    def __init__(self, page: Page, lab):
        self.page = page
        self.lab = lab
        self.js_errors: list[str] = []
        self.timings: dict[str, float] = {}  # seconds per step, for the test's report
        page.on("pageerror", lambda error: self.js_errors.append(str(error)))

    # waiting ----------------------------------------------------------------------------

    def _context(self) -> str:
        notes = []
        with contextlib.suppress(Exception):
            notes.append(f"kernel: {self.kernel_status()}")
        if self.js_errors:
            notes.append("JavaScript errors on the page: " + " | ".join(self.js_errors[-5:]))
        notes.append(f"JupyterLab's log, last lines:\n{self.lab.log_tail(15)}")
        return "\n".join(notes)

    def wait_for(self, what: str, expression: str, arg=None, timeout: float = CELL_TIMEOUT):
        """Wait until the JS ``expression`` (a function of ``arg``) is truthy; its value."""
        try:
            handle = self.page.wait_for_function(expression, arg=arg, timeout=timeout * 1000)
        except PlaywrightError as error:
            raise WaitError(
                f"Waited {timeout:.0f} s for {what}; it did not happen.\n"
                f"({type(error).__name__}: {str(error).splitlines()[0]})\n{self._context()}"
            ) from None
        return handle.json_value()

    def js(self, what: str, expression: str, arg=None, timeout: float = CELL_TIMEOUT):
        """Evaluate ``expression`` (may return a promise), bounded by ``timeout``."""
        bounded = (
            "async ([arg, ms]) => { let timer; const result = await Promise.race(["
            f"  Promise.resolve(({expression})(arg)),"
            "  new Promise((_, reject) => { timer = setTimeout("
            "    () => reject(new Error('timed out')), ms); }),"
            "]); clearTimeout(timer); return result; }"
        )
        try:
            return self.page.evaluate(bounded, [arg, timeout * 1000])
        except PlaywrightError as error:
            raise WaitError(
                f"Waited {timeout:.0f} s for {what}; it did not finish.\n"
                f"({str(error).splitlines()[0]})\n{self._context()}"
            ) from None

    # the notebook -----------------------------------------------------------------------

    def kernel_status(self) -> str:
        return self.page.evaluate(
            f"() => {{ const s = {_PANEL} && {_PANEL}.sessionContext;"
            " return s && s.session && s.session.kernel ? s.session.kernel.status : 'none'; }"
        )

    @contextlib.contextmanager
    def timed(self, step: str):
        start = time.monotonic()
        try:
            yield
        finally:
            self.timings[step] = round(time.monotonic() - start, 1)

    def open(self, relpath: str) -> None:
        """Open the notebook at ``relpath`` (under the server's root) and wait until its
        kernel is idle; hide the side panels, as for reading."""
        with self.timed("open"):
            self._open(relpath)

    def start(self) -> None:
        """Load JupyterLab in the page (a clean workspace) and wait until it has started."""
        self.page.goto(self.lab.address("lab?reset"), timeout=LOAD_TIMEOUT * 1000)
        self.wait_for(
            "JupyterLab's page to start (window.jupyterapp restored)",
            "() => window.jupyterapp && window.jupyterapp.started"
            " && window.jupyterapp.shell && document.querySelector('#jp-main-dock-panel')",
            timeout=LOAD_TIMEOUT,
        )
        self.js("JupyterLab to restore its layout", "() => window.jupyterapp.restored")
        self.loaded = True
        self.close()  # the Launcher a clean workspace opens

    def _open(self, relpath: str) -> None:
        if not getattr(self, "loaded", False):
            self.start()
        # File > Open, by its command (the file browser's double click runs the same one).
        self.js(
            f"JupyterLab to open {relpath}",
            "(path) => { window.jupyterapp.commands.execute('docmanager:open', {path});"
            " return true; }",
            arg=relpath,
        )
        self.wait_for(
            f"JupyterLab to show {relpath} with an idle kernel",
            """(path) => {
                const app = window.jupyterapp;
                const w = app && app.shell.currentWidget;
                if (!w || !w.context || w.context.path !== path || !w.content) return false;
                const k = w.sessionContext.session && w.sessionContext.session.kernel;
                return k && k.status === 'idle' && w.content.widgets.length > 0;
            }""",
            arg=relpath,
            timeout=LOAD_TIMEOUT,
        )
        self.page.evaluate(
            "() => { window.jupyterapp.shell.collapseLeft();"
            " window.jupyterapp.shell.collapseRight(); }"
        )

    def close(self) -> None:
        """Close every open document without saving, shutting its kernel down, so the next
        test starts from an empty Lab; if the page no longer answers, reload it next time."""
        try:
            self.js(
                "the open notebooks to close",
                """async () => {
                    const app = window.jupyterapp;
                    for (const w of Array.from(app.shell.widgets('main'))) {
                        if (w.context) w.context.model.dirty = false;  // no "Save?" dialog
                        if (w.sessionContext) await w.sessionContext.shutdown();
                        w.dispose();
                    }
                    return true;
                }""",
                timeout=15.0,
            )
        except Exception:  # noqa: BLE001 - the test's own failure is what matters
            self.loaded = False
        self.js_errors.clear()
        self.timings = {}

    def panel_selector(self) -> str:
        """A CSS selector of the open notebook's panel."""
        return "#" + self.page.evaluate(f"() => {_PANEL}.id")

    def cells(self):
        return self.page.locator(f"{self.panel_selector()} .jp-Notebook .jp-Cell")

    def cell(self, index: int):
        return self.cells().nth(index)

    def wait_idle(self, what: str, timeout: float = RUN_TIMEOUT) -> None:
        """Wait until the kernel is idle and no cell is queued or running ("[*]")."""
        self.wait_for(
            f"the kernel to go idle with no cell left running after {what}",
            f"""() => {{
                const w = {_PANEL};
                const k = w.sessionContext.session && w.sessionContext.session.kernel;
                if (!k || k.status !== 'idle') return false;
                if (w.content.widgets.some(
                    c => c.model.type === 'code' && c.model.executionState === 'running'))
                    return false;
                const prompts = w.node.querySelectorAll('.jp-InputPrompt');
                return !Array.from(prompts).some(p => p.textContent.includes('*'));
            }}""",
            timeout=timeout,
        )

    def run_all(self, timeout: float = RUN_TIMEOUT) -> bool:
        """Run > Run All Cells; wait for the kernel to go idle. True if no cell failed
        (JupyterLab stops at the first error, as for the student)."""
        with self.timed("run all"):
            return self._run_all(timeout)

    def _run_all(self, timeout: float) -> bool:
        ok = self.js(
            "Run All Cells",
            "() => window.jupyterapp.commands.execute('notebook:run-all-cells')",
            timeout=timeout,
        )
        self.wait_idle("Run All Cells", timeout=timeout)
        return bool(ok)

    def run_cells_before(self, index: int, skip: set[int], timeout: float = RUN_TIMEOUT) -> None:
        """Run, in order, each code cell above ``index`` that has not run yet, except those
        in ``skip`` (e.g. graded cells, which fail while the answers are blank)."""
        self.js(
            f"the cells above cell {index} to run",
            f"""async ([stop, skip]) => {{
                const w = {_PANEL};
                const cells = w.content.widgets;
                for (let i = 0; i < stop; i++) {{
                    const c = cells[i];
                    if (c.model.type !== 'code' || skip.includes(i)) continue;
                    if (c.model.executionCount !== null) continue;
                    w.content.activeCellIndex = i;
                    await window.jupyterapp.commands.execute('notebook:run-cell');
                }}
                return true;
            }}""",
            arg=[index, sorted(skip)],
            timeout=timeout,
        )
        self.wait_idle(f"running the cells above cell {index}", timeout=timeout)

    def execution_counts(self) -> list:
        return self.page.evaluate(
            f"() => {_CELLS}.map(c => c.model.type === 'code' ? c.model.executionCount : '-')"
        )

    # what the page shows ----------------------------------------------------------------

    def outputs_of(self, mime: str):
        return self.page.locator(
            f'{self.panel_selector()} .jp-OutputArea-output[data-mime-type="{mime}"]'
        )

    def error_outputs(self) -> list[str]:
        """The text of every error or stderr output on the page (JupyterLab renders both
        with the stderr MIME type)."""
        return self.outputs_of("application/vnd.jupyter.stderr").all_inner_texts()

    def math_count(self) -> int:
        """MathJax-rendered formulas (Markdown cells and LaTeX outputs)."""
        return self.page.locator(f"{self.panel_selector()} mjx-container").count()

    def math_errors(self) -> list[str]:
        """Formulas MathJax could not typeset (shown in red to the student)."""
        return self.page.locator(f"{self.panel_selector()} mjx-merror").all_inner_texts()

    def figures(self):
        """The figures shown as images (2D figures; every figure under the inline backend)."""
        return self.page.locator(f"{self.panel_selector()} .jp-OutputArea-output img")

    def canvases(self):
        """The figures shown as live canvases (ipympl: the 3D figures in JupyterLab)."""
        return self.page.locator(f"{self.panel_selector()} {LIVE_CANVAS}")

    def wait_rendered(self) -> None:
        """Wait until typesetting is done: no Markdown cell left unrendered and MathJax
        idle (no formula still in its raw TeX form)."""
        self.wait_for(
            "MathJax to finish typesetting the page",
            """(sel) => {
                const root = document.querySelector(sel);
                if (!root) return false;
                const busy = root.querySelectorAll('.jp-RenderedLatex:not(:has(mjx-container))');
                return busy.length === 0;
            }""",
            arg=self.panel_selector(),
        )

    def toolbar_button(self, label: str):
        """The notebook toolbar's button(s) labelled ``label`` (e.g. nbgrader's Validate)."""
        return self.page.locator(
            f"{self.panel_selector()} .jp-Toolbar .jp-ToolbarButtonComponent-label",
            has_text=label,
        )

    # widgets ----------------------------------------------------------------------------

    def slider_cells(self) -> list[int]:
        """Indices of the cells whose output holds an ipywidgets slider."""
        return self.page.evaluate(
            """(sel) => Array.from(document.querySelectorAll(sel + ' .jp-Notebook .jp-Cell'))
                .map((c, i) => c.querySelector('.widget-slider .noUi-handle') ? i : -1)
                .filter(i => i >= 0)""",
            self.panel_selector(),
        )

    def figure_of(self, index: int) -> str:
        """What the first figure of cell ``index`` shows now: its canvas's pixels (a data
        URL) for a live canvas, its ``src`` for an image; waits until it shows something."""
        return self.wait_for(
            f"the figure of cell {index} to be drawn",
            f"(el) => {_FIGURE_PIXELS}(el)",
            arg=self.cell(index).element_handle(),
        )

    def wait_figure_change(self, index: int, old: str, what: str) -> str:
        """Wait until the first figure of cell ``index`` shows something else than ``old``
        (after ``what``); returns what it shows."""
        return self.wait_for(
            f"the figure of cell {index} to change after {what}",
            f"([el, old]) => {{ const now = {_FIGURE_PIXELS}(el);"
            " return now && now !== old ? now : false; }",
            arg=[self.cell(index).element_handle(), old],
        )

    def move_slider(self, index: int, presses: int = 3) -> tuple[str, str, str, str]:
        """Focus the first slider of cell ``index`` and press → ``presses`` times, as a
        student can; wait for the figure of that cell to be redrawn (a live canvas redrawn
        in place, or a new image). Returns (value before, value after, figure before,
        figure after), a figure as :meth:`figure_of` gives it."""
        cell = self.cell(index)
        handle = cell.locator(".widget-slider .noUi-handle").first
        before_figure = self.figure_of(index)
        before_value = handle.get_attribute("aria-valuenow")
        handle.scroll_into_view_if_needed()
        handle.focus()
        for _ in range(presses):
            handle.press("ArrowRight")
        after_figure = self.wait_figure_change(
            index, before_figure, f"moving its slider ({presses} × → from {before_value})"
        )
        after_value = handle.get_attribute("aria-valuenow")
        return before_value, after_value, before_figure, after_figure

    def drag_canvas(self, index: int, dx: float = 140.0, dy: float = 50.0) -> tuple[str, str]:
        """Drag the mouse across the live canvas of cell ``index`` (press at its middle, move
        by (dx, dy), release), as a student turns a 3D figure; wait until the canvas shows
        something else before releasing. Returns (pixels before, pixels after)."""
        canvas = self.cell(index).locator(LIVE_CANVAS).first
        canvas.scroll_into_view_if_needed()
        before = self.figure_of(index)
        box = canvas.bounding_box()
        assert box, f"the canvas of cell {index} has no box on the page"
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        mouse = self.page.mouse
        mouse.move(x, y)
        mouse.down()
        try:
            mouse.move(x + dx, y + dy, steps=12)
            after = self.wait_figure_change(index, before, "dragging the mouse across it")
        finally:
            mouse.up()
        return before, after

    def kernel_output(self, code: str, what: str, timeout: float = CELL_TIMEOUT) -> str:
        """Run ``code`` in the notebook's kernel, outside any cell (nothing is shown on the
        page), and return what it printed; an error raises."""
        out = self.js(
            what,
            f"""async (code) => {{
                const kernel = {_PANEL}.sessionContext.session.kernel;
                const future = kernel.requestExecute(
                    {{code, silent: false, store_history: false}});
                let text = '';
                future.onIOPub = (msg) => {{
                    const t = msg.header.msg_type;
                    if (t === 'stream') text += msg.content.text;
                    if (t === 'error') text += '\\nERROR ' + msg.content.ename
                        + ': ' + msg.content.evalue;
                }};
                await future.done;
                return text;
            }}""",
            arg=code,
            timeout=timeout,
        )
        assert "\nERROR " not in out, f"{what}: the kernel raised:{out}"
        return out

    # answering --------------------------------------------------------------------------

    def type_student_id(self, index: int, student: str) -> None:
        """Replace the first line of cell ``index`` (``STUDENT_ID = ""  # …``) by the
        student's id, as a student does before running the notebook."""
        editor = self.cell(index).locator(".cm-content")
        editor.scroll_into_view_if_needed()
        editor.click()
        self.page.keyboard.press("Control+Home")
        self.page.keyboard.press("Shift+End")
        self.page.keyboard.insert_text(f'STUDENT_ID = "{student}"')

    def type_answer(self, index: int, text: str) -> None:
        """Click into the code of cell ``index``, go to its end, type ``text`` on a new line
        (inserted as typed text, without the editor's auto-indent or bracket closing)."""
        editor = self.cell(index).locator(".cm-content")
        editor.scroll_into_view_if_needed()
        editor.click()
        self.page.keyboard.press("Control+End")
        self.page.keyboard.press("Enter")  # answer cells are top-level: no indent follows
        self.page.keyboard.insert_text(text)

    def run_cell_and_next(self, index: int) -> None:
        """Shift+Enter in cell ``index`` (in edit or command mode), wait until idle."""
        self.js(
            f"cell {index} to be selected",
            f"(i) => {{ {_PANEL}.content.activeCellIndex = i; return true; }}",
            arg=index,
        )
        self.cell(index).locator(".jp-InputArea-editor").click()
        self.page.keyboard.press("Shift+Enter")
        self.wait_for(
            f"cell {index} to run after Shift+Enter",
            f"(i) => {_CELLS}[i].model.executionCount !== null",
            arg=index,
        )
        self.wait_idle(f"Shift+Enter in cell {index}", timeout=CELL_TIMEOUT)

    def feedback_lines(self, index: int) -> list[dict]:
        """The ✓/✗ lines (rotkit.grading's feedback) in the output of cell ``index``."""
        return (
            self.cell(index)
            .locator("[data-rotkit-code]")
            .evaluate_all(
                "els => els.map(e => ({code: e.dataset.rotkitCode, text: e.innerText,"
                " colour: getComputedStyle(e).color}))"
            )
        )

    # pictures ---------------------------------------------------------------------------

    def screenshot(self, path: Path, width: int = 1280, max_height: int = 30000) -> None:
        """The whole notebook in one picture: the window made as tall as the notebook."""
        path.parent.mkdir(parents=True, exist_ok=True)
        self.page.keyboard.press("Escape")
        height = self.page.evaluate(
            """(sel) => {
                const outer = document.querySelector(sel + ' .jp-WindowedPanel-outer');
                const cells = document.querySelectorAll(sel + ' .jp-Notebook .jp-Cell');
                if (!outer || !cells.length) return 0;
                const top = outer.getBoundingClientRect().top;
                const last = cells[cells.length - 1].getBoundingClientRect().bottom;
                // the notebook's own height, from its top to the end of its last cell
                return Math.ceil(top + (last - top) + outer.scrollTop + 60);
            }""",
            self.panel_selector(),
        )
        old = self.page.viewport_size
        self.page.set_viewport_size({"width": width, "height": max(800, min(height, max_height))})
        try:
            self.page.evaluate(
                "(sel) => { const o = document.querySelector(sel + ' .jp-WindowedPanel-outer');"
                " if (o) o.scrollTop = 0; }",
                self.panel_selector(),
            )
            time.sleep(0.5)  # Lumino lays the panels out again after the resize
            self.page.screenshot(path=str(path), full_page=True, timeout=CELL_TIMEOUT * 1000)
        finally:
            if old:
                self.page.set_viewport_size(old)
