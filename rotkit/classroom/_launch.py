"""Start a student's kernel with the student's rights (run by the grader, as root).

Usage (what :class:`rotkit.classroom.sandbox.SandboxKernelManager` runs)::

    python -I _launch.py '<json spec>' -- python -m ipykernel_launcher -f CONNECTION_FILE

The spec gives ``uid``, ``gid``, ``workdir`` and the resource limits. The launcher copies the
connection file (0600, owned by the grader) into the private work directory, owned by the
student user, sets the resource limits, drops every privilege (supplementary groups, gid,
uid: irreversibly) and replaces itself by the kernel, keeping its pid so that the grader can
interrupt and kill it. The kernel gets a minimal environment: nothing of the grader's (no
database URL, no tokens) reaches it.

Standard library only, imported by nothing: it runs before any privilege is dropped.
"""

import json
import os
import resource
import sys

KEEP_ENV = ("PATH", "LANG", "LC_ALL", "TZ", "JPY_PARENT_PID", "JPY_SESSION_NAME")


def main(argv):
    spec = json.loads(argv[1])
    if argv[2] != "--":
        raise SystemExit("usage: _launch.py SPEC -- KERNEL_CMD...")
    cmd = list(argv[3:])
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

    env = {k: os.environ[k] for k in KEEP_ENV if k in os.environ}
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

    limits = spec.get("limits", {})
    for name, value in limits.items():
        which = getattr(resource, name)
        resource.setrlimit(which, (value, value))

    if uid is not None:
        os.setgroups([])
        os.setgid(gid)
        os.setuid(uid)
        if os.getuid() != uid or os.geteuid() != uid:
            raise SystemExit("could not drop privileges")
    if not spec.get("debug"):
        # the kernel's own console chatter (not cell output, which travels over ZMQ)
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.dup2(null, 2)
    os.chdir(workdir)
    os.umask(0o077)
    os.execve(cmd[0], cmd, env)


if __name__ == "__main__":
    main(sys.argv)
