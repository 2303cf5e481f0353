"""Where a submission's cost goes at class size (issue 19 §7): per stage, per submission, at
N = 10, 100 and 1,000 students (``python benchmarks/bench_grading.py --class [N ...]``).

The class has N students with distinct ids, in turn right, wrong, blank and with another
variant's answers (a classmate's). Each stage is measured where it runs, from outside the
workers (nothing in the pipeline is changed for it):

- **kernel** (sampled: it does not depend on N): the course's own assignments graded by the
  real pipeline (``make grade``, one worker, sandboxed kernels) for a student handing in the
  solutions and one handing in the blank release; the seconds each notebook's kernel took,
  as the workers record them in the grading record;
- **verdict** (depends on N: a wrong answer is tried against every classmate's numbers, for
  ``other_variant``): ``rotkit.grading.verdict`` on the answers those kernels published
  (kept by a preprocessor put before ``RecomputeVerdicts`` in the config), judged for the
  student who gave them (right), for another student whose classmates include them (another
  variant's answer) or not (wrong), with N classmates; cold (the first submission a worker
  judges: every classmate's numbers drawn) and warm (the next ones);
- **tools rule** (sampled): each answered exercise's ``forbidden`` on the submitted cells;
- **feedback page** (sampled): ``feedback_html``'s exporter on each autograded notebook;
- **writer, export, report** (depend on N): :mod:`benchmarks.bench_gradebook` on SQLite
  (the writer: one more submission of ``kinematics`` in a gradebook of N students; the
  export and the report per student).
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
    return {"root": root, "cfg": cfg, "assignments": assignments, "right": right,
            "blank": blank, "kept": kept}  # fmt: skip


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


def verdict_seconds(sample, n: int, limit: int | None = None) -> dict:
    """Seconds of verdicts per submission with ``n`` classmates, per kind; cold and warm.
    ``limit``: judge only the first ``limit`` answers of each assignment and scale by the
    number of answers (a wrong answer is tried against every classmate: at N = 1,000 each
    one takes long enough for a sample to tell)."""
    from rotkit.classroom.settings import RotkitCourse
    from rotkit.grading import registry, verdict

    salt = RotkitCourse(config=sample["cfg"]).salt
    x = sample["right"]
    classmates = _ids(n - 1)
    cases = {
        "right": (x, [x, *classmates]),
        "wrong": (classmates[0], classmates),  # X's numbers are nobody's in this class
        "other_variant": (classmates[0], [*classmates[: n // 2], x, *classmates[n // 2 :]]),
    }
    out = {}
    # past 256 students an exercise's cache of drawn numbers is cleared as it fills
    # (Exercise._cached): warm is cold again
    for warm in (False, True) if n <= 256 else (False,):
        if not warm:  # a fresh worker: no classmate's numbers drawn yet
            for ex in registry._REGISTRY.values():
                ex._cache.clear()
        for kind, (student, others) in cases.items():
            per = []
            for a in sample["assignments"]:
                answers = [p for _, found in _answers(sample, x, a) for ps in found.values()
                           for p in ps]  # fmt: skip
                judged = answers[:limit] if limit else answers
                t = time.perf_counter()
                for p in judged:
                    verdict(p["exercise"], p, student=student, salt=salt, others=others)
                per.append((time.perf_counter() - t) * len(answers) / max(len(judged), 1))
            out[(kind, "warm" if warm else "cold")] = statistics.fmean(per)
    for kind in cases:
        out.setdefault((kind, "warm"), out[(kind, "cold")])
    for temp in ("cold", "warm"):
        out[("blank", temp)] = 0.0  # no answer reached the grader: nothing to judge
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


def measure(sizes=SIZES, sample_dir: str | None = None) -> dict:
    """Every stage at each size; ``sample_dir``: a sample course already graded (the folder
    a previous run kept with ``ROTKIT_BENCH_KEEP=1``), not graded again."""
    from benchmarks import bench_gradebook
    from rotkit.classroom import course

    base = Path(sample_dir or tempfile.mkdtemp(prefix="rotkit-bench-class-"))
    try:
        t = time.perf_counter()
        if sample_dir:
            root = base / "course"
            names = sorted(p.name for p in (root / "solutions").iterdir())
            sample = {"root": root, "cfg": course.load_config(root), "right": RIGHT,
                      "blank": BLANK, "kept": base / "payloads", "assignments": names}  # fmt: skip
        else:
            sample = sample_course(base)
        sample_s = time.perf_counter() - t
        fixed = {
            "kernel": kernel_seconds(sample),
            "tools rule": tools_seconds(sample),
            "feedback page": feedback_seconds(sample),
        }
        verdicts = {n: verdict_seconds(sample, n, None if n < 100 else 2 if n < 1000 else 1)
                    for n in sizes}  # fmt: skip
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
    for temp in ("cold", "warm"):
        out[f"verdict ({temp})"] = [
            statistics.fmean(m["verdicts"][n][(k, temp)] for k in KINDS) for n in sizes
        ]
    # a blank submission answers nothing: no tools rule to apply
    out["tools rule"] = [m["fixed"]["tools rule"] * 3 / 4] * len(sizes)
    out["feedback page"] = [m["fixed"]["feedback page"]] * len(sizes)
    g = m["gradebook"]
    out["gradebook writer"] = [g[n]["stages"]["writer"]["s"] for n in sizes]
    out["export"] = [g[n]["stages"]["export"]["s"] * 3 + g[n]["stages"]["lms"]["s"] for n in sizes]
    out["report"] = [g[n]["stages"]["report"]["s"] + g[n]["stages"]["summary"]["s"] for n in sizes]
    return out


def table(m: dict) -> str:
    sizes = m["sizes"]
    r = rows(m)
    head = f"{'stage':<18}" + "".join(f" {'N=' + str(n):>12}" for n in sizes) + f" {'ratio':>7}"
    lines = [head, "-" * len(head)]
    for stage, values in r.items():
        ratio = values[-1] / values[0] if values[0] else float("nan")
        lines.append(f"{stage:<18}" + "".join(f" {v * 1e3:>9.1f} ms" for v in values)
                     + f" {ratio:>6.2f}x")  # fmt: skip
    totals = [sum(r[s][i] for s in r if s != "verdict (cold)") for i in range(len(sizes))]
    lines.append(f"{'total (warm)':<18}" + "".join(f" {v * 1e3:>9.1f} ms" for v in totals)
                 + f" {totals[-1] / totals[0]:>6.2f}x")  # fmt: skip
    peak = [m["gradebook"][n]["peak_mb"] for n in sizes]
    lines.append(f"{'writer peak RSS':<18}" + "".join(f" {p:>9.0f} MB" for p in peak))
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
        "\nverdict: at N = 100 two answers per assignment judged, at 1,000 one, scaled to all"
    )
    print(table(m))
    return m


if __name__ == "__main__":
    sys.path.insert(0, str(REPO))
    main([int(a) for a in sys.argv[1:]] or None)
