"""``python -m rotkit.classroom {release,grade,collect,export}``: the instructor's commands.

Run from the course folder (or pass ``--root``). ``--db-url`` (or ``ROTKIT_DB_URL``) points the
gradebook at PostgreSQL; the default is nbgrader's SQLite ``gradebook.db`` in the course.
"""

from __future__ import annotations

import argparse
import sys

from . import collect, course, pipeline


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
    g.add_argument("-j", "--workers", type=int, default=0, help="parallel kernels (0: cores)")
    g.add_argument("--force", action="store_true", help="regrade unchanged submissions too")
    g.add_argument("--no-isolation", action="store_true", help="run kernels as yourself")
    g.add_argument("--to", default=None, help="grades CSV (default: <root>/grades.csv)")
    g.add_argument("--quiet", action="store_true", help="no progress lines")

    c = sub.add_parser("collect", help="unpack an LMS zip into submitted/<student>/<assignment>/")
    c.add_argument("zip")
    c.add_argument("assignment", nargs="?", default=None)
    c.add_argument("--regexp", default=None, help="named regexp of the file names")

    e = sub.add_parser("export", help="grades.csv from the gradebook (nbgrader's columns)")
    e.add_argument("--to", default=None)

    args = p.parse_args(argv)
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
        done = collect.collect(cfg, args.zip, args.assignment, args.regexp)
        for student, path in done:
            print(f"{student}: {path}")
        print(f"{len(done)} submissions collected")
        return 0
    if args.cmd == "export":
        opts = pipeline.Options(root=args.root, db_url=args.db_url)
        w = pipeline.Writer(opts)
        print(w.export(args.to or str(w.root / "grades.csv")))
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
