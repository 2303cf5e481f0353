"""The points of the solution notebooks, made from the catalog (``make release``).

An exercise's points are written once, in its scenario module (``Exercise.points``). Before
nbgrader generates the release, :func:`sync_points` writes them into the source notebooks
of ``solutions/<assignment>/``: the graded cell's nbgrader metadata (``points``, what the
gradebook records), its first line ``# N points`` (whatever follows on that line is kept),
and the notebook's paragraph
"This notebook: k exercises, **N points** (of the T of the assignment `a`)." at the end of
its first Markdown cell. A notebook already in agreement is left byte for byte as it is;
one that is not is rewritten as it was read (JSON, one-space indent, keys in their order), so
the diff shows only the points.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from rotkit.grading import catalog

_GRADE = re.compile(r'\bgrade\(\s*"([^"]+)"')
_COMMENT = re.compile(r"^# [\d.]+ points?\b")
_PARAGRAPH = re.compile(
    r"\n*This notebook: \d+ exercises?, \*\*[\d.]+ points?\*\* "
    r"\(of the [\d.]+ of the assignment `[^`]+`\)\.\s*$"
)


def _points(value: float) -> str:
    return f"{value:g} point" + ("" if value == 1 else "s")


def paragraph(assignment: str, notebook: str) -> str:
    """The notebook's line on its points, from the catalog."""
    ids = [i for i in catalog.assignment_ids(assignment) if catalog.get(i).notebook == notebook]
    mine = sum(catalog.get(i).points for i in ids)
    exercises = f"{len(ids)} exercise" + ("" if len(ids) == 1 else "s")
    return (
        f"This notebook: {exercises}, **{_points(mine)}** (of the "
        f"{catalog.total(assignment):g} of the assignment `{assignment}`)."
    )


def _text(cell) -> str:
    source = cell.get("source", "")
    return "".join(source) if isinstance(source, list) else source


def _set_text(cell, text: str) -> None:
    cell["source"] = text.splitlines(keepends=True)


def _graded_id(cell) -> str | None:
    meta = cell.get("metadata", {}).get("nbgrader", {})
    if cell.get("cell_type") != "code" or not meta.get("grade") or meta.get("solution"):
        return None
    found = set(_GRADE.findall(_text(cell)))
    if len(found) != 1:
        raise ValueError(
            f'graded cell {cell.get("id")!r}: expected one grade("id", …) call, found {found}'
        )
    return found.pop()


def sync_notebook(nb: dict, assignment: str, notebook: str) -> None:
    """Write the catalog's points into one notebook (JSON data, changed in place)."""
    for cell in nb["cells"]:
        exercise_id = _graded_id(cell)
        if exercise_id is None:
            continue
        points = catalog.get(exercise_id).points
        cell["metadata"]["nbgrader"]["points"] = int(points) if points == int(points) else points
        lines = _text(cell).split("\n")
        comment = f"# {_points(points)}"
        if lines and _COMMENT.match(lines[0]):
            lines[0] = _COMMENT.sub(comment, lines[0])
        else:
            lines.insert(0, comment)
        _set_text(cell, "\n".join(lines))
    intro = next(c for c in nb["cells"] if c.get("cell_type") == "markdown")
    text = _PARAGRAPH.sub("", _text(intro).rstrip())
    _set_text(intro, f"{text}\n\n{paragraph(assignment, notebook)}")


def sync_points(source: Path, assignment: str) -> list[Path]:
    """:func:`sync_notebook` over ``source/<assignment>/*.ipynb`` (an assignment of the
    catalog; others are left alone); returns the notebooks rewritten."""
    if assignment not in catalog.MODULES:
        return []
    unplaced = [i for i in catalog.assignment_ids(assignment) if not catalog.get(i).notebook]
    if unplaced:
        raise ValueError(f"{assignment}: exercises without a notebook= in the catalog: {unplaced}")
    changed = []
    for path in sorted(Path(source, assignment).glob("*.ipynb")):
        before = path.read_text(encoding="utf-8")
        nb = json.loads(before)
        sync_notebook(nb, assignment, path.stem)
        after = json.dumps(nb, indent=1, ensure_ascii=False) + "\n"
        if after != before:
            path.write_text(after, encoding="utf-8")
            changed.append(path)
    return changed
