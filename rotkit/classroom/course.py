"""The course as nbgrader sees it: its config, CourseDirectory and gradebook."""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
import sys
import tempfile
from pathlib import Path

from nbgrader.api import Gradebook
from nbgrader.apps import NbGraderAPI
from nbgrader.coursedir import CourseDirectory
from traitlets.config import Config
from traitlets.config.loader import PyFileConfigLoader

log = logging.getLogger("rotkit.classroom")

# nbgrader creates a new gradebook by running the `alembic` command found on PATH: make it
# the one of this environment even when python is run by its path (.venv/bin/python).
_bin = os.path.dirname(sys.executable)
if _bin not in os.environ.get("PATH", "").split(os.pathsep):
    os.environ["PATH"] = _bin + os.pathsep + os.environ.get("PATH", "")


def load_config(root: str | os.PathLike, db_url: str | None = None, overrides=None) -> Config:
    """The course's ``nbgrader_config.py`` (if any), with the root made absolute and, when
    given, the gradebook's ``db_url`` (``sqlite:///…`` or ``postgresql://…``)."""
    root = Path(root).resolve()
    cfg = Config()
    if (root / "nbgrader_config.py").exists():
        cfg.merge(PyFileConfigLoader("nbgrader_config.py", path=str(root)).load_config())
    cfg.CourseDirectory.root = str(root)
    db_url = db_url or os.environ.get("ROTKIT_DB_URL")
    if db_url:
        cfg.CourseDirectory.db_url = db_url
    if overrides:
        cfg.merge(overrides)
    url = cfg.CourseDirectory.db_url if "db_url" in cfg.CourseDirectory else ""
    if url and not url.startswith("sqlite") and not cfg.CourseDirectory.get("course_id"):
        # nbgrader's default course id '' has no row in the course table: SQLite does not
        # mind, PostgreSQL enforces the foreign key. nbgrader's preprocessors already use
        # "default_course" (Gradebook's default), so the converters must too.
        cfg.CourseDirectory.course_id = "default_course"
    return cfg


def coursedir(cfg: Config) -> CourseDirectory:
    return CourseDirectory(config=cfg)


def source_assignments(cd: CourseDirectory) -> list[str]:
    src = Path(cd.root, cd.source_directory)
    if not src.is_dir():
        return []
    return sorted(p.name for p in src.iterdir() if p.is_dir() and any(p.glob("*.ipynb")))


def _api(cd, cfg):
    return NbGraderAPI(coursedir=cd, config=cfg)


REGISTERED = ".rotkit-registered.json"


def _fingerprint(cd, cfg, assignment) -> str:
    """What the gradebook's record of an assignment depends on: its source files and the
    course's config."""
    h = hashlib.sha256()
    src = Path(cd.root, cd.source_directory, assignment)
    for p in sorted(src.rglob("*")):
        if p.is_file() and ".ipynb_checkpoints" not in p.parts:
            h.update(str(p.relative_to(src)).encode() + b"\0" + p.read_bytes() + b"\0")
    conf = Path(cd.root, "nbgrader_config.py")
    if conf.exists():
        h.update(conf.read_bytes())
    h.update(repr(sorted((k, repr(v)) for k, v in cfg.get("ClearSolutions", {}).items())).encode())
    return h.hexdigest()


def _registered(cd) -> dict:
    try:
        data = json.loads(Path(cd.root, REGISTERED).read_text())
    except (OSError, ValueError):
        return {}
    return data.get(cd.db_url, {}) if isinstance(data, dict) else {}


def _remember(cd, cfg, assignments) -> None:
    path = Path(cd.root, REGISTERED)
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        data = {}
    mine = data.setdefault(cd.db_url, {})
    for a in assignments:
        mine[a] = _fingerprint(cd, cfg, a)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=1))
    os.replace(tmp, path)


def _in_gradebook(cd, assignment) -> bool:
    n = len(list(Path(cd.root, cd.source_directory, assignment).glob("*.ipynb")))
    try:
        with gradebook(cd) as gb:
            return len(gb.find_assignment(assignment).notebooks) == n
    except Exception:  # noqa: BLE001 - missing, or no gradebook yet: register it
        return False


def release(cfg: Config, assignments=None) -> list[str]:
    """``nbgrader generate_assignment --force`` for each assignment: the student version in the
    release folder, and the assignment's cells in the gradebook; first, the points of the
    source notebooks are made from the catalog (:func:`rotkit.classroom.points.sync_points`)."""
    from .points import sync_points
    from .release import with_stamp

    cfg = with_stamp(cfg)
    cd = coursedir(cfg)
    done = []
    for a in assignments or source_assignments(cd):
        sync_points(Path(cd.root, cd.source_directory), a)
        result = _api(cd, cfg).generate_assignment(a, force=True, create=True)
        if not result["success"]:
            raise RuntimeError(f"generate_assignment {a} failed:\n{result.get('error', '')}")
        done.append(a)
    _remember(cd, cfg, done)
    return done


def register(cfg: Config, assignments) -> list[str]:
    """Put each assignment's source cells in the gradebook (what ``generate_assignment``
    records) without touching the release folder: the release is generated into a scratch
    folder and thrown away. Skips an assignment whose source and config did not change since
    it was last recorded in this gradebook (by ``release`` or here). Returns those it did."""
    cd0 = coursedir(cfg)
    known = _registered(cd0)
    todo = [
        a for a in assignments
        if known.get(a) != _fingerprint(cd0, cfg, a) or not _in_gradebook(cd0, a)
    ]  # fmt: skip
    if not todo:
        return []
    from .release import with_stamp

    with tempfile.TemporaryDirectory(prefix="rotkit-release-") as scratch:
        cfg2 = with_stamp(cfg)
        cfg2.merge(Config({"CourseDirectory": {"release_directory": scratch}}))
        cd = coursedir(cfg2)
        cd.release_directory = os.path.relpath(scratch, cd.root)
        for a in todo:
            result = _api(cd, cfg2).generate_assignment(a, force=True, create=True)
            if not result["success"]:
                raise RuntimeError(f"generate_assignment {a} failed:\n{result.get('error', '')}")
    _remember(cd0, cfg, todo)
    return todo


@contextlib.contextmanager
def gradebook(cd: CourseDirectory):
    with Gradebook(cd.db_url, cd.course_id) as gb:
        yield gb
