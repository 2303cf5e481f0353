"""nbgrader's release of solutions/, made in a scratch course folder (for the comparison test)."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

from tests.notebooks import ROOT, SOLUTIONS

NBGRADER = Path(ROOT, ".venv", "bin", "nbgrader")


def generate_release(scratch: Path) -> Path:
    """Copy the course to ``scratch``, run ``nbgrader generate_assignment`` on every assignment
    as `make release` does, and return the release folder it made."""
    course = scratch / "course"
    course.mkdir()
    shutil.copy(ROOT / "nbgrader_config.py", course)
    shutil.copytree(SOLUTIONS, course / "solutions")
    nbgrader = str(NBGRADER) if NBGRADER.exists() else "nbgrader"
    # nbgrader runs `alembic` from PATH to set up its gradebook.
    env = dict(os.environ, PATH=f"{NBGRADER.parent}{os.pathsep}{os.environ.get('PATH', '')}")
    for assignment in sorted(p.name for p in SOLUTIONS.iterdir() if p.is_dir()):
        subprocess.run(
            [nbgrader, "generate_assignment", assignment, "--force", "--log-level=ERROR"],
            cwd=course,
            env=env,
            check=True,
        )
    return course / "notebooks"
