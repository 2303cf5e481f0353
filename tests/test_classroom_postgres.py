"""The whole class-grading workflow against a real PostgreSQL server started by the test.

The server runs as an unprivileged user (``postgres`` when the tests run as root, else the
current user) on a temporary data directory, listening on a Unix socket only, in a directory
closed to everyone else (so a student's kernel cannot reach the gradebook). Skipped, saying
why, where the PostgreSQL server binaries or psycopg2 are not installed.
"""

from __future__ import annotations

import glob
import os
import pwd
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent / "fixtures" / "classroom"))
import classroom_helpers as h  # noqa: E402

from rotkit.classroom import pipeline  # noqa: E402


def _pg_bin():
    found = sorted(glob.glob("/usr/lib/postgresql/*/bin/initdb"))
    if found:
        return Path(found[-1]).parent
    initdb = shutil.which("initdb")
    return Path(initdb).parent if initdb else None


def _run_as(user, cmd, **kw):
    if os.geteuid() == 0:
        cmd = ["runuser", "-u", user, "--", *cmd]
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


@pytest.fixture(scope="module")
def postgres_url():
    bindir = _pg_bin()
    if bindir is None:
        pytest.skip("PostgreSQL server not installed (apt-get install postgresql)")
    pytest.importorskip("psycopg2", reason="psycopg2-binary not installed")
    user = "postgres" if os.geteuid() == 0 else pwd.getpwuid(os.getuid()).pw_name
    try:
        pwd.getpwnam(user)
    except KeyError:
        pytest.skip(f"no user {user!r} to run the PostgreSQL server as")
    base = Path(tempfile.mkdtemp(prefix="rotkit-pg-"))
    data, sock = base / "data", base / "sock"
    sock.mkdir()
    if os.geteuid() == 0:
        shutil.chown(base, user)
        shutil.chown(sock, user)
    os.chmod(base, 0o700)
    os.chmod(sock, 0o700)
    _run_as(user, [str(bindir / "initdb"), "-D", str(data), "--auth=trust", "-U", "postgres",
                   "--no-sync"])  # fmt: skip
    _run_as(user, [str(bindir / "pg_ctl"), "-D", str(data), "-w", "-l", str(base / "log"),
                   "-o", f"-c listen_addresses='' -c unix_socket_directories={sock} -c fsync=off",
                   "start"])  # fmt: skip
    try:
        for _ in range(50):
            ok = subprocess.run([str(bindir / "pg_isready"), "-h", str(sock)], capture_output=True)
            if ok.returncode == 0:
                break
            time.sleep(0.2)
        _run_as(user, [str(bindir / "createdb"), "-h", str(sock), "-U", "postgres", "gradebook"])
        yield f"postgresql+psycopg2://postgres@/gradebook?host={sock}"
    finally:
        subprocess.run(
            ["runuser", "-u", user, "--"] * (os.geteuid() == 0)
            + [str(bindir / "pg_ctl"), "-D", str(data), "-m", "immediate", "stop"],
            capture_output=True,
        )
        shutil.rmtree(base, ignore_errors=True)


def test_whole_workflow_on_postgresql(tmp_path, postgres_url):
    import sqlalchemy

    root = h.make_course(tmp_path / "course")
    (root / "gradebook.db").unlink()  # the release went to SQLite; grading must not
    expected = {"pg_right": 3, "pg_half": 1, "pg_junk": 0, "pg_loop": 1}
    h.submit(root, "pg_right", h.answered(root))
    h.submit(root, "pg_half", h.answered(root, b=h.WRONG_B))
    h.submit(root, "pg_junk", "{ not json")
    h.submit(root, "pg_loop", h.answered(root, b="import time\nwhile True:\n    time.sleep(1)"))
    opts = pipeline.Options(root=str(root), db_url=postgres_url, workers=2, progress=False)
    result = pipeline.grade(opts)
    assert not result["errors"]
    assert h.read_grades(root / "grades.csv") == expected
    for s in expected:
        assert (root / "feedback" / s / "rot1" / "rot1.html").exists()
    assert not (root / "gradebook.db").exists()  # nothing went to SQLite

    engine = sqlalchemy.create_engine(postgres_url)
    with engine.connect() as con:
        count = con.execute(sqlalchemy.text("select count(*) from grade")).scalar()
    assert count == 2 * len(expected)
    # a second grader's forced re-run: same grades, no duplicated rows
    again = pipeline.grade(
        pipeline.Options(root=str(root), db_url=postgres_url, workers=2, progress=False,
                         force=True, students=["pg_right", "pg_junk"])
    )  # fmt: skip
    assert again["graded"] == 2 and not again["errors"]
    assert h.read_grades(root / "grades.csv") == expected
    with engine.connect() as con:
        assert con.execute(sqlalchemy.text("select count(*) from grade")).scalar() == count
    engine.dispose()
