"""The widget stall: a cell that draws into an ipywidgets Output widget (the
course's sliders: ``interactive`` draws its figure into one) sometimes took exactly the cell
timeout, then went on as if nothing happened.

Cause: nbclient mimics the front end's Output widget and, on each output the widget
captures, sends the widget's new state to the kernel **on the shell channel**, from the task
that reads IOPub, while another task is waiting on that same shell socket for the cell's
execute_reply. zmq's file descriptor is edge-triggered, and the send consumes the edge of
the reply arriving next to it; the wait then sleeps until its timeout (where pyzmq polls once
more and finds the reply). Once in a few tens of such cells, it costs a whole cell timeout.

This test runs such a cell many times in one kernel under a short cell timeout, through the
grader's own executor: one lost wakeup is enough to exceed the bound.
"""

from __future__ import annotations

import time

import nbformat
import pytest
from jupyter_core.utils import run_sync

from rotkit.classroom.preprocessors import StudentExecute
from rotkit.classroom.sandbox import Sandbox

CELL = (
    "out = w.Output()\n"
    "display(out)\n"
    "with out:\n"
    "    display(HTML('<b>drawn</b>'))"
)  # fmt: skip
REPEAT = 80
TIMEOUT = 4


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_output_widget_cells_never_wait_for_the_timeout():
    cells = [nbformat.v4.new_code_cell(
        "import ipywidgets as w\nfrom IPython.display import HTML, display"
    )]  # fmt: skip
    cells += [nbformat.v4.new_code_cell(CELL) for _ in range(REPEAT)]
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}  # fmt: skip
    took = {}

    class Timed(StudentExecute):
        async def async_execute_cell(self, cell, cell_index, *args, **kwargs):
            t = time.monotonic()
            try:
                return await super().async_execute_cell(cell, cell_index, *args, **kwargs)
            finally:
                took[cell_index] = time.monotonic() - t

        execute_cell = run_sync(async_execute_cell)

    ex = Timed(sandbox=Sandbox(), timeout=TIMEOUT, notebook_timeout=600)
    nb, resources = ex.preprocess(nb, {})
    assert "aborted" not in resources["rotkit"], resources["rotkit"]
    assert len(took) == REPEAT + 1
    # ~0.02 s a cell; a single lost wakeup used to cost the whole TIMEOUT
    slow = {i: round(t, 2) for i, t in took.items() if t > TIMEOUT / 2}
    assert not slow, slow
    # what the cells drew is still in the notebook (widget state and outputs)
    assert all(not any(o.get("output_type") == "error" for o in c.outputs) for c in nb.cells)
