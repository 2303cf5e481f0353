"""The sandbox users ``rotkit-student-<k>`` and the worker slots that hold them
(:func:`sandboxes`), and, without bubblewrap, the directories made traversable for them
(:func:`make_reachable`)."""

from __future__ import annotations

import os
import pwd
import shutil
import stat
import subprocess
import sys
from pathlib import Path

from .box import Sandbox, font_list
from .cmdline import WITHOUT_BWRAP, bwrap_path

USER_PREFIX = "rotkit-student-"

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


def sandboxes(n: int, isolate: bool = True, fork_server: bool = False) -> list[Sandbox]:
    """``n`` worker identities; unprivileged users when possible (loud warning otherwise).
    ``fork_server``: under bubblewrap, each slot forks its kernels from a template started
    once (:mod:`.fork_server`)."""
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
        boxes.append(
            Sandbox(uid=uid, gid=gid, user=f"{USER_PREFIX}{k}", bwrap=bwrap,
                    fork_server=fork_server and bool(bwrap))
        )  # fmt: skip
    fonts = font_list()
    for box in boxes:
        box.fonts = fonts
    return boxes
