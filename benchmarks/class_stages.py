"""Where a submission's cost goes at class size (issue 19 §7): per stage, per submission, at
N = 10, 100 and 1,000 students (``python benchmarks/bench_grading.py --class [N ...]``).

The class has N students with distinct ids, in turn right, wrong, blank and with another
variant's answers (a classmate's). Each stage is measured where it runs, from outside the
workers (nothing in the pipeline is changed for it):

- **kernel** (sampled: it does not depend on N): the course's own assignments graded by the
  real pipeline (``make grade``, one worker, sandboxed kernels) for a student handing in the
  solutions and one handing in the blank release; the seconds each notebook's kernel took,
  as the workers record them in the grading record;
- **verdict** (a wrong answer is looked up among the classmates' expected answers, for
  ``other_variant``): ``rotkit.grading.verdict`` on every answer those kernels published
  (kept by a preprocessor put before ``RecomputeVerdicts`` in the config), judged for the
  student who gave them (right), for another student whose classmates include them (another
  variant's answer) or not (wrong), in a class of N, with the run's classmates' index
  installed as ``make grade``'s workers have it;
- **tools rule** (sampled): each answered exercise's ``forbidden`` on the submitted cells;
- **feedback page** (sampled): ``feedback_html``'s exporter on each autograded notebook;
- **writer, export, report** (depend on N): :mod:`benchmarks.bench_gradebook` on SQLite
  (the writer: one more submission of ``kinematics`` in a gradebook of N students; the
  export and the report per student).

Paid once per run, not per submission: the classmates' index
(:func:`rotkit.grading.classmates.share` of the three assignments, in the instructor's
process), from the numbers frozen at release, and drawn (a release without a roster; also
what each worker paid for itself before the index was shared); its install in a worker; the
canary (the solutions graded before the class, sampled on the course: it does not depend on
N). The machine's load average is sampled during the run (the ratios in one run are the
point, not the seconds). ``ROTKIT_BENCH_CLASS_JSON=path`` also writes the measures there.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

from nbconvert.preprocessors import Preprocessor
from traitlets import Bool, Unicode

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
SIZES = (10, 100, 1000)
KINDS = ("right", "wrong", "blank", "other_variant")
RIGHT, BLANK = "300001", "300002"  # the sample's students: the solutions, the blank release
STAGES = ("kernel", "verdict", "tools rule", "feedback page", "gradebook writer", "export",
          "report")  # fmt: skip


class KeepPayloads(Preprocessor):
    """Saves each graded cell's published answers (and the code cells' sources) to
    ``<folder>/<student>-<assignment>-<notebook>.json`` before the verdicts replace them."""

    folder = Unicode("").tag(config=True)
    enabled = Bool(True)  # nbconvert's default is off

    def preprocess(self, nb, resources):
        from rotkit.grading.payload import MIME

        info = resources.get("nbgrader", {})
        cells = [c.source if c.cell_type == "code" else "" for c in nb.cells]
        answers = {}
        for index, cell in enumerate(nb.cells):
            found = [
                out["data"][MIME]
                for out in cell.get("outputs", [])
                if out.get("output_type") in ("display_data", "execute_result")
                and MIME in out.get("data", {})
            ]
            if found:
                answers[index] = found
        name = f"{info.get('student')}-{info.get('assignment')}-{info.get('notebook')}.json"
        Path(self.folder, name).write_text(json.dumps({"cells": cells, "answers": answers}))
        return nb, resources


def _ids(n: int) -> list[str]:
    return [f"{200000 + i:06d}" for i in range(n)]


def sample_course(base: Path) -> dict:
    """The course graded by the pipeline for two students, right and blank; what the kernels
    published kept in ``base/payloads``."""
    from rotkit.classroom import course, pipeline

    root = base / "course"
    root.mkdir(parents=True)
    shutil.copy(REPO / "nbgrader_config.py", root)
    shutil.copytree(REPO / "solutions", root / "solutions")
    shutil.copytree(REPO / "notebooks", root / "notebooks")
    assignments = sorted(p.name for p in (root / "solutions").iterdir() if p.is_dir())
    right, blank = RIGHT, BLANK
    for student, src in ((right, "solutions"), (blank, "notebooks")):
        for a in assignments:
            dest = root / "submitted" / student / a
            dest.mkdir(parents=True)
            for nb in (root / src / a).glob("*.ipynb"):
                shutil.copy(nb, dest)
    kept = base / "payloads"
    kept.mkdir()
    overrides = {
        "GradingSteps": {
            "verdict_preprocessors": [
                "benchmarks.class_stages.KeepPayloads",
                "rotkit.classroom.preprocessors.RecomputeVerdicts",
            ]
        },
        "KeepPayloads": {"folder": str(kept)},
    }
    course.release(course.load_config(root))
    result = pipeline.grade(
        pipeline.Options(root=str(root), workers=1, progress=False, overrides=overrides)
    )
    if result["errors"]:
        raise RuntimeError(f"the sample course had grader errors: {result['errors']}")
    cfg = course.load_config(root)
    (base / "canary.json").write_text(json.dumps(result["canary"]["seconds"]))  # kept with it
    return {"root": root, "cfg": cfg, "assignments": assignments, "right": right,
            "blank": blank, "kept": kept, "canary_s": result["canary"]["seconds"]}  # fmt: skip


def kernel_seconds(sample) -> float:
    """Seconds of kernel per submission (one assignment), from the grading records."""
    from rotkit.classroom import course, records

    cd = course.coursedir(sample["cfg"])
    per = []
    for a in sample["assignments"]:
        for s in (sample["right"], sample["blank"]):
            state = records.read_state(cd, s, a) or {}
            per.append(sum(n.get("seconds") or 0 for n in state.get("notebooks", {}).values()))
    return statistics.fmean(per)


def _answers(sample, student, a):
    for path in sorted(Path(sample["kept"]).glob(f"{student}-{a}-*.json")):
        data = json.loads(path.read_text())
        yield data["cells"], {int(k): v for k, v in data["answers"].items()}


def _course_ids(sample) -> dict[str, list[str]]:
    """Per assignment, the exercises its verdicts may meet (the run's index has them)."""
    from rotkit.grading import catalog

    out = {}
    for a in sample["assignments"]:
        found = list(catalog.assignment_ids(a))
        found += [p["exercise"] for _, answers in _answers(sample, sample["right"], a)
                  for ps in answers.values() for p in ps]  # fmt: skip
        out[a] = list(dict.fromkeys(found))
    return out


def _computed_forgotten(ids) -> None:
    """No expected answer computed: the exercises' caches and the answer keys' own
    (``functools`` caches of the catalog's modules, e.g. the gyro lab's simulated runs)."""
    from rotkit.grading import catalog

    for i in ids:
        catalog.get(i)._cache.clear()
    for name, module in list(sys.modules.items()):
        if name.startswith("rotkit.grading.catalog") and module is not None:
            for value in list(vars(module).values()):
                if callable(getattr(value, "cache_clear", None)):
                    value.cache_clear()


def _fresh(ids) -> None:
    """A fresh process: no classmate's numbers drawn, no expected answer computed, no index."""
    from rotkit.grading import catalog, classmates

    classmates.forget()
    for i in ids:
        catalog.get(i).scenario._drawn.clear()
    _computed_forgotten(ids)


def verdict_seconds(sample, n: int) -> dict:
    """The verdicts of a class of ``n`` with the run's classmates' index, as ``make grade``
    gives it to its workers (:func:`rotkit.classroom.jobs.classmates_index`): its one-time
    build in the instructor's process, drawn (no release record; what each worker paid
    before, for itself) and from the numbers frozen at release; its install in a worker;
    then, per submission and kind, every answer of the sample judged with it, nothing of the
    student's computed before (a worker meets each submission once: its own expected
    answers, mistakes and simulated runs are part of its cost, whatever N)."""
    from rotkit.classroom.settings import RotkitCourse
    from rotkit.grading import classmates, get, release_record, verdict

    salt = RotkitCourse(config=sample["cfg"]).salt
    x = sample["right"]
    mates = _ids(n - 1)
    with_x = [*mates[: n // 2], x, *mates[n // 2 :]]  # a class of n: X's answers are its own
    cases = {
        "right": (x, with_x),
        "wrong": (mates[0], mates),  # X's numbers are nobody's in this class
        "other_variant": (mates[0], with_x),
    }
    per_assignment = _course_ids(sample)
    every = [i for ids in per_assignment.values() for i in ids]
    parts = [(ids, salt, with_x) for ids in per_assignment.values()]
    out = {}
    _fresh(every)
    t = time.perf_counter()
    classmates.share(parts)
    out["index drawn"] = time.perf_counter() - t
    recorded = {s: {i: get(i).params_for(s, salt) for i in every} for s in {*with_x, *mates}}
    _fresh(every)
    for student, params in recorded.items():
        release_record.freeze(params, student, salt)
    try:
        t = time.perf_counter()
        shared = classmates.share(parts)
        out["index frozen"] = time.perf_counter() - t
        out["index bytes"] = len(shared)
        other = classmates.share([(ids, salt, mates) for ids in per_assignment.values()])
        classmates.forget()
        t = time.perf_counter()
        classmates.install(shared)
        out["index install"] = time.perf_counter() - t
        classmates.install(other)
        for kind, (student, others) in cases.items():
            per = []
            for a in sample["assignments"]:
                answers = [p for _, found in _answers(sample, x, a) for ps in found.values()
                           for p in ps]  # fmt: skip
                # a worker meets each student once: nothing of theirs computed before
                _computed_forgotten(every)
                t = time.perf_counter()
                for p in answers:
                    verdict(p["exercise"], p, student=student, salt=salt, others=others)
                per.append(time.perf_counter() - t)
            out[kind] = statistics.fmean(per)
        out["blank"] = 0.0  # no answer reached the grader: nothing to judge
        built = len(classmates._INDEXES)
        assert built == 0, f"the verdicts built {built} indexes of their own"
    finally:
        for i in every:
            frozen = get(i).scenario.frozen
            for student in recorded:
                frozen.pop((salt, student), None)
        _fresh(every)
    return out


def tools_seconds(sample) -> float:
    """Seconds of tools rules per answered submission (each answered exercise, on the
    submitted cells), as ``RecomputeVerdicts`` calls them; the cache starts empty."""
    from rotkit.grading import get

    per = []
    for a in sample["assignments"]:
        t = time.perf_counter()
        for cells, answers in _answers(sample, sample["right"], a):
            for index, payloads in answers.items():
                for ex in dict.fromkeys(p["exercise"] for p in payloads):
                    get(ex).forbidden(cells, index)
        per.append(time.perf_counter() - t)
    return statistics.fmean(per)


def feedback_seconds(sample) -> float:
    """Seconds of feedback pages per submission: ``feedback_html``'s exporter, with the
    feedback preprocessors, on nbgrader's ``GetGrades`` annotation of each autograded
    notebook (what a worker is sent)."""
    import nbformat
    from nbgrader.preprocessors import GetGrades

    from rotkit.classroom import course, feedback_html, submissions
    from rotkit.classroom.steps import GradingSteps

    cfg = sample["cfg"]
    cd = course.coursedir(cfg)
    pps = GradingSteps(config=cfg).build("feedback", notes=[])
    exporter = feedback_html.feedback_exporter(cfg, pps)
    per = []
    for a in sample["assignments"]:
        for s in (sample["right"], sample["blank"]):
            folder = submissions.autograded_dir(cd, s, a)
            t = time.perf_counter()
            for path in sorted(folder.glob("*.ipynb")):
                nb = nbformat.read(str(path), as_version=4)
                resources = {
                    "unique_key": path.stem,
                    "nbgrader": {"student": s, "assignment": a, "notebook": path.stem,
                                 "db_url": cd.db_url},
                }  # fmt: skip
                nb, res = GetGrades(config=cfg)(nb, resources)
                shown = {k: res["nbgrader"][k] for k in ("score", "max_score", "late_penalty")}
                exporter.from_notebook_node(nb, resources={"nbgrader": shown,
                                                           "unique_key": path.stem})  # fmt: skip
            per.append(time.perf_counter() - t)
    return statistics.fmean(per)


class LoadAverage:
    """The machine's 1-minute load average, sampled every ``every`` seconds while it runs."""

    def __init__(self, every: float = 10.0):
        import threading

        self.every, self.samples = every, [os.getloadavg()[0]]
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.wait(self.every):
            self.samples.append(os.getloadavg()[0])

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        self.samples.append(os.getloadavg()[0])

    def summary(self) -> dict:
        return {"min": min(self.samples), "mean": statistics.fmean(self.samples),
                "max": max(self.samples), "n": len(self.samples)}  # fmt: skip


def measure(sizes=SIZES, sample_dir: str | None = None) -> dict:
    """Every stage at each size; ``sample_dir``: a sample course already graded (the folder
    a previous run kept with ``ROTKIT_BENCH_KEEP=1``), not graded again."""
    with LoadAverage() as load:
        m = _measure(sizes, sample_dir)
    m["load"] = load.summary()
    return m


def _measure(sizes, sample_dir) -> dict:
    from benchmarks import bench_gradebook
    from rotkit.classroom import course

    base = Path(sample_dir or tempfile.mkdtemp(prefix="rotkit-bench-class-"))
    try:
        t = time.perf_counter()
        if sample_dir:
            root = base / "course"
            names = sorted(p.name for p in (root / "solutions").iterdir() if p.is_dir())
            sample = {"root": root, "cfg": course.load_config(root), "right": RIGHT,
                      "blank": BLANK, "kept": base / "payloads", "assignments": names}  # fmt: skip
            canary = base / "canary.json"
            sample["canary_s"] = json.loads(canary.read_text()) if canary.is_file() else None
        else:
            sample = sample_course(base)
        sample_s = time.perf_counter() - t
        fixed = {
            "kernel": kernel_seconds(sample),
            "tools rule": tools_seconds(sample),
            "feedback page": feedback_seconds(sample),
            "canary": sample["canary_s"],
        }
        verdicts = {}
        for n in sizes:
            verdicts[n] = verdict_seconds(sample, n)
            print(f"  verdicts N={n}: done", file=sys.stderr, flush=True)
    finally:
        if not sample_dir and not os.environ.get("ROTKIT_BENCH_KEEP"):
            shutil.rmtree(base, ignore_errors=True)
    # the gradebook stages: measured here, or read from bench_gradebook's --json of this run
    done = os.environ.get("ROTKIT_BENCH_GRADEBOOK_JSON")
    found = json.loads(Path(done).read_text()) if done else None
    if found is None:
        found = bench_gradebook.measure(sizes, ("sqlite",))
    gradebook = {r["n"]: r for r in found if r["backend"] == "sqlite"}
    return {"sizes": list(sizes), "fixed": fixed, "verdicts": verdicts,
            "gradebook": gradebook, "sample_s": sample_s, "sample": str(base)}  # fmt: skip


def rows(m: dict) -> dict[str, list[float]]:
    """Per stage, seconds per submission at each N (the four kinds of student in turn)."""
    out = {}
    sizes = m["sizes"]
    out["kernel"] = [m["fixed"]["kernel"]] * len(sizes)
    out["verdict"] = [statistics.fmean(m["verdicts"][n][k] for k in KINDS) for n in sizes]
    # a blank submission answers nothing: no tools rule to apply
    out["tools rule"] = [m["fixed"]["tools rule"] * 3 / 4] * len(sizes)
    out["feedback page"] = [m["fixed"]["feedback page"]] * len(sizes)
    g = m["gradebook"]
    out["gradebook writer"] = [g[n]["stages"]["writer"]["s"] for n in sizes]
    out["export"] = [g[n]["stages"]["export"]["s"] * 3 + g[n]["stages"]["lms"]["s"] for n in sizes]
    out["report"] = [g[n]["stages"]["report"]["s"] + g[n]["stages"]["summary"]["s"] for n in sizes]
    return out


def per_run(m: dict) -> dict[str, list[float]]:
    """Seconds paid once per run (not per submission) at each N."""
    sizes, v = m["sizes"], m["verdicts"]
    out = {
        "index, frozen numbers": [v[n]["index frozen"] for n in sizes],
        "index, drawn": [v[n]["index drawn"] for n in sizes],
        "index install/worker": [v[n]["index install"] for n in sizes],
    }
    if m["fixed"].get("canary") is not None:
        out["canary"] = [m["fixed"]["canary"]] * len(sizes)
    return out


def _line(name, values, unit="ms") -> str:
    scale = 1e3 if unit == "ms" else 1.0
    ratio = values[-1] / values[0] if values[0] else float("nan")
    return (f"{name:<22}" + "".join(f" {v * scale:>9.1f} {unit:<2}" for v in values)
            + f" {ratio:>6.2f}x")  # fmt: skip


def table(m: dict) -> str:
    sizes = m["sizes"]
    r = rows(m)
    head = f"{'per submission':<22}" + "".join(f" {'N=' + str(n):>12}" for n in sizes)
    head += f" {'ratio':>7}"
    lines = [head, "-" * len(head)]
    lines += [_line(stage, values) for stage, values in r.items()]
    totals = [sum(r[s][i] for s in r) for i in range(len(sizes))]
    lines.append(_line("total", totals))
    peak = [m["gradebook"][n]["peak_mb"] for n in sizes]
    lines.append(f"{'writer peak RSS':<22}" + "".join(f" {p:>9.0f} MB" for p in peak))
    lines += ["", f"{'per run':<22}" + head[22:], "-" * len(head)]
    lines += [_line(stage, values, "ms" if "install" in stage else "s")
              for stage, values in per_run(m).items()]  # fmt: skip
    size = [m["verdicts"][n]["index bytes"] / 1024 for n in sizes]
    lines.append(f"{'index bytes':<22}" + "".join(f" {k:>8.0f} KiB" for k in size))
    load = m.get("load")
    if load:
        lines.append(f"\nload average (1 min) during the run: {load['min']:.1f} to "
                     f"{load['max']:.1f}, mean {load['mean']:.1f} ({load['n']} samples), "
                     f"{os.cpu_count()} cores")  # fmt: skip
    return "\n".join(lines)


def main(sizes=None, sample_dir=None) -> dict:
    sizes = tuple(sizes or SIZES)
    m = measure(sizes, sample_dir or os.environ.get("ROTKIT_BENCH_SAMPLE"))
    print(
        "\nA class of N students (right, wrong, blank, another variant's answers in turn), "
        f"per stage, per submission (one assignment of 3 notebooks), {os.cpu_count()} cores"
    )
    print(
        "kernel, tools rule, feedback page: sampled on the course (right and blank "
        "submissions); export: grades.csv rows + LMS grades; report: make report + summary;"
        "\nverdict: every answer judged with the run's classmates' index installed; per run: "
        "the index built by the instructor (from the frozen numbers, or drawn: what each "
        "worker paid before), its install in each worker, the canary"
    )
    print(table(m))
    out = os.environ.get("ROTKIT_BENCH_CLASS_JSON")
    if out:
        Path(out).write_text(json.dumps(_jsonable(m), indent=1))
    return m


def _jsonable(m: dict) -> dict:
    return {k: v for k, v in m.items() if k not in ("gradebook",)} | {
        "gradebook": {str(n): g for n, g in m["gradebook"].items()},
        "verdicts": {str(n): v for n, v in m["verdicts"].items()},
    }


if __name__ == "__main__":
    sys.path.insert(0, str(REPO))
    main([int(a) for a in sys.argv[1:]] or None)
