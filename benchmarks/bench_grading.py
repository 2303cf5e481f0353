"""Grading benchmark: N synthetic submissions, `make grade` vs serial `nbgrader autograde`.

The class (a mix of right, half right, wrong and broken submissions: an infinite loop, a
kernel that dies, a file that is not JSON) is built from the fixture assignment of the tests
and graded twice in the same run, each on its own copy of the course and its own gradebook:

- rotkit.classroom (every core, sandboxed kernels, verdicts recomputed, feedback HTML and
  grades.csv included);
- plain ``nbgrader autograde`` (one notebook at a time, autograde only: no feedback).

N defaults to 24; ``ROTKIT_BENCH_N=200 python -m benchmarks`` or
``python benchmarks/bench_grading.py 200`` for a class of 200.

The second case is the course itself (issue 13 §6): its own assignments (``solutions/``,
released in ``notebooks/``), ``ROTKIT_BENCH_STUDENTS`` students (default 6), half of them
handing in the instructor's solution, half the blank release; ``--course`` runs only it,
``--fixture`` only the first. ``--fork-server`` grades the course with ``make grade`` three
times in the same run: its kernels forked from a template per slot (``ROTKIT_FORK_SERVER=1``,
:mod:`rotkit.classroom.sandbox.fork_server`), the same without the canary (a fixed cost per
run, :mod:`rotkit.classroom.canary`), and each kernel started anew (``=0``), beside serial
nbgrader, with the load average; then the CPU seconds of a kernel per notebook, forked and
launched (:func:`kernel_cpu`; ``--kernel-cpu`` runs only that).

The third is a class at size (issue 19 §7, :mod:`benchmarks.class_stages`): N students with
distinct ids (right, wrong, blank, another variant's answers), the cost per submission of
each stage (kernel, verdict, tools rule, feedback page, gradebook writer, export, report) at
N = 10, 100 and 1,000; ``--class`` runs only it (``--class 10,100`` for other sizes).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "fixtures" / "classroom"))


def _build(root: Path, n: int) -> list[str]:
    import classroom_helpers as h

    h.make_course(root)
    return h.synthetic_class(root, n)


def _cpu() -> float:
    """CPU seconds of this process and of every process it has waited for: nbgrader and its
    kernels (not the sandboxed kernels of make grade, which bubblewrap's init reaps in their
    PID namespace: :func:`kernel_cpu` reads those)."""
    import resource

    me, kids = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def run_ours(root: Path, fork_server: bool | None = None, canary: bool = True) -> float:
    from rotkit.classroom import pipeline
    from rotkit.classroom.sandbox import fork_server as fs

    old = os.environ.get(fs.ENV)
    if fork_server is not None:
        os.environ[fs.ENV] = "1" if fork_server else "0"
    t = time.perf_counter()
    try:
        result = pipeline.grade(pipeline.Options(root=str(root), progress=False, canary=canary))
    finally:
        if old is None:
            os.environ.pop(fs.ENV, None)
        else:
            os.environ[fs.ENV] = old
    elapsed = time.perf_counter() - t
    if result["errors"]:
        print(f"  (rotkit.classroom: {len(result['errors'])} grader errors)", file=sys.stderr)
    return elapsed, result


def run_nbgrader(root: Path, assignments=("rot1",)) -> float:
    nbgrader = str(Path(sys.executable).with_name("nbgrader"))
    # the grader's kernels are headless (Agg, rotkit.classroom.sandbox.KERNEL_ENV): so are
    # nbgrader's here, or they would also draw every figure (ipympl through the notebooks'
    # rp.lab_figures(), PNGs inline) and the ratio would flatter the grader
    env = dict(os.environ, MPLBACKEND="Agg",
               PATH=str(Path(sys.executable).parent) + os.pathsep + os.environ["PATH"])  # fmt: skip
    for a in assignments:
        subprocess.run([nbgrader, "generate_assignment", a, "--force"], cwd=root, env=env,
                       check=True, capture_output=True)  # fmt: skip
    t = time.perf_counter()
    for a in assignments:
        subprocess.run(
            [nbgrader, "autograde", a, "--force"], cwd=root, env=env, capture_output=True
        )  # fmt: skip  (non-zero: some submissions failed)
    return time.perf_counter() - t


def _build_course(root: Path, students: int) -> tuple[list[str], int]:
    """The course itself: half the students hand in the solutions, half the blank release."""
    repo = HERE.parent
    root.mkdir(parents=True)
    shutil.copy(repo / "nbgrader_config.py", root)
    shutil.copytree(repo / "solutions", root / "solutions")
    shutil.copytree(repo / "notebooks", root / "notebooks")
    assignments = sorted(p.name for p in (root / "solutions").iterdir() if p.is_dir())
    notebooks = 0
    for i in range(students):
        src = root / ("solutions" if i % 2 == 0 else "notebooks")
        for a in assignments:
            dest = root / "submitted" / f"student{i:02d}" / a
            dest.mkdir(parents=True)
            for nb in sorted((src / a).glob("*.ipynb")):
                shutil.copy(nb, dest)
                notebooks += 1
    return assignments, notebooks


def main_course(students: int | None = None) -> dict:
    if students is None:
        students = int(os.environ.get("ROTKIT_BENCH_STUDENTS", 6))
    base = Path(tempfile.mkdtemp(prefix="rotkit-bench-course-"))
    try:
        ours_root, plain_root = base / "ours", base / "plain"
        assignments, notebooks = _build_course(ours_root, students)
        shutil.copytree(ours_root, plain_root)
        from rotkit.classroom import course

        course.release(course.load_config(ours_root))  # what `make release` leaves
        ours, result = run_ours(ours_root)
        plain = run_nbgrader(plain_root, assignments)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    print(f"\nGrading the course: {students} students x {len(assignments)} assignments "
          f"({notebooks} notebooks, half right, half blank) on {os.cpu_count()} cores")  # fmt: skip
    print(f"{'pipeline':<32} {'total s':>9} {'s/notebook':>11}")
    for name, total in (("rotkit.classroom (make grade)", ours),
                        ("nbgrader autograde (serial)", plain)):  # fmt: skip
        print(f"{name:<32} {total:>9.1f} {total / notebooks:>11.2f}")
    print(f"nbgrader serial / rotkit.classroom: {plain / ours:.2f}x "
          f"({result['workers']} workers, feedback + csv included)")  # fmt: skip
    return {"students": students, "ours_s": ours, "nbgrader_s": plain, "speedup": plain / ours}


def main_fork_server(students: int | None = None) -> dict:
    """The course graded with and without the fork server, and by serial nbgrader, in one run."""
    if students is None:
        students = int(os.environ.get("ROTKIT_BENCH_STUDENTS", 6))
    base = Path(tempfile.mkdtemp(prefix="rotkit-bench-fork-"))
    loads = [os.getloadavg()[0]]
    try:
        roots = {k: base / k for k in ("forked", "bare", "launched", "plain")}
        assignments, notebooks = _build_course(roots["forked"], students)
        for k in ("bare", "launched", "plain"):
            shutil.copytree(roots["forked"], roots[k])
        from rotkit.classroom import course

        for k in ("forked", "bare", "launched"):
            course.release(course.load_config(roots[k]))
        forked, _ = run_ours(roots["forked"], True)
        loads.append(os.getloadavg()[0])
        bare, _ = run_ours(roots["bare"], True, canary=False)
        loads.append(os.getloadavg()[0])
        launched, _ = run_ours(roots["launched"], False)
        loads.append(os.getloadavg()[0])
        cpu = _cpu()
        plain = run_nbgrader(roots["plain"], assignments)
        plain_cpu = _cpu() - cpu
        loads.append(os.getloadavg()[0])
    finally:
        shutil.rmtree(base, ignore_errors=True)
    print(f"\nGrading the course: {students} students x {len(assignments)} assignments "
          f"({notebooks} notebooks, half right, half blank) on {os.cpu_count()} cores; "
          f"load average (1 min) {' / '.join(f'{x:.1f}' for x in loads)}")  # fmt: skip
    print(f"{'pipeline':<40} {'total s':>8} {'vs nbgrader':>12}")
    rows = (("make grade, fork server", forked), ("the same without the canary", bare),
            ("make grade, a new kernel each", launched),
            ("nbgrader autograde (serial)", plain))  # fmt: skip
    for name, total in rows:
        print(f"{name:<40} {total:>8.1f} {plain / total:>11.2f}x")
    print(
        f"nbgrader's CPU seconds per notebook (its kernels included): {plain_cpu / notebooks:.2f}"
    )
    if os.geteuid() == 0:
        kernels = {k: kernel_cpu(k) for k in (True, False)}
        loads.append(os.getloadavg()[0])
        for k, name in ((True, "forked"), (False, "launched")):
            cpu = kernels[k]["kernels"]
            extra = (f", its template {kernels[k]['template']:.2f} s once per slot"
                     if kernels[k]["template"] is not None else "")  # fmt: skip
            print(f"a kernel's CPU seconds per notebook, {name}: {sum(cpu) / len(cpu):.2f} "
                  f"(min {min(cpu):.2f}, {len(cpu)} notebooks){extra}")  # fmt: skip
        print(f"load average (1 min) after: {loads[-1]:.1f}")
    return {"students": students, "forked_s": forked, "no_canary_s": bare, "launched_s": launched,
            "nbgrader_s": plain, "nbgrader_cpu": plain_cpu, "loads": loads,
            "notebooks": notebooks}  # fmt: skip


def main_kernel_cpu() -> None:
    for k, name in ((True, "forked"), (False, "launched")):
        r = kernel_cpu(k)
        cpu = r["kernels"]
        print(f"{name}: {sum(cpu) / len(cpu):.2f} s CPU per notebook {[round(c, 2) for c in cpu]}"
              f" template {r['template']}")  # fmt: skip


def kernel_cpu(fork: bool) -> dict:
    """The CPU seconds of each kernel (its process tree, read just before it is killed) of
    the course's solution notebooks run as a student on one slot, in this process; with the
    fork server, also its template's own CPU seconds (paid once per slot)."""
    from nbgrader.coursedir import CourseDirectory

    from rotkit.classroom import canary, course, jobs, sandbox
    from rotkit.classroom.sandbox import fork_server as fs
    from rotkit.classroom.sandbox.kernel import SandboxKernelManager as SKM

    base = Path(tempfile.mkdtemp(prefix="rotkit-bench-kernel-"))
    seen = []
    orig = SKM.shutdown_kernel

    async def shutdown(self, *a, **kw):
        seen.append(self.cpu_seconds())
        return await orig(self, *a, **kw)

    SKM.shutdown_kernel = shutdown
    box = sandbox.sandboxes(1, fork_server=fork)[0]
    template = None
    try:
        root = base / "course"
        assignments, _ = _build_course(root, 0)
        cfg = course.load_config(root)
        course.release(cfg)
        cd = CourseDirectory(config=cfg)
        worker = jobs.Worker(cfg, box)
        for a in assignments:
            worker.execute(canary.job(cfg, cd, a, canary.CANARY_ID))
        slot = fs.slot_of(box.uid)
        if fork and slot is not None and slot.server is not None:
            with open(f"/proc/{slot.server.pid}/stat", "rb") as f:
                fields = f.read().rsplit(b")", 1)[1].split()
            template = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    finally:
        SKM.shutdown_kernel = orig
        slot = fs.slot_of(box.uid)
        if slot is not None:
            slot.close()
            fs._SLOTS.pop((os.getpid(), box.uid), None)
        sandbox.release_all()
        shutil.rmtree(base, ignore_errors=True)
    cpu = [c for c in seen if c is not None]
    return {"kernels": cpu, "template": template}


def main(n: int | None = None) -> dict:
    """The three cases (``python -m benchmarks`` calls this)."""
    result = main_fixture(n)
    result["course"] = main_course()
    result["class"] = main_class()
    return result


def main_class(sizes=None) -> dict:
    sys.path.insert(0, str(HERE.parent))  # the workers import benchmarks.class_stages
    from benchmarks import class_stages

    return class_stages.main(sizes)


def main_fixture(n: int | None = None) -> dict:
    if n is None:
        n = int(os.environ.get("ROTKIT_BENCH_N", 24))
    base = Path(tempfile.mkdtemp(prefix="rotkit-bench-grading-"))
    try:
        ours_root, plain_root = base / "ours", base / "plain"
        _build(ours_root, n)
        shutil.copytree(ours_root, plain_root)
        for db in plain_root.glob("gradebook.db"):
            db.unlink()
        ours, result = run_ours(ours_root)
        plain = run_nbgrader(plain_root)
    finally:
        shutil.rmtree(base, ignore_errors=True)
    rows = [
        ("rotkit.classroom (make grade)", ours, f"{result['workers']} workers, feedback + csv"),
        ("nbgrader autograde (serial)", plain, "1 notebook at a time, no feedback"),
    ]
    print(f"\nGrading {n} synthetic submissions on {os.cpu_count()} cores")
    print(f"{'pipeline':<32} {'total s':>9} {'s/submission':>13}  notes")
    for name, total, notes in rows:
        print(f"{name:<32} {total:>9.1f} {total / n:>13.2f}  {notes}")
    print(f"ratio rotkit.classroom / nbgrader serial: {ours / plain:.2f} "
          f"({plain / ours:.1f}x faster)")  # fmt: skip
    return {"n": n, "ours_s": ours, "nbgrader_s": plain, "ratio": ours / plain}


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if "--kernel-cpu" in sys.argv:
        main_kernel_cpu()
    elif "--fork-server" in sys.argv:
        main_fork_server()
    elif "--class" in sys.argv:
        main_class([int(x) for a in args for x in a.split(",")] or None)
    else:
        if "--course" not in sys.argv:
            main_fixture(int(args[0]) if args else None)
        if "--fixture" not in sys.argv:
            main_course()
