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
"""

from __future__ import annotations

import asyncio
import json
import os
import pwd
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from jupyter_client.manager import AsyncKernelManager
from traitlets import Any as AnyTrait
from traitlets import Dict

LAUNCHER = str(Path(__file__).with_name("_launch.py"))
USER_PREFIX = "rotkit-student-"

#: Resource limits of a student's kernel (see ``man setrlimit``); generous for the course,
#: tight enough that a fork bomb, a runaway allocation or a file of 100 GB stop early.
DEFAULT_LIMITS = {
    "RLIMIT_AS": 6 * 2**30,
    "RLIMIT_FSIZE": 256 * 2**20,
    "RLIMIT_NPROC": 512,
    "RLIMIT_CORE": 0,
}

#: The kernel's environment beyond PATH/LANG: one thread per BLAS (many kernels run side by
#: side), a headless matplotlib.
KERNEL_ENV = {
    "MPLBACKEND": "Agg",
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "PYDEVD_DISABLE_FILE_VALIDATION": "1",
}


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
    ``channels``: the directory of the kernel's Unix sockets (see :meth:`Sandbox.make_workdir`).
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


@dataclass
class Sandbox:
    """One worker slot's identity: who the kernel runs as and with which limits."""

    uid: int | None = None
    gid: int | None = None
    user: str | None = None
    limits: dict = field(default_factory=lambda: dict(DEFAULT_LIMITS))
    bwrap: str | None = None  # the bubblewrap each kernel runs under (root only)
    channels: dict = field(default_factory=dict, repr=False)  # workdir -> its sockets' folder
    #: matplotlib's font list (file name, text), built once for the run (:func:`font_list`)
    fonts: tuple[str, str] | None = field(default=None, repr=False)

    @property
    def isolated(self) -> bool:
        return self.uid is not None

    def make_workdir(self, support_files: list[tuple[str, str]] = ()) -> str:
        """A fresh private directory for one notebook's kernel, owned by the student user.

        ``support_files``: (source path, name) pairs copied in (the assignment's data files).
        The notebook itself is not copied: the kernel receives its cells from the grader one
        at a time, and the sanitized notebook holds the hidden tests.
        """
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
            "env": KERNEL_ENV,
            "debug": bool(os.environ.get("ROTKIT_KERNEL_DEBUG")),
            "bwrap": bwrap_args(self.bwrap, workdir, self.channels.get(workdir))
            if self.isolated and self.bwrap
            else None,
            "channels": self.channels.get(workdir),
        }

    def cleanup(self, workdir: str | None) -> None:
        """Kill what the student's code left running (only for a sandbox user), drop workdir."""
        if self.isolated:
            kill_user_processes(self.uid)
        if workdir:
            shutil.rmtree(workdir, ignore_errors=True)
            channels = self.channels.pop(workdir, None)
            if channels:
                shutil.rmtree(channels, ignore_errors=True)


class SandboxKernelManager(AsyncKernelManager):
    """A kernel manager that starts the kernel through :mod:`rotkit.classroom._launch`."""

    sandbox_spec = AnyTrait(None, allow_none=True)
    extra_env = Dict({}, help="variables added to the kernel's environment (whose variant)")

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

    def format_kernel_cmd(self, extra_arguments=None):
        cmd = super().format_kernel_cmd(extra_arguments)
        if self.sandbox_spec is None:
            return cmd
        return [sys.executable, "-I", LAUNCHER, json.dumps(self.sandbox_spec), "--", *cmd]


def kill_user_processes(uid: int) -> int:
    """SIGKILL every process whose real uid is ``uid`` (a sandbox user, never a person)."""
    if uid is None or uid == 0 or uid == os.getuid():
        raise ValueError("refusing to kill the processes of a non-sandbox user")
    killed = 0
    for _ in range(3):
        pids = []
        for entry in os.listdir("/proc"):
            if not entry.isdigit():
                continue
            try:
                if os.stat(f"/proc/{entry}").st_uid == uid:
                    pids.append(int(entry))
            except OSError:
                continue
        if not pids:
            break
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
                killed += 1
            except OSError:
                pass
        time.sleep(0.05)
    return killed


_CLAIMED: dict[int, int] = {}


def _claim(k: int) -> bool:
    """Hold sandbox user ``k`` for this process (an exclusive lock file), so that two grading
    runs on one machine (two instructors, parallel test workers) never share a user: after a
    notebook, every process of its user is killed."""
    import fcntl

    if k in _CLAIMED:
        return False
    fd = os.open(f"/tmp/.{USER_PREFIX}{k}.lock", os.O_RDWR | os.O_CREAT, 0o600)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return False
    _CLAIMED[k] = fd
    return True


def release_all() -> None:
    """Give back the sandbox users this process holds."""
    while _CLAIMED:
        _, fd = _CLAIMED.popitem()
        os.close(fd)


def _ensure_user(name: str) -> tuple[int, int]:
    try:
        entry = pwd.getpwnam(name)
    except KeyError:
        useradd = shutil.which("useradd") or "/usr/sbin/useradd"
        subprocess.run(
            [useradd, "--system", "--no-create-home", "--home-dir", "/nonexistent",
             "--shell", "/usr/sbin/nologin", "--user-group", name],
            check=True, capture_output=True, text=True,
        )  # fmt: skip
        entry = pwd.getpwnam(name)
    return entry.pw_uid, entry.pw_gid


def make_reachable(paths=None) -> list[str]:
    """Let the sandbox users *traverse* (o+x, never list or read) the directories above the
    Python that runs the kernels and its packages (e.g. a Python installed in /root/.pyenv).
    Returns the directories changed."""
    if paths is None:
        import rotkit

        paths = [
            os.path.realpath(sys.executable),
            os.path.realpath(sys.base_prefix),
            sys.prefix,
            os.path.dirname(os.path.dirname(os.path.realpath(rotkit.__file__))),
        ]
    changed = []
    for path in paths:
        d = Path(path)
        d = d if d.is_dir() else d.parent
        for p in [d, *d.parents]:
            mode = stat.S_IMODE(p.stat().st_mode)
            if not mode & 0o001:
                os.chmod(p, mode | 0o001)
                changed.append(str(p))
    return sorted(set(changed))


def status() -> tuple[bool, str]:
    """Whether kernels can run as unprivileged users here, and why not."""
    if os.geteuid() != 0:
        return False, (
            "the grader is not root: student kernels run with YOUR rights and can read the "
            "solutions and the gradebook. Grade as root (or in CI) for isolation."
        )
    if bwrap_path() is None:
        return True, (
            "student kernels run as unprivileged users " + USER_PREFIX + "<k>, WITHOUT "
            f"bubblewrap ({WITHOUT_BWRAP}=1): they can reach the network"
        )
    return True, (
        "student kernels run as unprivileged users " + USER_PREFIX + "<k>, each in a "
        "bubblewrap sandbox without network"
    )


def sandboxes(n: int, isolate: bool = True) -> list[Sandbox]:
    """``n`` worker identities; unprivileged users when possible (loud warning otherwise)."""
    ok, why = status()
    if not (ok and isolate):
        if isolate:
            print(f"WARNING: {why}", file=sys.stderr)
        return [Sandbox() for _ in range(n)]
    bwrap = bwrap_path()
    if bwrap is None:
        print(f"WARNING: {why}", file=sys.stderr)
    changed = [] if bwrap else make_reachable()  # bwrap binds the Python in, as root
    if changed:
        print(
            "note: made traversable (o+x, not listable) for the sandbox users, so that they "
            "can run this Python: " + ", ".join(changed),
            file=sys.stderr,
        )
    boxes = []
    k = -1
    while len(boxes) < n:
        k += 1
        if not _claim(k):  # another grading run on this machine uses this user now
            continue
        try:
            uid, gid = _ensure_user(f"{USER_PREFIX}{k}")
        except (OSError, subprocess.CalledProcessError) as exc:
            detail = getattr(exc, "stderr", "") or exc
            print(
                f"WARNING: could not create the sandbox user {USER_PREFIX}{k} ({detail}): "
                "student kernels run with the grader's rights.",
                file=sys.stderr,
            )
            return [Sandbox() for _ in range(n)]
        boxes.append(Sandbox(uid=uid, gid=gid, user=f"{USER_PREFIX}{k}", bwrap=bwrap))
    fonts = font_list()
    for box in boxes:
        box.fonts = fonts
    return boxes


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


def private_paths(coursedir) -> list[Path]:
    """The course's paths a student must not read during grading."""
    root = Path(coursedir.root).resolve()
    paths = [
        root / coursedir.source_directory,
        root / coursedir.submitted_directory,
        root / coursedir.autograded_directory,
        root / coursedir.feedback_directory,
        root / ".git",
        root / "nbgrader_config.py",
        root / "gradebook.db",
    ]
    url = coursedir.db_url
    if url.startswith("sqlite:///"):
        paths.append(Path(url[len("sqlite:///") :]))
    return list(dict.fromkeys(p for p in paths))


def lock_down(coursedir) -> list[Path]:
    """The private paths that exist, for :func:`probe` to check. Without bubblewrap (as root
    with ``ROTKIT_WITHOUT_BWRAP=1``), also remove their "other" permission bits (group bits are
    kept, for a course shared by several instructors); under bubblewrap the kernel does not see
    the course at all, and nothing is changed."""
    done = []
    chmod = bwrap_path(required=False) is None
    for p in private_paths(coursedir):
        if p.exists() or p.is_symlink():
            mode = stat.S_IMODE(p.lstat().st_mode)
            if chmod and mode & 0o007:
                os.chmod(p, mode & ~0o007)
            done.append(p)
    return done


PROBE_OK = "rotkit-probe-ok"


def probe(box: Sandbox, paths: list[Path]) -> list[str]:
    """As the sandbox user, in the kernels' sandbox, try to read each path; return the ones it
    could read. Raises :class:`SandboxUnavailable` if the sandbox does not start, or if it has a
    network interface other than its loopback."""
    if not box.isolated:
        return []
    code = (
        "import os,socket,sys\n"
        "for p in sys.argv[1:]:\n"
        "    try:\n"
        "        os.listdir(p) if os.path.isdir(p) else open(p,'rb').read(1)\n"
        "        print(p)\n"
        "    except OSError:\n"
        "        pass\n"
        "print('net', *sorted(n for _, n in socket.if_nameindex()))\n"
        f"print({PROBE_OK!r}, os.getuid())\n"
    )
    workdir = box.make_workdir()
    spec = dict(box.spec(workdir), debug=True)  # keep its output
    try:
        out = subprocess.run(
            [sys.executable, "-I", LAUNCHER, json.dumps(spec), "--", sys.executable, "-I", "-c",
             code, *map(str, paths)],
            capture_output=True, text=True, timeout=60,
        )  # fmt: skip
    finally:
        box.cleanup(workdir)
    lines = out.stdout.splitlines()
    if f"{PROBE_OK} {box.uid}" not in lines:
        raise SandboxUnavailable(
            f"the student kernels' sandbox does not start ({' '.join(spec['bwrap'] or [])[:60]}"
            f"...): {out.stderr.strip()[-800:]}"
            + (f"\nSet {WITHOUT_BWRAP}=1 to grade without bubblewrap." if box.bwrap else "")
        )
    if box.bwrap and "net lo" not in lines:
        raise SandboxUnavailable(f"the kernels' sandbox has a network: {lines}")
    return [line for line in lines if line and not line.startswith(("net ", PROBE_OK))]
