"""nbgrader's cell metadata, read without trusting it (shared by the preprocessors)."""

from __future__ import annotations

NBGRADER_KEYS = ("grade", "solution", "locked", "task")


def nbgrader_md(cell) -> dict | None:
    """The cell's ``metadata.nbgrader`` if it is a dict, else None."""
    md = cell.get("metadata", {}).get("nbgrader")
    return md if isinstance(md, dict) else None
