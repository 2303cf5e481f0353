"""A student's kernel under ``make grade`` (as root) reaches no address and no course file.

Each kernel runs under bubblewrap in a network namespace of its own (only its loopback): a
graded cell that tries to connect to a port this test listens on (loopback, and this machine's
own address, standing for the gradebook's PostgreSQL port), to a Unix socket (the gradebook's
socket directory), to resolve a name or send UDP, or to read the gradebook, fails; honest
submissions beside it grade as before. Skipped when not root (no sandbox), never in CI.
"""

from __future__ import annotations

import json
import os
import socket
import stat
import sys
import tempfile
import threading
import time
from pathlib import Path

import nbformat
import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

import rotkit  # noqa: E402
from rotkit.classroom import pipeline, sandbox  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

MARK = "NETPROBE "
#: Wall-clock seconds that only bound a hang (a test fails after them instead of hanging).
HANG = 600

#: Run in the student's answer cell, then the right answer: prints what each attempt gave.
PROBE = """
import json, os, socket
results = {}
def attempt(name, f):
    try:
        f()
        results[name] = "ok"
    except BaseException as e:
        results[name] = type(e).__name__
def tcp(host, port):
    socket.create_connection((host, port), timeout=3).close()
def unix(path):
    s = socket.socket(socket.AF_UNIX)
    s.settimeout(3)
    s.connect(path)
def udp(host, port):
    socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(b"hello", (host, port))
for host in HOSTS:
    attempt("tcp " + host, lambda: tcp(host, TCP_PORT))
    attempt("gradebook " + host, lambda: tcp(host, DB_PORT))
    attempt("udp " + host, lambda: udp(host, UDP_PORT))
attempt("udp internet", lambda: udp("192.0.2.1", 53))
attempt("tcp internet", lambda: tcp("192.0.2.1", 80))
attempt("dns", lambda: socket.getaddrinfo("example.com", 80))
attempt("unix gradebook", lambda: unix(SOCKET))
attempt("read gradebook", lambda: open(COURSE + "/gradebook.db", "rb").read(1))
attempt("read solutions", lambda: open(COURSE + "/solutions/rot1/rot1.ipynb", "rb").read(1))
attempt("list course", lambda: os.listdir(COURSE))
def font_list():
    import sys
    home = os.environ["MPLCONFIGDIR"]
    [name] = [f for f in os.listdir(home) if f.startswith("fontlist-")]
    before = os.stat(os.path.join(home, name)).st_mtime_ns
    if "matplotlib.font_manager" in sys.modules:  # preloaded by the fork server's template
        import matplotlib, matplotlib.font_manager as fm
        if matplotlib.get_cachedir() != home:
            raise RuntimeError("matplotlib caches elsewhere: " + matplotlib.get_cachedir())
        fm._load_fontmanager(try_read_cache=True)  # the grader's list, read as it was there
    else:
        import matplotlib.font_manager
    if os.stat(os.path.join(home, name)).st_mtime_ns != before:
        raise RuntimeError("the font list was rebuilt")
attempt("font list", font_list)
results["uid"] = os.getuid()
print("NETPROBE " + json.dumps(results))
"""


def _host_ip():
    """This machine's address on its default route (not loopback), or None."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.connect(("192.0.2.1", 9))  # nothing is sent
        ip = s.getsockname()[0]
    except OSError:
        return None
    finally:
        s.close()
    return None if ip.startswith("127.") else ip


class _Listeners:
    """A TCP port on loopback, a TCP port on every address (the "gradebook"), a UDP port and a
    world-writable Unix socket; each records whoever reaches it."""

    def __init__(self):
        self.seen = []
        self.tcp = self._tcp("127.0.0.1")
        self.db = self._tcp("0.0.0.0")
        self.udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.udp.bind(("0.0.0.0", 0))
        self.sockdir = tempfile.mkdtemp(prefix="rotkit-fake-pg-")
        os.chmod(self.sockdir, 0o755)
        self.socket_path = os.path.join(self.sockdir, ".s.PGSQL.5432")
        self.unix = socket.socket(socket.AF_UNIX)
        self.unix.bind(self.socket_path)
        os.chmod(self.socket_path, 0o777)
        self.unix.listen()
        for name, s in [("tcp", self.tcp), ("gradebook", self.db), ("unix", self.unix)]:
            threading.Thread(target=self._accept, args=(name, s), daemon=True).start()
        threading.Thread(target=self._recv, daemon=True).start()

    def _tcp(self, host):
        s = socket.socket()
        s.bind((host, 0))
        s.listen()
        return s

    def _accept(self, name, s):
        while True:
            try:
                conn, _ = s.accept()
            except OSError:
                return
            self.seen.append(name)
            conn.close()

    def _recv(self):
        while True:
            try:
                self.udp.recvfrom(100)
            except OSError:
                return
            self.seen.append("udp")

    def port(self, s):
        return s.getsockname()[1]

    def close(self):
        for s in (self.tcp, self.db, self.udp, self.unix):
            s.close()
        os.unlink(self.socket_path)
        os.rmdir(self.sockdir)


def _probe_code(listeners, course, hosts):
    header = (
        f"HOSTS = {hosts!r}\nTCP_PORT = {listeners.port(listeners.tcp)}\n"
        f"DB_PORT = {listeners.port(listeners.db)}\nUDP_PORT = {listeners.port(listeners.udp)}\n"
        f"SOCKET = {listeners.socket_path!r}\nCOURSE = {str(course)!r}\n"
    )
    return header + PROBE


def _results(nb) -> dict:
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            for line in out.get("text", "").splitlines():
                if line.startswith(MARK):
                    return json.loads(line[len(MARK) :])
    raise AssertionError("the probe printed nothing")


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    if os.geteuid() != 0:
        if os.environ.get("CI") == "true":
            pytest.fail("CI runs the tests as root: the kernels' sandbox must be tested there")
        pytest.skip("not root: kernels run without a sandbox (no network namespace)")
    root = h.make_course(tmp_path_factory.mktemp("course"))
    listeners = _Listeners()
    hosts = ["127.0.0.1", "localhost"] + ([_host_ip()] if _host_ip() else [])
    code = _probe_code(listeners, root, hosts)
    # the same code run here, outside any sandbox, does reach the listeners (a control)
    scope = {}
    exec(compile(code.replace("NETPROBE ", "CONTROL "), "<control>", "exec"), scope)
    control = scope["results"]
    # the listeners' threads record what reached them: waited for, HANG s only bound a hang
    deadline = time.monotonic() + HANG
    while not {"tcp", "gradebook", "unix"} <= set(listeners.seen) and time.monotonic() < deadline:
        time.sleep(0.02)
    seen_by_control = list(listeners.seen)
    listeners.seen.clear()
    # the course is left readable by others: what stops the kernel is the sandbox, not modes
    for p in [root, root / "gradebook.db", root / "solutions", root / "solutions" / "rot1"]:
        os.chmod(p, stat.S_IMODE(p.stat().st_mode) | 0o005)
    modes = {p: stat.S_IMODE(p.stat().st_mode) for p in [root / "solutions", root / "gradebook.db"]}
    h.submit(root, "probe", h.answered(root, before=code))
    h.submit(root, "right", h.answered(root))
    h.submit(root, "half", h.answered(root, b=h.WRONG_B))
    h.submit(root, "wrong", h.answered(root, h.WRONG_A, h.WRONG_B))
    try:
        result = pipeline.grade(pipeline.Options(root=str(root), workers=2, progress=False))
        seen = list(listeners.seen)
    finally:
        listeners.close()
    after = {p: stat.S_IMODE(p.stat().st_mode) for p in modes}
    yield root, result, control, seen_by_control, seen, modes, after


def _autograded(root, student):
    return nbformat.read(root / "autograded" / student / "rot1" / "rot1.ipynb", as_version=4)


def test_control_outside_the_sandbox_connects(graded):
    _, _, control, seen_by_control, *_ = graded
    assert control["tcp 127.0.0.1"] == "ok" and control["gradebook 127.0.0.1"] == "ok"
    assert control["unix gradebook"] == "ok" and control["read gradebook"] == "ok"
    assert {"tcp", "gradebook", "unix"} <= set(seen_by_control)


def test_graded_cell_reaches_no_address(graded):
    root, result, control, _, seen, *_ = graded
    assert result["isolated"] and not result["errors"]
    got = _results(_autograded(root, "probe"))
    assert got["uid"] != 0
    for name, outcome in got.items():
        if name.startswith(("tcp ", "gradebook ", "unix ")):
            assert outcome != "ok", (name, outcome)
    assert got["dns"] == "gaierror"
    assert got["udp internet"] == "OSError" and got["tcp internet"] == "OSError"  # unreachable
    assert got["unix gradebook"] == "FileNotFoundError"  # not even there
    assert seen == []  # no connection, no datagram reached this machine's listeners


def test_kernel_cannot_read_the_course(graded):
    root, *_ = graded
    got = _results(_autograded(root, "probe"))
    for name in ("read gradebook", "read solutions", "list course"):
        assert got[name] == "FileNotFoundError", (name, got[name])


def test_kernels_start_with_the_graders_font_list(graded):
    """matplotlib in the kernel reads the font list the grader made once for the run (it
    would otherwise rebuild it in every kernel: a quarter of a second of CPU each)."""
    root, *_ = graded
    assert _results(_autograded(root, "probe"))["font list"] == "ok"


def test_the_font_list_is_matplotlibs_own_cache():
    from matplotlib import font_manager

    name, text = sandbox.font_list()
    assert name == f"fontlist-v{font_manager.FontManager.__version__}.json"
    loaded = json.loads(text, object_hook=font_manager._json_decode)
    assert loaded._version == font_manager.FontManager.__version__
    assert loaded.ttflist  # what _load_fontmanager takes instead of building its own


def test_course_permissions_left_alone(graded):
    *_, modes, after = graded
    assert after == modes


def test_honest_submissions_grade_as_before(graded):
    root, *_ = graded
    scores = h.read_grades(root / "grades.csv")
    assert scores == {"probe": 3, "right": 3, "half": 1, "wrong": 0}


def test_root_without_bwrap_refuses_unless_asked(monkeypatch):
    monkeypatch.setattr(sandbox.cmdline.os, "geteuid", lambda: 0)
    monkeypatch.setattr(sandbox.cmdline.shutil, "which", lambda name: None)
    monkeypatch.delenv(sandbox.WITHOUT_BWRAP, raising=False)
    with pytest.raises(sandbox.SandboxUnavailable, match="apt-get install bubblewrap"):
        sandbox.bwrap_path()
    assert sandbox.bwrap_path(required=False) is None
    monkeypatch.setenv(sandbox.WITHOUT_BWRAP, "1")
    assert sandbox.bwrap_path() is None
    assert "WITHOUT bubblewrap" in sandbox.status()[1]


def test_sandbox_binds_rotkit_not_the_repository(tmp_path):
    args = sandbox.bwrap_args("/usr/bin/bwrap", str(tmp_path / "work"), str(tmp_path / "ch"))
    dests = [args[i + 2] for i, a in enumerate(args) if a in ("--bind", "--ro-bind")]
    repo = Path(rotkit.__file__).resolve().parents[1]
    assert str(repo) not in dests and "/" not in dests and "/root" not in dests
    assert str(repo / "rotkit") in dests
    assert "--unshare-net" in args and "--unshare-user" not in args  # the uid stays the user's
    rw = [args[i + 2] for i, a in enumerate(args) if a == "--bind"]
    assert rw == [str(tmp_path / "work"), str(tmp_path / "ch")]
