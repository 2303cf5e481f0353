"""Unpack an LMS download into nbgrader's layout.

With a roster (``ROSTER=``, the LMS's own export: Moodle's grading worksheet, Canvas's
gradebook export), :func:`collect` reads the zip in the LMS's own naming (see
:mod:`rotkit.classroom.lms`), matches each file to its student by the LMS id in its name
(Moodle's participant number, Canvas's user id), and files it under the course id that the
roster gives. Nothing is dropped silently: files of students not in the roster, files not
named in the LMS's layout, files that are not notebooks, and the older of two files for one
notebook are listed in the result's ``problems``/``notes``.

Without a roster (a plain zip, one file per student) it is built on
nbgrader's ``zip_collect`` machinery: the zip is placed in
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

from . import course, lms

DEFAULT_REGEXP = r"(?P<student_id>[^_/]+?)_(?:.*[_/])?(?P<file_id>[^_/]+?)(?:-\d+)?\.ipynb$"


def _safe(student: str) -> str:
    # letters of any script are kept (an é stays an é)
    return re.sub(r"[^\w.@+-]|_", "", student.replace(" ", "")).lower() or "unknown"


class Collected(list):
    """The ``(student, path)`` pairs collected, with ``problems`` (files not collected, each
    with the reason) and ``notes`` (duplicates resolved, students without a submission)."""

    def __init__(self, items=(), problems=None, notes=None):
        super().__init__(items)
        self.problems = [] if problems is None else problems
        self.notes = [] if notes is None else notes


def pick_assignment(cd, assignment=None, *hints) -> str:
    """The assignment named, the only one, or the one whose name is in a file name given
    (an LMS names its downloads after the assignment)."""
    names = course.source_assignments(cd)
    if assignment is not None:
        if names and assignment not in names:
            raise SystemExit(f"no assignment {assignment!r} (one of {', '.join(names)})")
        return assignment
    if len(names) == 1:
        return names[0]
    found = {a for a in names for h in hints if h and lms._norm(a) in lms._norm(Path(str(h)).name)}
    if len(found) == 1:
        return found.pop()
    raise SystemExit(f"name the assignment (one of {', '.join(names)})")


def _notebook_for(filename: str, expected: set[str]) -> str | None:
    stem = Path(filename).name
    if not stem.lower().endswith(".ipynb"):
        return None
    stem = stem[: -len(".ipynb")]
    for cand in (stem, re.sub(r"(?:-\d+| \(\d+\))$", "", stem)):
        if cand in expected:
            return cand
    if len(expected) == 1:
        return next(iter(expected))  # one notebook per assignment: whatever it was named
    return ""


def collect(
    cfg, zip_path, assignment=None, regexp=None, roster=None, lms_name=None, id_column=None
) -> Collected:
    cd = course.coursedir(cfg)
    root = Path(cd.root)
    if not zipfile.is_zipfile(zip_path):
        raise SystemExit(f"{zip_path} is not a zip file")
    assignment = pick_assignment(cd, assignment, zip_path, roster)
    expected = {p.stem for p in Path(root, cd.source_directory, assignment).glob("*.ipynb")}
    if roster is not None:
        return _collect_lms(cd, zip_path, assignment, expected, roster, lms_name, id_column)
    layout = lms.detect([n for _, n in lms.zip_members(zip_path)], lms_name)
    warn = []
    if layout:
        warn.append(
            f"this is a {layout.capitalize()} download: without ROSTER= students are named "
            "after their display name; pass the LMS's roster export to match them by "
            f"{'participant number' if layout == lms.MOODLE else 'user id'}"
        )

    base = root / "downloaded" / assignment
    archive, extracted = base / "archive", base / "extracted"
    for d in (archive, extracted):
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
    shutil.copy(zip_path, archive / Path(zip_path).name)
    ExtractorPlugin(config=cfg).extract(str(archive), str(extracted))

    collector = FileNameCollectorPlugin(config=cfg, named_regexp=regexp or DEFAULT_REGEXP)
    stamp = _now()
    done, problems = Collected(notes=warn), []
    owner: dict[str, str] = {}  # student -> the LMS id it came from, when the name has one
    for path in sorted(p for p in extracted.rglob("*") if p.is_file()):
        parts = path.relative_to(extracted).parts
        if len(parts) > 1 and parts[0] == Path(zip_path).stem:
            parts = parts[1:]  # the folder the extractor made for the zip itself
        rel = "/".join(parts)
        info = collector.collect(rel)
        if not info:
            problems.append(f"{rel}: name not understood, not collected")
            continue
        student = _safe(info["student_id"])
        m = lms.parse_member(rel, layout) if layout else None
        if m is not None:
            if owner.setdefault(student, m.lms_id) != m.lms_id:
                # two students of the same name: never merged into one
                student = f"{student}-{m.lms_id}"
                warn.append(f"{rel}: another student is also named {m.name}: kept as {student}")
        notebook = info["file_id"]
        if len(expected) == 1 and notebook not in expected:
            notebook = next(iter(expected))  # one notebook per assignment: whatever it was named
        dest = Path(cd.format_path(cd.submitted_directory, student, assignment))
        dest.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, dest / f"{notebook}.ipynb")
        (dest / "timestamp.txt").write_text(info.get("timestamp") or stamp)
        done.append((student, str(dest / f"{notebook}.ipynb")))
    done.problems = problems
    return done


def _now() -> str:
    return datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M:%S.%f %Z")


def _collect_lms(cd, zip_path, assignment, expected, roster_path, lms_name, id_column):
    roster = lms.read_roster(roster_path, lms_name, id_column)
    students = roster.by_lms_id()
    layout = roster.lms
    members = lms.zip_members(zip_path)
    problems, notes = [], []
    chosen: dict[tuple[str, str], list] = {}
    for info, name in members:
        m = lms.parse_member(name, layout)
        if m is None:
            problems.append(f"{name}: not named as in a {layout} download, not collected")
            continue
        who = f"{m.name} ({'participant' if layout == lms.MOODLE else 'user id'} {m.lms_id})"
        student = students.get(m.lms_id)
        if student is None:
            problems.append(f"{name}: {who} is not in the roster {roster_path}, not collected")
            continue
        notebook = _notebook_for(m.filename, expected)
        if notebook is None:
            problems.append(f"{name}: not a notebook ({student.course_id}), not collected")
            continue
        if notebook == "":
            problems.append(
                f"{name}: {m.filename} is none of {', '.join(sorted(expected))} "
                f"({student.course_id}), not collected"
            )
            continue
        m.order = (info.date_time, *m.order, name)
        chosen.setdefault((student.course_id, notebook), []).append(m)

    done = Collected(problems=problems, notes=notes)
    stamp = _now()
    for (student, notebook), ms in sorted(chosen.items()):
        ms.sort(key=lambda m: m.order)
        latest = ms[-1]
        if len(ms) > 1:
            older = ", ".join(m.path for m in ms[:-1])
            notes.append(
                f"{student}: {len(ms)} files for {notebook}.ipynb, the latest kept: "
                f"{latest.path} ({_zip_time(latest)}); not collected: {older}"
            )
        if latest.late:
            notes.append(f"{student}: {notebook}.ipynb marked late by the LMS")
        dest = Path(cd.format_path(cd.submitted_directory, student, assignment))
        dest.mkdir(parents=True, exist_ok=True)
        with zipfile.ZipFile(zip_path) as z:
            info = next(i for i, n in members if n == latest.path)
            (dest / f"{notebook}.ipynb").write_bytes(z.read(info))
        (dest / "timestamp.txt").write_text(stamp)
        done.append((student, str(dest / f"{notebook}.ipynb")))
    submitted = {s for s, _ in chosen}
    for s in roster.students:
        if s.course_id not in submitted:
            notes.append(f"{s.course_id} ({s.name}): no submission in the zip")
    return done


def _zip_time(m) -> str:
    y, mo, d, h, mi, sec = m.order[0]
    return f"{y:04d}-{mo:02d}-{d:02d} {h:02d}:{mi:02d}:{sec:02d}"
