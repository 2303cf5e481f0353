"""Where the kernel takes the student id and the salt from: the grader, JupyterHub, the Unix
account (``c.RotkitCourse.student_id_source = "unix-user"``), the typed id; the course's
config above the working directory or in Jupyter's config path; the release's stamp."""

from __future__ import annotations

import getpass

import nbformat
import pytest
from traitlets.config import Config

from rotkit.classroom.release import StampCourse
from rotkit.classroom.settings import RotkitCourse
from rotkit.grading import identity, me


@pytest.fixture(autouse=True)
def clean(monkeypatch, tmp_path):
    for name in ("ROTKIT_STUDENT", "JUPYTERHUB_USER", "ROTKIT_SALT"):
        monkeypatch.delenv(name, raising=False)
    # Jupyter's config path: only folders of the test (no ~/.jupyter, no /etc/jupyter)
    monkeypatch.setenv("JUPYTER_CONFIG_DIR", str(tmp_path / "user-config"))
    monkeypatch.setenv("JUPYTER_CONFIG_PATH", str(tmp_path / "etc-jupyter"))
    monkeypatch.setenv("JUPYTER_PLATFORM_DIRS", "1")
    monkeypatch.setattr("jupyter_core.paths.SYSTEM_CONFIG_PATH", [])
    monkeypatch.setattr("jupyter_core.paths.ENV_CONFIG_PATH", [])
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    identity.forget()
    yield tmp_path
    identity.forget()


def write_config(folder, **settings):
    folder.mkdir(parents=True, exist_ok=True)
    lines = ["c = get_config()  # noqa: F821"]
    lines += [f"c.RotkitCourse.{k} = {v!r}" for k, v in settings.items()]
    (folder / "nbgrader_config.py").write_text("\n".join(lines) + "\n")


def test_typed_is_the_default_and_an_empty_id_is_no_id(clean):
    who = me("")
    assert who.student is None and "STUDENT_ID" in who.problem


def test_unix_user_from_the_config_in_jupyters_config_path(clean):
    write_config(clean / "etc-jupyter", student_id_source="unix-user", salt="shared-salt")
    who = me("")
    assert (who.student, who.salt, who.source) == (
        getpass.getuser(),
        "shared-salt",
        "your account on this server",
    )
    # the typed id is kept (shown), but the account decides; no id form to match
    assert me("123456").student == getpass.getuser()


def test_the_course_folders_config_wins_over_the_config_path(clean):
    write_config(clean / "etc-jupyter", student_id_source="unix-user", salt="shared-salt")
    write_config(clean / "work", student_id_source="typed", salt="course-salt")
    who = me("123456")
    assert (who.student, who.salt, who.source) == ("123456", "course-salt", "typed")


def test_the_grader_and_the_hub_win_over_the_unix_user(clean, monkeypatch):
    write_config(clean / "etc-jupyter", student_id_source="unix-user")
    monkeypatch.setenv("JUPYTERHUB_USER", "jdoe")
    assert me("").student == "jdoe"
    monkeypatch.setenv("ROTKIT_STUDENT", "grader-id")
    assert me("").student == "grader-id"


def test_the_stamped_call_says_unix_user_without_any_config(clean):
    who = me("", salt="s", pattern=r"\d{6}", id_source="unix-user")
    assert who.student == getpass.getuser()
    # salt and pattern stamped, the source from the config path
    write_config(clean / "etc-jupyter", student_id_source="unix-user")
    assert me("", salt="s", pattern=r"\d{6}").student == getpass.getuser()


def test_an_unreadable_config_is_skipped(clean):
    (clean / "etc-jupyter").mkdir()
    (clean / "etc-jupyter" / "nbgrader_config.py").write_text("this is not python(")
    assert me("123456").student == "123456"


def stamped(**course):
    cell = nbformat.v4.new_code_cell('STUDENT_ID = ""\nme(STUDENT_ID)')
    cfg = Config({"RotkitCourse": course})
    out, _ = StampCourse(config=cfg).preprocess_cell(cell, {}, 0)
    return out.source


def test_the_release_stamps_the_id_source_only_when_it_is_not_the_default():
    assert stamped(salt="s", student_id_pattern="x") == (
        "STUDENT_ID = \"\"\nme(STUDENT_ID, salt='s', pattern='x')"
    )
    assert stamped(salt="s", student_id_pattern="x", student_id_source="unix-user").endswith(
        "me(STUDENT_ID, salt='s', pattern='x', id_source='unix-user')"
    )


def test_the_course_setting_knows_only_the_two_sources():
    from traitlets import TraitError

    with pytest.raises(TraitError):
        RotkitCourse(config=Config({"RotkitCourse": {"student_id_source": "unix_user"}}))
