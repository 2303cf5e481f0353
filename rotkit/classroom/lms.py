"""Moodle and Canvas: their "download all submissions" zips, their rosters, and the files
they take back (grades, feedback).

Each format below is the one the LMS itself writes or reads; where it comes from is named
beside it (repository and path of the LMS's source), so that a change upstream can be
checked against one place.

**Submissions zip** (what :func:`parse_member` recognises):

- *Moodle* (``moodle/moodle`` ``mod/assign/locallib.php``, ``download_submissions``): every
  file of a participant is prefixed by ``clean_filename(<full name>_<participant number>)``
  (``_`` in the name replaced by a space, a group name and ``-`` before it in group mode,
  ``Participant`` instead of the name under blind marking), then
  ``_<plugin subtype>_<plugin name>_``. With "download submissions in folders" (the default
  since Moodle 3.1) that prefix is a folder, ``Élodie Dupré_1043_assignsubmission_file_/
  rotations.ipynb`` (Moodle ≥ 4.1 drops the trailing ``_``: ``…_assignsubmission_file/``);
  without it, a file-name prefix, ``Élodie Dupré_1043_assignsubmission_file_rotations.ipynb``.
  The *participant number* is per assignment (``assign_user_mapping``), the same number as
  the grading worksheet's ``Participant 1043``.
- *Canvas* (``instructure/canvas-lms`` ``app/models/content_zipper.rb``, ``get_filename``
  and ``add_upload_submission``): ``<sortable name>[_LATE]_<user id>_<file id>_<file
  name>``, the prefix stripped of every non-word character and lower-cased
  (``dupréélodie_late_4711_90210_rotations.ipynb``); a resubmitted file is often renamed
  ``rotations-1.ipynb``. The user id is the ``ID`` column of the gradebook export.

**Rosters** (``ROSTER=``; what :func:`read_roster` reads), the LMS's own export, which carries
the LMS id of each student beside the columns the course id can be taken from:

- *Moodle*: the offline *grading worksheet* of the assignment ("Download grading worksheet",
  ``moodle/moodle`` ``mod/assign/feedback/offline/locallib.php`` ``download_grades`` →
  ``mod/assign/gradingtable.php``): ``Identifier`` (``Participant <number>``), ``Full
  name``, the identity fields the site shows (``Email address``, ``ID number``,
  ``Username`` …), ``Status``, ``Grade``, ``Maximum grade``, ``Grade can be changed``, ``Last
  modified (submission)``, ``Last modified (grade)``, ``Feedback comments``. The participants
  page export has no participant numbers, so it cannot match a download; the worksheet does.
- *Canvas*: the gradebook export ("Export entire gradebook", ``instructure/canvas-lms``
  ``lib/gradebook_exporter.rb``): ``Student`` (sortable name), ``ID``, ``SIS User ID``,
  ``SIS Login ID``, ``Section``, one ``<assignment title> (<assignment id>)`` column per
  assignment, totals; the second row is ``    Points Possible`` (a ``Manual Posting`` row
  may come before it).

**The course id** of a student (the ``submitted/<student>/`` folder and nbgrader's student
id) is one column of the roster: by default Moodle's ``ID number``, else ``Username``, else
``Email address``; Canvas's ``SIS Login ID``, else ``SIS User ID``, else ``ID`` — the first
that every student has. ``--id-column`` chooses another. An e-mail address gives its local
part (``e.dupre@uni.example`` → ``e.dupre``). Two students with the same course id stop the
run (nothing is merged).

**Going back**: :func:`moodle_worksheet` fills ``Grade`` and ``Feedback comments`` of the
downloaded worksheet, every other column kept as it was, for "Upload grading worksheet"
(``mod/assign/feedback/offline/importgradeslib.php``: it finds its columns by the headers
``Identifier``, ``Grade`` and ``Last modified (grade)``, the id after ``Participant ``, and
skips a grade changed in Moodle after the worksheet's ``Last modified (grade)``).
:func:`canvas_csv` writes the gradebook import CSV (the export's own layout, read back by
Canvas's "Import"). :func:`moodle_feedback_zip` writes the feedback files in the download's
own folder layout, which "Upload multiple feedback files in a zip" takes back
(``mod/assign/feedback/file/importziplib.php``, ``is_valid_filename_for_import``: a path part
``<name>_<participant number>_<plugin subtype>_<plugin name>[_]``).
"""

from __future__ import annotations

import csv
import io
import re
import unicodedata
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

MOODLE, CANVAS = "moodle", "canvas"
LMS_NAMES = (MOODLE, CANVAS)

# Moodle: <name>_<participant number>_<subtype>_<plugin>[_<rest>]; the name has no "_"
# (Moodle replaces it by a space), so the first "_" ends it, as in Moodle's own importer.
_MOODLE_PART = re.compile(
    r"^(?P<name>[^_]*)_(?P<lms_id>\d+)_(?P<subtype>assign(?:submission|feedback))"
    r"_(?P<plugin>[a-z0-9]+)(?:_(?P<rest>.*))?$"
)
# Canvas: <lastfirst>[_late]_<user id>_<file id>_<file name> (prefix lower-cased).
_CANVAS_NAME = re.compile(
    r"^(?P<name>.+?)(?P<late>_late)?_(?P<lms_id>\d+)_(?P<file_id>\d+)_(?P<file>.+)$",
    re.IGNORECASE,
)
#: Moodle's worksheet identifier: get_string('hiddenuser', 'assign') . <participant number>
PARTICIPANT = "Participant "
CANVAS_POINTS_ROW = "Points Possible"
CANVAS_STUDENT_COLUMNS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")
MOODLE_ID_COLUMNS = ("ID number", "Username", "Email address")
CANVAS_ID_COLUMNS = ("SIS Login ID", "SIS User ID", "ID")


# --------------------------------------------------------------------------- zip members


@dataclass
class Member:
    """One file of an LMS download, as its name describes it."""

    path: str  # inside the zip
    lms: str
    lms_id: str  # Moodle participant number / Canvas user id
    name: str  # the display name in the file name (for messages only)
    filename: str  # the student's own file name
    late: bool = False
    plugin: str = "file"  # Moodle: file, onlinetext, …
    order: tuple = ()  # later sorts last: (zip time, Canvas file id, path)


def parse_member(path: str, lms: str | None = None) -> Member | None:
    """The LMS, student and original file name in a download's member ``path``, or None."""
    parts = [p for p in path.replace("\\", "/").split("/") if p]
    if lms in (None, MOODLE):
        for i, part in enumerate(parts):
            m = _MOODLE_PART.match(part)
            if not m:
                continue
            rest = [m["rest"]] if m["rest"] else []
            filename = "/".join(rest + parts[i + 1 :])
            if not filename:
                continue
            return Member(
                path,
                MOODLE,
                str(int(m["lms_id"])),
                m["name"],
                filename,
                plugin=m["plugin"],
            )
    if lms in (None, CANVAS) and parts:
        m = _CANVAS_NAME.match(parts[-1])
        if m:
            return Member(
                path,
                CANVAS,
                str(int(m["lms_id"])),
                m["name"],
                m["file"],
                late=bool(m["late"]),
                order=(int(m["file_id"]),),
            )
    return None


def detect(paths, lms: str | None = None) -> str | None:
    """Moodle or Canvas if most files of the zip are named in that LMS's layout."""
    if lms:
        return lms
    counts = {MOODLE: 0, CANVAS: 0}
    files = [p for p in paths if not p.endswith("/")]
    for p in files:
        m = parse_member(p)
        if m:
            counts[m.lms] += 1
    best = max(counts, key=counts.get)
    return best if files and counts[best] * 2 > len(files) else None


def zip_members(zip_path) -> list[tuple[zipfile.ZipInfo, str]]:
    """The files of the zip (no folders, no ``__MACOSX``/hidden files), with a readable name:
    zips written without the UTF-8 flag store names as cp437, which ``zipfile`` decodes as
    such; such a name that is valid UTF-8 is re-read as UTF-8 (Windows tools, older PHP)."""
    out = []
    with zipfile.ZipFile(zip_path) as z:
        for info in z.infolist():
            if info.is_dir():
                continue
            name = info.filename
            if not info.flag_bits & 0x800:
                try:
                    name = name.encode("cp437").decode("utf-8")
                except (UnicodeEncodeError, UnicodeDecodeError):
                    pass
            parts = name.split("/")
            if parts[0] == "__MACOSX" or parts[-1].startswith((".", "~")):
                continue
            out.append((info, unicodedata.normalize("NFC", name)))
    return out


# --------------------------------------------------------------------------- rosters


@dataclass
class Student:
    lms_id: str
    course_id: str
    name: str
    row: dict = field(default_factory=dict, repr=False)  # the roster row, every column


@dataclass
class Roster:
    """An LMS export: its rows as read (kept for the files written back) and its students."""

    lms: str
    path: str
    header: list[str]
    students: list[Student]
    id_column: str
    extra_rows: list[dict] = field(default_factory=list)  # Canvas: Points Possible, …

    def by_lms_id(self) -> dict[str, Student]:
        return {s.lms_id: s for s in self.students}


def _read_csv(path) -> tuple[list[str], list[dict]]:
    text = Path(path).read_bytes().decode("utf-8-sig")
    sample = text[:4096]
    try:
        dialect = csv.Sniffer().sniff(sample, delimiters=",;\t")
    except csv.Error:
        dialect = csv.excel
    reader = csv.reader(io.StringIO(text), dialect)
    rows = [r for r in reader if any(c.strip() for c in r)]
    if not rows:
        raise SystemExit(f"{path}: empty roster")
    header = [h.strip() for h in rows[0]]
    width = len(header)
    return header, [dict(zip(header, (r + [""] * width)[:width], strict=True)) for r in rows[1:]]


def course_id_from(value: str) -> str:
    """A course id (a folder name) from a roster value: an e-mail's local part; spaces,
    slashes and other separators become ``-``; letters of any script are kept."""
    value = unicodedata.normalize("NFC", value.strip())
    if re.fullmatch(r"[^@\s]+@[^@\s]+\.[^@\s]+", value):
        value = value.split("@")[0]
    value = re.sub(r"[^\w.@+-]+", "-", value).strip("-.")
    return value


def read_roster(path, lms: str | None = None, id_column: str | None = None) -> Roster:
    """Read a Moodle grading worksheet or a Canvas gradebook export (see the module doc)."""
    header, rows = _read_csv(path)
    found = None
    if "Identifier" in header:
        found = MOODLE
    elif {"Student", "ID"} <= set(header):
        found = CANVAS
    if found is None:
        raise SystemExit(
            f"{path}: not a Moodle grading worksheet (no 'Identifier' column) nor a Canvas "
            f"gradebook export (no 'Student' and 'ID' columns; the headers are read in English: "
            f"download it with English as the interface language); its columns: {', '.join(header)}"
        )
    if lms and lms != found:
        raise SystemExit(f"{path} is a {found} export, not {lms}")
    extra = []
    if found == MOODLE:
        students_rows = [r for r in rows if r["Identifier"].startswith(PARTICIPANT)]
        lms_ids = [str(int(r["Identifier"][len(PARTICIPANT) :])) for r in students_rows]
        names = [r.get("Full name", "") for r in students_rows]
        candidates = MOODLE_ID_COLUMNS
    else:
        students_rows = []
        for r in rows:
            if r["Student"].strip() == CANVAS_POINTS_ROW or not r["ID"].strip().isdigit():
                extra.append(r)  # Points Possible, Manual Posting, …
            else:
                students_rows.append(r)
        lms_ids = [str(int(r["ID"])) for r in students_rows]
        names = [r["Student"] for r in students_rows]
        candidates = CANVAS_ID_COLUMNS
    if id_column is None:
        id_column = next(
            (c for c in candidates if c in header and all(r[c].strip() for r in students_rows)),
            None,
        )
        if id_column is None:
            raise SystemExit(
                f"{path}: none of the columns {', '.join(candidates)} is filled for every "
                "student: choose the course id column with --id-column (ID_COLUMN=)"
            )
    elif id_column not in header:
        raise SystemExit(f"{path}: no column {id_column!r}; its columns: {', '.join(header)}")
    students = [
        Student(i, course_id_from(r[id_column]), n, r)
        for i, r, n in zip(lms_ids, students_rows, names, strict=True)
    ]
    problems = []
    seen: dict[str, Student] = {}
    for s in students:
        if not s.course_id:
            problems.append(f"{s.name} ({found} id {s.lms_id}) has no {id_column}")
        elif s.course_id in seen:
            o = seen[s.course_id]
            problems.append(
                f"{o.name} ({found} id {o.lms_id}) and {s.name} ({found} id {s.lms_id}) "
                f"both have the course id {s.course_id!r} (column {id_column})"
            )
        seen.setdefault(s.course_id, s)
    if problems:
        raise SystemExit(f"{path}:\n  " + "\n  ".join(problems) + "\nchoose --id-column")
    return Roster(found, str(path), header, students, id_column, extra)


# --------------------------------------------------------------------------- grades


@dataclass
class Grade:
    score: float
    max_score: float
    notebooks: dict[str, tuple[float, float]] = field(default_factory=dict)


def read_grades(cfg, assignment: str) -> dict[str, Grade]:
    """Per student, the assignment's score in the gradebook (nbgrader's scores, the whole
    class read at once by :func:`rotkit.classroom.records.read`)."""
    from . import course, records

    found = records.read(course.coursedir(cfg), assignment, grades=False, states=False)
    if found is None:  # never graded in this gradebook: no grades yet
        return {}
    return {
        sub.student: Grade(sub.score, sub.max_score, dict(sub.notebooks))
        for sub in found.submissions
    }


def feedback_comment(assignment: str, g: Grade) -> str:
    """The feedback comment sent with a grade: the points, per notebook when there are
    several, and where the details are."""
    text = f"Autograded {assignment}: {_score_text(g.score)}/{_score_text(g.max_score)} points"
    if len(g.notebooks) > 1:
        per = "; ".join(
            f"{n} {_score_text(s)}/{_score_text(m)}" for n, (s, m) in sorted(g.notebooks.items())
        )
        text += f" ({per})"
    return text + ". Each answer is explained in the feedback files."


def _score_text(x: float) -> str:
    return f"{x:.2f}".rstrip("0").rstrip(".")


def _scaled(g: Grade, lms_max: str) -> float:
    """The score on the LMS's scale when the LMS's maximum differs from nbgrader's."""
    try:
        top = float(lms_max.replace(",", "."))
    except ValueError:
        return g.score
    if top > 0 and g.max_score > 0 and abs(top - g.max_score) > 1e-9:
        return g.score * top / g.max_score
    return g.score


def _write_csv(to, header, rows) -> str:
    Path(to).parent.mkdir(parents=True, exist_ok=True)
    with open(to, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, quoting=csv.QUOTE_MINIMAL, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            w.writerow([r.get(h, "") for h in header])
    return str(to)


def moodle_worksheet(roster: Roster, assignment: str, grades: dict[str, Grade], to) -> dict:
    """Moodle's grading worksheet with ``Grade`` and ``Feedback comments`` filled in.

    Every row and column of the downloaded worksheet is kept (Moodle's importer reads
    ``Identifier``, ``Grade``, ``Last modified (grade)`` and the feedback columns by their
    headers). A grade is written with two decimals, on the worksheet's ``Maximum grade``
    if that differs from nbgrader's maximum. A student with no grade keeps an empty cell,
    which Moodle skips. Returns what was written and what was not.
    """
    if roster.lms != MOODLE:
        raise SystemExit(f"{roster.path} is not a Moodle grading worksheet")
    header = list(roster.header)
    if "Feedback comments" not in header:
        header.append("Feedback comments")
    rows, written, ungraded = [], [], []
    for s in roster.students:
        row = dict(s.row)
        g = grades.get(s.course_id)
        if g is None:
            ungraded.append(s.course_id)
        else:
            top = row.get("Maximum grade", row.get("Maximum Grade", ""))
            row["Grade"] = f"{_scaled(g, top):.2f}"
            row["Feedback comments"] = feedback_comment(assignment, g)
            written.append(s.course_id)
        rows.append(row)
    known = {s.course_id for s in roster.students}
    return {
        "path": _write_csv(to, header, rows),
        "written": written,
        "ungraded": ungraded,
        "not_in_roster": sorted(set(grades) - known),
    }


def _canvas_title(column: str) -> tuple[str, str | None]:
    m = re.fullmatch(r"(?P<title>.*?)\s*\((?P<id>\d+)\)", column)
    return (m["title"], m["id"]) if m else (column, None)


def _norm(text: str) -> str:
    return re.sub(r"[\W_]+", "", unicodedata.normalize("NFKD", text).casefold())


def canvas_column(roster: Roster, assignment: str) -> str:
    """The Canvas gradebook column of an nbgrader assignment: the ``<title> (<id>)`` column
    whose title is the assignment's name (case, spaces and punctuation aside); otherwise a
    new column named after the assignment (Canvas offers to create the assignment)."""
    matches = [
        h
        for h in roster.header
        if _canvas_title(h)[1] and _norm(_canvas_title(h)[0]) == _norm(assignment)
    ]
    if len(matches) > 1:
        raise SystemExit(f"{roster.path}: several columns for {assignment}: {matches}")
    return matches[0] if matches else assignment


def canvas_csv(roster: Roster, grades_by_assignment: dict[str, dict[str, Grade]], to) -> dict:
    """Canvas's gradebook import CSV: the student columns of the export, one column per
    assignment (its ``<title> (<id>)`` header), the ``Points Possible`` row, one row per
    student of the roster; a student without a grade keeps an empty cell."""
    if roster.lms != CANVAS:
        raise SystemExit(f"{roster.path} is not a Canvas gradebook export")
    student_cols = [c for c in CANVAS_STUDENT_COLUMNS if c in roster.header]
    columns = {a: canvas_column(roster, a) for a in grades_by_assignment}
    header = student_cols + list(columns.values())
    points_row = next(
        (r for r in roster.extra_rows if r["Student"].strip() == CANVAS_POINTS_ROW), {}
    )
    points = {"Student": "    " + CANVAS_POINTS_ROW}
    for a, col in columns.items():
        maxes = {g.max_score for g in grades_by_assignment[a].values()}
        points[col] = points_row.get(col) or (_score_text(max(maxes)) if maxes else "")
    rows, ungraded = [points], []
    for s in roster.students:
        out = {c: s.row[c] for c in student_cols}
        for a, col in columns.items():
            g = grades_by_assignment[a].get(s.course_id)
            if g is None:
                ungraded.append((s.course_id, a))
            else:
                out[col] = _score_text(round(_scaled(g, points[col]), 2))
        rows.append(out)
    known = {s.course_id for s in roster.students}
    missing = sorted({st for gs in grades_by_assignment.values() for st in gs} - known)
    return {
        "path": _write_csv(to, header, rows),
        "columns": columns,
        "ungraded": ungraded,
        "not_in_roster": missing,
    }


# --------------------------------------------------------------------------- feedback zip


def moodle_prefix(name: str, lms_id: str) -> str:
    """``<full name>_<participant number>`` as Moodle's download names it (``_`` in the name
    becomes a space; characters ``clean_filename`` refuses are dropped)."""
    name = re.sub(r'[\\/:*?"<>|\x00-\x1f]', "", name.replace("_", " ")).strip()
    return f"{name}_{lms_id}"


def moodle_feedback_zip(roster: Roster, feedback_dir, to) -> dict:
    """A zip of every student's feedback files for "Upload multiple feedback files in a
    zip": ``<full name>_<participant number>_assignsubmission_file_/<notebook>.html``, the
    download's own folder layout (read back by Moodle ≥ 3.1, trailing ``_`` included, which
    the importer of every version accepts). ``feedback_dir`` is
    ``feedback/<student>/<assignment>/`` with ``<student>`` left as ``{student}``."""
    if roster.lms != MOODLE:
        raise SystemExit(f"{roster.path} is not a Moodle grading worksheet")
    added, missing = [], []
    Path(to).parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(to, "w", zipfile.ZIP_DEFLATED) as z:
        for s in roster.students:
            folder = Path(str(feedback_dir).format(student=s.course_id))
            files = sorted(folder.glob("*.html")) if folder.is_dir() else []
            if not files:
                missing.append(s.course_id)
            for f in files:
                arc = f"{moodle_prefix(s.name, s.lms_id)}_assignsubmission_file_/{f.name}"
                z.write(f, arc)
                added.append(arc)
    return {"path": str(to), "files": added, "no_feedback": missing}
