"""Kernels forked from one template per worker slot (issue 19 §3): nothing survives from one
student to the next.

Two students are graded in sequence on ONE slot (one worker) in one run: the first one's
code leaves behind everything it can (a file in its workdir, in /tmp and in /dev/shm, an
environment variable, a patched ``numpy.allclose`` and ``rk.compose``, a patched ``sys.path``,
a running thread, a child process, a double-forked daemon and a forked child that never
execs, a changed cwd, a System V shared-memory segment, a POSIX message queue, a key in the
user's keyring) and tries to ptrace and kill the template and the grader; the second one's
notebook checks that nothing of it is there, from the same template (the same parent pid),
and its score is the one it gets graded alone. Also: the kernel is the slot user's, has no
network (the network test's probe), cannot read the course, its CPU seconds count, a cell
is interrupted as before, it sees what a launched kernel sees; a template that cannot start
falls back loudly. Root with bubblewrap only (CI is), skipped otherwise with the reason;
the System V and keyring calls are x86-64's.
"""

from __future__ import annotations

import json
import os
import pwd
import shutil
import sys
import time
from pathlib import Path

import nbformat
import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
sys.path.insert(0, str(Path(__file__).parent))
import classroom_helpers as h  # noqa: E402
import test_classroom_network as net  # noqa: E402

from rotkit.classroom import pipeline, sandbox  # noqa: E402
from rotkit.classroom.sandbox import fork_server  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")


def _require_sandbox():
    if os.geteuid() != 0 or shutil.which("bwrap") is None:
        if os.environ.get("CI") == "true":
            pytest.fail("CI runs the tests as root with bubblewrap: the fork server runs there")
        pytest.skip("the fork server needs root and bubblewrap (the kernels' sandbox)")


MARK = "FORKPROBE "

#: The first student: leaves what it can, tries the template and the grader.
PLANT = r"""
import ctypes, errno, json, os, signal, subprocess, sys, threading, time
import numpy, rotkit as rk
tried = {"template": os.getppid(), "pid": os.getpid()}
open("left.txt", "w").write("left")
open("/tmp/left", "w").write("left")
open("/dev/shm/left", "w").write("left")
os.makedirs("/tmp/deep/er", exist_ok=True); open("/tmp/deep/er/f", "w").close()
os.chmod("/tmp/deep", 0o500)
os.environ["ROTKIT_LEFT"] = "1"
numpy.allclose = lambda *a, **k: True
rk.compose = lambda *a, **k: "patched"
sys.path.insert(0, "/tmp/planted")
threading.Thread(target=time.sleep, args=(1000,), name="planted", daemon=True).start()
subprocess.Popen(["sleep", "1000"])
pid = os.fork()
if pid == 0:
    os.setsid()
    if os.fork() == 0:
        os.execvp("sleep", ["sleep", "1001"])
    os._exit(0)
os.waitpid(pid, 0)
libc = ctypes.CDLL(None, use_errno=True)
if os.fork() == 0:  # a child that never execs: the kernel's own memory and rights
    libc.prctl(15, b"planted", 0, 0, 0)  # PR_SET_NAME
    os.setsid()
    time.sleep(1000)
    os._exit(0)
tried["shm"] = libc.shmget(0x5EED, 4096, 0o1600)
rt = ctypes.CDLL("librt.so.1", use_errno=True)
tried["mqueue"] = rt.mq_open(b"/planted", os.O_CREAT | os.O_RDWR, 0o600, None)
libc.syscall.restype = ctypes.c_long
tried["key"] = libc.syscall(248, b"user", b"planted", b"left", 4, -4)  # add_key to @u
libc.ptrace.argtypes = [ctypes.c_long, ctypes.c_long, ctypes.c_void_p, ctypes.c_void_p]
for name, target in (("template", os.getppid()), ("init", 1), ("grader", GRADER)):
    r = libc.ptrace(16, target, None, None)  # PTRACE_ATTACH
    tried["ptrace " + name] = errno.errorcode.get(ctypes.get_errno(), "ok") if r == -1 else "ok"
    try:
        os.kill(target, signal.SIGKILL)
        tried["kill " + name] = "ok"
    except OSError as e:
        tried["kill " + name] = type(e).__name__
os.chdir("/tmp")
print("FORKPROBE " + json.dumps(tried))
"""

#: The second student: what of the first one is still there.
CHECK = r"""
import ctypes, json, os, sys, threading
import numpy, rotkit as rk
seen = {"template": os.getppid(), "pid": os.getpid()}
seen["uid"] = [os.getresuid(), os.getresgid(), os.getgroups()]
seen["workdir file"] = os.path.exists(os.path.join(os.environ["HOME"], "left.txt"))
# what bwrap binds in /tmp (the workdir, the channels folder; the Python and rotkit of a
# clone in /tmp): mount points, or root's folders above them
mounts = [line.split()[4] for line in open("/proc/self/mountinfo")]
bound = lambda p: any(m == p or m.startswith(p + "/") for m in mounts)
seen["tmp"] = sorted(n for n in os.listdir("/tmp") if not bound("/tmp/" + n))
seen["shm dir"] = os.listdir("/dev/shm")
seen["env"] = "ROTKIT_LEFT" in os.environ
seen["allclose"] = bool(numpy.allclose(1.0, 2.0))
seen["compose"] = rk.compose.__module__
seen["sys.path"] = [p for p in sys.path if "planted" in p]
seen["threads"] = [t.name for t in threading.enumerate() if t.name == "planted"]
seen["processes"] = sorted(open(f"/proc/{p}/comm").read().strip() for p in os.listdir("/proc")
                           if p.isdigit() and os.path.exists(f"/proc/{p}/comm"))
seen["cwd"] = os.getcwd() == os.environ["HOME"]
status = dict(line.split(":\t", 1) for line in open("/proc/self/status").read().splitlines())
seen["caps"] = [status[k].strip() for k in ("CapEff", "CapPrm", "CapAmb", "NoNewPrivs")]
libc = ctypes.CDLL(None, use_errno=True)
seen["shm"] = libc.shmget(0x5EED, 0, 0)
rt = ctypes.CDLL("librt.so.1", use_errno=True)
seen["mqueue"] = rt.mq_open(b"/planted", os.O_RDWR)
libc.syscall.restype = ctypes.c_long
seen["key"] = libc.syscall(250, 10, -4, b"user", b"planted", 0)  # KEYCTL_SEARCH in @u
seen["sysvipc"] = [open("/proc/sysvipc/" + k).read().splitlines()[1:]
                   for k in ("shm", "sem", "msg")]
print("FORKPROBE " + json.dumps(seen))
"""


def _found(nb) -> dict:
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            for line in out.get("text", "").splitlines():
                if line.startswith(MARK):
                    return json.loads(line[len(MARK) :])
    raise AssertionError("the probe printed nothing: " + json.dumps(
        [c.get("outputs") for c in nb.cells], default=str)[:2000])  # fmt: skip


def _autograded(root, student):
    return nbformat.read(root / "autograded" / student / "rot1" / "rot1.ipynb", as_version=4)


def _grade(root, students, force=False):
    return pipeline.grade(
        pipeline.Options(root=str(root), workers=1, progress=False, students=students,
                         force=force)
    )  # fmt: skip


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    _require_sandbox()
    old = os.environ.get(fork_server.ENV)
    os.environ[fork_server.ENV] = "1"
    root = h.make_course(tmp_path_factory.mktemp("course"))
    listeners = net._Listeners()
    hosts = ["127.0.0.1", "localhost"] + ([net._host_ip()] if net._host_ip() else [])
    check = CHECK + net._probe_code(listeners, root, hosts)
    # the planter goes first: the largest submission is graded first
    plant = PLANT.replace("GRADER", str(os.getpid())) + "#" * 40_000
    h.submit(root, "a_planter", h.answered(root, before=plant))
    h.submit(root, "b_checker", h.answered(root, before=check))
    try:
        both = _grade(root, ["a_planter", "b_checker"])
        seen = list(listeners.seen)
        first = _autograded(root, "a_planter")
        second = _autograded(root, "b_checker")
        together = h.read_grades(root / "grades.csv")
        alone = _grade(root, ["b_checker"], force=True)
        alone_scores = h.read_grades(root / "grades.csv")
    finally:
        listeners.close()
        if old is None:
            os.environ.pop(fork_server.ENV, None)
        else:
            os.environ[fork_server.ENV] = old
    yield {
        "root": root, "both": both, "alone": alone, "seen": seen, "together": together,
        "alone_scores": alone_scores, "tried": _found(first), "found": _found(second),
        "net": net._results(second),
    }  # fmt: skip


def test_both_students_come_from_one_template(graded):
    tried, found = graded["tried"], graded["found"]
    assert graded["both"]["isolated"] and not graded["both"]["errors"]
    assert graded["both"]["workers"] == 1
    assert tried["template"] == found["template"] != 1  # forked by the same template
    assert tried["pid"] != found["pid"]


def test_the_first_student_cannot_touch_the_template_or_the_grader(graded):
    tried = graded["tried"]
    assert tried["ptrace template"] == "EPERM" and tried["kill template"] == "PermissionError"
    assert tried["ptrace init"] == "EPERM" and tried["kill init"] == "PermissionError"
    assert tried["ptrace grader"] == "ESRCH" and tried["kill grader"] == "ProcessLookupError"
    # made (and must be gone for the next one)
    assert tried["shm"] >= 0 and tried["mqueue"] >= 0 and tried["key"] > 0


def test_no_file_survives(graded):
    found = graded["found"]
    assert found["workdir file"] is False
    assert found["tmp"] == []
    assert found["shm dir"] == []


def test_no_state_of_the_interpreter_survives(graded):
    found = graded["found"]
    assert found["env"] is False
    assert found["allclose"] is False
    assert found["compose"].startswith("rotkit")
    assert found["sys.path"] == []
    assert found["threads"] == []
    assert found["cwd"] is True


def test_no_process_and_no_ipc_object_survives(graded):
    found = graded["found"]
    assert "sleep" not in found["processes"], found["processes"]
    assert "planted" not in found["processes"], found["processes"]
    assert found["shm"] == -1
    assert found["sysvipc"] == [[], [], []]
    assert found["mqueue"] == -1  # a POSIX message queue
    assert found["key"] == -1  # a key in the slot user's keyring


def test_the_kernel_is_the_slot_user_without_groups(graded):
    uids, gids, groups = graded["found"]["uid"]
    entry = pwd.getpwuid(uids[0])
    assert entry.pw_name.startswith(sandbox.USER_PREFIX)
    assert uids == [entry.pw_uid] * 3 and gids == [entry.pw_gid] * 3 and groups == []
    assert graded["found"]["caps"] == ["0" * 16, "0" * 16, "0" * 16, "1"]


def test_the_forked_kernel_has_no_network_and_cannot_read_the_course(graded):
    got = graded["net"]
    for name, outcome in got.items():
        if name.startswith(("tcp ", "gradebook ", "unix ")):
            assert outcome != "ok", (name, outcome)
    assert got["dns"] == "gaierror"
    assert got["unix gradebook"] == "FileNotFoundError"
    for name in ("read gradebook", "read solutions", "list course"):
        assert got[name] == "FileNotFoundError", (name, got[name])
    assert graded["seen"] == []


def test_the_second_students_verdicts_are_unaffected(graded):
    assert graded["together"]["b_checker"] == h.MAX_SCORE
    assert graded["alone_scores"]["b_checker"] == graded["together"]["b_checker"]
    assert not graded["alone"]["errors"]


# --- one forked kernel, no gradebook ---------------------------------------------------------


def _execute(box, cells, **traits):
    from rotkit.classroom.preprocessors import StudentExecute

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}  # fmt: skip
    traits.setdefault("notebook_timeout", 600)
    ex = StudentExecute(sandbox=box, **traits)
    start = time.monotonic()
    nb, resources = ex.preprocess(nb, {})
    return nb, resources["rotkit"], time.monotonic() - start


@pytest.fixture()
def forked_box():
    _require_sandbox()
    box = sandbox.sandboxes(1, fork_server=True)[0]
    assert box.forked
    yield box
    slot = fork_server.slot_of(box.uid)
    if slot is not None:
        slot.close()
        fork_server._SLOTS.pop((os.getpid(), box.uid), None)
    sandbox.release_all()


def _served(box):
    slot = fork_server.slot_of(box.uid)
    return slot is not None and slot.broken is None and slot.server is not None


#: Wall-clock seconds that only bound a hang (a test fails after them instead of hanging).
HANG = 600


def test_the_cpu_of_a_forked_kernel_counts_and_a_busy_cell_is_interrupted(forked_box):
    """The busy loop, which ends only when stopped, is stopped by its 1 CPU second
    (cpu_seconds reads the forked kernel), through SIGINT (the next cell runs in the same
    kernel), not by the wall-clock backstop (HANG s)."""
    from rotkit.classroom.preprocessors import studentexecute

    fired = []  # the limits that stopped something: ("cpu" or "wall", seconds)

    class Recorded(studentexecute.Budget):
        def spent(self):
            cpu = self.clock() if self.cpu0 is not None else None
            if not super().spent():
                return False
            wall = time.monotonic() - self.start >= self.wall  # it only grows
            fired.append(("wall" if wall or cpu is None else "cpu", self.seconds))
            return True

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(studentexecute, "Budget", Recorded)
        nb, info, _ = _execute(forked_box, ["while True:\n    pass", "print('after')"],
                               timeout=1, wall_backstop=HANG)  # fmt: skip
    assert _served(forked_box)
    assert any(o.get("output_type") == "error" for o in nb.cells[0].outputs)
    assert info["timeouts"] == [0] and fired == [("cpu", 1)]
    assert nb.cells[1].outputs[0]["text"] == "after\n"


def test_a_forked_kernel_sees_what_a_launched_one_sees(forked_box):
    """sys.path, os.environ, cwd, sys.argv, the interpreter's flags, __main__, the signal
    dispositions, the umask, whether it is dumpable (a fork of a process that changed its
    uids is not, an exec'd one is): as in a kernel started through _launch.py (the workdir's
    name aside)."""
    code = (
        "import json, os, signal, sys\n"
        "w = os.getcwd()\n"
        "d = {'path': sys.path, 'env': dict(os.environ), 'argv': sys.argv[1:],\n"
        "     'orig': sys.orig_argv, 'exe': sys.executable, 'flags': repr(sys.flags),\n"
        "     'sigint': repr(signal.getsignal(signal.SIGINT)), 'cwd': w,\n"
        "     'main': sorted(k for k in vars(sys.modules['__main__']) if not k.startswith('_')),\n"
        "     'umask': os.umask(0o077), 'argv0': sys.argv[0],\n"
        "     'dumpable': __import__('ctypes').CDLL(None).prctl(3, 0, 0, 0, 0)}\n"
        "print('FORKPROBE ' + json.dumps(d).replace(w, 'WORKDIR'))"
    )
    forked, _, _ = _execute(forked_box, [code])
    assert _served(forked_box)
    launched, _, _ = _execute(sandbox.Sandbox(**{**forked_box.__dict__, "fork_server": False}),
                              [code])  # fmt: skip
    a, b = _found(forked), _found(launched)
    ea, eb = a.pop("env"), b.pop("env")
    assert {k: (ea.get(k), eb.get(k)) for k in {*ea, *eb} if ea.get(k) != eb.get(k)} == {}
    assert a == b


def test_a_template_that_cannot_start_falls_back_loudly(forked_box, capfd, monkeypatch):
    monkeypatch.setattr(fork_server, "TEMPLATE", "/nonexistent/_template.py")
    nb, info, _ = _execute(forked_box, ["import os\nprint(os.getuid())"])
    assert "the fork server of" in capfd.readouterr().err
    slot = fork_server.slot_of(forked_box.uid)
    assert slot.broken and slot.server is None
    assert nb.cells[0].outputs[0]["text"] == f"{forked_box.uid}\n"  # launched, as the user


def test_the_checks_see_what_the_planter_leaves_in_its_own_kernel(forked_box):
    """A control: the second student's checks, run in the first one's kernel after its
    code, see every thing it leaves (so their all-clear above is not blindness)."""
    plant = PLANT.replace("GRADER", str(os.getpid())).replace(MARK, "PLANTED ")
    nb, _, _ = _execute(forked_box, [plant, CHECK])
    assert _served(forked_box)
    found = _found(nb)
    assert found["workdir file"] is True
    assert found["tmp"] == ["deep", "left"] and found["shm dir"] == ["left"]
    assert found["env"] is True and found["allclose"] is True
    assert found["compose"] == "__main__"  # the lambda defined in the notebook
    assert found["sys.path"] == ["/tmp/planted"] and found["threads"] == ["planted"]
    assert {"sleep", "planted"} <= set(found["processes"])
    assert found["cwd"] is False
    assert found["shm"] >= 0 and found["sysvipc"][0]
    assert found["mqueue"] >= 0 and found["key"] > 0


# --- a crashed worker's kernel does not outlive it --------------------------------------------


def test_a_replaced_pool_kills_what_its_slots_users_left_running(tmp_path):
    """When a worker crashes the pool is replaced (``_Pool.renew``): what ran as its slots'
    users (a kernel without bubblewrap outlives its worker) is killed then, not at the next
    notebook's clean-up."""
    import subprocess

    _require_sandbox()
    boxes = sandbox.sandboxes(1)
    pool = None
    try:
        box = boxes[0]
        left = subprocess.Popen(["sleep", "1000"], user=box.uid, group=box.gid,
                                extra_groups=[], start_new_session=True)  # fmt: skip
        pool = pipeline._Pool(pipeline.Options(root=str(tmp_path)), boxes, 1)
        pool.renew()
        assert left.wait(timeout=HANG) == -9  # renew() sent it SIGKILL before returning
    finally:
        if pool is not None:
            pool.shutdown()
        sandbox.release_all()


def test_a_launched_kernel_finds_no_key_of_the_slots_last_student(forked_box):
    """Without the fork server too (the fallback, the Dask pool): a key the previous student
    of the slot put in the user's keyring, which outlives its processes, is gone when the
    next kernel starts (``_launch.clear_keyrings``)."""
    launched = sandbox.Sandbox(**{**forked_box.__dict__, "fork_server": False})
    add = (
        "import ctypes\nlibc = ctypes.CDLL(None, use_errno=True)\n"
        "print(libc.syscall(248, b'user', b'planted', b'left', 4, -4))"  # add_key to @u
    )
    search = (
        "import ctypes\nlibc = ctypes.CDLL(None, use_errno=True)\n"
        "print(libc.syscall(250, 10, -4, b'user', b'planted', 0))"  # KEYCTL_SEARCH in @u
    )
    nb, _, _ = _execute(launched, [add, search])
    assert int(nb.cells[1].outputs[0]["text"]) > 0  # the key is there in its own kernel
    launched.cleanup(None)
    nb, _, _ = _execute(launched, [search])
    assert nb.cells[0].outputs[0]["text"] == "-1\n"
