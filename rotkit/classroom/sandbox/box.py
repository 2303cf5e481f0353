"""One worker slot's sandbox (:class:`Sandbox`): who its kernels run as, with which limits, in
which private directory; and matplotlib's font list, made once for the run
(:func:`font_list`)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from .cmdline import bwrap_args, kernel_env
from .processes import kill_user_processes

#: Resource limits of a student's kernel (see ``man setrlimit``); generous for the course,
#: tight enough that a fork bomb, a runaway allocation or a file of 100 GB stop early.
DEFAULT_LIMITS = {
    "RLIMIT_AS": 6 * 2**30,
    "RLIMIT_FSIZE": 256 * 2**20,
    "RLIMIT_NPROC": 512,
    "RLIMIT_CORE": 0,
}


def grader_path_env() -> dict:
    """The kernel's ``PYTHONPATH``: the folder of the rotkit this grader imported, first, so
    that the kernel imports the very same rotkit whatever the venv has installed (an editable
    install from another folder would otherwise win, a folder the sandbox does not show);
    ``ROTKIT_GRADER_ROTKIT``: that package's directory, for the kernel to check
    (:data:`rotkit.classroom.canary.PROBE`)."""
    import rotkit

    here = os.path.dirname(os.path.realpath(rotkit.__file__))
    return {"PYTHONPATH": os.path.dirname(here), "ROTKIT_GRADER_ROTKIT": here}


@dataclass
class Sandbox:
    """One worker slot's identity: who the kernel runs as and with which limits."""

    uid: int | None = None
    gid: int | None = None
    user: str | None = None
    limits: dict = field(default_factory=lambda: dict(DEFAULT_LIMITS))
    bwrap: str | None = None  # the bubblewrap each kernel runs under (root only)
    #: kernels forked from a template started once per slot (:mod:`.fork_server`; bwrap only)
    fork_server: bool = False
    channels: dict = field(default_factory=dict, repr=False)  # workdir -> its sockets' folder
    #: matplotlib's font list (file name, text), built once for the run (:func:`font_list`)
    fonts: tuple[str, str] | None = field(default=None, repr=False)

    @property
    def isolated(self) -> bool:
        return self.uid is not None

    @property
    def forked(self) -> bool:
        """Whether this slot's kernels come from its fork server: its workdir and channels
        folder are then the slot's own, fixed, emptied after each kernel."""
        return self.fork_server and self.isolated and bool(self.bwrap)

    def make_workdir(self, support_files: list[tuple[str, str]] = ()) -> str:
        """A fresh private directory for one notebook's kernel, owned by the student user.

        ``support_files``: (source path, name) pairs copied in (the assignment's data files).
        The notebook itself is not copied: the kernel receives its cells from the grader one
        at a time, and the sanitized notebook holds the hidden tests.
        """
        slot = None
        if self.forked:
            from . import fork_server

            slot = fork_server.slot(self)
            workdir = slot.workdir
            fork_server.empty(workdir)
        else:
            workdir = tempfile.mkdtemp(prefix="rotkit-kernel-")
        for src, name in support_files:
            dest = Path(workdir, name)
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(src, dest)
        if self.fonts:
            # the kernel's MPLCONFIGDIR (_launch.py) starts with the font list, which
            # matplotlib would otherwise rebuild in every kernel (a quarter of a second)
            name, text = self.fonts
            Path(workdir, ".matplotlib").mkdir()
            Path(workdir, ".matplotlib", name).write_text(text, encoding="utf-8")
        if self.isolated:
            for root, dirs, files in os.walk(workdir):
                for n in dirs + files:
                    os.chown(os.path.join(root, n), self.uid, self.gid)
            os.chown(workdir, self.uid, self.gid)
        os.chmod(workdir, 0o700)
        if self.isolated and self.bwrap:
            # the kernel's Unix sockets: a folder of root's, writable by the student's group
            # until the kernel has bound them (SandboxKernelManager then seals it), so that the
            # kernel cannot swap a socket for a symlink to another socket of this machine, which
            # the grader, as root, would then connect to (the workdir cannot hold them: the
            # kernel owns it and could rename anything in it)
            if slot is not None:
                channels = slot.channels
                fork_server.empty(channels)
            else:
                channels = tempfile.mkdtemp(prefix="rotkit-channels-")
            os.chown(channels, 0, self.gid)
            os.chmod(channels, 0o770)
            self.channels[workdir] = channels
        return workdir

    def spec(self, workdir: str) -> dict:
        return {
            "uid": self.uid,
            "gid": self.gid,
            "workdir": workdir,
            "limits": self.limits if self.isolated else {},
            "env": kernel_env(),
            "debug": bool(os.environ.get("ROTKIT_KERNEL_DEBUG")),
            "bwrap": bwrap_args(self.bwrap, workdir, self.channels.get(workdir))
            if self.isolated and self.bwrap
            else None,
            "channels": self.channels.get(workdir),
            "fork_server": self.forked,
        }

    def cleanup(self, workdir: str | None) -> None:
        """Kill what the student's code left running (only for a sandbox user), drop workdir."""
        if self.isolated:
            kill_user_processes(self.uid)
        if workdir and self.forked:
            from . import fork_server

            s = fork_server.slot(self)
            if workdir == s.workdir:  # the slot's folders stay, empty, for its next kernel
                for d in (s.workdir, self.channels.pop(workdir, s.channels)):
                    fork_server.empty(d)
                return
        if workdir:
            shutil.rmtree(workdir, ignore_errors=True)
            channels = self.channels.pop(workdir, None)
            if channels:
                shutil.rmtree(channels, ignore_errors=True)


def font_list() -> tuple[str, str] | None:
    """matplotlib's font list as a kernel with a fresh ``MPLCONFIGDIR`` and an empty home
    builds it, made once by the grader (this Python, ``-I``, nothing of the student's):
    ``(file name, JSON text)``, or None if it could not be made (each kernel then builds
    its own). A font it lists that the sandbox does not show makes matplotlib rebuild the
    list in that kernel, as it does anywhere a cached font has gone."""
    with tempfile.TemporaryDirectory(prefix="rotkit-fonts-") as tmp:
        env = {"PATH": os.environ.get("PATH", ""), "HOME": tmp, "MPLCONFIGDIR": tmp,
               "MPLBACKEND": "Agg"}  # fmt: skip
        try:
            subprocess.run(
                [sys.executable, "-I", "-c", "import matplotlib.font_manager"],
                env=env, cwd=tmp, capture_output=True, timeout=120, check=True,
            )  # fmt: skip
        except (OSError, subprocess.SubprocessError):
            return None
        made = sorted(Path(tmp).glob("fontlist-*.json"))
        return (made[0].name, made[0].read_text(encoding="utf-8")) if made else None
