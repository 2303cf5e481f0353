"""Finding and reading submissions: which ones there are, which need grading, their notebooks
(never raising on anything a student can upload) and the files their kernel may need.

Nothing here writes the gradebook or runs a kernel.
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path

import nbformat
from nbformat.notebooknode import from_dict
from nbformat.v4 import new_notebook

from rotkit.grading.i18n import _

#: The record, in the autograded folder, that a submission has been graded: written last,
#: once its grades are in the gradebook and its feedback is written; without it, the next
#: run grades the submission again.
STATE = ".rotkit-grading.json"
MAX_NOTEBOOK_BYTES = 50 * 2**20


def submission_dir(cd, student, assignment) -> Path:
    return Path(cd.format_path(cd.submitted_directory, student, assignment))


def autograded_dir(cd, student, assignment) -> Path:
    return Path(cd.format_path(cd.autograded_directory, student, assignment))


def feedback_dir(cd, student, assignment) -> Path:
    return Path(cd.format_path(cd.feedback_directory, student, assignment))


def write_atomic(path: Path, text: str) -> None:
    """Write ``path`` whole or not at all (a temporary file beside it, then a rename)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def find(cd, assignments, students=()) -> list[tuple[str, str]]:
    """(assignment, student) of every submission folder, by student then assignment."""
    sub_root = Path(cd.root) / cd.submitted_directory
    found = []
    if not sub_root.is_dir():
        return found
    for sdir in sorted(p for p in sub_root.iterdir() if p.is_dir()):
        if students and sdir.name not in students:
            continue
        for a in assignments:
            if (sdir / a).is_dir():
                found.append((a, sdir.name))
    return found


def largest_first(cd, todo: list[tuple[str, str]]) -> list[tuple[str, str]]:
    """``todo`` ((assignment, student) pairs) with the largest submissions first (the bytes of
    their notebooks, a stand-in for their running time), so that the last ones to run, while
    the other workers have nothing left, are the short ones."""

    def size(item) -> int:
        a, s = item
        return sum(p.stat().st_size for p in submission_dir(cd, s, a).rglob("*.ipynb"))

    return sorted(todo, key=size, reverse=True)


def needs_grading(cd, a, s, force=False) -> bool:
    """Not graded yet, or submitted again since (``timestamp.txt``, else the files' times)."""
    if force:
        return True
    dest = autograded_dir(cd, s, a)
    state = dest / STATE
    if not state.exists():
        return True
    sub = submission_dir(cd, s, a)
    new, old = cd.get_existing_timestamp(sub), cd.get_existing_timestamp(dest)
    if new is not None and old is not None:
        return new > old
    newest = max((p.stat().st_mtime for p in sub.rglob("*") if p.is_file()), default=0)
    return newest > state.stat().st_mtime


def support_files(cfg, cd, a, sub: Path) -> list[tuple[str, str]]:
    """(path, name) of the files the kernel may need: the student's own, then the released
    ones over them (except ``Autograde.exclude_overwriting``)."""
    support = {}
    autograde = cfg.Autograde
    keep = autograde.exclude_overwriting if "exclude_overwriting" in autograde else {}
    exclude = set(keep.get(a, []))
    for p in sub.rglob("*"):
        if p.is_file() and p.suffix != ".ipynb" and p.name != "timestamp.txt":
            support[str(p.relative_to(sub))] = str(p)
    release = Path(cd.root, cd.release_directory, a)
    base = release if release.is_dir() else Path(cd.root, cd.source_directory, a)
    for p in base.rglob("*"):
        rel = str(p.relative_to(base))
        if p.is_file() and p.suffix != ".ipynb" and rel not in exclude:
            if ".ipynb_checkpoints" not in p.parts:
                support[rel] = str(p)
    return sorted((v, k) for k, v in support.items())


def read_submission(path: Path, notes: list[str]):
    """The submitted notebook, or an empty one (and why) if it is missing or unreadable.
    Returns (notebook, whether to run it)."""
    if not path.exists():
        notes.append(_("{notebook} was not submitted: graded as empty.").format(notebook=path.name))
        return new_notebook(), False
    try:
        data = path.read_bytes()
        if len(data) > MAX_NOTEBOOK_BYTES:
            raise ValueError(f"{len(data)} bytes, more than {MAX_NOTEBOOK_BYTES}")
        raw = json.loads(data.decode("utf-8"))
        if not isinstance(raw, dict) or not isinstance(raw.get("cells"), list):
            raise ValueError("no list of cells")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            nb = nbformat.reads(json.dumps(raw), as_version=4)
        _ensure_ids(nb)
        try:
            nbformat.validate(nb)
        except nbformat.ValidationError:
            nb = _repair(raw)
            notes.append(
                _("{notebook} was not a valid notebook: the readable cells were kept.").format(
                    notebook=path.name
                )
            )
        return nb, True
    except Exception as exc:  # noqa: BLE001 - anything a student can upload
        notes.append(
            _("{notebook} could not be read as a notebook ({error}): graded as empty.").format(
                notebook=path.name, error=f"{type(exc).__name__}: {str(exc)[:120]}"
            )
        )
        return new_notebook(), False


def _ensure_ids(nb):
    seen = set()
    for cell in nb.cells:
        cid = cell.get("id")
        if not isinstance(cid, str) or not cid or cid in seen:
            cell["id"] = nbformat.v4.nbbase.random_cell_id()
        seen.add(cell["id"])


def _repair(raw: dict):
    """A valid notebook from the cells of an invalid one (source and metadata kept)."""
    nb = new_notebook()
    kernelspec = raw.get("metadata", {}).get("kernelspec")
    if isinstance(kernelspec, dict):
        nb.metadata["kernelspec"] = kernelspec
    for c in raw.get("cells", []):
        if not isinstance(c, dict) or c.get("cell_type") not in ("code", "markdown", "raw"):
            continue
        src = c.get("source", "")
        src = "".join(map(str, src)) if isinstance(src, list) else str(src)
        md = c.get("metadata") if isinstance(c.get("metadata"), dict) else {}
        maker = {
            "code": nbformat.v4.new_code_cell,
            "markdown": nbformat.v4.new_markdown_cell,
            "raw": nbformat.v4.new_raw_cell,
        }[c["cell_type"]]
        cell = maker(source=src)
        try:
            cell.metadata.update(from_dict(json.loads(json.dumps(md))))
        except (TypeError, ValueError):
            pass
        nb.cells.append(cell)
    return nb
