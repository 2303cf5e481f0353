"""``make student-dist ROSTER=<roster>``: what a student receives; the numbers frozen.

Writes, under the course folder:

- ``dist/student/rotkit-<version>-py3-none-any.whl``: rotkit without the answer key (every
  ``rotkit/grading/catalog/**/*_key.py`` left out) and without ``rotkit/classroom`` (the
  instructor's grading: a student needs nbgrader's *Validate* only, which runs the notebook);
  built offline with ``pip wheel --no-deps --no-build-isolation`` from a copy of the package;
- ``dist/student/requirements.txt``: the wheel and the course's pins of what a student's Lab
  needs (JupyterLab, nbgrader, ipympl and rotkit's dependencies), from ``environment.txt``;
- ``dist/student/notebooks/<assignment>/``: the release (``notebooks/``, as nbgrader generated
  it: no solutions, no hidden tests) and beside it the student record
  (:data:`rotkit.grading.release_record.RECORD_NAME`): salt, language, rotkit's version and,
  per roster student keyed by a salted hash of the id, the released numbers and the
  commitments of the answers (those of the exercises whose numbers are everyone's once for
  all), plus a pool of practice draws;
- ``releases/<assignment>.json``: the instructor's record of every roster student's numbers
  (ids in clear; never handed out), which the grader uses from then on.

With ``c.RotkitCourse.self_study_release = True`` the wheel keeps the key (a deliberate
self-study release: the full local check) and every notebook says so at its identity cell.

The roster: a Moodle grading worksheet or a Canvas gradebook export (read as ``make
collect`` reads them, :func:`rotkit.classroom.lms.read_roster`), or a plain CSV with a column
``id``.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from rotkit.grading import release_record, variants
from rotkit.grading.catalog import MODULES

from . import course, lms

#: The packages of ``environment.txt`` a student's Lab needs beside the wheel.
STUDENT_PACKAGES = (
    "numpy",
    "sympy",
    "matplotlib",
    "ipywidgets",
    "ipympl",
    "jupyterlab",
    "nbgrader",
)


def read_ids(path, id_column: str | None = None, pattern: str = variants.ID_PATTERN) -> list[str]:
    """The course ids of a roster: Moodle's worksheet, Canvas's gradebook export (their id
    column, as ``make collect`` picks it), or a plain CSV with a column ``id``. SystemExit
    with what is wrong for anything else, or for an id not of the course's form."""
    header, rows = lms._read_csv(path)
    if "Identifier" in header or {"Student", "ID"} <= set(header):
        ids = [s.course_id for s in lms.read_roster(path, None, id_column).students]
    elif (id_column or "id") in header:
        column = id_column or "id"
        ids = [r[column].strip() for r in rows if r[column].strip()]
    else:
        raise SystemExit(
            f"{path}: not a roster this course reads: a Moodle grading worksheet (column "
            f"'Identifier'), a Canvas gradebook export (columns 'Student' and 'ID') or a plain "
            f"CSV with a column 'id'; its columns: {', '.join(header)}"
        )
    bad = [i for i in ids if not re.fullmatch(pattern, i)]
    if bad:
        raise SystemExit(
            f"{path}: ids not of the course's form ({pattern}): {', '.join(map(repr, bad[:5]))}"
        )
    if not ids:
        raise SystemExit(f"{path}: no student in the roster")
    return list(dict.fromkeys(ids))


def _package_copy(root: Path, to: Path, *, keys: bool) -> None:
    """The package's sources as the wheel holds them: without the keys (unless ``keys``),
    without ``rotkit/classroom``, without caches."""

    def ignore(folder, names):
        out = {n for n in names if n == "__pycache__" or n.endswith((".pyc", ".pyo"))}
        if Path(folder).resolve() == (root / "rotkit").resolve():
            out.add("classroom")
        if not keys:
            out |= {n for n in names if n.endswith("_key.py")}
        return out

    shutil.copytree(root / "rotkit", to / "rotkit", ignore=ignore)
    shutil.copy2(root / "pyproject.toml", to / "pyproject.toml")


def build_wheel(root, to, *, keys: bool = False) -> Path:
    """The student wheel of the course at ``root``, written into ``to``; its path."""
    root, to = Path(root).resolve(), Path(to).resolve()
    to.mkdir(parents=True, exist_ok=True)
    for old in to.glob("rotkit-*.whl"):
        old.unlink()
    with tempfile.TemporaryDirectory(prefix="rotkit-student-") as tmp:
        _package_copy(root, Path(tmp), keys=keys)
        subprocess.run(
            [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
             "--disable-pip-version-check", "--wheel-dir", str(to), tmp],
            check=True, cwd=tmp,
        )  # fmt: skip
    (wheel,) = to.glob("rotkit-*.whl")
    return wheel


def _requirements(root: Path, wheel: Path) -> str:
    pins = {}
    env = root / "environment.txt"
    for line in env.read_text().splitlines() if env.is_file() else []:
        name = re.split(r"[=<>!~\[; ]", line.strip(), maxsplit=1)[0].lower()
        if name in STUDENT_PACKAGES:
            pins[name] = line.strip()
    lines = [f"./{wheel.name}", *(pins.get(p, p) for p in STUDENT_PACKAGES)]
    return "\n".join(lines) + "\n"


def student_dist(
    cfg,
    roster_path,
    *,
    id_column=None,
    assignments=None,
    to=None,
    pool_size=None,
    seed=None,
    workers=1,
) -> dict:
    """Build ``dist/student/`` and ``releases/`` (see the module docstring) for the course of
    ``cfg``; returns what was written."""
    from .settings import RotkitCourse

    cd = course.coursedir(cfg)
    root = Path(cd.root)
    settings = RotkitCourse(config=cfg)
    ids = read_ids(roster_path, id_column, settings.student_id_pattern)
    release = root / cd.release_directory
    names = [a for a in MODULES if (release / a).is_dir()]
    if assignments:
        unknown = sorted(set(assignments) - set(names))
        if unknown:
            raise SystemExit(f"no released assignment {', '.join(unknown)}: run make release")
        names = [a for a in names if a in assignments]
    out = Path(to) if to else root / "dist" / "student"
    if out.exists():
        shutil.rmtree(out)
    wheel = build_wheel(root, out, keys=settings.self_study_release)
    (out / "requirements.txt").write_text(_requirements(root, wheel))
    (root / "releases").mkdir(exist_ok=True)
    written = {"wheel": wheel, "students": len(ids), "assignments": {}}
    for a in names:
        folder = out / "notebooks" / a
        shutil.copytree(release / a, folder, ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
        record = release_record.student_record(
            a,
            ids,
            settings.salt,
            language=settings.language,
            self_study=settings.self_study_release,
            pool_size=release_record.POOL_SIZE if pool_size is None else pool_size,
            seed=seed,
            workers=workers,
        )
        (folder / release_record.RECORD_NAME).write_text(json.dumps(record))
        frozen = release_record.frozen_record(a, ids, settings.salt)
        path = root / "releases" / f"{a}.json"
        path.write_text(json.dumps(frozen, indent=1))
        written["assignments"][a] = {"folder": folder, "frozen": path}
    return written
