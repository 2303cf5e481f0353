"""What a cell that draws into an ipywidgets Output widget costs in the grader's executor
(``StudentExecute``): REPEAT such cells in one kernel, each cell's wall-clock time, its
median and the slowest, and how many took more than half of a cell timeout of TIMEOUT s,
what one lost wakeup of the widget stall used to cost (``rotkit.classroom._kernel_client``).
Beside it the same cells with nbclient's own Output widget mimic (which sends the widget's
state on the shell channel while the reply is awaited, the stall's cause), the slices of
the channels' waits still on. The tests check the fixes themselves
(``tests/test_classroom_widget_stall.py``); a clock cannot, on a shared machine.
"""

from __future__ import annotations

import os
import statistics
import time
import warnings

REPEAT = int(os.environ.get("BENCH_WIDGET_REPEAT", 80))
TIMEOUT = 4


def cell_times(widget=None) -> list[float]:
    import nbformat
    from jupyter_core.utils import run_sync

    from rotkit.classroom.preprocessors import StudentExecute
    from rotkit.classroom.sandbox import Sandbox

    cell = "out = w.Output()\ndisplay(out)\nwith out:\n    display(HTML('<b>drawn</b>'))"
    cells = [nbformat.v4.new_code_cell("import ipywidgets as w\nfrom IPython.display import "
                                       "HTML, display")]  # fmt: skip
    cells += [nbformat.v4.new_code_cell(cell) for _ in range(REPEAT)]
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}  # fmt: skip
    took = {}

    class Timed(StudentExecute):
        async def async_start_new_kernel_client(self):
            kc = await super().async_start_new_kernel_client()
            if widget is not None:
                self.widget_registry = {"@jupyter-widgets/output": {"OutputModel": widget}}
            return kc

        start_new_kernel_client = run_sync(async_start_new_kernel_client)

        async def async_execute_cell(self, cell, cell_index, *args, **kwargs):
            t = time.perf_counter()
            try:
                return await super().async_execute_cell(cell, cell_index, *args, **kwargs)
            finally:
                took[cell_index] = time.perf_counter() - t

        execute_cell = run_sync(async_execute_cell)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        Timed(sandbox=Sandbox(), timeout=TIMEOUT, notebook_timeout=600).preprocess(nb, {})
    return [took[i] for i in sorted(took) if i > 0]  # the widget cells, not the imports


def main():
    from nbclient.output_widget import OutputWidget

    print(f"{REPEAT} Output-widget cells in one kernel; cell timeout {TIMEOUT} s")
    print(f"{'executor':38s} {'median s':>9s} {'slowest s':>10s} {'> timeout/2':>12s}")
    for name, widget in (("StudentExecute (the grader)", None),
                         ("the same, nbclient's Output widget", OutputWidget)):  # fmt: skip
        times = cell_times(widget)
        slow = sum(t > TIMEOUT / 2 for t in times)
        print(f"{name:38s} {statistics.median(times):9.3f} {max(times):10.3f} {slow:12d}")


if __name__ == "__main__":
    main()
