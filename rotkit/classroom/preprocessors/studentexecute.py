"""StudentExecute (autograde, in place of nbgrader's ``Execute``): the kernel run as the
student (:mod:`rotkit.classroom.sandbox`), each cell's output capped, and the outputs of the
cells that ran kept when the kernel dies, hangs or exits, with where it stopped."""

from __future__ import annotations

import os
import signal
import threading
import time

from nbclient.exceptions import CellTimeoutError, DeadKernelError
from nbformat.notebooknode import NotebookNode
from nbgrader.preprocessors import Execute
from traitlets import Any as AnyTrait
from traitlets import Enum, Integer, List

from rotkit.grading import i18n
from rotkit.grading.i18n import _
from rotkit.grading.payload import MIME

from .._kernel_client import SteadyKernelClient
from ..judge import feedback_language, stopped
from ..sandbox import SandboxKernelManager, kill_user_processes


def variant_env(config, nbgrader_info: dict) -> dict:
    """The kernel's ``ROTKIT_STUDENT``, ``ROTKIT_SALT`` and ``ROTKIT_LANGUAGE``: the student's
    id from the folder being graded (``submitted/<id>/``), so that their notebook draws their
    own numbers, and the course's language for the feedback."""
    from ..settings import RotkitCourse

    course = RotkitCourse(config=config)
    env = {"ROTKIT_SALT": course.salt, "ROTKIT_LANGUAGE": course.language}
    if nbgrader_info.get("student"):
        env["ROTKIT_STUDENT"] = str(nbgrader_info["student"])
    return env


class StudentExecute(SteadyKernelClient, Execute):
    """nbgrader's Execute, with the kernel started as the student and the run never lost
    (and without nbclient's widget stall, see :mod:`rotkit.classroom._kernel_client`)."""

    kernel_manager_class = SandboxKernelManager
    sandbox = AnyTrait(None, allow_none=True, help="a rotkit.classroom.sandbox.Sandbox")
    support_files = List([], help="(path, name) pairs copied into the kernel's directory")
    max_output_bytes = Integer(
        2_000_000, help="stream and display bytes kept per cell while it runs (the rest dropped)"
    ).tag(config=True)
    max_answer_payloads = Integer(200, help="answer payloads kept per cell").tag(config=True)
    shutdown_kernel = Enum(
        ["graceful", "immediate"],
        default_value="immediate",
        help="how the kernel stops after the last cell: every output has arrived by then, "
        "and nothing the student's kernel would do on a graceful exit matters to the grade "
        "(its directory is thrown away), so it is killed rather than waited for (1-2 s a "
        "notebook)",
    ).tag(config=True)
    notebook_timeout = Integer(
        900, help="seconds for a whole notebook; past that the kernel is killed"
    ).tag(config=True)

    def create_kernel_manager(self):
        km = super().create_kernel_manager()
        km.extra_env = self._variant_env
        if self.sandbox is not None and self.sandbox.isolated:
            km.sandbox_spec = self._spec
        return km

    def preprocess(self, nb, resources=None, km=None):
        with i18n.using(feedback_language(self.config)):
            return self._preprocess(nb, resources, km)

    def _preprocess(self, nb, resources, km):
        from ..sandbox import Sandbox

        box = self.sandbox or Sandbox()
        workdir = box.make_workdir(self.support_files)
        self._variant_env = variant_env(self.config, (resources or {}).get("nbgrader", {}))
        self._spec = box.spec(workdir)
        self._spec["env"] = {**self._spec["env"], **self._variant_env}
        resources = resources if resources is not None else {}
        resources.setdefault("metadata", {})["path"] = workdir
        info = resources.setdefault("rotkit", {})
        self._index = -1
        self._bytes = {}
        self._payloads = {}
        self._out_of_time = False
        watchdog = threading.Timer(self.notebook_timeout, self._kill, args=(box,))
        watchdog.daemon = True
        watchdog.start()
        start = time.monotonic()
        try:
            nb, resources = super().preprocess(nb, resources, km=km)
        except (DeadKernelError, CellTimeoutError, RuntimeError, TimeoutError, OSError) as exc:
            if self._out_of_time:
                aborted = stopped("notebook_timeout", self._index, seconds=self.notebook_timeout)
            elif isinstance(exc, DeadKernelError):
                aborted = stopped("dead", self._index)
            elif isinstance(exc, CellTimeoutError):
                aborted = stopped("cell_timeout", self._index)
            elif self._index < 0:
                aborted = stopped("no_start", self._index, error=str(exc))
            else:
                aborted = stopped(None, self._index, reason=type(exc).__name__)
            info["aborted"] = aborted
            self.log.warning("Execution stopped at cell %d: %s", self._index, aborted["reason"])
        finally:
            watchdog.cancel()
            box.cleanup(workdir)
        info["seconds"] = round(time.monotonic() - start, 3)
        return nb, resources

    def _kill(self, box):
        self._out_of_time = True
        if box.isolated:
            kill_user_processes(box.uid)
        elif self.km is not None and getattr(self.km, "provisioner", None) is not None:
            proc = getattr(self.km.provisioner, "process", None)
            if proc is not None:
                try:
                    os.killpg(proc.pid, signal.SIGKILL)
                except OSError:
                    proc.kill()

    def preprocess_cell(self, cell, resources, index):
        self._index = index
        return super().preprocess_cell(cell, resources, index)

    def output(self, outs, msg, display_id, cell_index):
        content = msg.get("content", {})
        data = content.get("data") or {}
        if msg["msg_type"] in ("display_data", "execute_result") and MIME in data:
            n = self._payloads.get(cell_index, 0) + 1
            self._payloads[cell_index] = n
            if n > self.max_answer_payloads:
                return None
            return super().output(outs, msg, display_id, cell_index)
        size = len(content.get("text", "")) + sum(len(str(v)) for v in data.values())
        used = self._bytes.get(cell_index, 0)
        self._bytes[cell_index] = used + size
        if used + size > self.max_output_bytes:
            if used <= self.max_output_bytes:
                truncated = _("output truncated by the grader (over {limit} bytes)").format(
                    limit=self.max_output_bytes
                )
                outs.append(
                    NotebookNode(
                        output_type="stream", name="stdout", text=f"\n... {truncated} ...\n"
                    )
                )
            return None
        return super().output(outs, msg, display_id, cell_index)
