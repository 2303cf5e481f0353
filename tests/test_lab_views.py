"""`make lab` shows the student's nbgrader tools on the release and the instructor's on the
sources: the Lab is started by `make lab` itself (a free loopback port, a token, bounded
waits, always shut down), then asked which nbgrader plugins its page disables and which
nbgrader server extensions answer."""

from __future__ import annotations

import json
import re
import secrets
import subprocess
import urllib.error
import urllib.request

import pytest

from tests.browser.lab import Lab, _environment, _stop, _wait_until_up, _write_settings, free_port
from tests.notebooks import ROOT

INSTRUCTOR_PLUGINS = (
    "@jupyter/nbgrader:create-assignment",
    "@jupyter/nbgrader:formgrader",
    "@jupyter/nbgrader:course-list",
)
STUDENT_PLUGINS = ("@jupyter/nbgrader:validate-assignment", "@jupyter/nbgrader:assignment-list")
#: A URL of each nbgrader server extension (404 when it is not loaded).
INSTRUCTOR_URLS = ("formgrader", "formgraders")  # formgrader, course_list
STUDENT_URLS = ("assignments/validate", "nbgrader_version?version=0")  # validate, list
#: Wall-clock seconds that only bound a hang: Lab's start, then each request (a loaded
#: machine answers late, not never)
START_HANG, REQUEST_HANG = 600, 120


def _status(lab: Lab, path: str) -> int:
    request = urllib.request.Request(
        f"{lab.url}/{path}", headers={"Authorization": f"token {lab.token}"}
    )
    try:
        with urllib.request.urlopen(request, timeout=REQUEST_HANG) as response:
            return response.status
    except urllib.error.HTTPError as error:
        return error.code


def _page_config(lab: Lab) -> dict:
    with urllib.request.urlopen(lab.address("lab"), timeout=REQUEST_HANG) as response:
        html = response.read().decode()
    found = re.search(r'<script id="jupyter-config-data" type="application/json">(.*?)</script>',
                      html, re.S)  # fmt: skip
    assert found, html[:2000]
    return json.loads(found.group(1))


def _make_lab(tmp_path, lab_dir: str):
    """``make lab LAB_DIR=…`` as a developer runs it, on a port and token of the test."""
    home = tmp_path / "jupyter"
    home.mkdir()
    _write_settings(home / "settings")
    port, token = free_port(), secrets.token_hex(24)
    lab = Lab(url=f"http://127.0.0.1:{port}", token=token, root=ROOT / lab_dir,
              log=home / "server.log")  # fmt: skip
    args = (
        f"--no-browser --ServerApp.ip=127.0.0.1 --ServerApp.port={port} "
        f"--ServerApp.port_retries=0 --IdentityProvider.token={token} --LabApp.news_url="
    )
    with open(lab.log, "wb") as log:
        proc = subprocess.Popen(
            ["make", "--no-print-directory", "-C", str(ROOT), "lab", f"LAB_DIR={lab_dir}",
             f"LAB_ARGS={args}"],
            env=_environment(home), stdin=subprocess.DEVNULL, stdout=log,
            stderr=subprocess.STDOUT, start_new_session=True,
        )  # fmt: skip
    return proc, lab


@pytest.fixture(params=["notebooks", "solutions"])
def view(request, tmp_path):
    proc, lab = _make_lab(tmp_path, request.param)
    try:
        _wait_until_up(proc, lab, START_HANG)
        yield request.param, lab
    finally:
        _stop(proc, lab)


def test_the_release_shows_the_students_tools_and_the_sources_the_instructors(view):
    lab_dir, lab = view
    listed = _page_config(lab).get("disabledExtensions", [])
    disabled = {k for k, v in listed.items() if v} if isinstance(listed, dict) else set(listed)
    answers = {path: _status(lab, path) for path in INSTRUCTOR_URLS + STUDENT_URLS}
    where = f"{lab_dir}: disabled {sorted(disabled)}, answers {answers}\n{lab.log_tail()}"
    assert not disabled & set(STUDENT_PLUGINS), where
    assert all(answers[p] != 404 for p in STUDENT_URLS), where
    if lab_dir == "notebooks":
        assert set(INSTRUCTOR_PLUGINS) <= disabled, where
        assert all(answers[p] == 404 for p in INSTRUCTOR_URLS), where
    else:
        assert not disabled & set(INSTRUCTOR_PLUGINS), where
        assert all(answers[p] != 404 for p in INSTRUCTOR_URLS), where
