"""One grading run per course at a time: an exclusive lock on ``<course>/.rotkit-grade.lock``.

A second ``make grade`` on a course being graded **refuses at once** (it does not wait):
it would find nothing left to do once the first is over, and two instructors should learn
that the other one is grading, not wait silently behind them. The message names the pid,
user, host and start time of the run that holds the lock. The lock is ``fcntl.flock``: it
goes with the process that holds it, so a run killed with ``kill -9`` (or a closed laptop)
leaves no stale lock, only a file with its last holder written in it. Two machines grading
the same course folder over NFS are not covered (flock is not reliable there); the same
gradebook on PostgreSQL from two course folders is not locked either.
"""

from __future__ import annotations

import contextlib
import datetime
import fcntl
import getpass
import json
import os
import socket
from pathlib import Path

LOCK = ".rotkit-grade.lock"


class GradingInProgress(SystemExit):
    """Another grading run holds this course (exits ``make grade`` with this message)."""


def _holder(fd) -> str:
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        info = json.loads(os.read(fd, 4096).decode() or "{}")
    except (OSError, ValueError):
        info = {}
    if not info:
        return "another process"
    return (
        f"pid {info.get('pid')} ({info.get('user')}@{info.get('host')}, "
        f"started {info.get('started')})"
    )


@contextlib.contextmanager
def exclusive(root):
    """Hold the course's grading lock for the ``with`` block, or raise GradingInProgress."""
    path = Path(root) / LOCK
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise GradingInProgress(
                f"make grade: another grading run is grading this course: {_holder(fd)}. "
                "This one did nothing. "
                f"Run it again when that run is over (the lock, {path}, goes with its process)."
            ) from None
        info = {
            "pid": os.getpid(),
            "user": getpass.getuser(),
            "host": socket.gethostname(),
            "started": datetime.datetime.now().isoformat(timespec="seconds"),
        }
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps(info).encode(), 0)
        yield path
    finally:
        os.close(fd)
