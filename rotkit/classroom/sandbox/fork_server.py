"""Kernels that start once per slot: the grader's side of the fork server (``_template.py``).

As root with bubblewrap, each worker slot starts one bwrap (the same command line as a
kernel's under ``_launch.py``, :func:`~rotkit.classroom.sandbox.cmdline.bwrap_args`, on the
slot's fixed workdir and channels folder, :class:`Slot`), which runs the template: root with
CAP_SETUID/CAP_SETGID only, the kernels' imports done once, never running a student's code. For
each notebook :func:`launch` writes the kernel's command line and environment (exactly
``_launch.prepare``'s) into the workdir, asks the template over a socket pair to fork a kernel,
and hands jupyter_client a :class:`ForkedKernel`, a ``Popen`` look-alike on the kernel's pid as
seen from outside (its session and process group are its own, as ``start_new_session`` gives):
interrupts, kills, polls and :class:`~rotkit.classroom.sandbox.processes.ProcessTree` work on it
as on a launched kernel.

Between notebooks :meth:`~rotkit.classroom.sandbox.Sandbox.cleanup` kills every process of
the slot user and empties the workdir and the channels folder (outside, as root); the template
empties the sandbox's /tmp, /dev/shm and IPC objects and checks that nothing is left before it
forks the next kernel. When the template cannot start or fails, the slot's kernels start
through ``_launch.py`` for the rest of the run, with a warning on stderr.

Off with ``c.RotkitCourse.fork_server = False`` or ``ROTKIT_FORK_SERVER=0`` (which wins).
"""

from __future__ import annotations

import atexit
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from . import _launch
from .cmdline import KERNEL_ENV, NUMERIC_ENV, visible_paths
from .processes import kill_user_processes

TEMPLATE = str(Path(__file__).with_name("_template.py"))

#: "0" switches the fork server off, "1" on, whatever the course's setting says.
ENV = "ROTKIT_FORK_SERVER"

#: The kernel environment's variables that the interpreter or the preloaded modules read as
#: they start: the template starts with these, and a kernel whose own differ is launched
#: through ``_launch.py`` instead.
STARTUP_ENV = ("PATH", "LANG", "LC_ALL", "TZ", "PYTHONPATH", "PYTHONNOUSERSITE", "HOME",
               "TMPDIR", "IPYTHONDIR", "MPLCONFIGDIR", "JUPYTER_RUNTIME_DIR",
               "ROTKIT_GRADER_ROTKIT", *KERNEL_ENV, *NUMERIC_ENV)  # fmt: skip

#: The kernel's command line and environment, in the workdir (``_template.LAUNCH_FILE``).
LAUNCH_FILE = ".kernel-launch.json"

#: Seconds for the template to start (its imports) and to answer a request.
START_TIMEOUT = 180.0
REQUEST_TIMEOUT = 60.0


class ForkServerError(RuntimeError):
    """The template did not start, or did not answer as it should."""


def enabled(cfg=None) -> bool:
    """Whether kernels are forked from a template (root with bubblewrap only, see
    :func:`rotkit.classroom.sandbox.sandboxes`): ``ROTKIT_FORK_SERVER`` if set, else
    ``c.RotkitCourse.fork_server``."""
    env = os.environ.get(ENV)
    if env in ("0", "1"):
        return env == "1"
    from ..settings import RotkitCourse

    return bool(RotkitCourse(config=cfg).fork_server) if cfg is not None else True


def empty(folder: str) -> None:
    """Remove everything in ``folder`` (symbolic links removed, never followed)."""
    for entry in os.scandir(folder):
        if entry.is_dir(follow_symlinks=False):
            shutil.rmtree(entry.path, ignore_errors=True)
        else:
            try:
                os.unlink(entry.path)
            except FileNotFoundError:
                pass


class Slot:
    """One worker slot's fixed folders (bound into its bwrap) and its fork server, in this
    process."""

    def __init__(self, uid: int, gid: int, user: str | None):
        self.uid, self.gid, self.user = uid, gid, user
        self.workdir = tempfile.mkdtemp(prefix="rotkit-kernel-")
        self.channels = tempfile.mkdtemp(prefix="rotkit-channels-")
        self.server: ForkServer | None = None
        self.broken: str | None = None  # why this slot's kernels are launched, not forked
        self.pid = os.getpid()
        atexit.register(self.close)

    def fail(self, why: str) -> None:
        self.broken = why
        print(
            f"WARNING: the fork server of {self.user or self.uid} failed ({why}): its kernels "
            "start through _launch.py (a new sandbox each) for the rest of this run",
            file=sys.stderr,
        )
        if self.server is not None:
            self.server.close()
            self.server = None
        kill_user_processes(self.uid)

    def close(self) -> None:
        if os.getpid() != self.pid:
            return
        if self.server is not None:
            self.server.close()
            self.server = None
        for d in (self.workdir, self.channels):
            shutil.rmtree(d, ignore_errors=True)


_SLOTS: dict[tuple[int, int], Slot] = {}


def slot(box) -> Slot:
    """The slot of sandbox ``box`` in this process (made on first use)."""
    key = (os.getpid(), box.uid)
    if key not in _SLOTS:
        _SLOTS[key] = Slot(box.uid, box.gid, box.user)
    return _SLOTS[key]


def slot_of(uid: int) -> Slot | None:
    return _SLOTS.get((os.getpid(), uid))


def _status(pid: int) -> dict[str, list[str]]:
    try:
        with open(f"/proc/{pid}/status") as f:
            return {k: v.split() for k, _, v in (line.partition(":") for line in f)}
    except OSError:
        return {}


def _children(pid: int) -> list[int]:
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(p) for p in f.read().split()]
    except OSError:
        return [int(p) for p in os.listdir("/proc") if p.isdigit()
                and _status(int(p)).get("PPid") == [str(pid)]]  # fmt: skip


def outer_pid(inner: int, parents: list[int], depth: int = 3) -> int | None:
    """The pid, in this PID namespace, of the process under ``parents`` (up to ``depth``
    generations) whose pid in its own namespace (``NSpid``'s last field) is ``inner``."""
    level = list(parents)
    for _ in range(depth):
        nxt = []
        for p in level:
            for c in _children(p):
                ns = _status(c).get("NSpid", [])
                if len(ns) > 1 and ns[-1] == str(inner):
                    return c
                nxt.append(c)
        level = nxt
    return None


def _state(pid: int) -> str | None:
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            return f.read().rsplit(b")", 1)[1].split()[0].decode()
    except (OSError, IndexError):
        return None


class ForkServer:
    """One slot's bwrap and the template in it; requests one at a time (a lock)."""

    def __init__(self, slot: Slot, spec: dict, env: dict):
        self.slot, self.env = slot, dict(env)
        self.lock = threading.Lock()
        self.proc: subprocess.Popen | None = None
        self.dead = threading.Event()
        ours, theirs = socket.socketpair()
        self.sock = ours
        template_spec = {"uid": slot.uid, "gid": slot.gid, "workdir": slot.workdir,
                         "limits": spec.get("limits", {}), "debug": spec.get("debug", False),
                         # what bwrap binds in: the slot's folders, and the Python and
                         # rotkit, which may live in /tmp too (a clone there: read-only)
                         "keep": [slot.workdir, slot.channels, *visible_paths()]}  # fmt: skip
        # the IPC namespace's POSIX message queues, outliving their processes: mounted, so
        # that the template's cleaner can list and remove them
        bwrap = [*spec["bwrap"], "--mqueue", "/dev/mqueue"]
        cmd = [*bwrap, "--", sys.executable, TEMPLATE, str(theirs.fileno()),
               json.dumps(template_spec)]  # fmt: skip
        started = threading.Event()
        errors = []

        def keep():
            # bwrap's --die-with-parent follows the thread that started it: this one, which
            # lives as long as the process does
            try:
                self.proc = subprocess.Popen(
                    cmd, pass_fds=[theirs.fileno()], env=self.env, stdin=subprocess.DEVNULL,
                    stdout=subprocess.DEVNULL, start_new_session=True,
                    cwd=slot.workdir,  # as jupyter_client starts _launch.py: bwrap's PWD
                )  # fmt: skip
            except OSError as exc:
                errors.append(exc)
                started.set()
                self.dead.set()
                return
            started.set()
            self.proc.wait()
            self.dead.set()

        threading.Thread(target=keep, name=f"fork-server-{slot.uid}", daemon=True).start()
        started.wait()
        theirs.close()
        if errors:
            raise ForkServerError(f"bwrap did not start: {errors[0]}")
        hello = self._read(START_TIMEOUT)
        if "pid" not in hello:
            raise ForkServerError(hello.get("error", f"unexpected answer {hello}"))
        self.pid = outer_pid(hello["pid"], [self.proc.pid])
        if self.pid is None:
            raise ForkServerError("the template's pid is not found under bwrap")

    def _read(self, timeout: float) -> dict:
        self.sock.settimeout(timeout)
        data = b""
        try:
            while not data.endswith(b"\n"):
                chunk = self.sock.recv(65536)
                if not chunk:
                    raise ForkServerError("the template has exited")
                data += chunk
        except OSError as exc:
            raise ForkServerError(f"the template does not answer: {exc}") from exc
        return json.loads(data)

    def request(self, op: str, timeout: float = REQUEST_TIMEOUT, **kw) -> dict:
        with self.lock:
            if self.dead.is_set():
                raise ForkServerError("the template has exited")
            try:
                self.sock.sendall(json.dumps({"op": op, **kw}).encode() + b"\n")
            except OSError as exc:
                raise ForkServerError(f"the template does not listen: {exc}") from exc
            return self._read(timeout)

    def start_kernel(self, argv: list[str], env: dict) -> ForkedKernel:
        wrong = [k for k in STARTUP_ENV if env.get(k) != self.env.get(k)]
        wrong += [k for k in env if k.startswith("PYTHON") and k not in STARTUP_ENV]
        if wrong:
            raise ValueError(f"the kernel's {', '.join(wrong)} differ from the template's")
        path = os.path.join(self.slot.workdir, LAUNCH_FILE)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o600)
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump({"argv": argv, "env": env}, f)
        os.chown(path, self.slot.uid, self.slot.gid)
        reply = self.request("start")
        if "pid" not in reply:
            raise ForkServerError(reply.get("error", f"unexpected answer {reply}"))
        pid = outer_pid(reply["pid"], [self.pid], depth=1)
        if pid is None:
            raise ForkServerError(f"the kernel {reply['pid']} is not found under the template")
        return ForkedKernel(self, reply["pid"], pid)

    def reap(self, inner: int) -> int | None:
        return self.request("reap", pid=inner).get("status")

    def close(self) -> None:
        try:
            self.sock.close()  # the template reads the end of its input, and exits
        except OSError:
            pass
        if self.proc is not None and not self.dead.wait(2.0):
            self.proc.kill()
            self.dead.wait(5.0)


class ForkedKernel:
    """A kernel forked by the template, as jupyter_client's provisioner uses a ``Popen``:
    ``pid`` (outside), ``poll``, ``wait``, ``send_signal``, ``kill``, ``terminate``. The
    template keeps it as a zombie until :meth:`poll` sees it dead and reaps it, so its pid
    is never another process's while this object may signal it."""

    stdin = stdout = stderr = None

    def __init__(self, server: ForkServer, inner: int, pid: int):
        self.server, self.inner, self.pid = server, inner, pid
        self.returncode: int | None = None

    def poll(self) -> int | None:
        if self.returncode is not None:
            return self.returncode
        if _state(self.pid) not in (None, "Z", "X"):
            return None
        try:
            status = self.server.reap(self.inner)
        except ForkServerError:
            status = -signal.SIGKILL  # the template and its sandbox are gone
        if status is not None:
            self.returncode = status
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if deadline is not None and time.monotonic() > deadline:
                raise subprocess.TimeoutExpired(str(self.pid), timeout)
            time.sleep(0.02)
        return self.returncode

    def send_signal(self, signum: int) -> None:
        if self.returncode is None:
            os.kill(self.pid, signum)

    def kill(self) -> None:
        self.send_signal(signal.SIGKILL)

    def terminate(self) -> None:
        self.send_signal(signal.SIGTERM)


def launch(spec: dict, kernel_cmd: list[str], env: dict, box_uid: int) -> ForkedKernel | None:
    """Fork the kernel of ``kernel_cmd`` (jupyter_client's, after ``_launch.py``'s ``--``)
    from the slot's template; None when it cannot (said on stderr once per slot): the caller
    then launches it through ``_launch.py``."""
    s = slot_of(box_uid)
    if s is None or s.broken is not None or spec["workdir"] != s.workdir:
        return None
    cmd, kenv = _launch.prepare(spec, list(kernel_cmd), environ=env)
    kenv.pop("JPY_PARENT_PID", None)  # as under bwrap: its parent is not the grader
    try:
        if s.server is None:
            template_env = {k: kenv[k] for k in STARTUP_ENV if k in kenv}
            s.server = ForkServer(s, spec, template_env)
        return s.server.start_kernel(cmd, kenv)
    except ValueError as exc:  # this kernel only
        print(f"WARNING: {exc}: launched, not forked", file=sys.stderr)
        _drop_launch_file(s)
        return None
    except (ForkServerError, OSError) as exc:
        _drop_launch_file(s)
        s.fail(str(exc))
        return None


def _drop_launch_file(s: Slot) -> None:
    try:
        os.unlink(os.path.join(s.workdir, LAUNCH_FILE))
    except OSError:
        pass
