"""Two fixes to how nbclient talks to the kernel, for :class:`StudentExecute`.

**The widget stall.** nbclient mimics the front end's Output widget (``interactive``, the
course's sliders, draws into one) and, for each output the widget captures, sends the
widget's new state back to the kernel on the *shell* channel, from the task that reads
IOPub, while another task waits on that same shell socket for the cell's ``execute_reply``.
zmq's file descriptor is edge-triggered; the send can consume the edge of the reply arriving
next to it, and the waiting task then sleeps until the cell timeout (when pyzmq polls once
more and finds the reply). Once in a few tens of such cells a notebook idled for a whole cell
timeout (``tests/test_classroom_widget_stall.py``).

- :class:`GraderOutputWidget` records what the widget shows (in the notebook's widget state)
  but sends nothing to the kernel: no one in the kernel reads it back during grading, and
  nothing is sent on the shell channel while a reply is awaited.
- :func:`wake_in_slices` makes a channel's waits poll in short slices, so that a wakeup lost
  any other way costs at most a slice, not the cell timeout.
"""

from __future__ import annotations

import time
from queue import Empty

from jupyter_core.utils import run_sync
from nbclient.output_widget import OutputWidget

#: Longest a channel waits in one poll.
SLICE = 0.5


class GraderOutputWidget(OutputWidget):
    """nbclient's Output widget mimic, without the state sent back to the kernel."""

    def sync_state(self) -> None:
        pass


def wake_in_slices(channel, slice_seconds: float = SLICE) -> None:
    """Make ``channel.get_msg(timeout)`` (async) poll at most ``slice_seconds`` at a time,
    keeping its overall timeout (``None``: wait for ever)."""
    get_msg = channel.get_msg

    async def sliced(timeout=None):
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            left = slice_seconds if deadline is None else deadline - time.monotonic()
            try:
                return await get_msg(timeout=max(0.0, min(slice_seconds, left)))
            except Empty:
                if deadline is not None and time.monotonic() >= deadline:
                    raise

    channel.get_msg = sliced


class SteadyKernelClient:
    """Mixin for a ``NotebookClient`` (or ``ExecutePreprocessor``) subclass: both fixes,
    installed when the kernel client starts."""

    async def async_start_new_kernel_client(self):
        kc = await super().async_start_new_kernel_client()
        self.widget_registry = {"@jupyter-widgets/output": {"OutputModel": GraderOutputWidget}}
        wake_in_slices(kc.shell_channel)
        wake_in_slices(kc.iopub_channel)
        return kc

    # nbclient binds its sync form to its own async method: bind it to this one
    start_new_kernel_client = run_sync(async_start_new_kernel_client)
