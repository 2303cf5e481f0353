"""Grade a whole class: parallel execution in sandboxed kernels, one gradebook writer.

The work of nbgrader's ``autograde`` is split at its two gradebook steps:

1. **prepare** (the writer, this process): create the student and the submission in the
   gradebook, read the submitted notebook (an unreadable or missing one becomes an empty
   notebook), and sanitize it with nbgrader's preprocessors (``ClearOutput``,
   ``DeduplicateIds``, ``OverwriteKernelspec``, :class:`RestoreCells`, ``CheckCellMetadata``).
2. **execute** (a worker process, one per core): run it in the student's kernel
   (:class:`StudentExecute`), then nbgrader's ``IgnorePattern`` and ``LimitOutput``, then
   :class:`RecomputeVerdicts`; no gradebook access.
3. **save** (the writer): nbgrader's ``SaveAutoGrades``, ``AssignLatePenalties``,
   ``CheckCellMetadata``; the autograded notebook; ``GetGrades`` for the feedback.
4. **feedback** (a worker): the HTML, by nbgrader's feedback template, sanitized.

Only this process opens the gradebook for writing, so SQLite (which takes one writer) and
PostgreSQL both work; the workers do the slow part, all at once.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import shutil
import statistics
import sys
import time
import traceback
import warnings
from collections import deque
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path

import nbformat
from nbconvert.exporters import HTMLExporter
from nbconvert.preprocessors import CSSHTMLHeaderPreprocessor
from nbformat.notebooknode import from_dict
from nbformat.v4 import new_notebook
from nbgrader import utils
from nbgrader.api import MissingEntry
from nbgrader.plugins import CsvExportPlugin
from nbgrader.preprocessors import (
    AssignLatePenalties,
    CheckCellMetadata,
    ClearOutput,
    DeduplicateIds,
    GetGrades,
    IgnorePattern,
    LimitOutput,
    OverwriteKernelspec,
    SaveAutoGrades,
)
from traitlets.config import Config

from . import course, sandbox
from .preprocessors import (
    FeedbackSanitizer,
    RecomputeVerdicts,
    RestoreCells,
    ScrubMetadata,
    StudentExecute,
    exercises_in,
)

STATE = ".rotkit-grading.json"

# nbgrader's update_or_create_submission trips a harmless SQLAlchemy autoflush warning
warnings.filterwarnings("ignore", message=".*not in session.*")
MAX_NOTEBOOK_BYTES = 50 * 2**20


@dataclass
class Options:
    root: str
    db_url: str | None = None
    workers: int = 0  # 0: every core
    force: bool = False
    isolate: bool = True
    assignments: list[str] = field(default_factory=list)
    students: list[str] = field(default_factory=list)
    overrides: dict = field(default_factory=dict)  # extra nbgrader/traitlets config
    progress: bool = True
    export_to: str | None = None  # default <root>/grades.csv


# --------------------------------------------------------------------------- reading


def read_submission(path: Path, notes: list[str]):
    """The submitted notebook, or an empty one (and why) if it is missing or unreadable.
    Returns (notebook, whether to run it)."""
    if not path.exists():
        notes.append(f"{path.name} was not submitted: graded as empty.")
        return new_notebook(), False
    try:
        data = path.read_bytes()
        if len(data) > MAX_NOTEBOOK_BYTES:
            raise ValueError(f"{len(data)} bytes, more than {MAX_NOTEBOOK_BYTES}")
        raw = json.loads(data.decode("utf-8"))
        if not isinstance(raw, dict) or not isinstance(raw.get("cells"), list):
            raise ValueError("no list of cells")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            nb = nbformat.reads(json.dumps(raw), as_version=4)
        _ensure_ids(nb)
        try:
            nbformat.validate(nb)
        except nbformat.ValidationError:
            nb = _repair(raw)
            notes.append(f"{path.name} was not a valid notebook: the readable cells were kept.")
        return nb, True
    except Exception as exc:  # noqa: BLE001 - anything a student can upload
        notes.append(
            f"{path.name} could not be read as a notebook ({type(exc).__name__}: "
            f"{str(exc)[:120]}): graded as empty."
        )
        return new_notebook(), False


def _ensure_ids(nb):
    seen = set()
    for cell in nb.cells:
        cid = cell.get("id")
        if not isinstance(cid, str) or not cid or cid in seen:
            cell["id"] = nbformat.v4.nbbase.random_cell_id()
        seen.add(cell["id"])


def _repair(raw: dict):
    """A valid notebook from the cells of an invalid one (source and metadata kept)."""
    nb = new_notebook()
    kernelspec = raw.get("metadata", {}).get("kernelspec")
    if isinstance(kernelspec, dict):
        nb.metadata["kernelspec"] = kernelspec
    for c in raw.get("cells", []):
        if not isinstance(c, dict) or c.get("cell_type") not in ("code", "markdown", "raw"):
            continue
        src = c.get("source", "")
        src = "".join(map(str, src)) if isinstance(src, list) else str(src)
        md = c.get("metadata") if isinstance(c.get("metadata"), dict) else {}
        maker = {
            "code": nbformat.v4.new_code_cell,
            "markdown": nbformat.v4.new_markdown_cell,
            "raw": nbformat.v4.new_raw_cell,
        }[c["cell_type"]]
        cell = maker(source=src)
        try:
            cell.metadata.update(from_dict(json.loads(json.dumps(md))))
        except (TypeError, ValueError):
            pass
        nb.cells.append(cell)
    return nb


# --------------------------------------------------------------------------- the writer


class Writer:
    """Everything that touches the gradebook, in one process."""

    def __init__(self, opts: Options):
        self.opts = opts
        self.cfg = course.load_config(opts.root, opts.db_url, Config(opts.overrides))
        self.cd = course.coursedir(self.cfg)
        self.root = Path(self.cd.root)

    def path(self, step, student, assignment) -> Path:
        return Path(self.cd.format_path(step, student, assignment))

    def submissions(self, assignments) -> list[tuple[str, str]]:
        sub_root = self.root / self.cd.submitted_directory
        found = []
        if not sub_root.is_dir():
            return found
        for sdir in sorted(p for p in sub_root.iterdir() if p.is_dir()):
            if self.opts.students and sdir.name not in self.opts.students:
                continue
            for a in assignments:
                if (sdir / a).is_dir():
                    found.append((a, sdir.name))
        return found

    def needs_grading(self, a, s) -> bool:
        if self.opts.force:
            return True
        dest = self.path(self.cd.autograded_directory, s, a)
        state = dest / STATE
        if not state.exists():
            return True
        sub = self.path(self.cd.submitted_directory, s, a)
        new, old = self.cd.get_existing_timestamp(sub), self.cd.get_existing_timestamp(dest)
        if new is not None and old is not None:
            return new > old
        newest = max((p.stat().st_mtime for p in sub.rglob("*") if p.is_file()), default=0)
        return newest > state.stat().st_mtime

    def _resources(self, a, s, name):
        return {
            "unique_key": name,
            "output_files_dir": f"{name}_files",
            "nbgrader": {"student": s, "assignment": a, "notebook": name,
                         "db_url": self.cd.db_url},
        }  # fmt: skip

    def sanitize(self, nb, a, s, name, notes):
        resources = self._resources(a, s, name)
        pps = [
            ClearOutput(config=self.cfg),
            ScrubMetadata(config=self.cfg),
            DeduplicateIds(config=self.cfg),
            OverwriteKernelspec(config=self.cfg),
            RestoreCells(config=self.cfg, add_missing_cells=True),
            CheckCellMetadata(config=self.cfg),
        ]
        for pp in pps:
            nb, resources = pp(nb, resources)
        notes.extend(resources.get("rotkit", {}).get("notes", []))
        return nb

    def prepare(self, a, s) -> dict:
        cd = self.cd
        sub = self.path(cd.submitted_directory, s, a)
        dest = self.path(cd.autograded_directory, s, a)
        if dest.exists():
            for p in dest.rglob("*"):
                if p.is_file():
                    p.chmod(0o644)
            shutil.rmtree(dest)
        dest.mkdir(parents=True)
        timestamp = cd.get_existing_timestamp(str(sub))
        with course.gradebook(cd) as gb:
            gb.update_or_create_student(s)
            if timestamp:
                gb.update_or_create_submission(a, s, timestamp=timestamp)
            else:
                gb.update_or_create_submission(a, s)
            assignment = gb.find_assignment(a)
            manifests = {}
            for notebook in assignment.notebooks:
                solution = {c.name for c in notebook.solution_cells}
                m = {}
                for gc in notebook.grade_cells:
                    if gc.cell_type == "code" and gc.name not in solution:
                        src = gb.find_source_cell(gc.name, notebook.name, a).source
                        m[gc.name] = exercises_in(src)
                manifests[notebook.name] = m
        if (sub / "timestamp.txt").exists():
            shutil.copy(sub / "timestamp.txt", dest / "timestamp.txt")

        # files the kernel may need: the student's own, then the released ones over them
        support = {}
        autograde = self.cfg.Autograde
        keep = autograde.exclude_overwriting if "exclude_overwriting" in autograde else {}
        exclude = set(keep.get(a, []))
        for p in sub.rglob("*"):
            if p.is_file() and p.suffix != ".ipynb" and p.name != "timestamp.txt":
                support[str(p.relative_to(sub))] = str(p)
        release = Path(cd.root, cd.release_directory, a)
        base = release if release.is_dir() else Path(cd.root, cd.source_directory, a)
        for p in base.rglob("*"):
            rel = str(p.relative_to(base))
            if p.is_file() and p.suffix != ".ipynb" and rel not in exclude:
                if ".ipynb_checkpoints" not in p.parts:
                    support[rel] = str(p)

        expected = set(manifests)
        notebooks = []
        extra = sorted(p.stem for p in sub.glob("*.ipynb") if p.stem not in expected)
        for name in sorted(expected):
            notes = []
            if extra:
                notes.append(
                    "Not graded (not part of this assignment): "
                    + ", ".join(f"{x}.ipynb" for x in extra)
                )
            nb, run = read_submission(sub / f"{name}.ipynb", notes)
            try:
                nb = self.sanitize(nb, a, s, name, notes)
            except Exception as exc:  # noqa: BLE001
                notes.append(
                    f"{name}.ipynb could not be prepared for grading ({type(exc).__name__}): "
                    "graded as empty."
                )
                nb, run = self.sanitize(new_notebook(), a, s, name, []), False
            notebooks.append(
                {"name": name, "nb": nb, "run": run, "manifest": manifests[name], "notes": notes}
            )
        return {
            "assignment": a,
            "student": s,
            "notebooks": notebooks,
            "support": sorted((v, k) for k, v in support.items()),
        }

    def save(self, job, results) -> dict:
        a, s = job["assignment"], job["student"]
        dest = self.path(self.cd.autograded_directory, s, a)
        fb = []
        state = {"assignment": a, "student": s, "notebooks": {}}
        perms = int(str(664 if self.cd.groupshared else 444), 8)
        for item in results:
            name, nb = item["name"], item["nb"]
            resources = self._resources(a, s, name)
            for pp in (
                SaveAutoGrades(config=self.cfg),
                AssignLatePenalties(config=self.cfg),
                CheckCellMetadata(config=self.cfg),
            ):
                nb, resources = pp(nb, resources)
            with course.gradebook(self.cd) as gb:
                # an autograded cell absent from the notebook still gets its zero
                snb = gb.find_submission_notebook(name, a, s)
                for grade in snb.grades:
                    if grade.auto_score is None and grade.cell.cell_type == "code":
                        try:
                            gb.find_solution_cell(grade.cell.name, name, a)
                        except MissingEntry:
                            grade.auto_score = 0
                            grade.needs_manual_grade = False
                gb.db.commit()
            path = dest / f"{name}.ipynb"
            nbformat.write(nb, str(path))
            os.chmod(path, perms)
            annotated, res = GetGrades(config=self.cfg)(nbformat.from_dict(nb), resources)
            info = item.get("rotkit", {})
            state["notebooks"][name] = {
                "score": res["nbgrader"]["score"],
                "max_score": res["nbgrader"]["max_score"],
                "notes": item["notes"],
                "aborted": info.get("aborted"),
                "seconds": info.get("seconds"),
            }
            fb.append(
                {
                    "name": name,
                    "nb": annotated,
                    "nbgrader": {
                        k: res["nbgrader"][k] for k in ("score", "max_score", "late_penalty")
                    },
                    "notes": item["notes"] + _aborted_note(info.get("aborted")),
                }
            )
        (dest / STATE).write_text(json.dumps(state, indent=1, default=str))
        return {
            "assignment": a,
            "student": s,
            "notebooks": fb,
            "dest": str(self.path(self.cd.feedback_directory, s, a)),
            "timestamp": str(dest / "timestamp.txt"),
        }

    def summary(self, assignments) -> list[dict]:
        rows = []
        with course.gradebook(self.cd) as gb:
            for a in assignments:
                try:
                    assignment = gb.find_assignment(a)
                except MissingEntry:
                    continue
                scores, problems = [], []
                for sub in assignment.submissions:
                    scores.append(max(0.0, sub.score - (sub.late_submission_penalty or 0)))
                    state = self.path(self.cd.autograded_directory, sub.student.id, a) / STATE
                    if state.exists():
                        st = json.loads(state.read_text())
                        if any(
                            n.get("aborted") or any("graded as empty" in x for x in n["notes"])
                            for n in st["notebooks"].values()
                        ):
                            problems.append(sub.student.id)
                rows.append(
                    {
                        "assignment": a,
                        "students": len(scores),
                        "max_score": assignment.max_score,
                        "mean": statistics.fmean(scores) if scores else 0.0,
                        "median": statistics.median(scores) if scores else 0.0,
                        "failures": len(problems),
                        "failed": sorted(problems),
                    }
                )
        return rows

    def export(self, to: str) -> str:
        with course.gradebook(self.cd) as gb:
            CsvExportPlugin(to=to).export(gb)
        return to


def _aborted_note(aborted):
    if not aborted:
        return []
    if aborted["cell_index"] < 0:
        return [f"Your notebook was not run: {aborted['reason']}."]
    return [
        f"Grading stopped at cell {aborted['cell_index'] + 1}: {aborted['reason']}. "
        "Cells after it were not run."
    ]


# --------------------------------------------------------------------------- the workers

_W = {}


def _worker_init(opts_dict, boxes, slots):
    opts = Options(**opts_dict)
    _W["cfg"] = course.load_config(opts.root, opts.db_url, Config(opts.overrides))
    _W["box"] = boxes[slots.get()]
    _W["root"] = opts.root
    # the checks are imported once per worker, before any kernel output is judged
    try:
        from .preprocessors import load_function

        load_function(RecomputeVerdicts(config=_W["cfg"]).verdict_function)
    except Exception:  # noqa: BLE001 - reported per cell later
        pass


def execute_job(job, cfg=None, box=None):
    """Run the prepared notebooks of one submission; no gradebook access."""
    cfg = cfg or _W["cfg"]
    box = box or _W.get("box") or sandbox.Sandbox()
    out = []
    for item in job["notebooks"]:
        nb = item["nb"]
        resources = {
            "unique_key": item["name"],
            "nbgrader": {"student": job["student"], "assignment": job["assignment"],
                         "notebook": item["name"], "db_url": None},
            "rotkit": {"manifest": item["manifest"]},
        }  # fmt: skip
        if item["run"]:
            ex = StudentExecute(config=cfg, sandbox=box, support_files=job["support"])
            nb, resources = ex(nb, resources)
            for pp in (IgnorePattern(config=cfg), LimitOutput(config=cfg)):
                nb, resources = pp(nb, resources)
        else:
            resources["rotkit"]["aborted"] = {
                "cell_index": -1,
                "reason": "there was no readable notebook to run",
            }
        nb, resources = RecomputeVerdicts(config=cfg)(nb, resources)
        info = {k: v for k, v in resources["rotkit"].items() if k != "manifest"}
        out.append({"name": item["name"], "nb": nb, "notes": item["notes"], "rotkit": info})
    return out


def feedback_job(job, cfg=None):
    """Render the feedback HTML of one submission (nbgrader's feedback template)."""
    cfg = cfg or _W["cfg"]
    c = Config(cfg)
    nbgrader_dir = Path(utils.__file__).parent
    c.HTMLExporter.template_name = "feedback"
    c.HTMLExporter.extra_template_basedirs = [
        str(nbgrader_dir / "server_extensions" / "formgrader" / "templates")
    ]
    c.HTMLExporter.extra_template_paths = [
        str(nbgrader_dir / "server_extensions/formgrader/static/node_modules/bootstrap/dist/css")
    ]
    dest = Path(job["dest"])
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    for item in job["notebooks"]:
        exporter = HTMLExporter(config=c)
        exporter.register_preprocessor(FeedbackSanitizer(notes=item["notes"]), enabled=True)
        exporter.register_preprocessor(CSSHTMLHeaderPreprocessor(config=c), enabled=True)
        resources = {"nbgrader": dict(item["nbgrader"]), "unique_key": item["name"]}
        body, _ = exporter.from_notebook_node(nbformat.from_dict(item["nb"]), resources=resources)
        (dest / f"{item['name']}.html").write_text(body, encoding="utf-8")
    if os.path.exists(job["timestamp"]):
        shutil.copy(job["timestamp"], dest / "timestamp.txt")
    return str(dest)


# --------------------------------------------------------------------------- the run


class Progress:
    def __init__(self, total, enabled=True, stream=sys.stderr):
        self.total, self.done, self.enabled, self.stream = total, 0, enabled, stream
        self.start = time.monotonic()

    def step(self, label, running=()):
        self.done += 1
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.start
        left = elapsed / self.done * (self.total - self.done)
        now = ", ".join(running[:3]) + (" …" if len(running) > 3 else "")
        print(
            f"[{self.done}/{self.total}] {label} done · {_hms(elapsed)} elapsed, "
            f"~{_hms(left)} left" + (f" · grading {now}" if now else ""),
            file=self.stream,
            flush=True,
        )


def _hms(t):
    t = int(round(t))
    return f"{t // 60}:{t % 60:02d}"


def grade(opts: Options) -> dict:
    """Autograde every submission (of the selected assignments), write feedback, export."""
    writer = Writer(opts)
    cd = writer.cd
    assignments = opts.assignments or course.source_assignments(cd)
    course.register(writer.cfg, assignments)
    locked = sandbox.lock_down(cd) if os.geteuid() == 0 else []

    subs = writer.submissions(assignments)
    todo = deque(x for x in subs if writer.needs_grading(*x))
    skipped = len(subs) - len(todo)
    n = opts.workers or os.cpu_count() or 1
    n = max(1, min(n, len(todo) or 1))
    boxes = sandbox.sandboxes(n, isolate=opts.isolate)
    leaks = sandbox.probe(boxes[0], locked)
    if leaks:
        print("WARNING: the student user can read: " + ", ".join(leaks), file=sys.stderr)
    progress = Progress(len(todo), opts.progress)
    if opts.progress:
        print(
            f"grading {len(todo)} submissions ({skipped} unchanged, skipped) of "
            f"{', '.join(assignments)} with {n} workers; {sandbox.status()[1]}",
            file=sys.stderr,
        )
    errors = []
    ctx = multiprocessing.get_context("spawn")
    opts_dict = dict(opts.__dict__)

    def new_pool():
        slots = ctx.Queue()
        for k in range(n):
            slots.put(k)
        return ProcessPoolExecutor(n, mp_context=ctx, initializer=_worker_init,
                                   initargs=(opts_dict, boxes, slots))  # fmt: skip

    pool = new_pool()
    inflight = {}  # future -> (kind, job, attempts)
    try:
        while todo or inflight:
            while todo and sum(k == "exec" for k, _, _ in inflight.values()) < 2 * n:
                a, s = todo.popleft()
                try:
                    job = writer.prepare(a, s)
                except Exception:  # noqa: BLE001
                    errors.append((a, s, traceback.format_exc()))
                    progress.step(f"{s}/{a} (ERROR)")
                    continue
                inflight[pool.submit(execute_job, job)] = ("exec", job, 1)
            done, _ = wait(list(inflight), timeout=5, return_when=FIRST_COMPLETED)
            broken = False
            for fut in done:
                kind, job, attempts = inflight.pop(fut)
                label = f"{job['student']}/{job['assignment']}"
                try:
                    result = fut.result()
                except BrokenProcessPool:
                    broken = True
                    inflight[fut] = (kind, job, attempts)
                    continue
                except Exception:  # noqa: BLE001
                    result = None
                    tb = traceback.format_exc()
                if kind == "exec":
                    if result is None:
                        result = _fallback(job, writer.cfg, "the grader failed on this notebook")
                        errors.append((job["assignment"], job["student"], tb))
                    try:
                        fjob = writer.save(job, result)
                    except Exception:  # noqa: BLE001
                        errors.append((job["assignment"], job["student"], traceback.format_exc()))
                        progress.step(f"{label} (ERROR)")
                        continue
                    inflight[pool.submit(feedback_job, fjob)] = ("feedback", fjob, 1)
                else:
                    if result is None:
                        errors.append((job["assignment"], job["student"], tb))
                    running = [j["student"] for k, j, _ in inflight.values() if k == "exec"]
                    progress.step(label, running)
            if broken:
                pool.shutdown(wait=False, cancel_futures=True)
                pool = new_pool()
                pending = list(inflight.values())
                inflight.clear()
                for kind, job, attempts in pending:
                    if attempts >= 2 and kind == "exec":
                        fjob = writer.save(job, _fallback(job, writer.cfg, "the grader crashed"))
                        inflight[pool.submit(feedback_job, fjob)] = ("feedback", fjob, 1)
                    else:
                        fn = execute_job if kind == "exec" else feedback_job
                        inflight[pool.submit(fn, job)] = (kind, job, attempts + 1)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        sandbox.release_all()

    to = opts.export_to or str(Path(cd.root) / "grades.csv")
    writer.export(to)
    rows = writer.summary(assignments)
    for a, s, tb in errors:
        print(f"ERROR grading {s}/{a}:\n{tb}", file=sys.stderr)
    return {
        "graded": progress.done,
        "skipped": skipped,
        "errors": errors,
        "summary": rows,
        "grades_csv": to,
        "seconds": time.monotonic() - progress.start,
        "workers": n,
        "isolated": boxes[0].isolated,
    }


def _fallback(job, cfg, reason):
    out = []
    for item in job["notebooks"]:
        resources = {
            "nbgrader": {},
            "rotkit": {"manifest": item["manifest"],
                       "aborted": {"cell_index": -1, "reason": reason}},
        }  # fmt: skip
        recompute = RecomputeVerdicts(config=cfg, judge=lambda e, p: None)
        nb, resources = recompute(item["nb"], resources)
        info = {k: v for k, v in resources["rotkit"].items() if k != "manifest"}
        out.append({"name": item["name"], "nb": nb, "notes": item["notes"], "rotkit": info})
    return out


def format_summary(rows) -> str:
    head = (
        f"{'assignment':<16} {'students':>8} {'mean':>8} {'median':>8} {'max':>6} {'failures':>8}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r['assignment']:<16} {r['students']:>8} {r['mean']:>8.2f} {r['median']:>8.2f} "
            f"{r['max_score']:>6g} {r['failures']:>8}"
        )
        if r["failed"]:
            lines.append(f"  failures (not fully run or unreadable): {', '.join(r['failed'])}")
    return "\n".join(lines)
