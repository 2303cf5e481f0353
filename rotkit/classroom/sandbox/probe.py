"""What the student user can reach, checked before grading: the course's private paths
(:func:`private_paths`; closed to "other" users without bubblewrap, :func:`lock_down`) and the
sandbox itself (:func:`probe`)."""

from __future__ import annotations

import dataclasses
import json
import os
import stat
import subprocess
import sys
from pathlib import Path

from .box import Sandbox
from .cmdline import WITHOUT_BWRAP, SandboxUnavailable, bwrap_path
from .kernel import LAUNCHER


def private_paths(coursedir) -> list[Path]:
    """The course's paths a student must not read during grading."""
    root = Path(coursedir.root).resolve()
    paths = [
        root / coursedir.source_directory,
        root / coursedir.submitted_directory,
        root / coursedir.autograded_directory,
        root / coursedir.feedback_directory,
        root / ".git",
        root / "nbgrader_config.py",
        root / "gradebook.db",
    ]
    url = coursedir.db_url
    if url.startswith("sqlite:///"):
        paths.append(Path(url[len("sqlite:///") :]))
    return list(dict.fromkeys(p for p in paths))


def lock_down(coursedir) -> list[Path]:
    """The private paths that exist, for :func:`probe` to check. Without bubblewrap (as root
    with ``ROTKIT_WITHOUT_BWRAP=1``), also remove their "other" permission bits (group bits are
    kept, for a course shared by several instructors); under bubblewrap the kernel does not see
    the course at all, and nothing is changed."""
    done = []
    chmod = bwrap_path(required=False) is None
    for p in private_paths(coursedir):
        if p.exists() or p.is_symlink():
            mode = stat.S_IMODE(p.lstat().st_mode)
            if chmod and mode & 0o007:
                os.chmod(p, mode & ~0o007)
            done.append(p)
    return done


PROBE_OK = "rotkit-probe-ok"


def probe(box: Sandbox, paths: list[Path]) -> list[str]:
    """As the sandbox user, in the kernels' sandbox, try to read each path; return the ones it
    could read. Raises :class:`SandboxUnavailable` if the sandbox does not start, or if it has a
    network interface other than its loopback."""
    if not box.isolated:
        return []
    box = dataclasses.replace(box, fork_server=False)  # its own sandbox, run through _launch.py
    code = (
        "import os,socket,sys\n"
        "for p in sys.argv[1:]:\n"
        "    try:\n"
        "        os.listdir(p) if os.path.isdir(p) else open(p,'rb').read(1)\n"
        "        print(p)\n"
        "    except OSError:\n"
        "        pass\n"
        "print('net', *sorted(n for _, n in socket.if_nameindex()))\n"
        f"print({PROBE_OK!r}, os.getuid())\n"
    )
    workdir = box.make_workdir()
    spec = dict(box.spec(workdir), debug=True)  # keep its output
    try:
        out = subprocess.run(
            [sys.executable, "-I", LAUNCHER, json.dumps(spec), "--", sys.executable, "-I", "-c",
             code, *map(str, paths)],
            capture_output=True, text=True, timeout=60,
        )  # fmt: skip
    finally:
        box.cleanup(workdir)
    lines = out.stdout.splitlines()
    if f"{PROBE_OK} {box.uid}" not in lines:
        raise SandboxUnavailable(
            f"the student kernels' sandbox does not start ({' '.join(spec['bwrap'] or [])[:60]}"
            f"...): {out.stderr.strip()[-800:]}"
            + (f"\nSet {WITHOUT_BWRAP}=1 to grade without bubblewrap." if box.bwrap else "")
        )
    if box.bwrap and "net lo" not in lines:
        raise SandboxUnavailable(f"the kernels' sandbox has a network: {lines}")
    return [line for line in lines if line and not line.startswith(("net ", PROBE_OK))]
