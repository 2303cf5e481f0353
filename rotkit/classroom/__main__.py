"""``python -m rotkit.classroom {release,grade,collect,export,feedback-zip,report,regrade-diff}``:
the instructor's commands.

Run from the course folder (or pass ``--root``). ``--db-url`` (or ``ROTKIT_DB_URL``) points the
gradebook at PostgreSQL; the default is nbgrader's SQLite ``gradebook.db`` in the course.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from . import collect, course, lms, pipeline, regrade, report, student_dist


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m rotkit.classroom", description=__doc__)
    p.add_argument("--root", default=".", help="the course folder (default: .)")
    p.add_argument("--db-url", default=None, help="gradebook URL (default: sqlite in the course)")
    sub = p.add_subparsers(dest="cmd", required=True)

    r = sub.add_parser("release", help="nbgrader generate_assignment for every assignment")
    r.add_argument("assignments", nargs="*")

    g = sub.add_parser("grade", help="autograde, feedback, grades.csv and a summary")
    g.add_argument("assignments", nargs="*")
    g.add_argument("--student", action="append", default=[], help="only this student")
    g.add_argument(
        "-j", "--workers", type=int, default=0, help="parallel kernels (0: one more than the cores)"
    )
    g.add_argument("--force", action="store_true", help="regrade unchanged submissions too")
    g.add_argument("--no-isolation", action="store_true", help="run kernels as yourself")
    g.add_argument("--to", default=None, help="grades CSV (default: <root>/grades.csv)")
    g.add_argument("--quiet", action="store_true", help="no progress lines")
    g.add_argument(
        "--no-canary",
        action="store_true",
        help="do not grade the solutions first (for the tests' speed only: never for a real run)",
    )
    g.add_argument(
        "--scheduler", default=None, help="a Dask scheduler (tcp://host:8786): its workers grade"
    )

    c = sub.add_parser("collect", help="unpack an LMS zip into submitted/<student>/<assignment>/")
    c.add_argument("zip")
    c.add_argument("assignment", nargs="?", default=None)
    c.add_argument("--regexp", default=None, help="named regexp of the file names")
    c.add_argument("--roster", default=None, help=ROSTER_HELP)
    c.add_argument(
        "--lms", choices=lms.LMS_NAMES, default=None, help="the zip's LMS (default: guessed)"
    )
    c.add_argument("--id-column", default=None, help=ID_HELP)

    e = sub.add_parser("export", help="grades.csv from the gradebook (nbgrader's columns)")
    e.add_argument("--to", default=None)
    e.add_argument(
        "--lms",
        choices=lms.LMS_NAMES,
        default=None,
        help="moodle: the grading worksheet to upload; canvas: the gradebook import CSV",
    )
    e.add_argument("--roster", default=None, help=ROSTER_HELP)
    e.add_argument("--id-column", default=None, help=ID_HELP)
    e.add_argument("assignments", nargs="*", help="moodle: the worksheet's assignment")

    f = sub.add_parser("feedback-zip", help="feedback files as a zip for Moodle's bulk upload")
    f.add_argument("assignment", nargs="?", default=None)
    f.add_argument("--roster", required=True, help=ROSTER_HELP)
    f.add_argument("--id-column", default=None, help=ID_HELP)
    f.add_argument("--to", default=None)

    rp = sub.add_parser("report", help="what the class got wrong: reports/<assignment>.html")
    rp.add_argument("assignments", nargs="*")
    rp.add_argument("--to", default=None, help="the folder (default: <root>/reports)")

    rd = sub.add_parser(
        "regrade-diff",
        help="what a regrade would change: the graded answers judged again, "
        "reports/regrade-diff.csv; nothing changed",
    )
    rd.add_argument("assignments", nargs="*")
    rd.add_argument("--to", default=None, help="the CSV (default: <root>/reports/regrade-diff.csv)")

    sd = sub.add_parser(
        "student-dist", help="dist/student/: the key-less wheel and the release with its record"
    )
    sd.add_argument("assignments", nargs="*")
    sd.add_argument("--roster", required=True, help=ROSTER_HELP + ", or a plain CSV with 'id'")
    sd.add_argument("--id-column", default=None, help=ID_HELP)
    sd.add_argument("--to", default=None, help="the folder (default: <root>/dist/student)")
    sd.add_argument("--pool", type=int, default=None, help="practice draws per exercise")
    sd.add_argument("-j", "--workers", type=int, default=0, help="processes (0: one per core)")

    args = p.parse_args(argv)
    if args.cmd == "regrade-diff":
        cfg = course.load_config(args.root, args.db_url)
        print(regrade.format_summary(regrade.diff(cfg, args.assignments or None, args.to)))
        return 0
    if args.cmd == "student-dist":
        cfg = course.load_config(args.root, args.db_url)
        done = student_dist.student_dist(
            cfg,
            args.roster,
            id_column=args.id_column,
            assignments=args.assignments,
            to=args.to,
            pool_size=args.pool,
            workers=args.workers or os.cpu_count() or 1,
        )
        for a, where in done["assignments"].items():
            print(f"{a}: {where['folder']} (numbers frozen in {where['frozen']})")
        print(f"{done['students']} students; the wheel: {done['wheel']}")
        return 0
    if args.cmd == "release":
        cfg = course.load_config(args.root, args.db_url)
        for a in course.release(cfg, args.assignments or None):
            print(f"released {a}")
        return 0
    if args.cmd == "grade":
        opts = pipeline.Options(
            root=args.root,
            db_url=args.db_url,
            workers=args.workers,
            force=args.force,
            isolate=not args.no_isolation,
            assignments=args.assignments,
            students=args.student,
            export_to=args.to,
            progress=not args.quiet,
            canary=not args.no_canary,
            scheduler=args.scheduler,
        )
        result = pipeline.grade(opts)
        print(pipeline.format_summary(result["summary"]))
        print(
            f"{result['graded']} graded, {result['skipped']} unchanged, "
            f"{len(result['errors'])} errors in {result['seconds']:.1f} s "
            f"({result['workers']} workers); grades: {result['grades_csv']}"
        )
        return 1 if result["errors"] else 0
    if args.cmd == "collect":
        cfg = course.load_config(args.root, args.db_url)
        done = collect.collect(
            cfg, args.zip, args.assignment, args.regexp, args.roster, args.lms, args.id_column
        )
        for student, path in done:
            print(f"{student}: {path}")
        for note in done.notes:
            print(f"note: {note}")
        for problem in done.problems:
            print(f"NOT COLLECTED: {problem}")
        print(
            f"{len(done)} files collected for {len({s for s, _ in done})} students"
            + (
                f"; {len(done.problems)} files not collected (listed above)"
                if done.problems
                else ""
            )
        )
        return 1 if done.problems else 0
    if args.cmd == "export":
        if args.lms:
            return _export_lms(args)
        opts = pipeline.Options(root=args.root, db_url=args.db_url)
        w = pipeline.Writer(opts)
        print(w.export(args.to or str(w.root / "grades.csv")))
        return 0
    if args.cmd == "feedback-zip":
        cfg = course.load_config(args.root, args.db_url)
        cd = course.coursedir(cfg)
        a = collect.pick_assignment(cd, args.assignment, args.roster)
        roster = lms.read_roster(args.roster, lms.MOODLE, args.id_column)
        folder = cd.format_path(cd.feedback_directory, "{student}", a)
        to = args.to or str(Path(cd.root) / f"moodle-feedback-{a}.zip")
        r = lms.moodle_feedback_zip(roster, folder, to)
        for s in r["no_feedback"]:
            print(f"note: {s}: no feedback files for {a}")
        print(f"{len(r['files'])} feedback files: {r['path']}")
        return 0
    if args.cmd == "report":
        cfg = course.load_config(args.root, args.db_url)
        done = report.report(cfg, args.assignments or None, args.to)
        for a, page, table in done:
            print(f"{a}: {page} (and {table.name}, {report.items_csv(page.parent, a).name})")
        if not done:
            print("no graded submissions: nothing to report (run make grade first)")
        return 0
    return 2


ROSTER_HELP = (
    "the LMS's roster export: Moodle's grading worksheet of the assignment, or Canvas's "
    "gradebook export; students are matched by their LMS id"
)
ID_HELP = (
    "the roster column that gives the course's student id (default: Moodle 'ID number', "
    "'Username', 'Email address'; Canvas 'SIS Login ID', 'SIS User ID', 'ID')"
)


def _export_lms(args) -> int:
    if not args.roster:
        raise SystemExit(f"--lms {args.lms} needs --roster (ROSTER=): the LMS's own export")
    cfg = course.load_config(args.root, args.db_url)
    cd = course.coursedir(cfg)
    roster = lms.read_roster(args.roster, args.lms, args.id_column)
    if args.lms == lms.MOODLE:
        if len(args.assignments) > 1:
            raise SystemExit("a Moodle worksheet belongs to one assignment: name one")
        a = collect.pick_assignment(cd, (args.assignments or [None])[0], args.roster)
        to = args.to or str(Path(cd.root) / f"moodle-grades-{a}.csv")
        r = lms.moodle_worksheet(roster, a, lms.read_grades(cfg, a), to)
        graded = len(r["written"])
    else:
        # by default the assignments graded so far: one not yet submitted gets no column
        # (Canvas would offer to create it as a new assignment)
        grades = {
            a: lms.read_grades(cfg, a) for a in args.assignments or course.source_assignments(cd)
        }
        names = args.assignments or [a for a, g in grades.items() if g]
        to = args.to or str(Path(cd.root) / "canvas-grades.csv")
        r = lms.canvas_csv(roster, {a: grades[a] for a in names}, to)
        for a, col in r["columns"].items():
            print(f"{a} → Canvas column {col!r}")
        graded = len(roster.students) * len(names) - len(r["ungraded"])
    for s in r["ungraded"]:
        print(f"note: no grade for {s if isinstance(s, str) else ' in '.join(s)}: left empty")
    for s in r["not_in_roster"]:
        print(f"NOT EXPORTED: {s} is graded but not in the roster {args.roster}")
    print(f"{graded} grades written: {r['path']}")
    return 1 if r["not_in_roster"] else 0


if __name__ == "__main__":
    sys.exit(main())
