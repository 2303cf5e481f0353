"""Helpers of the notebook tests: find, execute and inspect the course's notebooks."""

from __future__ import annotations

import os
import time
from contextlib import contextmanager
from pathlib import Path

import nbformat
from nbclient import NotebookClient

from rotkit.classroom._kernel_client import SteadyKernelClient

ROOT = Path(__file__).resolve().parent.parent
SOLUTIONS = ROOT / "solutions"
RELEASE = ROOT / "notebooks"
CELL_TIMEOUT = 120


def notebooks(folder: Path) -> list[Path]:
    return sorted(folder.glob("*/*.ipynb"))


def nbgrader_meta(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def is_graded_test(cell) -> bool:
    meta = nbgrader_meta(cell)
    return cell.cell_type == "code" and meta.get("grade", False) and not meta.get("solution", False)


@contextmanager
def student_env(student: str | None):
    """ROTKIT_STUDENT set to ``student`` (unset for None) for the kernels started inside."""
    saved = os.environ.pop("ROTKIT_STUDENT", None)
    if student is not None:
        os.environ["ROTKIT_STUDENT"] = student
    try:
        yield
    finally:
        os.environ.pop("ROTKIT_STUDENT", None)
        if saved is not None:
            os.environ["ROTKIT_STUDENT"] = saved


#: The student the notebook tests run as unless they say otherwise (any id: a test of many
#: ids is in tests/test_variants_notebooks.py).
DEFAULT_STUDENT = "100001"


class _Client(SteadyKernelClient, NotebookClient):
    """nbclient without its widget stall (a slider cell idling for the whole cell timeout)."""


def execute(path: Path, allow_errors: bool = False, student: str | None = DEFAULT_STUDENT):
    """Run a notebook top to bottom in its own folder, as ``student`` (the grader's way of
    saying whose variant: ``ROTKIT_STUDENT``); returns (notebook, seconds)."""
    nb = nbformat.read(path, as_version=4)
    client = _Client(
        nb,
        timeout=CELL_TIMEOUT,
        kernel_name="python3",
        allow_errors=allow_errors,
        resources={"metadata": {"path": str(path.parent)}},
    )
    start = time.perf_counter()
    with student_env(student):
        client.execute()
    return nb, time.perf_counter() - start


def errors(cell) -> list[dict]:
    return [o for o in cell.get("outputs", []) if o.get("output_type") == "error"]


def text_of(cell) -> str:
    """Everything a cell showed, as plain text (streams, text/plain and text/html)."""
    parts = []
    for out in cell.get("outputs", []):
        if "text" in out:
            parts.append(out["text"])
        for mime in ("text/plain", "text/html"):
            if mime in out.get("data", {}):
                parts.append(out["data"][mime])
    return "\n".join(parts)


def solution_function_source(exercise_id: str) -> tuple[str, str]:
    """``(name, code)`` of the function the solution notebook writes for a function exercise:
    the cell that defines the name its ``check("<id>", name)`` cell passes."""
    import re

    for path in sorted(SOLUTIONS.glob("*/*.ipynb")):
        cells = [c.source for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]
        for src in cells:
            found = re.search(rf'check\("{exercise_id}", (\w+)\)', src)
            if found is None:
                continue
            name = found.group(1)
            (code,) = [c for c in cells if f"def {name}(" in c]
            return name, code
    raise LookupError(exercise_id)
