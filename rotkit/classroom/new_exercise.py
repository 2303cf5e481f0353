"""``make new-exercise ASSIGNMENT=… NOTEBOOK=… ID=…``: the stub of one exercise, ready to fill in.

Writes, for a new scenario named after the exercise id,

- ``rotkit/grading/catalog/<assignment>/<module>.py``: the public part (the Scenario with the
  lecture's numbers and a draw, the Exercise with its notebook, points, title, statement and
  tools rule), its name added to the package's ``SCENARIOS``;
- ``rotkit/grading/catalog/<assignment>/<module>_key.py``: the key (expected answer, known
  mistakes), which raises ``NotImplementedError`` until it is written;
- the six cells of the exercise at the end of ``solutions/<assignment>/<notebook>.ipynb``: the
  prompt, the statement, the answer cell (an nbgrader solution region), the self-check, the
  graded cell (its points are the catalog's, written again by ``make release``) and the
  practice cell.

Nothing existing is overwritten: an id, a module or a cell id already taken is refused. The
steps that follow are in ``solutions/README.md`` ("Adding an exercise").
"""

from __future__ import annotations

import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
_ID = re.compile(r"ex_[a-z0-9_]+")

PUBLIC = '''"""TITLE (NOTEBOOK).

What the exercise asks, in a sentence or two; which understanding it names.
"""

from __future__ import annotations

from math import pi

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.ASSIGNMENT import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import ROTATION_LIBRARIES, Tools

# The lecture's numbers (the worked example), and a student's own: ONE candidate per call,
# the core draws again until every answer and known mistake stays apart.
SCENARIO = Scenario(
    "ID",
    {"alpha": pi / 3},
    lambda rng: {"alpha": variants.angle(rng, 20, 160)},
    # the variant families, for make report's item statistics: a few categories
    families=lambda p: {"alpha": sc.angle_band(p["alpha"])},
)

ID = register(
    Exercise(
        id="ID",
        kind="matrix",
        title=N_("TITLE"),
        notebook="NOTEBOOK",
        scenario=SCENARIO,
        statement=lambda alpha: _("the rotation by {angle} about $x$. Give `answer`.").format(
            angle=deg(alpha)
        ),
        tools=Tools(
            ROTATION_LIBRARIES,
            N_("This exercise asks for … written by you: not …, which does it for you."),
        ),
        points=1,
    )
)
'''

KEY = '''"""The key of ID (:mod:`.MODULE`): the expected answer and the known
mistakes."""

from __future__ import annotations

from rotkit.grading.catalog.ASSIGNMENT.MODULE import ID
from rotkit.grading.exercises import answer_key


def _expected(alpha):
    raise NotImplementedError("ID: write the expected answer")


# Known mistakes, if the kind's own diagnosis does not name them: a function returning
# [Mistake(the wrong answer, "wrong_order", N_("What the student is told.")), …] (Mistake
# from rotkit.grading.exercises, N_ from rotkit.grading.i18n), given as mistakes=…; or, for a
# matrix or quaternion, factors=lambda …: [(axis, angle), …] instead of expected=.
answer_key(ID, expected=_expected)
'''


def _cell(kind: str, cell_id: str, source: str, nbgrader: dict | None = None, tags=()) -> dict:
    cell = {"cell_type": kind, "id": cell_id, "metadata": {}, "source": []}
    if tags:
        cell["metadata"]["tags"] = list(tags)
    if nbgrader is not None:
        cell["metadata"]["nbgrader"] = {**nbgrader, "grade_id": cell_id, "schema_version": 3}
    if kind == "code":
        cell["execution_count"] = None
        cell["outputs"] = []
    cell["source"] = source.splitlines(keepends=True)
    return cell


def cells(exercise_id: str, title: str, points: int = 1) -> list[dict]:
    """The six cells of one exercise, with their nbgrader metadata."""
    stem = exercise_id.removeprefix("ex_").replace("_", "-")
    worth = f"{points} point" + ("" if points == 1 else "s")
    return [
        _cell("markdown", f"{stem}-prompt", f"### Exercise — {title}\n\nWhat to do."),
        _cell("code", f"{stem}-statement", f'statement("{exercise_id}")'),
        _cell(
            "code",
            f"{stem}-answer",
            f'p = params("{exercise_id}")\nanswer = None  # your answer\n'
            "### BEGIN SOLUTION\nanswer = ...\n### END SOLUTION",
            {"grade": False, "solution": True, "locked": False},
        ),
        _cell("code", f"{stem}-check", f'check("{exercise_id}", answer)'),
        _cell(
            "code",
            f"{stem}-grade",
            f'# {worth}: the same check as above, graded\ngrade("{exercise_id}", answer)',
            {"grade": True, "solution": False, "locked": True, "points": points},
            tags=["raises-exception"],  # Run All goes on past it (it fails until answered)
        ),
        _cell(
            "code", f"{stem}-practice", f'practice("{exercise_id}")  # fresh numbers, not graded'
        ),
    ]


def _add_to_scenarios(init: Path, module: str) -> None:
    text = init.read_text()
    match = re.search(r"SCENARIOS = \((.*?)\n\)", text, re.S)
    if match is None:
        raise ValueError(f"{init}: no SCENARIOS = (…) tuple to add {module!r} to")
    text = text[: match.end() - 2] + f'\n    "{module}",' + text[match.end() - 2 :]
    init.write_text(text)


def new_exercise(assignment: str, notebook: str, exercise_id: str, title: str = "",
                 root: Path = ROOT) -> list[Path]:  # fmt: skip
    """Write the stub of ``exercise_id`` (see the module docstring); returns the files
    written. ValueError, saying what, if anything it would write already exists."""
    if not _ID.fullmatch(exercise_id):
        raise ValueError(
            f"ID: expected ex_ then lower-case letters, digits, _; got {exercise_id!r}"
        )
    package = root / "rotkit" / "grading" / "catalog" / assignment
    nb_path = root / "solutions" / assignment / f"{notebook}.ipynb"
    if not (package / "__init__.py").exists():
        raise ValueError(f"ASSIGNMENT: no catalog package {package.relative_to(root)}")
    if not nb_path.exists():
        known = sorted(p.stem for p in nb_path.parent.glob("*.ipynb"))
        raise ValueError(f"NOTEBOOK: expected one of {known}, got {notebook!r}")
    module = exercise_id.removeprefix("ex_")
    public, key = package / f"{module}.py", package / f"{module}_key.py"
    nb = json.loads(nb_path.read_text(encoding="utf-8"))
    new_cells = cells(exercise_id, title or exercise_id)
    taken = {c.get("id") for c in nb["cells"]} & {c["id"] for c in new_cells}
    grep = re.compile(rf'id="{exercise_id}"')
    if any(grep.search(p.read_text()) for p in package.rglob("*.py")):
        raise ValueError(f"ID: {exercise_id!r} is already an exercise of {assignment}")
    for path in (public, key):
        if path.exists():
            raise ValueError(f"{path.relative_to(root)} exists already")
    if taken:
        raise ValueError(f"{nb_path.relative_to(root)} has cells {sorted(taken)} already")
    fill = {"ASSIGNMENT": assignment, "NOTEBOOK": notebook, "MODULE": module}
    text_public, text_key = PUBLIC, KEY
    for word, value in [*fill.items(), ("TITLE", title or exercise_id), ("ID", exercise_id)]:
        text_public, text_key = text_public.replace(word, value), text_key.replace(word, value)
    public.write_text(text_public)
    key.write_text(text_key)
    _add_to_scenarios(package / "__init__.py", module)
    nb["cells"].extend(new_cells)
    nb_path.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    return [public, key, package / "__init__.py", nb_path]


def main(argv=None) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="make new-exercise", description=__doc__.split("\n")[0])
    parser.add_argument("assignment", help="e.g. quaternions")
    parser.add_argument("notebook", help="the notebook's name without .ipynb")
    parser.add_argument("id", help="the exercise id, ex_…")
    parser.add_argument("--title", default="", help="the exercise's title")
    args = parser.parse_args(argv)
    try:
        written = new_exercise(args.assignment, args.notebook, args.id, args.title)
    except ValueError as error:
        parser.error(str(error))
    for path in written:
        print(f"wrote {path.relative_to(ROOT)}")
    print("next: solutions/README.md, 'Adding an exercise'")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
