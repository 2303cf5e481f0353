"""Where a student's code runs: an unprivileged user, a sandbox without network, limits.

When the grader runs as root (CI, a grading server), each worker slot ``k`` runs its kernels as
its own system user ``rotkit-student-k`` (created on first use, no home, no login shell), so a
student's code cannot read the instructor's files, signal the grader, or look at another
student's kernel running beside it. Each kernel also runs under bubblewrap (``bwrap``, Debian's
``bubblewrap``, the sandbox Flatpak uses; :func:`bwrap_args`): its own network namespace with
nothing but a loopback of its own (no address of this machine or any other can be reached; the
grader talks to the kernel over Unix sockets, jupyter_client's ``ipc`` transport, in a folder of
root's sealed once the kernel has bound them), its own PID, IPC and UTS namespaces, and a
filesystem that holds only ``/usr``, a few files of ``/etc``, the Python that runs it, the
rotkit package, and its private directory. The course folder is not in it at all, so nothing
of the instructor's is chmod-ed; :func:`probe` checks, as the student user in the sandbox, that
the sandbox starts, has no network and reads none of the course's private paths.

As root without ``bwrap`` the grader refuses to start (:class:`SandboxUnavailable`) unless
``ROTKIT_WITHOUT_BWRAP=1`` asks for the weaker isolation of before: users only, the network
open, the course's private paths closed to "other" users (:func:`lock_down`) and the
directories above the Python made traversable (:func:`make_reachable`).

When the grader is not root it cannot change user: the kernels then run with the grader's own
rights, in a private directory, without bubblewrap, and :func:`status` says so loudly.

One module per job:

- :mod:`.cmdline` — bubblewrap's command line (what the kernel sees), whether to use it;
- :mod:`.box` — :class:`Sandbox`, one worker slot: its user, limits, private directory,
  environment; the font list made once per run;
- :mod:`.users` — the sandbox users and the slots that hold them, :func:`sandboxes`,
  :func:`status`, and without bubblewrap :func:`make_reachable`;
- :mod:`.kernel` — :class:`SandboxKernelManager`, which starts the kernel through
  ``_launch.py`` (the privilege drop, inside the sandbox) and reads its CPU time;
- :mod:`.processes` — the kernel's processes in ``/proc``: their CPU time
  (:class:`ProcessTree`), :func:`kill_user_processes`;
- :mod:`.probe` — the course's private paths, the chmod fallback, :func:`probe`;
- :mod:`.fork_server` — as root with bubblewrap, one sandbox per worker slot holding a
  template (``_template.py``: root with CAP_SETUID/CAP_SETGID only, the kernels' imports
  done once, never running a student's code) that forks each kernel, dropped to the slot
  user; nothing of a kernel survives into the next (``c.RotkitCourse.fork_server``).
"""

from .box import DEFAULT_LIMITS, Sandbox, font_list, grader_path_env
from .cmdline import (
    ETC_FILES,
    KERNEL_ENV,
    TMPFS_SIZE,
    WITHOUT_BWRAP,
    SandboxUnavailable,
    bwrap_args,
    bwrap_path,
    visible_paths,
)
from .kernel import LAUNCHER, SandboxKernelManager
from .probe import PROBE_OK, lock_down, private_paths, probe
from .processes import ProcessTree, kill_user_processes
from .users import USER_PREFIX, make_reachable, release_all, sandboxes, status

__all__ = [
    "DEFAULT_LIMITS",
    "ETC_FILES",
    "KERNEL_ENV",
    "LAUNCHER",
    "PROBE_OK",
    "TMPFS_SIZE",
    "USER_PREFIX",
    "WITHOUT_BWRAP",
    "ProcessTree",
    "Sandbox",
    "SandboxKernelManager",
    "SandboxUnavailable",
    "bwrap_args",
    "bwrap_path",
    "font_list",
    "grader_path_env",
    "kill_user_processes",
    "lock_down",
    "make_reachable",
    "private_paths",
    "probe",
    "release_all",
    "sandboxes",
    "status",
    "visible_paths",
]
