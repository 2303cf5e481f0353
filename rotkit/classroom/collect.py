"""Unpack an LMS download (one file per student, in one zip) into nbgrader's layout.

Built on nbgrader's ``zip_collect`` machinery: the zip is placed in
``downloaded/<assignment>/archive/``, nbgrader's :class:`ExtractorPlugin` extracts it, its
:class:`FileNameCollectorPlugin` reads the student id out of each file name, and the files
land in ``submitted/<student>/<assignment>/<notebook>.ipynb`` with a ``timestamp.txt``.

The default regexp takes the first ``_``-separated token as the student id and the last
``.ipynb`` name as the notebook, which fits the usual LMS names (Canvas:
``doejane_12345_678901_rotations.ipynb``, Moodle: ``Jane Doe_12345_assignsubmission_file_/
rotations.ipynb``); a ``-1``/``-2`` resubmission suffix is dropped.
"""

from __future__ import annotations

import datetime
import re
import shutil
import zipfile
from pathlib import Path

from nbgrader.plugins.zipcollect import ExtractorPlugin, FileNameCollectorPlugin

from . import course

DEFAULT_REGEXP = r"(?P<student_id>[^_/]+?)_(?:.*[_/])?(?P<file_id>[^_/]+?)(?:-\d+)?\.ipynb$"


def _safe(student: str) -> str:
    return re.sub(r"[^A-Za-z0-9.@+-]", "", student.replace(" ", "")).lower() or "unknown"


def collect(cfg, zip_path, assignment=None, regexp=None) -> list[tuple[str, str]]:
    cd = course.coursedir(cfg)
    root = Path(cd.root)
    names = course.source_assignments(cd)
    if assignment is None:
        if len(names) != 1:
            raise SystemExit(f"name the assignment (one of {', '.join(names)})")
        assignment = names[0]
    expected = {p.stem for p in Path(root, cd.source_directory, assignment).glob("*.ipynb")}
    if not zipfile.is_zipfile(zip_path):
        raise SystemExit(f"{zip_path} is not a zip file")

    base = root / "downloaded" / assignment
    archive, extracted = base / "archive", base / "extracted"
    for d in (archive, extracted):
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
    shutil.copy(zip_path, archive / Path(zip_path).name)
    ExtractorPlugin(config=cfg).extract(str(archive), str(extracted))

    collector = FileNameCollectorPlugin(config=cfg, named_regexp=regexp or DEFAULT_REGEXP)
    stamp = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M:%S.%f %Z")
    done = []
    for path in sorted(p for p in extracted.rglob("*") if p.is_file()):
        parts = path.relative_to(extracted).parts
        if len(parts) > 1 and parts[0] == Path(zip_path).stem:
            parts = parts[1:]  # the folder the extractor made for the zip itself
        rel = "/".join(parts)
        info = collector.collect(rel)
        if not info:
            print(f"skipped (name not understood): {rel}")
            continue
        student = _safe(info["student_id"])
        notebook = info["file_id"]
        if len(expected) == 1 and notebook not in expected:
            notebook = next(iter(expected))  # one notebook per assignment: whatever it was named
        dest = Path(cd.format_path(cd.submitted_directory, student, assignment))
        dest.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, dest / f"{notebook}.ipynb")
        (dest / "timestamp.txt").write_text(info.get("timestamp") or stamp)
        done.append((student, str(dest / f"{notebook}.ipynb")))
    return done
