"""nbgrader's release of solutions/, made in a scratch course folder (for the comparison test)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from tests.notebooks import ROOT, SOLUTIONS


def generate_release(scratch: Path) -> Path:
    """Copy the course to ``scratch``, release it with the command `make release` runs
    (``python -m rotkit.classroom release``: nbgrader's generate_assignment for every
    assignment), and return the release folder it made."""
    course = scratch / "course"
    course.mkdir()
    shutil.copy(ROOT / "nbgrader_config.py", course)
    shutil.copytree(SOLUTIONS, course / "solutions")
    # nbgrader runs `alembic` from PATH to set up its gradebook.
    bin_dir = Path(sys.executable).parent
    env = dict(os.environ, PATH=f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}")
    subprocess.run(
        [sys.executable, "-m", "rotkit.classroom", "--root", str(course), "release"],
        cwd=course,
        env=env,
        check=True,
        capture_output=True,
    )
    return course / "notebooks"
