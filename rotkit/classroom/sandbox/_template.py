"""The fork server's template: one per worker slot, inside that slot's bubblewrap (run by the
grader, see :mod:`rotkit.classroom.sandbox.fork_server`).

Usage (what :class:`~rotkit.classroom.sandbox.fork_server.ForkServer` runs under bwrap)::

    python _template.py FD '<json spec>'

Root in the sandbox with CAP_SETUID and CAP_SETGID only, as ``_launch.py``'s inner launcher is
(bwrap drops every other capability and sets no_new_privs). It imports once what every kernel
imports (ipykernel, NumPy, SymPy, matplotlib with Agg, rotkit), then serves requests on the
socket ``FD`` (one JSON line each, from the grader only: the socket is one end of a socket pair,
no path to connect to). It never runs a student's code. For each kernel (``start``) it:

1. checks that nothing of the previous kernel survives: a child dropped to the slot user
   empties /tmp, /dev/shm and /var/tmp and removes the user's System V IPC objects (what root
   with two capabilities may not do), then the template checks that they are empty and that no
   process of the user is left in the sandbox (the grader killed them all, outside);
2. forks the kernel: the child sets the limits, drops to the slot user (irreversibly, checked
   as ``_launch.enter`` does), reads the kernel's command line and environment from
   ``.kernel-launch.json`` in the workdir (written there by the grader, so that nothing of one
   student's passes through the template's memory to the next one's kernel), and runs
   ``ipykernel_launcher`` as ``python -m`` does (same ``sys.argv``, ``sys.path``, ``__main__``,
   cwd, environment, signal dispositions as ``_launch.py``'s kernel).

The template keeps each kernel as a zombie until the grader asks (``reap``): its pid, seen from
outside, cannot be reused while the grader may still signal it.

Standard library only, besides the modules it preloads; imported by nothing.
"""

import json
import os
import resource
import signal
import socket
import sys

#: What every kernel imports (the notebooks' first cell and ipykernel itself), and what the
#: course's notebooks import later on in most kernels (measured, December 2026: 0.1 to 0.3 s
#: of CPU in each kernel): ipykernel's debugger (debugpy, at the kernel's start), ipywidgets
#: (the sliders), what ``sympy.simplify`` and SymPy's matrices import at their first use, and
#: the course's exercises (:data:`CATALOG`).
PRELOAD = (
    "numpy", "sympy", "matplotlib", "matplotlib.pyplot", "matplotlib.backends.backend_agg",
    "ipykernel.kernelapp", "ipykernel.ipkernel", "ipykernel.debugger", "IPython.display",
    "ipywidgets", "sympy.combinatorics", "sympy.physics.units", "rotkit", "rotkit.sym",
    "rotkit.plot", "rotkit.grading", "rotkit.textbook",
)  # fmt: skip
#: The module whose ``load()`` imports every exercise's modules (the first ``check`` would).
CATALOG = "rotkit.grading.catalog"

LAUNCH_FILE = ".kernel-launch.json"
#: What a kernel can write to in the sandbox besides its workdir, and what outlives its
#: processes there: emptied before each kernel (/dev/mqueue, the IPC namespace's POSIX
#: message queues, is mounted in the fork server's sandbox for that).
SCRATCH = ("/tmp", "/dev/shm", "/var/tmp", "/dev/mqueue")

#: keyctl(2)'s system call number: the slot user's keyrings (``@u``, ``@us``) outlive its
#: processes, so they are cleared too.
KEYCTL = {"x86_64": 250, "aarch64": 219}
SIGNALS = [s for s in signal.valid_signals() if s not in (signal.SIGKILL, signal.SIGSTOP)]


def preload(spec):
    """The imports, as the slot user (real and effective ids, the saved one kept root's to
    come back: the workdir, with matplotlib's font list in it, is the user's, 0700, and
    matplotlib checks it with ``access``, the real uid) in the workdir (where matplotlib
    looks for a matplotlibrc), as the kernel does them; nothing of a student's has run yet."""
    os.setresgid(spec["gid"], spec["gid"], 0)
    os.setresuid(spec["uid"], spec["uid"], 0)
    before = dict(os.environ)
    try:
        os.chdir(spec["workdir"])
        for name in PRELOAD:
            __import__(name)
        __import__(CATALOG)
        sys.modules[CATALOG].load()
        # what the imports wrote into the environment (debugpy: PYDEVD_USE_FRAME_EVAL), which
        # each kernel's own imports would have written into its own
        spec["_environ_set"] = {k: v for k, v in os.environ.items() if k not in before}
    finally:
        os.chdir("/")
        os.setresuid(0, 0, 0)
        os.setresgid(0, 0, 0)


def drop(spec):
    """Set the limits, clear the groups, become the slot user for good (as ``_launch.enter``)."""
    uid, gid = spec["uid"], spec["gid"]
    for name, value in spec.get("limits", {}).items():
        resource.setrlimit(getattr(resource, name), (value, value))
    os.setgroups([])
    os.setgid(gid)
    os.setuid(uid)
    if os.getuid() != uid or os.geteuid() != uid or os.getgid() != gid or os.getgroups():
        raise SystemExit("could not drop privileges")
    try:
        os.setuid(0)
    except PermissionError:
        pass
    else:
        raise SystemExit("could take root back")


def _kept(path, spec):
    """Whether ``path`` is, or leads to, a folder bound into the sandbox (the workdir and the
    channels folder, which live in the grader's /tmp): bwrap's, never the student's."""
    return any(k == path or k.startswith(path + "/") for k in spec["keep"])


def _clean(path, spec):
    for entry in os.scandir(path):
        if _kept(entry.path, spec):
            continue
        try:
            if entry.is_dir(follow_symlinks=False):
                os.chmod(entry.path, 0o700)
                _clean(entry.path, spec)
                os.rmdir(entry.path)
            else:
                os.unlink(entry.path)
        except OSError:
            pass


def _ipc_ids(kind, uid=None):
    """(id, owner uid) of the System V objects of this IPC namespace (``/proc/sysvipc``)."""
    out = []
    try:
        with open(f"/proc/sysvipc/{kind}") as f:
            header = f.readline().split()
            key = {"shm": "shmid", "sem": "semid", "msg": "msqid"}[kind]
            for line in f:
                fields = dict(zip(header, line.split(), strict=False))
                out.append((int(fields[key]), int(fields["uid"])))
    except OSError:
        pass
    return [i for i, u in out if uid is None or u == uid]


def cleaner(spec):
    """In a child dropped to the slot user: empty the scratch folders, remove its IPC objects."""
    import ctypes

    drop(spec)
    for path in SCRATCH:
        if os.path.isdir(path):
            _clean(path, spec)
    libc = ctypes.CDLL(None, use_errno=True)
    keyctl = KEYCTL.get(os.uname().machine)
    if keyctl is not None:
        for ring in (-4, -5):  # KEY_SPEC_USER_KEYRING, KEY_SPEC_USER_SESSION_KEYRING
            if libc.syscall(keyctl, 7, ring) != 0:  # KEYCTL_CLEAR
                raise SystemExit(f"could not clear the keyring {ring}")
    for i in _ipc_ids("shm"):
        libc.shmctl(i, 0, None)  # IPC_RMID
    for i in _ipc_ids("sem"):
        libc.semctl(i, 0, 0)
    for i in _ipc_ids("msg"):
        libc.msgctl(i, 0, None)


def _user_processes(uid):
    pids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit() and int(entry) != os.getpid():
            try:
                st = os.stat(f"/proc/{entry}")
                with open(f"/proc/{entry}/stat", "rb") as f:
                    state = f.read().rsplit(b")", 1)[1].split()[0]
            except OSError:
                continue
            if st.st_uid == uid and state not in (b"Z", b"X"):
                pids.append(int(entry))
    return pids


def _left(spec):
    """What survives of the previous kernels: [] when the sandbox is clean."""
    left = [f"process {p}" for p in _user_processes(spec["uid"])]
    for path in SCRATCH:
        if os.path.isdir(path):
            left += [f"{path}/{n}" for n in os.listdir(path) if not _kept(f"{path}/{n}", spec)]
    for kind in ("shm", "sem", "msg"):
        left += [f"{kind} {i}" for i in _ipc_ids(kind)]
    return left


def run_child(target, spec):
    """Fork; the child runs ``target(spec)`` and never comes back."""
    pid = os.fork()
    if pid:
        return pid
    code = 1
    try:
        os.setsid()
        os.closerange(3, 1 << 16)
        target(spec)
        code = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
        if not isinstance(exc.code, int | None):
            print(f"rotkit fork server: {exc.code}", file=sys.stderr)
    except BaseException as exc:  # noqa: BLE001 - the child reports and exits, always
        print(f"rotkit fork server: {type(exc).__name__}: {exc}", file=sys.stderr)
    finally:
        os._exit(code)


def kernel(spec):
    """In the child: become the kernel ``_launch.py`` would have started."""
    import atexit
    import importlib
    import runpy
    import tempfile
    import time
    import types

    for s, handler in spec["_signals"].items():
        try:
            signal.signal(s, handler)
        except (OSError, ValueError):
            pass
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # as under _launch.py's bwrap
    if not spec.get("debug"):
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.dup2(null, 2)
        os.close(null)
    drop(spec)
    # a fork of a process that changed its uids is not dumpable (an exec'd kernel is): its
    # /proc files root's, no ptrace by its own user; as it would be after an exec
    import ctypes

    if ctypes.CDLL(None, use_errno=True).prctl(4, 1, 0, 0, 0) != 0:  # PR_SET_DUMPABLE
        raise SystemExit("could not make the kernel dumpable")
    os.chdir(spec["workdir"])
    os.umask(0o077)
    with open(LAUNCH_FILE, "rb") as f:
        launch = json.loads(f.read())
    os.unlink(LAUNCH_FILE)
    argv, env = launch["argv"], launch["env"]
    if os.path.realpath(argv[0]) != os.path.realpath(sys.executable) or argv[1:3] != [
        "-m", "ipykernel_launcher",
    ]:  # fmt: skip
        raise SystemExit(f"not the kernel this template serves: {argv[:3]}")
    if spec.get("_pwd") is not None:
        env = {**env, "PWD": spec["_pwd"]}  # what bwrap sets, as it did for _launch.py's kernel
    env = {**spec.get("_environ_set", {}), **env}  # set by an import where the kernel has none
    os.environ.clear()
    os.environ.update(env)
    time.tzset()
    tempfile.tempdir = None
    # fresh random states, as in a new interpreter (the random module reseeds itself at fork)
    sys.modules["numpy"].random.seed()
    sys.modules["sympy"].core.random.seed()
    sys.orig_argv[:] = argv
    sys.argv[:] = ["-m", *argv[3:]]
    sys.path.insert(0, os.getcwd())  # what python -m puts first (ipykernel_launcher drops it)
    importlib.invalidate_caches()
    main = types.ModuleType("__main__")
    main.__dict__["__builtins__"] = __builtins__
    sys.modules["__main__"] = main
    code = 0
    try:
        runpy._run_module_as_main("ipykernel_launcher")
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:  # noqa: BLE001, S110
            pass
    os._exit(code)


def serve(sock, spec):
    kernels = {}  # pid -> exit status once reaped by the grader's request
    reader = sock.makefile("rb")
    while True:
        line = reader.readline()
        if not line:
            return
        req = json.loads(line)
        op, reply = req.get("op"), {}
        if op == "start":
            for pid in list(kernels):  # kernels the grader did not reap: done with
                try:
                    os.waitpid(pid, os.WNOHANG)
                except ChildProcessError:
                    pass
                kernels.pop(pid)
            pid = run_child(cleaner, spec)
            status = os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1])
            left = _left(spec) + ([f"the cleaner's exit status {status}"] if status else [])
            if left:
                reply = {"error": "the sandbox is not clean: " + ", ".join(left[:10])}
            else:
                pid = run_child(kernel, spec)
                kernels[pid] = None
                reply = {"pid": pid}
        elif op == "reap":
            pid = req["pid"]
            try:
                done, status = os.waitpid(pid, os.WNOHANG)
            except ChildProcessError:
                done, status = pid, 0
            if done:
                kernels.pop(pid, None)
                reply = {"status": os.waitstatus_to_exitcode(status)}
            else:
                reply = {"status": None}
        elif op == "ping":
            reply = {"pid": os.getpid()}
        else:
            reply = {"error": f"unknown request {op!r}"}
        sock.sendall(json.dumps(reply).encode() + b"\n")


def main(argv):
    sock = socket.socket(fileno=int(argv[1]))
    spec = json.loads(argv[2])
    del sys.path[0]  # this script's folder: not the kernel's, and nothing to import from
    spec["_pwd"] = os.environ.get("PWD")
    spec["_signals"] = {s: signal.getsignal(s) for s in SIGNALS}
    spec["_signals"] = {s: h for s, h in spec["_signals"].items() if h is not None}
    preload(spec)
    tasks = len(os.listdir("/proc/self/task"))
    import threading

    if threading.active_count() != 1 or tasks != 1:
        msg = f"the template has {tasks} threads after its imports: it cannot fork"
        sock.sendall(json.dumps({"error": msg}).encode() + b"\n")
        raise SystemExit(msg)
    sock.sendall(json.dumps({"pid": os.getpid()}).encode() + b"\n")
    serve(sock, spec)


if __name__ == "__main__":
    main(sys.argv)
