"""Time-outs in the kernel's CPU seconds: a grade does not depend on the
machine's load.

A student whose first answer cell computes for a while (``BURN`` CPU seconds, under a cell
time-out slightly above) is graded alone, then again while CPU hogs keep both cores busy: the
same full score both times. A cell that never ends is interrupted at its time-out and its
notebook run once more before its grade is written; the summary says so. The cell-level
rules (CPU of the kernel and of its children, the wall-clock backstop) are checked on the
grader's executor directly.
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

#: CPU seconds the first answer cell computes, under a cell time-out of TIMEOUT (an integer:
#: nbgrader's trait) CPU seconds
BURN = 1.2
TIMEOUT = 2
#: a wall-clock backstop far enough not to bite on a loaded test machine
BACKSTOP = 10


def _burn(seconds: float) -> str:
    """A cell that computes for ``seconds`` CPU seconds."""
    return (
        "import time\n"
        "_t = time.process_time()\n"
        f"while time.process_time() - _t < {seconds}:\n"
        "    pass"
    )  # fmt: skip


BUSY = _burn(BURN)
#: processes that keep the cores busy, each in a session of its own as the kernels are
#: (the scheduler shares the CPU between sessions)
HOGS = 4


def _overrides():
    return {
        "ExecutePreprocessor": {"timeout": TIMEOUT},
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
    h.submit(root, "loop", h.answered(root, before="while True:\n    pass"))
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


def _execute(cells, box=None, **traits):
    from rotkit.classroom.preprocessors import StudentExecute
    from rotkit.classroom.sandbox import Sandbox

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}  # fmt: skip
    traits.setdefault("notebook_timeout", 600)
    ex = StudentExecute(sandbox=box or Sandbox(), **traits)
    start = time.monotonic()
    nb, resources = ex.preprocess(nb, {})
    return nb, resources["rotkit"], time.monotonic() - start


def _interrupted(cell):
    return any(o.get("output_type") == "error" for o in cell.outputs)


def test_a_cell_is_timed_out_by_its_cpu_seconds_not_the_wall_clock():
    # the busy cell would compute 3 CPU seconds: its interrupt at 1 comes long before it ends,
    # even when a loaded machine delays the watcher (with 1.2 s, CI under load once saw the
    # loop end first)
    nb, info, _ = _execute(["import time\ntime.sleep(3)\nslept = 1", _burn(3.0), "print(slept)"],
                           timeout=1, wall_backstop=5)  # fmt: skip
    assert not _interrupted(nb.cells[0])  # 3 s asleep: no CPU, under the 5 s backstop
    assert _interrupted(nb.cells[1])  # 3 CPU seconds > 1
    assert info["timeouts"] == [1]
    assert nb.cells[2].outputs[0]["text"] == "1\n"


def test_the_cpu_of_the_kernels_children_counts():
    child = "import time\nt = time.process_time()\nwhile time.process_time() - t < 30: pass"
    cell = f"import subprocess, sys\nsubprocess.run([sys.executable, '-c', {child!r}])"
    nb, info, took = _execute([cell], timeout=1, wall_backstop=25)
    assert _interrupted(nb.cells[0]) and info["timeouts"] == [0]
    assert took < 25


def test_the_cpu_of_a_kernel_in_the_sandbox_counts():
    """As root the kernel is bubblewrap's grandchild, run as a sandbox user: its CPU is found
    (the loop is stopped by its 1 CPU second, not by the 30 s backstop)."""
    if os.geteuid() != 0:
        if os.environ.get("CI"):
            pytest.fail("CI runs the tests as root: the kernels' sandbox must be tested there")
        pytest.skip("not root: kernels run without a sandbox")
    box = sandbox.sandboxes(1)[0]
    try:
        assert box.isolated
        nb, info, took = _execute(["while True:\n    pass", "x = 1"], box, timeout=1,
                                  wall_backstop=30)  # fmt: skip
    finally:
        sandbox.release_all()
    assert _interrupted(nb.cells[0]) and info["timeouts"] == [0]
    assert took < 15


def test_the_notebook_time_limit_counts_cpu_seconds_too():
    busy = "t = time.process_time()\nwhile time.process_time() - t < 3.5:\n    pass"
    nb, info, took = _execute(["import time\ntime.sleep(4)", busy, "x = 1"], timeout=60,
                              notebook_timeout=3, wall_backstop=20)  # fmt: skip
    # the 4 s asleep (no CPU) fit in the notebook's 3 CPU seconds; the loop does not
    assert info["aborted"]["code"] == "notebook_timeout", info
    assert info["aborted"]["cell_index"] == 1
    assert took < 40


def test_the_wall_clock_backstop_interrupts_a_cell_that_waits():
    nb, info, took = _execute(["import time\ntime.sleep(60)", "x = 1"], timeout=1,
                              wall_backstop=3)  # fmt: skip
    assert _interrupted(nb.cells[0]) and info["timeouts"] == [0]
    assert took < 30


def test_the_kernel_under_bubblewrap_counts_from_its_first_cell():
    """The tree is made when bwrap has started but not yet its kernel: the kernel, which
    appears a moment later, counts at once, not only from the next rescan."""
    import subprocess
    import sys

    from rotkit.classroom.sandbox.processes import ProcessTree

    # a process named bwrap (as /proc says) that starts a busy child half a second later
    wrapper = (
        "import subprocess, sys, time\n"
        "open('/proc/self/comm', 'w').write('bwrap')\n"
        "time.sleep(0.5)\n"
        "busy = 'import time\\nt = time.process_time()\\nwhile time.process_time() - t < 3: pass'\n"
        "subprocess.run([sys.executable, '-c', busy])\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", wrapper])
    try:
        time.sleep(0.2)
        tree = ProcessTree(proc.pid)
        assert tree.cpu_seconds() is not None
        deadline = time.monotonic() + 2.5  # well inside the 5 s rescan
        spent = 0.0
        while time.monotonic() < deadline and spent < 0.5:
            time.sleep(0.1)
            spent = tree.cpu_seconds() or 0.0
        assert spent >= 0.5, f"the child's CPU was not counted before the rescan: {spent}"
    finally:
        proc.kill()
        proc.wait()
