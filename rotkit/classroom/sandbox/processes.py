"""The kernel's processes, read from ``/proc``: the end of every process of a sandbox user
(:func:`kill_user_processes`)."""

from __future__ import annotations

import os
import signal
import time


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
