"""Start a student's kernel with the student's rights (run by the grader, as root).

Usage (what :class:`rotkit.classroom.sandbox.SandboxKernelManager` runs)::

    python -I _launch.py '<json spec>' -- python -m ipykernel_launcher -f CONNECTION_FILE

The spec gives ``uid``, ``gid``, ``workdir``, the resource limits and ``bwrap``, bubblewrap's
command line (see :func:`rotkit.classroom.sandbox.cmdline.bwrap_args`) or null. The launcher
copies the connection file (0600, owned by the grader) into the private work directory, owned by the
student user. Without bwrap it then sets the resource limits, drops every privilege
(supplementary groups, gid, uid: irreversibly) and replaces itself by the kernel, keeping its
pid so that the grader can interrupt and kill it. With bwrap it replaces itself by bwrap, which
runs this launcher again inside the sandbox (``"inner": true``), still as root but with only
CAP_SETUID and CAP_SETGID, to set the limits, drop to the student user and exec the kernel
there. SIGINT is ignored from then on in bwrap's own processes (an interrupt to the process
group would kill them, and the kernel with them); the kernel sets its own handler while it
runs a cell. The kernel gets a minimal environment: nothing of the grader's (no database URL,
no tokens) reaches it, and the student user's keyrings, which outlive its processes, are
emptied before the kernel starts.

Standard library only, imported only by :mod:`.fork_server` (for :func:`prepare`): it runs
before any privilege is dropped.
"""

import json
import os
import resource
import signal
import sys

KEEP_ENV = ("PATH", "LANG", "LC_ALL", "TZ", "JPY_PARENT_PID", "JPY_SESSION_NAME")


def main(argv):
    spec = json.loads(argv[1])
    if argv[2] != "--":
        raise SystemExit("usage: _launch.py SPEC -- KERNEL_CMD...")
    cmd = list(argv[3:])
    if spec.get("inner"):  # in the sandbox: the environment is ready
        enter(spec, cmd, dict(os.environ))
    cmd, env = prepare(spec, cmd)
    if not spec.get("debug"):
        # the kernel's own console chatter (not cell output, which travels over ZMQ)
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.dup2(null, 2)
    bwrap = spec.get("bwrap")
    if bwrap:
        env.pop("JPY_PARENT_PID", None)  # its parent is bwrap's init (pid 1): not a death
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        # what the inner launcher needs (its argv is visible to ps: no environment in it)
        inner = {k: spec.get(k) for k in ("uid", "gid", "workdir", "limits")}
        inner["inner"] = True
        here = os.path.abspath(__file__)
        argv = [*bwrap, "--", sys.executable, "-I", here, json.dumps(inner), "--", *cmd]
        os.execve(bwrap[0], argv, env)
    enter(spec, cmd, env)


def prepare(spec, cmd, environ=None):
    """Outside the sandbox: the connection file and the environment of the kernel (from
    ``environ``, by default this process's: also what the fork server's kernels get)."""
    environ = os.environ if environ is None else environ
    workdir = spec["workdir"]
    uid, gid = spec.get("uid"), spec.get("gid")

    # the connection file, readable by the kernel once it runs as the student
    if "-f" in cmd:
        i = cmd.index("-f") + 1
        with open(cmd[i], "rb") as f:
            connection = f.read()
        private = os.path.join(workdir, ".kernel-connection.json")
        fd = os.open(private, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
        with os.fdopen(fd, "wb") as f:
            f.write(connection)
        if uid is not None:
            os.chown(private, uid, gid)
        cmd[i] = private

    env = {k: environ[k] for k in KEEP_ENV if k in environ}
    env.update(spec.get("env", {}))
    env.update(
        HOME=workdir,
        TMPDIR=os.path.join(workdir, "tmp"),
        IPYTHONDIR=os.path.join(workdir, ".ipython"),
        MPLCONFIGDIR=os.path.join(workdir, ".matplotlib"),
        JUPYTER_RUNTIME_DIR=os.path.join(workdir, ".jupyter-runtime"),
        PYTHONNOUSERSITE="1",
    )
    os.makedirs(env["TMPDIR"], exist_ok=True)
    if uid is not None:
        os.chown(env["TMPDIR"], uid, gid)
    return cmd, env


def enter(spec, cmd, env):
    """Set the limits, drop to the student user, exec the kernel in its private directory."""
    uid, gid = spec.get("uid"), spec.get("gid")
    limits = spec.get("limits", {})
    for name, value in limits.items():
        which = getattr(resource, name)
        resource.setrlimit(which, (value, value))

    if uid is not None:
        os.setgroups([])
        os.setgid(gid)
        os.setuid(uid)
        if os.getuid() != uid or os.geteuid() != uid or os.getgid() != gid or os.getgroups():
            raise SystemExit("could not drop privileges")
    clear_keyrings()
    os.chdir(spec["workdir"])
    os.umask(0o077)
    os.execve(cmd[0], cmd, env)


#: keyctl(2)'s system call number, by machine.
KEYCTL = {"x86_64": 250, "aarch64": 219}


def clear_keyrings():
    """As the student user: empty the user's keyrings (``@u``, ``@us``), which outlive every
    process of the user, so that a key the previous student of this slot added is gone."""
    import ctypes

    keyctl = KEYCTL.get(os.uname().machine)
    if keyctl is None:
        return
    libc = ctypes.CDLL(None, use_errno=True)
    for ring in (-4, -5):  # KEY_SPEC_USER_KEYRING, KEY_SPEC_USER_SESSION_KEYRING
        if libc.syscall(keyctl, 7, ring) != 0:  # KEYCTL_CLEAR
            raise SystemExit(f"could not clear the keyring {ring}")


if __name__ == "__main__":
    main(sys.argv)
