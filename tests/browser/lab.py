"""A private JupyterLab server for the browser test.

:func:`jupyterlab` starts ``python -m jupyterlab`` on a free loopback port with a random
token, with its own (temporary) config, data, runtime, settings and workspaces folders so
nothing of the developer's own Jupyter set-up leaks in or is written to, waits (bounded)
until it answers, and always shuts it down, kernels included, when the ``with`` block ends,
failure or not.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

START_TIMEOUT = 60.0
STOP_TIMEOUT = 15.0

# JupyterLab settings for the test: every cell rendered in the DOM (not virtualised: the
# page is checked and photographed whole), no autosave racing our edits, no news/update
# pop-ups asking the network, and the light theme a student sees by default.
SETTINGS = {
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {
        "windowingMode": "none",
    },
    "@jupyterlab/docmanager-extension/plugin.jupyterlab-settings": {
        "autosave": False,
    },
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {
        "fetchNews": "false",
        "checkForUpdates": False,
    },
}


@dataclass
class Lab:
    url: str  # http://127.0.0.1:PORT
    token: str
    root: Path  # the folder it serves
    log: Path  # the server's stdout and stderr
    picks: dict = field(default_factory=dict)  # what the test chose to open, by assignment

    def address(self, path: str = "lab") -> str:
        """The page at ``path`` (e.g. "lab/tree/a/b.ipynb"), logged in by the token."""
        sep = "&" if "?" in path else "?"
        return f"{self.url}/{path}{sep}token={self.token}"

    def log_tail(self, lines: int = 40) -> str:
        try:
            text = self.log.read_text(errors="replace").splitlines()
        except OSError:
            return "(no server log)"
        return "\n".join(text[-lines:])

    def api(self, path: str, method: str = "GET", timeout: float = 5.0):
        request = urllib.request.Request(
            f"{self.url}/{path}",
            method=method,
            headers={"Authorization": f"token {self.token}"},
            data=b"" if method == "POST" else None,
        )
        with urllib.request.urlopen(request, timeout=timeout) as response:
            body = response.read()
        return json.loads(body) if body else None


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _write_settings(settings_dir: Path) -> None:
    for rel, values in SETTINGS.items():
        target = settings_dir / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(json.dumps(values))


def _environment(home: Path) -> dict[str, str]:
    env = dict(os.environ)
    # The test process forces matplotlib's Agg backend (tests/conftest.py); the kernel must
    # not inherit it, or figures are never sent to the page (ipykernel sets the inline
    # backend only when MPLBACKEND is unset).
    env.pop("MPLBACKEND", None)
    env.pop("JUPYTER_PATH", None)
    env.pop("JUPYTER_CONFIG_PATH", None)
    env.update(
        JUPYTER_CONFIG_DIR=str(home / "config"),
        JUPYTER_DATA_DIR=str(home / "data"),
        JUPYTER_RUNTIME_DIR=str(home / "runtime"),
        JUPYTERLAB_SETTINGS_DIR=str(home / "settings"),
        JUPYTERLAB_WORKSPACES_DIR=str(home / "workspaces"),
        IPYTHONDIR=str(home / "ipython"),
        MPLCONFIGDIR=str(home / "matplotlib"),
        JUPYTER_PLATFORM_DIRS="1",
        PYTHONDONTWRITEBYTECODE="1",
    )
    bin_dir = str(Path(sys.executable).parent)
    env["PATH"] = bin_dir + os.pathsep + env.get("PATH", "")
    return env


def _wait_until_up(proc: subprocess.Popen, lab: Lab, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    last = "no answer yet"
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(
                f"JupyterLab exited (code {proc.returncode}) before answering on {lab.url}; "
                f"its log:\n{lab.log_tail()}"
            )
        try:
            lab.api("api/status", timeout=2.0)
            return
        except (urllib.error.URLError, OSError, ValueError) as error:
            last = repr(error)
        time.sleep(0.25)
    raise TimeoutError(
        f"JupyterLab did not answer GET {lab.url}/api/status within {timeout:.0f} s "
        f"(last: {last}); its log:\n{lab.log_tail()}"
    )


def _stop(proc: subprocess.Popen, lab: Lab) -> None:
    if proc.poll() is None:
        # A polite shutdown first: the server stops its kernels itself.
        with contextlib.suppress(Exception):
            lab.api("api/shutdown", method="POST", timeout=3.0)
        with contextlib.suppress(subprocess.TimeoutExpired):
            proc.wait(STOP_TIMEOUT)
    # Whatever is left of the process group we started (server, kernels): TERM, then KILL.
    for sig, wait in ((signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        with contextlib.suppress(subprocess.TimeoutExpired):
            proc.wait(wait)
        if sig == signal.SIGTERM:
            # the group may outlive its leader (kernels); check whether anyone is left
            try:
                os.killpg(proc.pid, 0)
            except ProcessLookupError:
                break


@contextlib.contextmanager
def jupyterlab(root: Path, home: Path, timeout: float = START_TIMEOUT):
    """Serve ``root`` with a private JupyterLab; yields a :class:`Lab`. ``home`` is an empty
    temporary folder for its config, runtime data and log."""
    home.mkdir(parents=True, exist_ok=True)
    _write_settings(home / "settings")
    port = free_port()
    token = secrets.token_hex(24)
    lab = Lab(url=f"http://127.0.0.1:{port}", token=token, root=root, log=home / "server.log")
    command = [
        sys.executable,
        "-m",
        "jupyterlab",
        "--no-browser",
        "--ServerApp.ip=127.0.0.1",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--ServerApp.root_dir={root}",
        f"--IdentityProvider.token={token}",
        "--ServerApp.allow_root=True",
        "--ServerApp.disable_check_xsrf=False",
        # window.jupyterapp: lets the test ask the app (kernel status, cell list) the way
        # JupyterLab's own UI tests (Galata) do; what is asserted is still the page.
        "--LabApp.expose_app_in_browser=True",
        "--LabApp.news_url=",
    ]
    with open(lab.log, "wb") as log:
        proc = subprocess.Popen(
            command,
            cwd=root,
            env=_environment(home),
            stdin=subprocess.DEVNULL,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,  # its own process group: kernels are stopped with it
        )
    try:
        _wait_until_up(proc, lab, timeout)
        yield lab
    finally:
        _stop(proc, lab)
