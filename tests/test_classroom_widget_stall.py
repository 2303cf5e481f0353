"""The widget stall: a cell that draws into an ipywidgets Output widget (the
course's sliders: ``interactive`` draws its figure into one) sometimes took exactly the cell
timeout, then went on as if nothing happened.

Cause: nbclient mimics the front end's Output widget and, on each output the widget
captures, sends the widget's new state to the kernel **on the shell channel**, from the task
that reads IOPub, while another task is waiting on that same shell socket for the cell's
execute_reply. zmq's file descriptor is edge-triggered, and the send consumes the edge of
the reply arriving next to it; the wait then sleeps until its timeout (where pyzmq polls once
more and finds the reply). Once in a few tens of such cells, it costs a whole cell timeout.

These tests check the two fixes (``rotkit.classroom._kernel_client``), not a clock: the
grader's executor runs such cells sending nothing but the cells themselves on the shell
channel (nbclient's own widget, the control, does send), and a channel's wait polls in
slices, so that a wakeup lost any other way costs a slice. How long such cells take, and
the slowest of them, is measured by ``benchmarks/bench_widget_stall.py``.
"""

from __future__ import annotations

import asyncio
from collections import Counter
from queue import Empty

import nbformat
import pytest
from jupyter_core.utils import run_sync
from nbclient.output_widget import OutputWidget

from rotkit.classroom._kernel_client import SLICE, wake_in_slices
from rotkit.classroom.preprocessors import StudentExecute
from rotkit.classroom.sandbox import Sandbox

CELL = (
    "out = w.Output()\n"
    "display(out)\n"
    "with out:\n"
    "    display(HTML('<b>drawn</b>'))"
)  # fmt: skip
REPEAT = 20
#: CPU seconds of a cell (what a stall does not spend): a hang bound here, as its backstop
TIMEOUT = 30


def _notebook(repeat: int):
    cells = [nbformat.v4.new_code_cell(
        "import ipywidgets as w\nfrom IPython.display import HTML, display"
    )]  # fmt: skip
    cells += [nbformat.v4.new_code_cell(CELL) for _ in range(repeat)]
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}  # fmt: skip
    return nb


def _run(nb, widget=None):
    """Run ``nb`` in the grader's executor (with ``widget`` as nbclient's Output widget
    mimic if given); returns the notebook, rotkit's resources and the type of every message
    sent on the shell channel once the kernel was ready."""
    sent = []

    class Watched(StudentExecute):
        async def async_start_new_kernel_client(self):
            kc = await super().async_start_new_kernel_client()
            if widget is not None:
                self.widget_registry = {"@jupyter-widgets/output": {"OutputModel": widget}}
            send = kc.shell_channel.send

            def recorded(msg):
                sent.append(msg["header"]["msg_type"])
                return send(msg)

            kc.shell_channel.send = recorded
            return kc

        start_new_kernel_client = run_sync(async_start_new_kernel_client)

    ex = Watched(sandbox=Sandbox(), timeout=TIMEOUT, notebook_timeout=600)
    nb, resources = ex.preprocess(nb, {})
    return nb, resources["rotkit"], Counter(sent)


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_output_widget_cells_send_nothing_on_the_shell_channel():
    nb, info, sent = _run(_notebook(REPEAT))
    assert "aborted" not in info and info["timeouts"] == [], info
    # only the cells (and nbclient's kernel_info_request before them): nothing sent while a
    # reply is awaited, so no reply's wakeup is lost
    sent.pop("kernel_info_request", None)
    assert sent == {"execute_request": REPEAT + 1}, sent
    # what the cells drew is still in the notebook (widget state and outputs)
    assert all(not any(o.get("output_type") == "error" for o in c.outputs) for c in nb.cells)
    state = nb.metadata["widgets"]["application/vnd.jupyter.widget-state+json"]["state"]
    drawn = [m for m in state.values() if m["model_name"] == "OutputModel"]
    assert len(drawn) == REPEAT
    assert all("<b>drawn</b>" in str(m["state"]["outputs"]) for m in drawn)


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_nbclients_own_output_widget_sends_its_state_on_the_shell_channel():
    """The control: with nbclient's widget mimic the same cells send a comm message for every
    output they draw, the sends that lost the replies' wakeups."""
    _, _, sent = _run(_notebook(3), widget=OutputWidget)
    assert sent["execute_request"] == 4 and sent["comm_msg"] >= 3, sent


class _Channel:
    """A channel whose wait finds nothing (a lost wakeup) ``lost`` times, then the reply."""

    def __init__(self, lost: int):
        self.lost, self.waits = lost, []

    async def get_msg(self, timeout=None):
        self.waits.append(timeout)
        if len(self.waits) <= self.lost:
            raise Empty
        return "reply"


def test_a_channels_wait_polls_in_slices():
    channel = _Channel(lost=3)
    wake_in_slices(channel)
    # a wait for ever, or far longer than a slice, polls a slice at a time
    assert asyncio.run(channel.get_msg(timeout=None)) == "reply"
    assert channel.waits == [SLICE] * 4
    channel = _Channel(lost=3)
    wake_in_slices(channel)
    assert asyncio.run(channel.get_msg(timeout=3600)) == "reply"
    assert len(channel.waits) == 4 and all(0 < t <= SLICE for t in channel.waits)


def test_a_sliced_wait_still_ends_at_its_timeout():
    channel = _Channel(lost=10**9)
    wake_in_slices(channel)
    with pytest.raises(Empty):
        asyncio.run(channel.get_msg(timeout=0))
    assert channel.waits == [0]
