"""Which grader gave each grade: every ``make grade`` run recorded in ``<course>/runs.jsonl``.

One JSON line per run, written once its canary has passed and before any submission is saved:
``{"run", "time", "rotkit", "commit", "catalog", "modules", "assignments", "canary"}`` —
the run's id, its start (UTC, ISO 8601), rotkit's version and git commit (``null`` outside a
checkout; ``+dirty`` when the checkout has changes), and the catalog's fingerprint: the
SHA-256 of every scenario module of the catalog, public part and key (``modules``: each one's
own), so that two runs with the same ``catalog`` judged every answer by the same source. Each
submission the run grades says so in its grading record
(``autograded/<student>/<assignment>/.rotkit-grading.json``, ``"run"``).
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import uuid
from datetime import UTC, datetime
from importlib import import_module, metadata
from pathlib import Path

#: The runs' record, in the course folder.
RUNS = "runs.jsonl"


def catalog_fingerprint() -> tuple[str, dict[str, str]]:
    """(the catalog's SHA-256, module -> its own) over every scenario module's source and
    its key's (``rotkit.grading.catalog``)."""
    from rotkit.grading import catalog

    modules = {}
    for assignment in catalog.MODULES:
        for name in catalog.scenario_modules(assignment):
            for dotted in (name, f"{name}_key"):
                try:
                    path = Path(import_module(dotted).__file__)
                except ModuleNotFoundError:
                    continue  # a copy of the course without its keys
                modules[dotted] = hashlib.sha256(path.read_bytes()).hexdigest()
    whole = hashlib.sha256(json.dumps(modules, sort_keys=True).encode()).hexdigest()
    return whole, modules


def rotkit_version() -> str:
    try:
        return metadata.version("rotkit")
    except metadata.PackageNotFoundError:
        import rotkit

        return str(getattr(rotkit, "__version__", "unknown"))


def git_commit() -> str | None:
    """The commit of the checkout rotkit is imported from (``+dirty`` with changes), or None."""
    import rotkit

    here = os.path.dirname(os.path.realpath(rotkit.__file__))
    try:
        head = subprocess.run(
            ["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10
        )
        if head.returncode:
            return None
        dirty = subprocess.run(
            ["git", "-C", here, "status", "--porcelain", "--", here],
            capture_output=True, text=True, timeout=30,
        )  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def record(root, assignments, canary: dict | None = None) -> dict:
    """Append this run to ``<root>/runs.jsonl``; returns the record."""
    whole, modules = catalog_fingerprint()
    now = datetime.now(UTC)
    run = {
        "run": f"{now:%Y%m%dT%H%M%SZ}-{uuid.uuid4().hex[:8]}",
        "time": now.isoformat(timespec="seconds"),
        "rotkit": rotkit_version(),
        "commit": git_commit(),
        "catalog": whole,
        "modules": modules,
        "assignments": list(assignments),
        "canary": canary,
    }
    with open(Path(root) / RUNS, "a", encoding="utf-8") as f:
        f.write(json.dumps(run, default=list) + "\n")
    return run


def read(root) -> dict[str, dict]:
    """run id -> its record, for every run of the course (unreadable lines skipped)."""
    out = {}
    try:
        lines = (Path(root) / RUNS).read_text(encoding="utf-8").splitlines()
    except OSError:
        return out
    for line in lines:
        try:
            run = json.loads(line)
        except ValueError:
            continue
        if isinstance(run, dict) and "run" in run:
            out[run["run"]] = run
    return out
