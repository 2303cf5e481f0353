"""Which notebooks the browser test opens, and what it types into them.

For each assignment (a folder of ``solutions/``): the first solution notebook that has a
slider, and a released notebook with a self-check it can answer wrongly on purpose: the
same notebook if it has one, else the first that does. The wrong answer is the expected
answer inverted (the transposed matrix, the conjugate quaternion), written out as numbers
the way a student who copies digits types them; the self-check must then refuse it and say
why in words (digits typed in: the grader reads how an answer is made). The student first
types their id (:data:`STUDENT`) into the identity cell, so the exercises show their own
numbers, and the wrong answer is computed from that student's variant.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOLUTIONS = ROOT / "solutions"
RELEASE = ROOT / "notebooks"

SLIDER = re.compile(r"\w*slider\(|ipywidgets|\binteract(ive)?\(", re.IGNORECASE)
CHECK = re.compile(r"""\bcheck\(\s*["'](\w+)["']\s*,\s*([A-Za-z_]\w*)\s*\)""")
# What the inverted answer must be called by the self-check (rotkit.grading's code).
WRONG_CODE = "forbidden"
#: The id the browser's student types into the identity cell (the course's form: 6 digits).
STUDENT = "271828"
IDENTITY = re.compile(r"^me\(STUDENT_ID", re.M)


@dataclass(frozen=True)
class WrongAnswer:
    exercise: str
    answer_cell: int  # the cell the student types into
    check_cell: int  # the self-check cell after it
    text: str  # what is typed
    code: str  # the diagnosis expected, one of rotkit.grading.CODES
    words: str  # a word the diagnosis must contain


def assignments() -> list[str]:
    if not SOLUTIONS.is_dir():
        return []
    return sorted(p.name for p in SOLUTIONS.iterdir() if p.is_dir() and any(p.glob("*.ipynb")))


def _read(path: Path):
    import nbformat  # here, not at collection: it takes seconds to import

    return nbformat.read(path, as_version=4)


def nbgrader(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def graded_cells(nb) -> set[int]:
    return {
        i
        for i, c in enumerate(nb.cells)
        if c.cell_type == "code" and nbgrader(c).get("grade") and not nbgrader(c).get("solution")
    }


def has_slider(nb) -> bool:
    return any(c.cell_type == "code" and SLIDER.search(c.source) for c in nb.cells)


def _numbers(values) -> str:
    def fmt(x: float) -> str:
        x = 0.0 if abs(x) < 1e-12 else float(x)
        return repr(round(x, 12))

    if values.ndim == 1:
        return "[" + ", ".join(fmt(x) for x in values) + "]"
    return "[" + ", ".join(_numbers(row) for row in values) + "]"


def _typed(values) -> str:
    """Numbers as a student types them: a matrix one row a line (short lines, so the
    editor does not scroll sideways in the screenshot)."""
    if values.ndim == 1:
        return _numbers(values)
    return "[\n" + "".join(f"    {_numbers(row)},\n" for row in values) + "]"


def _variant(exercise) -> dict:
    """The parameters of :data:`STUDENT`'s variant, under the course's salt."""
    from rotkit.grading.identity import course_settings

    return exercise.params_for(STUDENT, course_settings(ROOT).get("salt", "rotkit"))


def identity_cell(nb) -> int | None:
    """The index of the cell where the student types their id (``me(STUDENT_ID…)``)."""
    return next(
        (i for i, c in enumerate(nb.cells) if c.cell_type == "code" and IDENTITY.search(c.source)),
        None,
    )


def wrong_answers(nb) -> list[WrongAnswer]:
    """The self-checks of ``nb`` that can be answered with an inverted matrix/quaternion."""
    import numpy as np

    from rotkit.grading import get

    found = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code" or i in graded_cells(nb):
            continue
        match = CHECK.search(cell.source)
        if not match:
            continue
        exercise_id, name = match.groups()
        try:
            exercise = get(exercise_id)
        except KeyError:
            continue
        if exercise.kind not in ("matrix", "quaternion"):
            continue
        answer = next(
            (
                j
                for j in range(i - 1, -1, -1)
                if nb.cells[j].cell_type == "code"
                and nbgrader(nb.cells[j]).get("solution")
                and re.search(rf"^\s*{name}\s*=", nb.cells[j].source, re.M)
            ),
            None,
        )
        if answer is None:
            continue
        expected = np.asarray(exercise.expected_for(_variant(exercise)), dtype=float)
        if exercise.kind == "matrix":
            wrong, what = expected.T, "the transposed matrix"
        else:
            wrong, what = expected * np.array([1.0, -1.0, -1.0, -1.0]), "the conjugate"
        found.append(
            WrongAnswer(
                exercise=exercise_id,
                answer_cell=answer,
                check_cell=i,
                text=f"# {what}, on purpose:\n{name} = {_typed(wrong)}",
                code=WRONG_CODE,
                words="compute it in the cell",
            )
        )
    return found


@dataclass(frozen=True)
class Pick:
    assignment: str
    solution: Path  # relative to the course root (ROOT or a copy of it)
    release: Path | None
    solution_has_slider: bool
    wrong: WrongAnswer | None
    graded: frozenset[int]  # graded cells of the release


def pick(assignment: str, root: Path = ROOT) -> Pick:
    solutions = sorted((root / "solutions" / assignment).glob("*.ipynb"))
    with_slider = [p for p in solutions if has_slider(_read(p))]
    solution = (with_slider or solutions)[0]
    releases = sorted((root / "notebooks" / assignment).glob("*.ipynb"))
    twin = root / "notebooks" / assignment / solution.name
    ordered = ([twin] if twin in releases else []) + [p for p in releases if p != twin]
    release, wrong, graded = None, None, frozenset()
    for path in ordered:
        nb = _read(path)
        answers = wrong_answers(nb)
        if answers:
            release, wrong, graded = path, answers[0], frozenset(graded_cells(nb))
            break
    if release is None and ordered:
        release = ordered[0]
        graded = frozenset(graded_cells(_read(release)))
    return Pick(
        assignment=assignment,
        solution=solution.relative_to(root),
        release=release.relative_to(root) if release else None,
        solution_has_slider=bool(with_slider),
        wrong=wrong,
        graded=graded,
    )
