"""Feedback in English and French (rotkit.grading.i18n): every message and code has both, the
catalogs are complete and up to date with the code, and the language is chosen by the course,
the grader, or the student."""

from __future__ import annotations

import ast
import io
import re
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
from rotkit.grading import CODES, check_matrix, check_quaternion, function_answers, i18n, identity
from rotkit.grading import catalog as catalog_modules
from rotkit.grading.catalog import get
from rotkit.grading.diagnose import factor_candidates, normalize_factors
from rotkit.grading.exercises import to_numbers
from rotkit.grading.i18n import _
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
    identity.forget()
    yield
    i18n.set_language(None)
    i18n.set_course_language(None)
    identity.forget()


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


def _prose(text: str) -> str:
    """A message without its code spans, math and placeholders (typography is for prose)."""
    return re.sub(r"`[^`]*`|\$[^$]*\$|\{[^{}]*\}", "", text)


def test_french_punctuation_has_its_non_breaking_space():
    """French typography: a non-breaking space (U+00A0) before « : », « ; », « ? », « ! » and
    inside guillemets, never a plain one (which lets the line break before the sign)."""
    bad = []
    for m in _catalog(FR_PO):
        if not m.id:
            continue
        for text in m.string if isinstance(m.string, tuple) else [m.string]:
            if re.search(r" [:;?!»]|« ", _prose(text)):
                bad.append(text)
    assert bad == [], bad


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


#: Phrasings a French reader stumbles on (calques of the English, wrong typography), each
#: with what to write instead. Checked against every msgstr of fr/rotkit.po
#: and the French titles of the notebooks' sections.
UNFRENCH = {
    r"\bnouvel (?:[xyz]|\$|\{)": "« nouvel axe y′ », not « nouvel y′ »",
    r"\bdu plus récent\b": "« autour du nouvel axe x″ », not « du plus récent x″ »",
    r"\(\s*−?\d+°\s*,\s*−?\d+°\s*\]": "« ]−180°, 180°] », not « (−180°, 180°] »",
    r"\bangles? du milieu\b": "« angle intermédiaire », not « angle du milieu »",
    r"\bf(?:ait|ont) l'ordre\b": "« ordonne les facteurs », not « fait l'ordre »",
    r"\best demandée?s? (?:comme|à partir)": "« … est à écrire / à calculer », not « est demandé »",
    r"\b(?:le|du|au) (?:Rotation|Quaternion) de S": "« la classe Rotation de SciPy »",
    r"\b(?:la|cette|une) dérivation\b": "« le calcul » for a derivation (dérivation: d/dt)",
    r"\bqui a dérivé\b": "« entachée de dérive », not « qui a dérivé »",
    r"\bs'allongent de\b": "« sont multipliées par », not « s'allongent de »",
    r"\bse multiplie à chaque\b|\bse cumule\b": "« ces facteurs se multiplient »",
    r"\bpar deux deux fois\b": "« divisé deux fois par deux »",
    r"\b[Ll]e repère est faux\b": "« Ce n'est pas le bon repère »",
    r"\bC'est Gram|\bGram–Schmidt sur\b": "« le procédé de Gram–Schmidt appliqué aux colonnes »",
    r"\bR[eé]-orthonormalis": "« Réorthonormalisation », in one word",
}


def _unfrench(text: str) -> list[str]:
    return [why for pattern, why in UNFRENCH.items() if re.search(pattern, text)]


def test_no_known_mistranslation_in_french():
    bad = []
    for m in _catalog(FR_PO):
        strings = m.string if isinstance(m.string, tuple) else (m.string,)
        bad += [(s, _unfrench(s)) for s in strings if m.id and _unfrench(s)]
    assert not bad, "\n".join(f"{s!r}: {why}" for s, why in bad)


def test_no_known_mistranslation_in_the_french_titles_of_the_notebooks():
    import nbformat

    bad = []
    for path in sorted((ROOT / "solutions").glob("*/*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type != "markdown":
                continue
            for line in cell.source.splitlines():
                if line.startswith("#") and " — " in line:
                    french = line.split(" — ")[0]
                    bad += [(path.name, french, why) for why in _unfrench(french)]
    assert not bad, bad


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
    argv += [f"--output-file={out}", str(GRADING), str(ROOT / "rotkit" / "classroom")]
    CommandLineInterface().run(argv)
    extracted, committed = set(_messages(_catalog(out))), set(_messages(_catalog(POT)))
    assert extracted - committed == set(), "messages not in rotkit.pot: run make i18n"
    assert committed - extracted == set(), "rotkit.pot has messages no longer in the code"
    assert len(extracted) > 150


def test_no_message_is_left_unwrapped():
    """The message of every fail(), Invalid() and ok() of rotkit.grading (its catalog
    included) goes through _(), and no _() or N_() is given an f-string (its id would not be
    constant)."""
    found = []
    for path in sorted(GRADING.glob("*.py")) + sorted(GRADING.glob("catalog/*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.Call):
                continue
            name = getattr(node.func, "id", getattr(node.func, "attr", ""))
            if name in ("_", "N_") and node.args and isinstance(node.args[0], ast.JoinedStr):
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
        identity.me("123456", salt="s", pattern=r"\d{6}", language="klingon")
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
    who = identity.me("123456", salt="s", pattern=r"\d{6}", language="fr")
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


# --- the catalog's texts: statements, known mistakes, tools, case labels, partial credit ---------

#: Students whose variants are rendered, beside the lecture's numbers (None).
VARIANT_STUDENTS = (None, "s1", "123456", "zz-9", "alice")
#: Case labels that are pure math, the same in every language (handled explicitly).
MATH_LABELS = {"1·q", "i·j", "j·i", "k·k", "j·k", "q·q*"}


def _placeholder_names() -> set[str]:
    """Every replacement field name of the messages of the .pot ({angle}, {turns}, …)."""
    names = set()
    for m in _catalog(POT):
        for text in m.id if isinstance(m.id, tuple) else (m.id,):
            names.update(f for f in _fields(text) if f.isidentifier())
    return names


PLACEHOLDERS = re.compile(
    r"\{(" + "|".join(sorted(_placeholder_names(), key=len, reverse=True)) + r")\}"
)


#: English words that no French text has: one left outside code (`…`) and math ($…$) in a
#: French rendering is a fragment that was not translated (a text made of translated and
#: untranslated parts differs from its English rendering, so comparing is not enough).
ENGLISH_WORDS = re.compile(
    r"\b(the|about|then|with|of|is|are|from|give|which|this|that|not|turned|frame|frames|"
    r"near|random|beyond|past|by|for|in|to|each|your|and|it|its|turn|turns|fixed|body|new|"
    r"axes of|exercise|matrix|answer|where|yaw|pitch|roll|generic|general|unit|inputs)\b",
    re.IGNORECASE,
)
CODE_OR_MATH = re.compile(r"`[^`]*`|\$[^$]*\$|\w+(?:\.\w+)+")  # and dotted names: sp.Matrix


def _english_left(text: str) -> list[str]:
    return ENGLISH_WORDS.findall(CODE_OR_MATH.sub(" ", text))


def _every_exercise():
    catalog_modules.load()
    for assignment in catalog_modules.MODULES:
        for exercise_id in catalog_modules.assignment_ids(assignment):
            yield get(exercise_id)


def _answer_data(exercise, wrong):
    if exercise.kind == "choice":
        return sorted(wrong)
    return exercise.serialize(wrong)  # as the student's answer travels (axis/angle, screw too)


def _rendered(exercise, params) -> dict[str, str]:
    """What the student reads of this variant, in the current language: title, statement,
    the tools rule, each known mistake (its message, and the feedback it gets when answered),
    the feedback each mistake of its factors gets,
    a wrong row of a vector's, the labels of a function exercise's inputs and its categories."""
    out = {"title": exercise.shown_title(), "statement": exercise.statement_for(params)}
    if exercise.tools is not None:
        out["tools"] = exercise.tools.reason()
    if exercise.key.mistakes is not None:
        for k, (wrong, code, message) in enumerate(exercise.mistakes_for(params)):
            if message is not None:  # None: a mistake the kind's own check names
                out[f"mistake {k} ({code})"] = _(message)
            feedback = exercise.check_data(_answer_data(exercise, wrong), params)
            if not feedback.passed:  # (the lecture's numbers may make a mistake right)
                out[f"feedback {k} ({code})"] = feedback.message
    if exercise.key.factors is not None and exercise.rule.from_rotation is not None:
        factors = normalize_factors(exercise.factors_for(params))
        for k, (code, _m, M) in enumerate(factor_candidates(factors, exercise.options.frame)):
            try:
                answer = to_numbers(exercise.rule.from_rotation(M))
            except ValueError:  # a quaternion exercise's unnormalised axis: no rotation
                continue
            feedback = exercise.check_data(answer, params)
            if not feedback.passed:
                out[f"diagnosis {k} ({code})"] = feedback.message
    rows = exercise.options.rows
    if rows:
        wrong = np.array(to_numbers(exercise.expected_for(params)), dtype=float)
        wrong[0] += 0.5
        out["wrong row"] = exercise.check_data(wrong.tolist(), params).message
    spec = exercise.key.function
    if spec is not None:
        for label, _args in spec.cases():
            out[f"label {label}"] = function_answers._shown(spec, label)
        for name, (_share, shown) in (spec.weights or {}).items():
            out[f"category {name}"] = _(shown)
    return out


def test_every_text_of_the_catalog_is_rendered_in_french():
    """For every exercise of every assignment and several students' variants, every text the
    student reads exists in French: it differs from its English rendering (a string left
    unwrapped, or unmarked, renders the same) and has all its placeholders filled in."""
    checked, same, partly, unfilled = 0, [], [], []
    for exercise in _every_exercise():
        for who in VARIANT_STUDENTS:
            params = exercise.params_for(who)
            with i18n.using("en"):
                english = _rendered(exercise, params)
            with i18n.using("fr"):
                french = _rendered(exercise, params)
            assert english.keys() == french.keys()
            for what, text in english.items():
                checked += 1
                where = f"{exercise.id} [{who}] {what}"
                if what.startswith("label ") and text in MATH_LABELS:
                    assert french[what] == text, where  # pure math: the same in French
                elif french[what] == text:
                    same.append(f"{where}: {text[:80]!r}")
                elif _english_left(french[what]):
                    partly.append(f"{where}: {_english_left(french[what])} in {french[what]!r}")
                for shown in (text, french[what]):
                    if PLACEHOLDERS.search(shown):
                        unfilled.append(f"{where}: {shown[:80]!r}")
    assert not same, f"{len(same)} texts are not translated: {same[:20]}"
    assert not partly, f"{len(partly)} texts are partly English: {partly[:20]}"
    assert not unfilled, f"placeholders left in {unfilled[:20]}"
    assert checked > 2500


def test_the_english_rendering_of_the_catalog_is_the_default():
    """Without a choice the catalog's texts are English (conftest pins ROTKIT_LANGUAGE=en)."""
    exercise = get("ex3_2a")
    assert exercise.statement_for().startswith("a) a rotation by 90° about $z$, then by 90°")
    assert exercise.shown_title() == exercise.title == "Exercice 3.2 a): two turns about fixed axes"


def test_a_constant_marked_at_import_is_translated_when_it_is_shown():
    """The catalog's messages are made at import time (N_): the language chosen afterwards,
    in the same process, is the one the student reads."""
    import sys

    from rotkit.grading.catalog.quaternions import rotate_vector_key

    # imported before the switch
    assert "rotkit.grading.catalog.quaternions.rotate_vector_key" in sys.modules
    assert rotate_vector_key.ROTATE_MISTAKES["wrong"].startswith("The second factor is Q again")
    exercise = get("ex_quat_rotate_vector")
    q, v = exercise.params["q"], exercise.params["v"]
    wrong = rotate_vector_key.sandwich(np.array(q), np.array(v), np.array(q))  # Q {0, v} Q
    assert exercise.check_data(wrong.tolist()).message.startswith("The second factor is Q again")
    grading.language("fr")
    feedback = exercise.check_data(wrong.tolist())
    assert feedback.code == "wrong"
    assert feedback.message == (
        "Le second facteur est encore Q\u00a0: ce doit être le conjugué Q* = {λ0, −λ}."
    )
    assert exercise.statement_for().startswith("$Q = (0.5,\\ 0.5,\\ 0.5,\\ 0.5)$ (scalaire en")
    title = "**Le vecteur Q {0, v} Q* (deux produits (11g))**"
    assert grading.statement("ex_quat_rotate_vector").text.startswith(title)
    assert "scalar" not in exercise.tools.reason() and "produits" in exercise.tools.reason()
    grading.language("en")
    assert exercise.check_data(wrong.tolist()).message.startswith("The second factor is Q again")


def test_the_cached_diagnosis_of_a_catalog_follows_the_language():
    """An exercise caches its factors, not their diagnoses: the messages are the language's."""
    exercise = get("ex_euler_zyx")
    factors = normalize_factors(exercise.factors_for())
    code, _message, wrong = next(factor_candidates(factors, exercise.options.frame))
    data = to_numbers(wrong)
    with i18n.using("en"):
        english = exercise.check_data(data).message
    with i18n.using("fr"):
        french = exercise.check_data(data).message
    assert code == "wrong_order" and "wrong order" in english
    assert "mauvais ordre" in french


def _rodrigues_wrong_near_pi(axis, angle):
    n = axis / np.linalg.norm(axis)
    K = np.array([[0.0, -n[2], n[1]], [n[2], 0.0, -n[0]], [-n[1], n[0], 0.0]])
    R = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    near_pi = abs(abs(np.remainder(angle + np.pi, 2 * np.pi) - np.pi) - np.pi) < 1e-6
    return R + 1.0 if near_pi else R


def _product_normalised(q_m, q_l):
    a, b = q_m[0], q_l[0]
    u, v = np.asarray(q_m[1:]), np.asarray(q_l[1:])
    q = np.concatenate([[a * b - u @ v], a * v + b * u + np.cross(u, v)])
    return q / np.linalg.norm(q)


@pytest.mark.parametrize(
    ("exercise_id", "function", "english", "french"),
    [
        (
            "ex_rodrigues",
            _rodrigues_wrong_near_pi,
            "Correct everywhere except angles near 180° (see Limitations) (75% of the points).",
            "Juste partout sauf les angles proches de 180° (voir Limitations) (75% des points).",
        ),
        (
            "ex_quat_multiply",
            _product_normalised,
            "Correct everywhere except quaternions that are not of norm 1 (do not normalise)",
            "Juste partout sauf les quaternions qui ne sont pas de norme 1 (ne normez pas)",
        ),
    ],
)
def test_partial_credit_feedback_reads_in_french(exercise_id, function, english, french):
    exercise = get(exercise_id)
    data = exercise.serialize(function)
    with i18n.using("en"):
        in_english = exercise.check_data(data)
    with i18n.using("fr"):
        in_french = exercise.check_data(data)
    assert in_english.fraction == in_french.fraction == 0.75
    assert english in in_english.message and french in in_french.message
    assert in_french.message.startswith("Faux sur ") and "For " not in in_french.message


def test_the_comparisons_of_the_function_exercises_read_in_french():
    """The messages made by the catalog's own comparisons (ok/fail in compare_…)."""
    from rotkit.grading.catalog.kinematics import matrix_to_euler_key as kinematics
    from rotkit.grading.catalog.quaternions import multiply_key

    q_m, q_l = rk.quat_from_axis_angle([1, 2, 3], 0.7), rk.quat_from_axis_angle([0, 1, 1], 2.0)
    product = rk.quat_multiply(q_m, q_l)
    R = rk.euler_to_matrix([0.5, 0.3, 0.2])
    at_lock = kinematics._locked_matrix(0.7, np.pi / 2, 0.0)
    outputs = [
        (multiply_key.compare_quat_multiply, product, [q_m, q_l]),
        (multiply_key.compare_quat_multiply, rk.quat_multiply(q_l, q_m), [q_m, q_l]),
        (multiply_key.compare_quat_multiply, rk.quat_conjugate(product), [q_m, q_l]),
        (multiply_key.compare_quat_multiply, -product, [q_m, q_l]),
        (multiply_key.compare_quat_multiply, [1.0, 0.0, 0.0, 0.0], [q_m, q_l]),
        (kinematics.compare_matrix_to_euler, [0.5, 0.3, 0.2], [R]),
        (kinematics.compare_matrix_to_euler, [0.5 + np.pi, np.pi - 0.3, 0.2 + np.pi], [R]),
        (kinematics.compare_matrix_to_euler, np.degrees([0.5, 0.3, 0.2]), [R]),
        (kinematics.compare_matrix_to_euler, [0.2, 0.3, 0.5], [R]),
        (kinematics.compare_matrix_to_euler, rk.matrix_to_euler(R, "zyx"), [R]),
        (kinematics.compare_matrix_to_euler, [0.1, 0.2, 0.3], [at_lock]),
        (kinematics.compare_matrix_to_euler, [0.1, 0.2, 0.3], [R]),
    ]
    codes = []
    for compare, output, args in outputs:
        output = np.asarray(output, dtype=float).tolist()
        with i18n.using("en"):
            english = compare(output, args)
        with i18n.using("fr"):
            french = compare(output, args)
        assert english.code == french.code
        assert english.message != french.message, english.message
        codes.append(english.code)
        with i18n.using("fr"):
            assert not compare(output, args, diagnose=False).message.startswith("Not ")
    assert codes.count("ok") == 2 and "degrees" in codes and "wrong_order" in codes
