"""Feedback in English and French (rotkit.grading.i18n): every message and code has both, the
catalogs are complete and up to date with the code, and the language is chosen by the course,
the grader, or the student."""

from __future__ import annotations

import ast
import io
import string
import warnings
from pathlib import Path

import numpy as np
import pytest
from babel.messages.frontend import CommandLineInterface
from babel.messages.mofile import read_mo, write_mo
from babel.messages.pofile import read_po

import rotkit as rk
import rotkit.grading as grading
from rotkit.grading import CODES, check_matrix, check_quaternion, i18n, student
from rotkit.grading.catalog import get
from rotkit.grading.payload import make_payload
from rotkit.grading.verdict import verdict

ROOT = Path(__file__).resolve().parents[1]
GRADING = ROOT / "rotkit" / "grading"
LOCALE = GRADING / "locale"
POT = LOCALE / "rotkit.pot"
FR_PO = LOCALE / "fr" / "LC_MESSAGES" / "rotkit.po"
FR_MO = LOCALE / "fr" / "LC_MESSAGES" / "rotkit.mo"

FACTORS = [("z", 0.5), ("y", 0.3)]
R = rk.rotation_from_factors(FACTORS)


@pytest.fixture(autouse=True)
def clean_language(monkeypatch, tmp_path):
    """Each test starts with no choice made and no course file (conftest pins English)."""
    monkeypatch.chdir(tmp_path)
    for name in ("ROTKIT_STUDENT", "JUPYTERHUB_USER", "ROTKIT_SALT"):
        monkeypatch.delenv(name, raising=False)
    i18n.set_language(None)
    i18n.set_course_language(None)
    student.forget()
    yield
    i18n.set_language(None)
    i18n.set_course_language(None)
    student.forget()


def _catalog(path: Path):
    with open(path, "rb") as f:
        return read_po(f)


def _key(message) -> str:
    return message.id[0] if isinstance(message.id, tuple) else message.id


def _messages(catalog) -> dict:
    return {_key(m): m for m in catalog if m.id}


def _fields(text: str) -> list[str]:
    """The replacement fields of a str.format template, in order ({name}, {norm}, ...)."""
    try:
        return sorted(f for _, f, _, _ in string.Formatter().parse(text) if f is not None)
    except ValueError:  # not a template (unbalanced braces): compare the braces themselves
        return sorted(c for c in text if c in "{}")


# --- the catalogs ---------------------------------------------------------------------------------


def test_every_code_has_a_french_description_different_from_the_english():
    english = {code: CODES[code] for code in CODES}
    assert english == CODES.english
    with i18n.using("fr"):
        for code in CODES:
            french = CODES[code]
            assert french and french != english[code], code


def test_no_message_of_the_pot_is_untranslated_or_fuzzy_in_french():
    template, french = _messages(_catalog(POT)), _messages(_catalog(FR_PO))
    missing = sorted(set(template) - set(french))
    assert not missing, f"not in fr/rotkit.po (run make i18n and translate): {missing}"
    untranslated = [
        key
        for key, m in french.items()
        if key in template
        and (m.fuzzy or not all(m.string if isinstance(m.string, tuple) else [m.string]))
    ]
    assert not untranslated, f"untranslated or fuzzy in fr/rotkit.po: {untranslated}"
    stale = sorted(set(french) - set(template))
    assert not stale, f"in fr/rotkit.po but no longer in the code (run make i18n): {stale}"


def test_the_placeholders_of_every_translation_are_those_of_its_message():
    wrong = []
    for m in _catalog(FR_PO):
        if not m.id:
            continue
        ids = m.id if isinstance(m.id, tuple) else (m.id,)
        strings = m.string if isinstance(m.string, tuple) else (m.string,)
        want = _fields(ids[-1])
        assert _fields(ids[0]) == want, f"singular and plural differ: {m.id}"
        wrong += [(ids[0], s) for s in strings if _fields(s) != want]
    assert not wrong, wrong


def test_plural_forms_are_french():
    catalog = _catalog(FR_PO)
    assert catalog.num_plurals == 2 and catalog.plural_expr == "(n > 1)"
    with i18n.using("fr"):
        assert "n'est pas juste" in grading.check_vector([1.0, 2.0, 0.0], [1.0, 2.0, 3.0]).message
        assert "ne sont pas justes" in grading.check_vector([1.0, 0.0, 0.0], [1, 2, 3]).message


def test_the_committed_mo_is_the_compiled_po():
    compiled = io.BytesIO()
    write_mo(compiled, _catalog(FR_PO))
    compiled.seek(0)
    with open(FR_MO, "rb") as f:
        committed = read_mo(f)
    fresh = read_mo(compiled)

    def table(catalog):
        def plain(x):
            return tuple(x) if isinstance(x, (list, tuple)) else x

        return {plain(m.id): plain(m.string) for m in catalog if m.id}

    assert table(committed) == table(fresh), "rotkit.mo is out of date: run make i18n"


def test_the_pot_holds_every_message_of_the_code(tmp_path):
    out = tmp_path / "rotkit.pot"
    argv = ["pybabel", "-q", "extract", f"--mapping-file={ROOT / 'babel.cfg'}"]
    argv += [f"--output-file={out}", str(GRADING)]
    CommandLineInterface().run(argv)
    extracted, committed = set(_messages(_catalog(out))), set(_messages(_catalog(POT)))
    assert extracted - committed == set(), "messages not in rotkit.pot: run make i18n"
    assert committed - extracted == set(), "rotkit.pot has messages no longer in the code"
    assert len(extracted) > 150


def test_no_message_is_left_unwrapped():
    """The message of every fail(), Invalid() and ok() of rotkit.grading (its catalog aside,
    for now) goes through _(), and no _() is given an f-string (its id would not be constant)."""
    found = []
    for path in sorted(GRADING.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.Call):
                continue
            name = getattr(node.func, "id", getattr(node.func, "attr", ""))
            if name == "_" and node.args and isinstance(node.args[0], ast.JoinedStr):
                found.append(f"{path.name}:{node.lineno} _(f-string)")
            position = {"fail": 1, "Invalid": 1, "ok": 0}.get(name)
            if position is None or len(node.args) <= position:
                continue
            for part in ast.walk(node.args[position]):
                if isinstance(part, ast.Call):
                    break  # _(...), a helper's message: translated there
                literal = isinstance(part, ast.Constant) and isinstance(part.value, str)
                if isinstance(part, ast.JoinedStr) or (
                    literal and any(c.isalpha() for c in part.value)
                ):
                    found.append(f"{path.name}:{node.lineno} {name}(...) with a bare string")
                    break
    assert not found, found


# --- switching -----------------------------------------------------------------------------------


def test_one_call_switches_a_real_check_to_french_and_back():
    english = check_matrix(R.T, R, FACTORS)
    assert english.code == "inverse" and "transpose of the right matrix" in english.message
    assert grading.language("fr") == "fr" == grading.language()
    french = check_matrix(R.T, R, FACTORS)
    assert french.code == "inverse" and "transposée" in french.message
    assert "rotation inverse" in french.message
    assert check_matrix(R, R).message == "Juste."
    order = check_matrix(rk.rotation_from_factors(FACTORS, "body"), R, FACTORS)
    assert "composées dans le mauvais ordre" in order.message
    conjugate = check_quaternion(rk.quat_conjugate(rk.quat_from_matrix(R)), rk.quat_from_matrix(R))
    assert "conjugué" in conjugate.message
    assert grading.language("en") == "en"
    assert check_matrix(R.T, R, FACTORS).message == english.message


def test_messages_built_from_parts_read_in_french():
    grading.language("fr")
    one_sign = check_matrix(rk.rotation_from_factors([("z", 0.5), ("y", -0.3)]), R, FACTORS)
    assert one_sign.message.startswith("La rotation autour de y a le mauvais signe")
    turn = [("z", 0.5)]
    degrees = check_matrix(
        rk.rotation_from_factors([("z", 0.5 * 180 / np.pi)]), rk.rot_z(0.5), turn
    )
    assert degrees.code == "degrees"
    assert degrees.message.startswith("L'angle ressemble à des degrés utilisés comme des radians")
    shape = check_matrix([[1, 2]], R)
    assert shape.message == "La matrice a la forme (1, 2), on attendait une matrice 3×3."
    blank = check_matrix(None, R)
    assert blank.message.startswith("Pas encore de réponse")
    choice = grading.check_choice({"force", "couple"}, {"force", "moment"})
    assert choice.message == "Pas tout à fait\u00a0: 1 de vos choix n'a pas sa place et 1 manque."


def test_how_it_works_in_both_languages():
    english = grading.how_it_works()
    assert english._repr_markdown_().startswith("**How the exercises work.**")
    assert "# YOUR CODE HERE" in english.text and "radians" in english.text
    with i18n.using("fr"):
        french = grading.how_it_works()
    assert french.text.startswith("**Comment fonctionnent les exercices.**")
    assert "# YOUR CODE HERE" in french.text and "composées dans le mauvais ordre" in french.text


def test_an_unknown_language_is_refused_with_a_clear_error():
    with pytest.raises(ValueError, match=r"unknown language 'de'.*en, fr"):
        grading.language("de")
    with pytest.raises(TypeError):
        grading.language(3)
    with pytest.raises(ValueError, match="unknown language"):
        student.me("123456", salt="s", pattern=r"\d{6}", language="klingon")
    assert grading.language() == "en"
    assert i18n.normalize("fr_CH") == i18n.normalize("FR-fr") == "fr"


def test_the_grader_sets_the_language_with_rotkit_language(monkeypatch):
    monkeypatch.setenv("ROTKIT_LANGUAGE", "fr")
    assert i18n.current() == "fr"
    assert "transposée" in check_matrix(R.T, R, FACTORS).message
    exercise = get("ex3_2a")
    wrong = exercise.expected_for().T
    payload = make_payload(exercise, exercise.serialize(wrong))
    assert "transposée" in verdict("ex3_2a", payload).message  # the trusted side too
    grading.language("en")  # the student's own choice comes first
    assert "transpose of the right matrix" in check_matrix(R.T, R, FACTORS).message


def test_an_unknown_language_in_a_setting_warns_and_stays_english(monkeypatch):
    monkeypatch.setenv("ROTKIT_LANGUAGE", "tlh")
    i18n._warned.clear()
    with pytest.warns(UserWarning, match="unknown language 'tlh'"):
        assert i18n.current() == "en"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert check_matrix(R, R).passed  # a check never fails because of a setting


def test_the_course_setting_in_nbgrader_config(monkeypatch, tmp_path):
    monkeypatch.delenv("ROTKIT_LANGUAGE")
    assert i18n.current() == "en"
    (tmp_path / "nbgrader_config.py").write_text(
        'c = get_config()\nc.RotkitCourse.language = "fr"\n', encoding="utf-8"
    )
    (tmp_path / "rotations").mkdir()
    monkeypatch.chdir(tmp_path / "rotations")  # a notebook's folder, below the course's
    assert i18n.current() == "fr"
    assert "transposée" in check_matrix(R.T, R, FACTORS).message
    monkeypatch.setenv("ROTKIT_LANGUAGE", "en")  # the grader's word comes before the file
    assert i18n.current() == "en"


def test_the_course_setting_stamped_into_me(monkeypatch):
    monkeypatch.delenv("ROTKIT_LANGUAGE")
    who = student.me("123456", salt="s", pattern=r"\d{6}", language="fr")
    assert i18n.current() == "fr"
    assert who._repr_markdown_().startswith("Vos exercices sont tirés pour **123456** (saisi)")
    assert "transposée" in check_matrix(R.T, R, FACTORS).message
    monkeypatch.setenv("ROTKIT_LANGUAGE", "en")
    assert i18n.current() == "en"
    grading.language("fr")
    assert i18n.current() == "fr"


def test_a_blank_function_answer_is_recognised_whatever_language_the_kernel_spoke():
    exercise = get("ex_rodrigues")
    with i18n.using("fr"):
        data = exercise.serialize(lambda axis, angle: None)
    feedback = exercise.check_data(data)
    assert feedback.code == "not_numeric" and feedback.message.startswith("No answer yet")


def test_the_release_stamps_the_language_when_it_is_not_english():
    from nbformat.v4 import new_code_cell
    from traitlets import TraitError
    from traitlets.config import Config

    from rotkit.classroom.release import StampCourse
    from rotkit.classroom.settings import RotkitCourse

    def stamped(section):
        cell = new_code_cell("STUDENT_ID = ''\nme(STUDENT_ID)")
        config = Config({"RotkitCourse": {"salt": "s", **section}})
        return StampCourse(config=config).preprocess_cell(cell, {}, 0)[0].source

    assert "me(STUDENT_ID, salt='s', pattern=" in stamped({})
    assert "language" not in stamped({}) and "language" not in stamped({"language": "en"})
    assert stamped({"language": "fr"}).endswith(", language='fr')")
    assert RotkitCourse().language == "en"
    with pytest.raises(TraitError):
        RotkitCourse(config=Config({"RotkitCourse": {"language": "de"}}))
