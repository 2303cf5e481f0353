"""Time-outs in the kernel's CPU seconds: a grade does not depend on the
machine's load.

A student whose first answer cell computes for a while (``BURN`` CPU seconds, under a cell
time-out slightly above) is graded alone, then again while CPU hogs keep both cores busy: the
same full score both times. A cell that never ends is interrupted at its time-out and its
notebook run once more before its grade is written; the summary says so. The cell-level
rules (CPU of the kernel and of its children, the wall-clock backstop) are checked on the
grader's executor directly.

No assertion here depends on how busy the machine is: a cell that must be stopped by its CPU
seconds never ends by itself (it can only be stopped, and :func:`limits` records which limit
stopped it, the CPU's or the wall clock's), a cell that must not be stopped uses no CPU, and
every wall-clock bound that is not what a test is about is :data:`HANG`, far beyond what the
test takes however loaded the machine: it only turns a hang into a failure.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import pipeline, sandbox  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

#: Wall-clock seconds that only bound a hang (a test fails after them instead of hanging).
HANG = 600
#: CPU seconds the first answer cell computes, under a cell time-out of TIMEOUT (an integer:
#: nbgrader's trait) CPU seconds: CPU seconds against CPU seconds, whatever the load (the loop
#: reads the kernel's process_time(), every thread of it, which is what the time-out counts)
BURN = 1.2
TIMEOUT = 2
#: the wall-clock backstop (a multiple of TIMEOUT): a hang bound only, HANG seconds
BACKSTOP = HANG // TIMEOUT
BUSY = (
    "import time\n"
    "_t = time.process_time()\n"
    f"while time.process_time() - _t < {BURN}:\n"
    "    pass"
)  # fmt: skip
#: a cell that computes until it is stopped
FOREVER = "while True:\n    pass"
#: a cell that waits, without computing, until it is stopped
ASLEEP = "import time\nwhile True:\n    time.sleep(1)"
#: processes that keep the cores busy, each in a session of its own as the kernels are
#: (the scheduler shares the CPU between sessions)
HOGS = 4


def _overrides():
    # iopub_timeout: the wait for a cell's last outputs, after its reply or its interrupt (4 s
    # on the wall clock by default); a hang bound here, where no kernel ignores an interrupt
    return {
        "ExecutePreprocessor": {"timeout": TIMEOUT, "iopub_timeout": HANG},
        "StudentExecute": {"wall_backstop": BACKSTOP},
    }


def _grade(root, students):
    return pipeline.grade(
        pipeline.Options(root=str(root), workers=1, progress=False, students=students,
                         overrides=_overrides())
    )  # fmt: skip


class Hogs:
    """``n`` processes spinning on the CPU while the block runs."""

    def __init__(self, n):
        self.n, self.procs = n, []

    def __enter__(self):
        for _ in range(self.n):
            self.procs.append(
                subprocess.Popen([sys.executable, "-c", "while True:\n    pass"],
                                 start_new_session=True)
            )  # fmt: skip
        return self

    def __exit__(self, *exc):
        for p in self.procs:
            p.kill()
        for p in self.procs:
            p.wait()


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = h.make_course(tmp_path_factory.mktemp("course"))
    h.submit(root, "alone", h.answered(root, before=BUSY))
    h.submit(root, "loop", h.answered(root, before=FOREVER))
    h.submit(root, "busy", h.answered(root, before=BUSY))
    alone = _grade(root, ["alone", "loop"])
    with Hogs(HOGS):
        busy = _grade(root, ["busy"])
    return root, alone, busy


def test_the_same_score_alone_and_on_a_busy_machine(graded):
    root, alone, busy = graded
    assert not alone["errors"] and not busy["errors"]
    scores = h.read_grades(root / "grades.csv")
    assert scores["alone"] == h.MAX_SCORE
    assert scores["busy"] == scores["alone"]


def test_a_timed_out_notebook_is_run_once_more_and_the_summary_says_so(graded):
    root, alone, busy = graded
    scores = h.read_grades(root / "grades.csv")
    assert scores["loop"] == 2  # interrupted in its first answer, twice: b still counts
    (row,) = alone["summary"]
    assert row["retried"] == ["loop"]
    assert "loop" in pipeline.format_summary(alone["summary"]).split("retried")[1]
    (row,) = busy["summary"]
    assert row["retried"] == []


# --- the executor's own rules, one kernel, no gradebook -------------------------------------


@pytest.fixture
def limits(monkeypatch):
    """The limits that stopped something while the test runs, in order: ``(kind, seconds)``,
    ``kind`` "cpu" (the kernel's CPU seconds reached ``seconds``) or "wall" (the wall-clock
    backstop of a ``seconds`` limit), for a cell's time-out and the notebook's alike."""
    from rotkit.classroom.preprocessors import studentexecute

    fired = []

    class Recorded(studentexecute.Budget):
        def spent(self):
            cpu = self.clock() if self.cpu0 is not None else None
            if not super().spent():
                return False
            # the wall clock only grows: past the backstop now if it was when checked
            wall = time.monotonic() - self.start >= self.wall
            fired.append(("wall" if wall or cpu is None else "cpu", self.seconds))
            return True

    monkeypatch.setattr(studentexecute, "Budget", Recorded)
    return fired


def _execute(cells, box=None, **traits):
    from rotkit.classroom.preprocessors import StudentExecute
    from rotkit.classroom.sandbox import Sandbox

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}  # fmt: skip
    traits.setdefault("notebook_timeout", HANG)
    ex = StudentExecute(sandbox=box or Sandbox(), **traits)
    nb, resources = ex.preprocess(nb, {})
    return nb, resources["rotkit"]


def _interrupted(cell):
    return any(o.get("output_type") == "error" for o in cell.outputs)


def test_a_cell_is_timed_out_by_its_cpu_seconds_not_the_wall_clock(limits):
    # 3 s asleep (no CPU) under a 1 s time-out; then a loop that ends only when stopped: by
    # its 1 CPU second, long before its wall-clock backstop (HANG)
    nb, info = _execute(["import time\ntime.sleep(3)\nslept = 1", FOREVER, "print(slept)"],
                        timeout=1, wall_backstop=HANG)  # fmt: skip
    assert not _interrupted(nb.cells[0])
    assert _interrupted(nb.cells[1])
    assert info["timeouts"] == [1] and limits == [("cpu", 1)]
    assert nb.cells[2].outputs[0]["text"] == "1\n"


def test_the_cpu_of_the_kernels_children_counts(limits):
    # the kernel waits for its child without computing; the child computes until stopped (it
    # ends by itself after 100 CPU seconds, so that nothing outlives a failed test for long)
    child = "import time\nt = time.process_time()\nwhile time.process_time() - t < 100: pass"
    cell = f"import subprocess, sys\nsubprocess.run([sys.executable, '-c', {child!r}])"
    nb, info = _execute([cell], timeout=1, wall_backstop=HANG)
    assert _interrupted(nb.cells[0]) and info["timeouts"] == [0]
    assert limits == [("cpu", 1)]


def test_the_cpu_of_a_kernel_in_the_sandbox_counts(limits):
    """As root the kernel is bubblewrap's grandchild, run as a sandbox user: its CPU is found
    (the loop is stopped by its 1 CPU second, not by the wall-clock backstop)."""
    if os.geteuid() != 0:
        if os.environ.get("CI"):
            pytest.fail("CI runs the tests as root: the kernels' sandbox must be tested there")
        pytest.skip("not root: kernels run without a sandbox")
    box = sandbox.sandboxes(1)[0]
    try:
        assert box.isolated
        nb, info = _execute([FOREVER, "x = 1"], box, timeout=1, wall_backstop=HANG)
    finally:
        sandbox.release_all()
    assert _interrupted(nb.cells[0]) and info["timeouts"] == [0]
    assert limits == [("cpu", 1)]


def test_the_notebook_time_limit_counts_cpu_seconds_too(limits):
    # 4 s asleep (no CPU) fit in the notebook's 3 CPU seconds (the kernel's start, some 0.4
    # CPU second, counts too); the loop, which ends only when stopped, does not. The cells'
    # own limit (HANG CPU seconds) and the wall-clock backstops (HANG s) never come first.
    nb, info = _execute(["import time\ntime.sleep(4)", FOREVER, "x = 1"], timeout=HANG,
                        notebook_timeout=3, wall_backstop=HANG / 3)  # fmt: skip
    assert info["aborted"]["code"] == "notebook_timeout", info
    assert info["aborted"]["cell_index"] == 1
    assert limits == [("cpu", 3)]


def test_the_wall_clock_backstop_interrupts_a_cell_that_waits(limits):
    # a cell that waits without computing until it is stopped: only the backstop, 3 times its
    # 1 s time-out, can stop it (the notebook's own limit is HANG s on the wall clock)
    nb, info = _execute([ASLEEP, "x = 1"], timeout=1, wall_backstop=3,
                        notebook_timeout=HANG // 3)  # fmt: skip
    assert _interrupted(nb.cells[0]) and info["timeouts"] == [0]
    assert limits == [("wall", 1)] and "aborted" not in info
    assert not _interrupted(nb.cells[1])


def test_the_kernel_under_bubblewrap_counts_from_its_first_cell(monkeypatch):
    """The tree is made when bwrap has started but not yet its kernel: the kernel, which
    appears after it, counts at once, not only from the next rescan (here: never, and the
    startup window does not close while the test runs)."""
    import signal

    from rotkit.classroom.sandbox import processes

    monkeypatch.setattr(processes, "STARTUP", HANG)
    # a process named bwrap (as /proc says) that starts its busy child when told to; the
    # child computes 1 CPU second, says so, and stays alive until the test closes its stdin
    child = (
        "import sys, time\nt = time.process_time()\nwhile time.process_time() - t < 1: pass\n"
        "print('computed', flush=True)\nsys.stdin.readline()"
    )
    wrapper = (
        "import subprocess, sys\n"
        "open('/proc/self/comm', 'w').write('bwrap')\n"
        "print('named', flush=True)\n"
        "sys.stdin.readline()\n"
        f"subprocess.run([sys.executable, '-c', {child!r}])\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", wrapper], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True, start_new_session=True)  # fmt: skip
    try:
        assert proc.stdout.readline() == "named\n"
        tree = processes.ProcessTree(proc.pid, rescan=float("inf"))
        before = tree.cpu_seconds()  # bubblewrap alone
        assert before is not None
        proc.stdin.write("go\n")
        proc.stdin.flush()
        assert proc.stdout.readline() == "computed\n"
        spent = tree.cpu_seconds() - before
        # /proc counts in clock ticks: a tick or two less than the child's process_time()
        assert spent >= 0.95, f"the child's CPU was not counted before the rescan: {spent}"
        proc.stdin.close()
        assert proc.wait(timeout=HANG) == 0
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
