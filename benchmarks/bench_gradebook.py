"""The gradebook at class size (issue 19 §2): the writer, the export and the report at
N = 10, 100 and 1,000 students, on SQLite and on PostgreSQL, per submission.

Each case is a fresh gradebook of the course itself (its three assignments registered as
``make release`` does) filled, by bulk inserts, with N students who handed in every
assignment: ``rotations`` and ``quaternions`` in full, and ``kinematics`` (the assignment
being graded) for all but the last ``K`` students. Then, timed per submission:

- **writer**: :class:`~rotkit.classroom.gradebook.GradebookWriter` writes the last ``K``
  submissions of ``kinematics`` (``prepare``: student, submission, sanitized notebooks;
  ``save``: the scores, the autograded notebook, ``GetGrades``; ``mark_done``), as
  ``make grade``'s main process does, on results made without kernels (the graded cells'
  outputs written by the grader's own ``RecomputeVerdicts`` with a judge that answers at
  once: right, wrong, blank, another variant's answer, in turn). ``K`` = min(N, 20): the
  marginal cost of a submission in a gradebook of N students;
- **export**: ``grades.csv`` (every assignment × student row), and the LMS's grades
  (:func:`rotkit.classroom.lms.read_grades`, what the Moodle and Canvas files are made of);
- **report**: ``make report kinematics`` (page and CSV) and ``make grade``'s summary, over the
  N graded submissions (the others' autograded records are copies of the written ones).

Also counted: SQL statements per submission (every engine's), and the process's peak
memory (each case runs in a process of its own: ``ru_maxrss``).

``python -m benchmarks.bench_gradebook [--sizes 10,100,1000] [--backends sqlite,postgresql]``;
PostgreSQL is skipped (saying so) where its server binaries or psycopg2 are missing.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(REPO / "tests" / "fixtures" / "classroom"))
import class_gradebook as cg  # noqa: E402

SIZES = (10, 100, 1000)
TARGET = "kinematics"
STAGES = ("writer", "export", "lms", "report", "summary")


# --- counting SQL statements ---------------------------------------------------------------


class Statements:
    """Counts every SQL statement any engine of this process sends."""

    def __init__(self):
        from sqlalchemy import event
        from sqlalchemy.engine import Engine

        self.n = 0
        event.listen(Engine, "before_cursor_execute", self._count)

    def _count(self, *args, **kwargs):
        self.n += 1


# --- the course and its gradebook ------------------------------------------------------------


def build_course(root: Path, db_url: str | None):
    """The course's config, solutions and release in ``root``; its assignments registered in
    the gradebook at ``db_url`` (default SQLite in ``root``)."""
    from rotkit.classroom import course

    root.mkdir(parents=True)
    shutil.copy(REPO / "nbgrader_config.py", root)
    shutil.copytree(REPO / "solutions", root / "solutions")
    shutil.copytree(REPO / "notebooks", root / "notebooks")
    cfg = course.load_config(root, db_url)
    course.register(cfg, course.source_assignments(course.coursedir(cfg)))
    return cfg


def _timed(counter, fn):
    """(wall seconds, CPU seconds, statements, value) of ``fn()``. The CPU seconds are this
    process's: on a loaded machine the steadier measure, but blind to PostgreSQL's server."""
    q0, t0, c0 = counter.n, time.perf_counter(), time.process_time()
    value = fn()
    return time.perf_counter() - t0, time.process_time() - c0, counter.n - q0, value


def run_case(backend: str, n: int, db_url: str | None, base: Path) -> dict:
    """One gradebook of ``n`` students: every stage, per submission."""
    from rotkit.classroom import course, lms, progress, report
    from rotkit.classroom.gradebook import GradebookWriter

    counter = Statements()
    root = base / f"{backend}-{n}"
    t0 = time.perf_counter()
    cfg = build_course(root, db_url)
    cd = course.coursedir(cfg)
    keep = min(n, 20)
    cg.fill(cd, n, keep, TARGET)
    cg.write_submissions(cd, [cg.student_id(i) for i in range(keep)], TARGET)
    setup = time.perf_counter() - t0

    writer = GradebookWriter(cfg)
    total = [0.0, 0.0, 0]
    done = {}
    for i in range(keep):
        s = cg.student_id(i)
        m1 = _timed(counter, lambda s=s: writer.prepare(TARGET, s))
        results = cg.synthetic_results(m1[3], cfg, cg.kind_of(i))  # a worker's part: not timed
        m2 = _timed(counter, lambda job=m1[3], results=results: writer.save(job, results))
        m3 = _timed(counter, lambda fjob=m2[3]: writer.mark_done(fjob))
        for m in (m1, m2, m3):
            total = [total[k] + m[k] for k in range(3)]
        done.setdefault(cg.kind_of(i), s)
    cg.copy_records(cd, done, [(i, cg.student_id(i)) for i in range(keep, n)], TARGET)
    stages = {"writer": [x / keep for x in total]}

    rows = n * len(course.source_assignments(cd))  # grades.csv: every student × assignment
    *m, _ = _timed(counter, lambda: writer.export(str(root / "grades.csv")))
    stages["export"] = [x / rows for x in m]
    *m, grades = _timed(counter, lambda: lms.read_grades(cfg, TARGET))
    assert len(grades) == n, (len(grades), n)
    stages["lms"] = [x / n for x in m]
    *m, written = _timed(counter, lambda: report.report(cfg, [TARGET]))
    assert written, "no report written"
    stages["report"] = [x / n for x in m]
    *m, summary = _timed(counter, lambda: progress.summary(cd, [TARGET]))
    assert summary[0]["students"] == n, summary
    stages["summary"] = [x / n for x in m]
    getattr(writer, "close", lambda: None)()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # MB (Linux: KB)
    stages = {k: {"s": s, "cpu": c, "queries": q} for k, (s, c, q) in stages.items()}
    return {"backend": backend, "n": n, "setup_s": setup, "peak_mb": peak, "stages": stages}


# --- driving the cases, each in a process of its own --------------------------------------


def _one(backend: str, n: int, db_url: str | None) -> dict:
    base = Path(tempfile.mkdtemp(prefix="rotkit-bench-gradebook-"))
    try:
        return run_case(backend, n, db_url, base)
    finally:
        shutil.rmtree(base, ignore_errors=True)


def _postgres():
    """A PostgreSQL server for the run, or the reason there is none."""
    try:
        import postgres_server as pg
        import psycopg2  # noqa: F401
    except ImportError as exc:
        return None, f"psycopg2 missing ({exc})"
    bindir = pg.pg_bin()
    if bindir is None:
        return None, "PostgreSQL server not installed (apt-get install postgresql)"
    return pg.start_server(bindir, pg.server_user()), ""


def measure(sizes=SIZES, backends=("sqlite", "postgresql")) -> list[dict]:
    server, why = (None, "")
    if "postgresql" in backends:
        server, why = _postgres()
        if server is None:
            print(f"  (PostgreSQL skipped: {why})", file=sys.stderr)
    out = []
    try:
        for backend in backends:
            if backend == "postgresql" and server is None:
                continue
            for n in sizes:
                url = server.createdb(f"bench_{n}") if backend == "postgresql" else None
                cmd = [sys.executable, "-m", "benchmarks.bench_gradebook", "--one", backend,
                       str(n)] + (["--db-url", url] if url else [])  # fmt: skip
                done = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
                if done.returncode:
                    raise RuntimeError(f"{backend} N={n} failed:\n{done.stderr[-4000:]}")
                out.append(json.loads(done.stdout.strip().splitlines()[-1]))
                print(f"  {backend} N={n}: done", file=sys.stderr, flush=True)
    finally:
        if server is not None:
            server.remove()
    return out


def table(results: list[dict]) -> str:
    """Per backend and stage: ms per submission (and SQL statements) at each N, and the ratio
    of the largest N to the smallest."""
    lines = []
    for backend in dict.fromkeys(r["backend"] for r in results):
        rs = sorted((r for r in results if r["backend"] == backend), key=lambda r: r["n"])
        head = f"{backend:<10} {'stage':<8}" + "".join(f" {'N=' + str(r['n']):>24}" for r in rs)
        head += f" {'ratio':>7}"
        lines += [head, "-" * len(head)]
        for stage in STAGES:
            cells = [r["stages"][stage] for r in rs]
            lines.append(
                f"{'':<10} {stage:<8}"
                + "".join(
                    f" {c['s'] * 1e3:>8.2f} ({c['cpu'] * 1e3:>7.2f}) {c['queries']:>5.1f}q"
                    for c in cells
                )
                + f" {cells[-1]['s'] / cells[0]['s']:>6.2f}x"
            )
        lines.append(f"{'':<10} {'peak':<8}" + "".join(f" {r['peak_mb']:>14.0f} MB" for r in rs))
    return "\n".join(lines)


def main(sizes=None, backends=None) -> list[dict]:
    sizes = sizes or tuple(int(x) for x in os.environ.get("ROTKIT_BENCH_SIZES", "").split(",")
                           if x) or SIZES  # fmt: skip
    backends = backends or ("sqlite", "postgresql")
    results = measure(sizes, backends)
    print("\nThe gradebook per submission: wall ms (CPU ms of this process) and SQL statements")
    print("writer: one more submission of a 3-notebook assignment; export: per row of "
          "grades.csv;\nlms: per student of read_grades; report/summary: per student")  # fmt: skip
    print(table(results))
    return results


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--one", nargs=2, metavar=("BACKEND", "N"))
    p.add_argument("--db-url", default=None)
    p.add_argument("--sizes", default=None)
    p.add_argument("--backends", default=None)
    p.add_argument("--json", default=None, help="also write the results here")
    args = p.parse_args()
    if args.one:
        backend, n = args.one[0], int(args.one[1])
        print(json.dumps(_one(backend, n, args.db_url)))
    else:
        res = main(
            tuple(int(x) for x in args.sizes.split(",")) if args.sizes else None,
            tuple(args.backends.split(",")) if args.backends else None,
        )
        if args.json:
            Path(args.json).write_text(json.dumps(res, indent=1))
