"""The kernel manager of a student's kernel: started through ``_launch.py`` (as the student,
under bubblewrap when root), its channels sealed once bound, its CPU time read from
``/proc`` (:meth:`SandboxKernelManager.cpu_seconds`)."""

from __future__ import annotations

import asyncio
import json
import os
import sys
import time
from pathlib import Path

from jupyter_client.manager import AsyncKernelManager
from traitlets import Any as AnyTrait
from traitlets import Dict

from .processes import ProcessTree

LAUNCHER = str(Path(__file__).with_name("_launch.py"))


class SandboxKernelManager(AsyncKernelManager):
    """A kernel manager that starts the kernel through :mod:`rotkit.classroom.sandbox._launch`."""

    sandbox_spec = AnyTrait(None, allow_none=True)
    extra_env = Dict({}, help="variables added to the kernel's environment (whose variant)")
    _tree = None

    async def _async_pre_start_kernel(self, **kw):
        spec = self.sandbox_spec
        if spec and spec.get("bwrap"):
            # no network in the sandbox: the channels are Unix sockets, in a folder of root's
            self.transport = "ipc"
            self.ip = os.path.join(spec["channels"], "kernel")
        if self.extra_env:
            kw["env"] = {**kw.get("env", os.environ), **self.extra_env}
        return await super()._async_pre_start_kernel(**kw)

    async def _async_post_start_kernel(self, **kw):
        await super()._async_post_start_kernel(**kw)
        spec = self.sandbox_spec
        if spec and spec.get("bwrap"):
            await self._seal(spec["channels"])

    async def _seal(self, channels, timeout=120.0):
        """Once the kernel has bound its sockets, close their folder to it (root's, 0750)."""
        ports = (self.shell_port, self.iopub_port, self.stdin_port, self.control_port,
                 self.hb_port)  # fmt: skip
        paths = [f"{self.ip}-{port}" for port in ports]
        deadline = time.monotonic() + timeout
        while not all(os.path.exists(p) for p in paths):
            if time.monotonic() > deadline or not await self._async_is_alive():
                break  # the kernel will not come up: nbclient says so
            await asyncio.sleep(0.02)
        os.chmod(channels, 0o750)

    async def _async_launch_kernel(self, kernel_cmd, **kw):
        spec = self.sandbox_spec
        if spec and spec.get("fork_server"):
            from . import fork_server

            raw = kernel_cmd[kernel_cmd.index("--") + 1 :]
            kernel = fork_server.launch(spec, raw, kw.get("env") or os.environ, spec["uid"])
            if kernel is not None:  # else: through _launch.py, as without the fork server
                p = self.provisioner
                p.process, p.pid, p.pgid, p.cwd = kernel, kernel.pid, kernel.pid, spec["workdir"]
                self._reconcile_connection_info(p.connection_info)
                return
        await super()._async_launch_kernel(kernel_cmd, **kw)

    def format_kernel_cmd(self, extra_arguments=None):
        cmd = super().format_kernel_cmd(extra_arguments)
        if self.sandbox_spec is None:
            return cmd
        return [sys.executable, "-I", LAUNCHER, json.dumps(self.sandbox_spec), "--", *cmd]

    def cpu_seconds(self) -> float | None:
        """The CPU seconds the kernel has spent since it started: the process this manager
        started (the kernel, or bubblewrap around it) and every process under it, the
        student's code's own children included. None before it starts and after it ends."""
        process = getattr(getattr(self, "provisioner", None), "process", None)
        pid = getattr(process, "pid", None)
        if pid is None:
            return None
        tree = self._tree
        if tree is None or tree.pid != pid:
            tree = self._tree = ProcessTree(pid)
        return tree.cpu_seconds()
