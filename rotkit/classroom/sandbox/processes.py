"""The kernel's processes, read from ``/proc``: the CPU seconds of a process and every
process under it (:class:`ProcessTree`, what the time-outs count), and the end of every
process of a sandbox user (:func:`kill_user_processes`)."""

from __future__ import annotations

import os
import signal
import threading
import time

#: Clock ticks per second of ``/proc/<pid>/stat``'s times.
TICKS = os.sysconf("SC_CLK_TCK")


def _stat(pid: int) -> tuple[int, int] | None:
    """``(parent pid, CPU ticks)`` of a process: its user and system time and those of its
    children it has waited for (utime, stime, cutime, cstime; ``man 5 proc``); None if gone."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            data = f.read()
    except OSError:
        return None
    # the command name, in parentheses, may hold spaces and parentheses: the fields follow
    # the last ")", from field 3 (state) on
    fields = data[data.rindex(b")") + 2 :].split()
    try:
        return int(fields[1]), sum(int(x) for x in fields[11:15])
    except (IndexError, ValueError):
        return None


def _pids() -> list[int]:
    return [int(e) for e in os.listdir("/proc") if e.isdigit()]


def _command(pid: int) -> str:
    """The command name of process ``pid`` ("" if it is gone)."""
    try:
        with open(f"/proc/{pid}/comm") as f:
            return f.read().strip()
    except OSError:
        return ""


#: Seconds after a tree is made during which a read scans until the root has a child.
STARTUP = 10.0


class ProcessTree:
    """The CPU time of process ``pid`` and of every process under it.

    A child's time is its own while it runs and its parent's (cutime, cstime) once reaped, so
    the sum over the tree keeps what every process of it spent, the ended ones included.
    Under bubblewrap the kernel is a grandchild of ``pid`` (bwrap, then bwrap's init of the
    sandbox's PID namespace, which adopts whatever the student's code leaves orphaned). The
    tree is found by a scan of ``/proc`` at most every ``rescan`` seconds (at every read in
    its first :data:`STARTUP` seconds while only bubblewrap's own processes are known); between
    scans only its known processes are read (a child started since then counts from the next scan;
    a scan costs some 20 ms with 150 processes, a read of the known ones 0.1 ms). Safe to use
    from several threads.
    """

    def __init__(self, pid: int, rescan: float = 5.0):
        self.pid, self.rescan = pid, rescan
        self._known: set[int] = {pid}
        self._scanned = float("-inf")
        self._created = time.monotonic()
        self._wrapper = _command(pid) == "bwrap"  # the kernel is under it, a moment later
        self._inner = False  # whether a process other than bubblewrap's own is known
        self._lock = threading.Lock()

    def _scan(self) -> None:
        children: dict[int, list[int]] = {}
        for pid in _pids():
            st = _stat(pid)
            if st is not None:
                children.setdefault(st[0], []).append(pid)
        found, todo = {self.pid}, [self.pid]
        while todo:
            for child in children.get(todo.pop(), ()):
                if child not in found:
                    found.add(child)
                    todo.append(child)
        self._known = found
        if self._wrapper and not self._inner:
            self._inner = any(_command(p) not in ("bwrap", "") for p in found)

    def cpu_seconds(self) -> float | None:
        """CPU seconds spent so far by the tree; None once its root process is gone."""
        with self._lock:
            now = time.monotonic()
            # in the first seconds, until a process under the root is found (under bubblewrap
            # the kernel appears a moment after bwrap), every read scans: the first cell counts
            searching = self._wrapper and not self._inner and now - self._created < STARTUP
            if searching or now - self._scanned >= self.rescan:
                self._scan()
                self._scanned = now
            total, alive = 0, False
            for pid in list(self._known):
                st = _stat(pid)
                if st is None:
                    self._known.discard(pid)
                    continue
                alive = alive or pid == self.pid
                total += st[1]
            return total / TICKS if alive else None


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
