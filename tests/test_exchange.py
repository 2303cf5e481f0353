"""The course on a shared server, through nbgrader's exchange, end to end, as real Unix users.

The test (root) creates an instructor and two students, each with a home of their own, an
exchange folder and a config folder that plays ``/etc/jupyter`` (``JUPYTER_CONFIG_PATH``),
then runs nbgrader's own commands as each of them: the instructor releases
(``make release``'s command, then ``nbgrader release_assignment``), the students fetch, work
and submit (the second after the due date, then once more pretending to be the first), the
instructor collects, grades (``make grade``'s command) and releases the feedback, the
students fetch it. Asserted: each student gets their own grade and feedback; a student can
read neither another's submission nor their feedback, nor list the exchange; the late
submission is late and loses its points (``LateSubmissionPlugin.penalty_method = "zero"``);
the ids are the Unix accounts that submitted, the same the kernel drew for while the student
worked; a submission that names another student is not collected. The users and every
folder are removed at the end.

Needs root (``useradd``); skipped otherwise, and when the Python cannot be run by other
users, except in CI (``CI=true``), where it must run.
"""

from __future__ import annotations

import csv
import datetime
import json
import os
import pwd
import secrets
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import nbformat
import pytest

from rotkit.classroom import sandbox
from rotkit.grading import catalog, get, variants
from rotkit.grading.exercises import plain_params
from tests.notebooks import RELEASE, ROOT, SOLUTIONS, nbgrader_meta

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

ASSIGNMENT = "rotations"
COURSE = "rot101"
SALT = "exchange-test-salt"
BIN = Path(sys.executable).parent
IN_CI = os.environ.get("CI", "").lower() == "true"
#: Wall-clock seconds that only bound a hang of one command (grading: twice that)
HANG = 600
#: One answer of the late student's, answered with the transposed matrix.
WRONG = ("02-successive-rotations.ipynb", "ex3_2a")

SHARED_CONFIG = f"""\
# What a shared server puts in /etc/jupyter/nbgrader_config.py, for everyone.
c = get_config()  # noqa: F821
c.Exchange.root = {{exchange!r}}
c.CourseDirectory.course_id = {COURSE!r}
c.ExchangeFactory.submit = "rotkit.classroom.exchange.PrivateSubmit"
c.ExchangeFactory.collect = "rotkit.classroom.exchange.OwnerCheckedCollect"
c.RotkitCourse.salt = {SALT!r}
c.RotkitCourse.student_id_source = "unix-user"
"""

COURSE_CONFIG = f"""
# --- the course on a shared server (tests/test_exchange.py) ---
c.CourseDirectory.course_id = {COURSE!r}
c.RotkitCourse.salt = {SALT!r}
c.RotkitCourse.student_id_source = "unix-user"
c.LateSubmissionPlugin.penalty_method = "zero"
"""

#: Run as a student: for each path, whether it can be listed/read ("ok") or why not.
PROBE = """\
import json, os, sys
out = {}
for p in sys.argv[1:]:
    try:
        os.listdir(p) if os.path.isdir(p) else open(p, "rb").read(1)
        out[p] = "ok"
    except OSError as e:
        out[p] = type(e).__name__
print(json.dumps(out))
"""

#: Run as a student in their assignment folder: whose numbers the kernel draws.
DRAWS = """\
import json
from rotkit.grading import params, identity, variants
from rotkit.grading.exercises import plain_params
who = identity.current()
print(json.dumps({"student": who.student, "source": who.source, "salt": who.salt,
                  "seed": variants.seed(who.salt, "ex3_2a", who.student),
                  "params": plain_params(params("ex3_2a"))}))
"""


class Users:
    """Unix users made by the test, removed (with their processes) at the end."""

    def __init__(self, base: Path):
        self.base = base
        self.names: list[str] = []
        self.tag = secrets.token_hex(3)

    def add(self, role: str) -> str:
        name = f"rkx{self.tag}{role}"
        home = self.base / "home" / name
        subprocess.run(
            ["useradd", "--no-create-home", "--home-dir", str(home), "--shell",
             "/usr/sbin/nologin", "--user-group", name],
            check=True, capture_output=True, text=True,
        )  # fmt: skip
        self.names.append(name)
        entry = pwd.getpwnam(name)
        home.mkdir(parents=True)
        os.chown(home, entry.pw_uid, entry.pw_gid)
        os.chmod(home, 0o700)  # what HOME_MODE 0700 gives; Debian's useradd default is 0755
        return name

    def remove_all(self) -> None:
        for name in self.names:
            try:
                uid = pwd.getpwnam(name).pw_uid
            except KeyError:
                continue
            sandbox.kill_user_processes(uid)
            subprocess.run(["userdel", name], capture_output=True)
            subprocess.run(["groupdel", name], capture_output=True)


def home(user: str) -> Path:
    return Path(pwd.getpwnam(user).pw_dir)


class Server:
    """The shared server of the test: its users, exchange, shared config and course."""

    def __init__(self, base: Path, users: Users):
        self.base = base
        self.users = users
        self.exchange = base / "exchange"
        self.etc = base / "etc-jupyter"
        self.course = base / "course"

    def env(self, user: str) -> dict:
        h = home(user)
        return {
            "PATH": f"{BIN}:/usr/local/bin:/usr/bin:/bin",
            "HOME": str(h),
            "USER": user,
            "LOGNAME": user,
            "LANG": "C.UTF-8",
            "MPLBACKEND": "Agg",
            "JUPYTER_CONFIG_DIR": str(h / ".jupyter"),
            "JUPYTER_CONFIG_PATH": str(self.etc),
            "JUPYTER_PLATFORM_DIRS": "1",
            "PYTHONDONTWRITEBYTECODE": "1",
        }

    def run(self, user, *cmd, cwd=None, check=True, timeout=HANG) -> subprocess.CompletedProcess:
        entry = pwd.getpwnam(user)
        result = subprocess.run(
            [str(c) for c in cmd],
            cwd=cwd or home(user),
            env=self.env(user),
            user=entry.pw_uid,
            group=entry.pw_gid,
            extra_groups=[],
            umask=0o022,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        if check and result.returncode != 0:
            raise AssertionError(
                f"{' '.join(map(str, cmd))} as {user} failed ({result.returncode}):\n"
                f"{result.stdout}\n{result.stderr}"
            )
        return result

    def nbgrader(self, user, *args, **kw):
        return self.run(user, BIN / "nbgrader", *args, **kw)

    def python(self, user, *args, **kw):
        return self.run(user, sys.executable, *args, **kw)

    def probe(self, user, *paths) -> dict:
        out = self.python(user, "-I", "-c", PROBE, *paths).stdout
        return {Path(k): v for k, v in json.loads(out).items()}


def _can_run_python(user: str) -> bool:
    entry = pwd.getpwnam(user)
    try:
        result = subprocess.run(
            [sys.executable, "-c", "import rotkit, nbgrader"],
            user=entry.pw_uid, group=entry.pw_gid, extra_groups=[], capture_output=True,
            cwd="/", env={"PATH": "/usr/bin:/bin", "HOME": "/"},
        )  # fmt: skip
    except PermissionError:  # a closed directory above the Python: exec itself is refused
        return False
    return result.returncode == 0


def _transpose_answer(path: Path, exercise_id: str) -> None:
    """Append `R = R.T` to the answer cell that the graded cell of ``exercise_id`` reads."""
    nb = nbformat.read(path, as_version=4)
    cells = nb.cells
    graded = next(i for i, c in enumerate(cells) if f'grade("{exercise_id}"' in c.source)
    name = cells[graded].source.split(f'grade("{exercise_id}",')[1].split(")")[0].strip()
    answer = max(
        i
        for i, c in enumerate(cells[:graded])
        if nbgrader_meta(c).get("solution") and f"{name} =" in c.source
    )
    cells[answer].source += f"\n{name} = np.asarray({name}, dtype=float).T"
    nbformat.write(nb, path)


def _work(server: Server, student: str, wrong: bool) -> None:
    """The student's work: the instructor's solutions (one answer transposed if ``wrong``),
    saved over the fetched notebooks, owned by the student."""
    folder = home(student) / ASSIGNMENT
    entry = pwd.getpwnam(student)
    for path in sorted((SOLUTIONS / ASSIGNMENT).glob("*.ipynb")):
        target = folder / path.name
        shutil.copy(path, target)
        os.chown(target, entry.pw_uid, entry.pw_gid)
    if wrong:
        _transpose_answer(folder / WRONG[0], WRONG[1])


def _chown_tree(path: Path, user: str) -> None:
    entry = pwd.getpwnam(user)
    for root, dirs, files in os.walk(path):
        for n in dirs + files:
            os.chown(os.path.join(root, n), entry.pw_uid, entry.pw_gid)
    os.chown(path, entry.pw_uid, entry.pw_gid)


@pytest.fixture(scope="module")
def server():
    if os.geteuid() != 0 or not shutil.which("useradd"):
        pytest.skip("needs root and useradd: the test creates Unix users (it runs in CI)")
    base = Path(tempfile.mkdtemp(prefix="rotkit-exchange-"))
    os.chmod(base, 0o755)
    users = Users(base)
    try:
        instructor, alice, bob = users.add("i"), users.add("a"), users.add("b")
        if not _can_run_python(alice):
            if not IN_CI:
                pytest.skip(
                    f"other users cannot run {sys.executable} (a closed directory above it); "
                    "`make grade` as root would make its ancestors traversable (o+x): in CI "
                    "this test does so"
                )
            sandbox.make_reachable()
            assert _can_run_python(alice), f"{sys.executable} is still out of reach"
        srv = Server(base, users)
        srv.exchange.mkdir()
        os.chmod(srv.exchange, 0o1777)  # nbgrader: writable by all; sticky: no renaming others'
        srv.etc.mkdir()
        (srv.etc / "nbgrader_config.py").write_text(
            SHARED_CONFIG.format(exchange=str(srv.exchange))
        )
        os.chmod(srv.etc / "nbgrader_config.py", 0o644)
        srv.course.mkdir()
        shutil.copy(ROOT / "nbgrader_config.py", srv.course)
        with open(srv.course / "nbgrader_config.py", "a") as f:
            f.write(COURSE_CONFIG)
        shutil.copytree(SOLUTIONS / ASSIGNMENT, srv.course / "solutions" / ASSIGNMENT)
        shutil.copytree(RELEASE / ASSIGNMENT, srv.course / "notebooks" / ASSIGNMENT)
        _chown_tree(srv.course, instructor)
        os.chmod(srv.course, 0o700)
        srv.roles = {"instructor": instructor, "alice": alice, "bob": bob}
        srv.log = {}
        _scenario(srv)
        yield srv
    finally:
        users.remove_all()
        shutil.rmtree(base, ignore_errors=True)


def _scenario(srv: Server) -> None:
    """The term, in order; what each step printed is kept in ``srv.log``."""
    inst, alice, bob = srv.roles["instructor"], srv.roles["alice"], srv.roles["bob"]
    course = srv.course
    # the instructor: `make release`, then nbgrader's release to the exchange
    srv.python(inst, "-m", "rotkit.classroom", "release", ASSIGNMENT, cwd=course)
    srv.nbgrader(inst, "release_assignment", ASSIGNMENT, cwd=course)
    # the students fetch, and work
    for student in (alice, bob):
        srv.nbgrader(student, "fetch_assignment", ASSIGNMENT)
        srv.log[f"draws {student}"] = json.loads(
            srv.python(student, "-c", DRAWS, cwd=home(student) / ASSIGNMENT).stdout
        )
    _work(srv, alice, wrong=False)
    _work(srv, bob, wrong=True)
    # alice submits on time; the due date passes; bob submits late, then as alice (the sleeps
    # only keep the timestamps apart: they wait for nothing, and load only widens the gaps)
    srv.log["submit alice"] = srv.nbgrader(alice, "submit", ASSIGNMENT).stderr
    time.sleep(1.0)
    due = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M:%S.%f UTC")
    srv.nbgrader(inst, "db", "assignment", "add", ASSIGNMENT, f"--duedate={due}", cwd=course)
    time.sleep(1.0)
    srv.log["submit bob"] = srv.nbgrader(bob, "submit", ASSIGNMENT).stderr
    blank = home(bob) / "as-alice"
    shutil.copytree(RELEASE / ASSIGNMENT, blank / ASSIGNMENT)
    _chown_tree(blank, bob)
    time.sleep(1.0)
    srv.log["spoof"] = srv.nbgrader(
        bob, "submit", ASSIGNMENT, f"--student={alice}", cwd=blank
    ).stderr
    srv.log["inbound"] = sorted(p.name for p in (srv.exchange / COURSE / "inbound").iterdir())
    # the instructor collects, grades (`make grade`), releases the feedback
    srv.log["collect"] = srv.nbgrader(inst, "collect", ASSIGNMENT, cwd=course).stderr
    graded = srv.python(
        inst, "-m", "rotkit.classroom", "grade", "-j", "2", "--quiet", cwd=course, timeout=2 * HANG
    )
    srv.log["grade"] = graded.stdout + graded.stderr
    srv.nbgrader(inst, "release_feedback", ASSIGNMENT, cwd=course)
    for student in (alice, bob):
        srv.nbgrader(student, "fetch_feedback", ASSIGNMENT)


def _grades(srv: Server) -> dict:
    with open(srv.course / "grades.csv", newline="") as f:
        return {r["student_id"]: r for r in csv.DictReader(f)}


def test_each_student_gets_their_own_grade_and_the_late_one_loses_it(server):
    alice, bob = server.roles["alice"], server.roles["bob"]
    grades = _grades(server)
    assert set(grades) == {alice, bob}, grades
    total = catalog.total(ASSIGNMENT)
    assert float(grades[alice]["score"]) == float(grades[alice]["max_score"]) == total
    assert float(grades[alice]["late_submission_penalty"]) == 0.0
    raw = total - get(WRONG[1]).points
    assert float(grades[bob]["raw_score"]) == raw, grades[bob]
    assert float(grades[bob]["late_submission_penalty"]) == raw
    assert float(grades[bob]["score"]) == 0.0
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{server.course / 'gradebook.db'}", COURSE) as gb:
        assert gb.find_submission(ASSIGNMENT, bob).total_seconds_late > 0
        assert gb.find_submission(ASSIGNMENT, alice).total_seconds_late == 0


def test_each_student_fetches_their_own_feedback_and_only_theirs(server):
    for name in ("alice", "bob"):
        student = server.roles[name]
        fetched = sorted((home(student) / ASSIGNMENT / "feedback").glob("*/*.html"))
        mine = server.course / "feedback" / student / ASSIGNMENT
        assert [p.name for p in fetched] == sorted(p.name for p in mine.glob("*.html")), fetched
        for path in fetched:
            assert path.read_bytes() == (mine / path.name).read_bytes()
    bob_feedback = home(server.roles["bob"]) / ASSIGNMENT / "feedback"
    wrong = next(bob_feedback.glob(f"*/{Path(WRONG[0]).stem}.html")).read_text()
    assert "inverse rotation" in wrong


def test_a_student_can_read_no_other_submission_or_feedback(server):
    alice, bob = server.roles["alice"], server.roles["bob"]
    inbound = server.exchange / COURSE / "inbound"
    own = [inbound / n for n in server.log["inbound"] if n.startswith(f"{alice}+")]
    alices = [p for p in own if p.owner() == alice]
    assert alices, server.log["inbound"]
    submission = alices[0]
    notebook = next(submission.glob("*.ipynb"))
    cache = home(alice) / ".local/share/jupyter/nbgrader_cache"
    paths = [
        inbound,  # list the submissions
        submission,  # knowing its name
        notebook,
        submission / "submission_secret.txt",  # what names alice's feedback
        server.exchange / COURSE / "feedback",  # list the feedback
        home(alice),
        server.course,
    ]
    seen = server.probe(bob, *paths)
    assert all(seen[p] == "PermissionError" for p in paths), seen
    # nbgrader makes the cache with the umask (0755): PrivateSubmit closes it
    assert cache.stat().st_mode & 0o077 == 0
    # nor write into it (nbgrader's default top folder is 0777)
    tamper = server.python(bob, "-c", f"open({str(submission / 'x')!r}, 'w')", check=False).stderr
    assert "PermissionError" in tamper
    # the instructor's group reads it: what collect needed
    assert server.probe(server.roles["instructor"], notebook)[notebook] == "ok"


def test_the_ids_are_the_unix_accounts_that_submitted(server):
    alice, bob = server.roles["alice"], server.roles["bob"]
    submitted = server.course / "submitted"
    assert sorted(p.name for p in submitted.iterdir()) == [alice, bob]
    # bob's submission in alice's name was refused, alice's own collected
    assert "Not collected" in server.log["collect"] and bob in server.log["collect"]
    spoofed = [
        server.exchange / COURSE / "inbound" / n
        for n in server.log["inbound"]
        if n.startswith(f"{alice}+")
    ]
    assert sorted(p.owner() for p in spoofed) == sorted([alice, bob])
    collected = submitted / alice / ASSIGNMENT / "01-direction-cosines.ipynb"
    assert collected.read_bytes() == (SOLUTIONS / ASSIGNMENT / collected.name).read_bytes()
    # while they worked, each kernel drew the numbers of the account: what the grader drew
    ex = get(WRONG[1])
    for student in (alice, bob):
        draws = server.log[f"draws {student}"]
        assert (draws["student"], draws["salt"]) == (student, SALT), draws
        assert draws["params"] == json.loads(json.dumps(plain_params(ex.params_for(student, SALT))))
        assert draws["seed"] == variants.seed(SALT, WRONG[1], student)
    assert server.log[f"draws {alice}"]["seed"] != server.log[f"draws {bob}"]["seed"]


def test_with_nbgraders_own_submit_a_classmate_could_read_it(server):
    """Why the course configures PrivateSubmit: nbgrader's submit (after the course's run,
    so the grades above are untouched) leaves the submission world-readable and its folder
    world-writable; only its unguessable name hides it."""
    alice, bob = server.roles["alice"], server.roles["bob"]
    inbound = server.exchange / COURSE / "inbound"
    before = set(inbound.iterdir())
    server.nbgrader(
        bob,
        "submit",
        ASSIGNMENT,
        "--ExchangeFactory.submit=nbgrader.exchange.default.submit.ExchangeSubmit",
    )
    (submission,) = set(inbound.iterdir()) - before
    assert submission.stat().st_mode & 0o777 == 0o777
    notebook = next(submission.glob("*.ipynb"))
    assert server.probe(alice, inbound, notebook) == {inbound: "PermissionError", notebook: "ok"}
