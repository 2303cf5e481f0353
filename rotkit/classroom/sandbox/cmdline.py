"""bubblewrap's command line: what a student's kernel sees (:func:`bwrap_args`), and whether
bubblewrap is to be used at all (:func:`bwrap_path`)."""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

#: The kernel's environment beyond PATH/LANG: one thread per BLAS (many kernels run side by
#: side), a headless matplotlib.
KERNEL_ENV = {
    "MPLBACKEND": "Agg",
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "PYDEVD_DISABLE_FILE_VALIDATION": "1",
}

#: The variables that choose OpenBLAS's and NumPy's code paths as they load: the grader's own
#: are passed on to the kernel (where an administrator sets ``OPENBLAS_CORETYPE``, the
#: detected kernel is slow or broken there), ``c.RotkitCourse.kernel_env`` winning. Another
#: path gives other last bits, which no grade depends on.
NUMERIC_ENV = ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "NPY_DISABLE_CPU_FEATURES",
               "NPY_ENABLE_CPU_FEATURES")  # fmt: skip


def kernel_env(environ=None) -> dict:
    """:data:`KERNEL_ENV` and the grader's own :data:`NUMERIC_ENV` (``environ``: default this
    process's environment)."""
    environ = os.environ if environ is None else environ
    return {**KERNEL_ENV, **{k: environ[k] for k in NUMERIC_ENV if k in environ}}


#: Set to 1 to grade as root without bubblewrap (users only, network open, course chmod-ed).
WITHOUT_BWRAP = "ROTKIT_WITHOUT_BWRAP"

#: The files of /etc a kernel sees (what the dynamic linker, time zones, user names, fonts and
#: MIME types need); the rest of /etc (configurations, credentials) is not there.
ETC_FILES = (
    "ld.so.cache", "ld.so.conf", "ld.so.conf.d", "localtime", "timezone", "passwd", "group",
    "nsswitch.conf", "hosts", "protocols", "services", "mime.types", "fonts", "os-release",
)  # fmt: skip

#: Size of the kernel's own /tmp and /dev/shm (memory), in bytes.
TMPFS_SIZE = 64 * 2**20


class SandboxUnavailable(SystemExit):
    """The grader runs as root but cannot sandbox the kernels (bwrap missing or failing)."""


def bwrap_path(required: bool = True) -> str | None:
    """The bubblewrap to run as root, or None when not root or asked not to. Missing as root:
    :class:`SandboxUnavailable` (``required``) or None."""
    if os.geteuid() != 0 or os.environ.get(WITHOUT_BWRAP) == "1":
        return None
    found = shutil.which("bwrap")
    if found is None and required:
        raise SandboxUnavailable(
            "make grade runs as root but bubblewrap is not installed: student kernels would "
            "reach the network and the gradebook. Install it (apt-get install bubblewrap), or "
            f"set {WITHOUT_BWRAP}=1 to grade with the weaker isolation (sandbox users only)."
        )
    return found


def visible_paths() -> list[str]:
    """The directories a kernel sees read-only besides /usr: the prefixes of the Python that
    runs it (the venv and its base Python) and the rotkit package (an editable install's
    source folder: the package's own directory, not the repository around it)."""
    import rotkit

    paths = [sys.prefix, sys.exec_prefix, sys.base_prefix, sys.base_exec_prefix]
    paths.append(os.path.dirname(os.path.realpath(rotkit.__file__)))
    out = []
    for p in paths:
        out += [os.path.abspath(p), os.path.realpath(p)]
    return list(dict.fromkeys(out))


def _under(path: str, parent: str) -> bool:
    return path == parent or path.startswith(parent.rstrip("/") + "/")


def bwrap_args(bwrap: str, workdir: str, channels: str | None = None) -> list[str]:
    """bubblewrap's command line for one kernel (without the command to run in it).

    Run by root, without a user namespace: the kernel's uid is the sandbox user's own, on this
    machine as in the sandbox (``_launch.py`` drops to it inside, the only capabilities left to
    it for that being CAP_SETUID and CAP_SETGID, lost with the drop; bwrap sets no_new_privs).
    No ``--new-session``: the grader interrupts a cell by signalling the kernel's process group.
    ``channels``: the directory of the kernel's Unix sockets (see
    :meth:`~rotkit.classroom.sandbox.Sandbox.make_workdir`).
    """
    a = [
        bwrap, "--unshare-net", "--unshare-pid", "--unshare-ipc", "--unshare-uts",
        "--unshare-cgroup-try", "--hostname", "rotkit-kernel", "--die-with-parent",
        "--cap-drop", "ALL", "--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID",
        "--ro-bind", "/usr", "/usr",
    ]  # fmt: skip
    for name in ("bin", "sbin", "lib", "lib32", "lib64", "libx32"):
        p = "/" + name
        if os.path.islink(p):
            a += ["--symlink", os.readlink(p), p]
        elif os.path.isdir(p):
            a += ["--ro-bind", p, p]
    a += ["--perms", "0755", "--dir", "/etc"]
    for name in ETC_FILES:
        if os.path.exists("/etc/" + name):
            a += ["--ro-bind", "/etc/" + name, "/etc/" + name]
    a += ["--dev", "/dev", "--proc", "/proc"]
    for tmp in ("/tmp", "/dev/shm"):
        a += ["--perms", "1777", "--size", str(TMPFS_SIZE), "--tmpfs", tmp]
    covered = ["/usr"]  # host directories bound at their own path
    made = {"/", "/etc", "/dev", "/proc", "/tmp"}
    binds = [("--ro-bind", os.path.realpath(p), p) for p in visible_paths()]
    binds += [("--bind", d, d) for d in (workdir, channels) if d]
    for how, src, dest in binds:
        if how == "--ro-bind" and any(_under(dest, c) for c in covered):
            continue  # visible already (a Python in /usr, a package inside the venv)
        for parent in reversed(Path(dest).parents):
            d = str(parent)
            if d not in made and not any(_under(d, c) for c in covered):
                a += ["--perms", "0755", "--dir", d]  # else made 0700, closed to the kernel
                made.add(d)
        a += [how, src, dest]
        covered.append(dest)
    return a
