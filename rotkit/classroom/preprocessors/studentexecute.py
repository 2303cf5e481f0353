"""StudentExecute (autograde, in place of nbgrader's ``Execute``): the kernel run as the
student (:mod:`rotkit.classroom.sandbox`), time-outs counted in the kernel's CPU seconds, each
cell's output capped, and the outputs of the cells that ran kept when the kernel dies, hangs or
exits, with where it stopped."""

from __future__ import annotations

import asyncio
import os
import signal
import threading
import time
from queue import Empty

from nbclient.exceptions import CellTimeoutError, DeadKernelError
from nbclient.util import ensure_async
from nbformat.notebooknode import NotebookNode
from nbgrader.preprocessors import Execute
from traitlets import Any as AnyTrait
from traitlets import Enum, Float, Integer, List

from rotkit.grading import i18n
from rotkit.grading.i18n import _
from rotkit.grading.payload import MIME

from .._kernel_client import SteadyKernelClient
from ..judge import feedback_language, stopped
from ..sandbox import SandboxKernelManager, grader_path_env, kill_user_processes

#: How often (seconds) a running cell's time is looked at, and the notebook's.
POLL = 0.25
WATCH = 1.0


def variant_env(config, nbgrader_info: dict) -> dict:
    """The kernel's ``ROTKIT_STUDENT``, ``ROTKIT_SALT`` and ``ROTKIT_LANGUAGE``: the student's
    id from the folder being graded (``submitted/<id>/``), the course's language for the
    feedback, the student's numbers (``ROTKIT_FROZEN``, :func:`frozen_env`), and the course's
    ``kernel_env``."""
    from ..settings import RotkitCourse

    course = RotkitCourse(config=config)
    env = {str(k): str(v) for k, v in course.kernel_env.items()}
    env.update(ROTKIT_SALT=course.salt, ROTKIT_LANGUAGE=course.language)
    if nbgrader_info.get("student"):
        env["ROTKIT_STUDENT"] = str(nbgrader_info["student"])
        env.update(frozen_env(config, nbgrader_info))
    return env


def frozen_env(config, nbgrader_info: dict) -> dict:
    """The student's numbers (``ROTKIT_FROZEN``, read by the kernel's ``me()``): as the
    instructor's ``releases/<assignment>.json`` recorded them, else as this grader draws them;
    never the notebook's, never the kernel's own draw."""
    from nbgrader.coursedir import CourseDirectory

    from rotkit.grading import release_record

    from ..settings import RotkitCourse

    if not nbgrader_info.get("assignment"):
        return {}
    root = CourseDirectory(config=config).root
    salt = RotkitCourse(config=config).salt
    return release_record.frozen_env(
        root, str(nbgrader_info["assignment"]), str(nbgrader_info["student"]), salt
    )


class Budget:
    """A time limit in the kernel's CPU seconds, with a wall-clock backstop.

    ``clock()``: the kernel's CPU seconds so far (None when unknown: then the limit is
    counted on the wall clock, as nbclient does). Spent once the kernel has computed
    ``seconds`` since the budget began (``from_zero``: since the kernel started), or once
    ``backstop`` times ``seconds`` have passed on the wall clock (a cell that waits without
    computing: a sleep, a blocked read)."""

    def __init__(self, seconds: float, backstop: float, clock, from_zero: bool = False):
        self.seconds, self.wall, self.clock = seconds, seconds * backstop, clock
        self.start = time.monotonic()
        self.cpu0 = 0.0 if from_zero else clock()

    def spent(self) -> bool:
        elapsed = time.monotonic() - self.start
        if elapsed >= self.wall:
            return True
        cpu = self.clock() if self.cpu0 is not None else None
        if cpu is None:
            return elapsed >= self.seconds
        return cpu - self.cpu0 >= self.seconds


class StudentExecute(SteadyKernelClient, Execute):
    """nbgrader's Execute, with the kernel started as the student and the run never lost
    (and without nbclient's widget stall, see :mod:`rotkit.classroom._kernel_client`).

    ``timeout`` (a cell, ``c.ExecutePreprocessor.timeout``) and :attr:`notebook_timeout` are
    counted in the CPU seconds of the kernel and of every process under it
    (:meth:`~rotkit.classroom.sandbox.SandboxKernelManager.cpu_seconds`), so that a grade
    does not depend on the machine's load; the wall clock bounds them only as a backstop,
    :attr:`wall_backstop` times as long. The cells that reached their time limit are
    recorded (``resources["rotkit"]["timeouts"]``, their indices)."""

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
        900,
        help="CPU seconds of the kernel for a whole notebook; past that the kernel is killed",
    ).tag(config=True)
    wall_backstop = Float(
        4.0,
        help="the wall-clock bound of a cell and of the notebook, as a multiple of their time "
        "limits (which count the kernel's CPU seconds): for code that waits without computing",
    ).tag(config=True)

    def create_kernel_manager(self):
        km = super().create_kernel_manager()
        km.extra_env = self._variant_env
        if self.sandbox is not None and self.sandbox.isolated:
            km.sandbox_spec = self._spec
        return km

    def _cpu_seconds(self):
        """The kernel's CPU seconds so far, or None if unknown."""
        km = self.km
        read = getattr(km, "cpu_seconds", None)
        return read() if read is not None else None

    def preprocess(self, nb, resources=None, km=None):
        with i18n.using(feedback_language(self.config)):
            return self._preprocess(nb, resources, km)

    def _preprocess(self, nb, resources, km):
        from ..sandbox import Sandbox

        box = self.sandbox or Sandbox()
        workdir = box.make_workdir(self.support_files)
        self._variant_env = {
            **grader_path_env(),  # the kernel imports the grader's rotkit, not the venv's
            **variant_env(self.config, (resources or {}).get("nbgrader", {})),
        }
        self._spec = box.spec(workdir)
        self._spec["env"] = {**self._spec["env"], **self._variant_env}
        resources = resources if resources is not None else {}
        resources.setdefault("metadata", {})["path"] = workdir
        info = resources.setdefault("rotkit", {})
        self._index = -1
        self._bytes = {}
        self._payloads = {}
        self._timeouts = []
        self._out_of_time = False
        done = threading.Event()
        watchdog = threading.Thread(target=self._watch, args=(box, done), daemon=True)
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
            done.set()
            watchdog.join()
            box.cleanup(workdir)
        info["seconds"] = round(time.monotonic() - start, 3)
        info["timeouts"] = sorted(set(self._timeouts))
        return nb, resources

    def _watch(self, box, done):
        """The notebook's time limit: the kernel is killed once it is spent."""
        budget = Budget(self.notebook_timeout, self.wall_backstop, self._cpu_seconds, True)
        while not done.wait(WATCH):
            if self.km is not None and budget.spent():
                self._kill(box)
                return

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

    async def _async_poll_for_reply(
        self, msg_id, cell, timeout, task_poll_output_msg, task_poll_kernel_alive
    ):
        """nbclient's wait for a cell's reply (``NotebookClient._async_poll_for_reply``, the
        same steps), with its time-out counted by a :class:`Budget`: the kernel's CPU seconds,
        the wall clock as a backstop."""
        budget = None if timeout is None else Budget(timeout, self.wall_backstop, self._cpu_seconds)
        error_on_timeout_reply = None
        while True:
            try:
                if error_on_timeout_reply:
                    msg = error_on_timeout_reply
                    msg["parent_header"] = {"msg_id": msg_id}
                else:
                    wait = None if budget is None else POLL
                    msg = await ensure_async(self.kc.shell_channel.get_msg(timeout=wait))
                if msg["parent_header"].get("msg_id") == msg_id:
                    if self.record_timing:
                        from nbclient.client import timestamp

                        cell["metadata"]["execution"]["shell.execute_reply"] = timestamp(msg)
                    try:
                        await asyncio.wait_for(task_poll_output_msg, self.iopub_timeout)
                    except (TimeoutError, Empty):
                        if self.raise_on_iopub_timeout:
                            task_poll_kernel_alive.cancel()
                            raise CellTimeoutError.error_from_timeout_and_cell(
                                "Timeout waiting for IOPub output", self.iopub_timeout, cell
                            ) from None
                        self.log.warning("Timeout waiting for IOPub output")
                    task_poll_kernel_alive.cancel()
                    return msg
            except Empty:
                if not budget.spent():
                    continue
                task_poll_kernel_alive.cancel()
                await self._async_check_alive()
                self._timeouts.append(self._index)
                error_on_timeout_reply = await self._async_handle_timeout(timeout, cell)
                if error_on_timeout_reply is None:  # interrupted: a new period, as nbclient
                    budget = Budget(timeout, self.wall_backstop, self._cpu_seconds)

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
