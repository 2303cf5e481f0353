"""Variants per student: seeds, identity, statements, other variants, practice, tools rules."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotkit as rk
from rotkit.grading import (
    check,
    grade,
    identity,
    me,
    params,
    practice,
    statement,
    variants,
    verdict,
)
from rotkit.grading.exercises import Mistake
from rotkit.grading.notebook import NoIdentity
from rotkit.grading.payload import make_payload
from rotkit.grading.registry import register
from rotkit.grading.tools import (
    Tools,
    answer_cells,
    forbidden_in_answer,
    forbidden_uses,
    numpy_only,
)
from tests.defining import define

TURNS = define(
    id="test_variant_turns",
    kind="matrix",
    title="Two turns about fixed axes",
    params={"first": "z", "second": "y", "alpha": math.pi / 2, "beta": math.pi / 2},
    factors=lambda first, second, alpha, beta: [(first, alpha), (second, beta)],
    draw=lambda rng: {
        **dict(zip(("first", "second"), variants.two_axes(rng), strict=True)),
        "alpha": math.radians(variants.angle_deg(rng)),
        "beta": math.radians(variants.angle_deg(rng)),
    },
    statement=lambda first, second, alpha, beta: (
        f"a rotation by {math.degrees(alpha):.0f}° about {first}, then by "
        f"{math.degrees(beta):.0f}° about the fixed {second} axis"
    ),
    tools=Tools(("rotkit.compose", "rotkit.rotation_from_factors"), "Multiply the turns yourself."),
)
register(TURNS, replace=True)


def answer_for(p):
    return rk.rotation_from_factors([(p["first"], p["alpha"]), (p["second"], p["beta"])])


@pytest.fixture(autouse=True)
def no_identity(monkeypatch):
    for name in ("ROTKIT_STUDENT", "JUPYTERHUB_USER", "ROTKIT_SALT"):
        monkeypatch.delenv(name, raising=False)
    identity.forget()
    yield
    identity.forget()


# --- seeds ---------------------------------------------------------------------------------------


def test_a_seed_is_the_same_for_the_same_three_and_differs_otherwise():
    s = variants.seed("salt", "ex", "123456")
    assert s == variants.seed("salt", "ex", "123456")
    assert len({s, variants.seed("salt2", "ex", "123456"), variants.seed("salt", "ex2", "123456"),
                variants.seed("salt", "ex", "123457")}) == 4  # fmt: skip


def test_two_students_get_different_numbers_and_fail_with_each_others_answers():
    a, b = TURNS.params_for("111111", "s"), TURNS.params_for("222222", "s")
    assert a != b
    assert TURNS.check(answer_for(a), a).passed
    wrong = TURNS.judge(TURNS.serialize(answer_for(b)), a, [("another student's numbers", b)])
    assert not wrong.passed and wrong.code == "other_variant"
    assert "another student's numbers" in wrong.message


def test_the_salt_changes_every_variant():
    assert TURNS.params_for("111111", "2026") != TURNS.params_for("111111", "2027")


def test_draws_are_well_posed_for_many_students():
    for k in range(300):
        p = TURNS.params_for(f"{k:06d}", "s")
        assert TURNS.ambiguities(p) == [], (k, p)
        assert p["first"] != p["second"]
        for angle in (p["alpha"], p["beta"]):
            assert round(math.degrees(angle)) % 45 != 0


def test_the_quarter_turns_of_the_lecture_are_ambiguous_and_so_never_drawn():
    assert TURNS.ambiguities(dict(TURNS.params)), "at 90°, two mistakes give the same matrix"


def test_two_known_mistakes_of_one_code_with_other_messages_are_kept_apart():
    """The first listed would hide the second, whose message tells another story; with the
    same message, nothing is hidden."""
    told = define(
        id="test_same_code", kind="number", params={"a": 2.0}, expected=lambda a: a,
        mistakes=lambda a: [Mistake(2 * a, "wrong", "doubled"), Mistake(a * a, "wrong", "squared")],
    )  # fmt: skip
    assert told.ambiguities({"a": 2.0}), "2a and a² are both 4"
    assert told.ambiguities({"a": 3.0}) == []
    alike = define(
        id="test_same_story", kind="number", params={"a": 2.0}, expected=lambda a: a,
        mistakes=lambda a: [Mistake(2 * a, "wrong", "off"), Mistake(a * a, "wrong", "off")],
    )  # fmt: skip
    assert alike.ambiguities({"a": 2.0}) == []


def test_a_draw_that_is_never_well_posed_is_the_authors_error():
    bad = define(
        id="test_never_posed", kind="matrix", params={"a": 0.0},
        factors=lambda a: [("x", a), ("x", a)], draw=lambda rng: {"a": math.pi / 2},
    )  # fmt: skip
    with pytest.raises(RuntimeError, match="no well-posed variant"):
        bad.params_for("111111")


@pytest.mark.parametrize("bad", ["", "12", "1234567", "abcdef", " 12345x"])
def test_a_student_id_of_the_wrong_form_is_refused_with_the_form(bad):
    with pytest.raises(ValueError, match=r"expected the form"):
        variants.check_student_id(bad, r"\d{6}")
    assert variants.check_student_id(" 123456 ", r"\d{6}") == "123456"


# --- identity in the kernel ----------------------------------------------------------------------


def test_no_identity_says_so_instead_of_judging_against_someone_elses_numbers():
    who = me("")
    assert who.student is None and "STUDENT_ID" in who.problem
    feedback = check("test_variant_turns", answer_for(TURNS.params))
    assert not feedback.passed and feedback.code == "no_identity"
    with pytest.raises(NoIdentity, match="No student id yet"):
        params("test_variant_turns")
    with pytest.raises(AssertionError, match="No student id yet"):
        grade("test_variant_turns", answer_for(TURNS.params))
    assert "No student id yet" in statement("test_variant_turns")._repr_markdown_()


def test_a_typed_id_is_checked_against_the_courses_form():
    assert me("12x", pattern=r"\d{6}", salt="s").student is None
    assert "does not look like a student id" in identity.current().problem
    who = me("123456", pattern=r"\d{6}", salt="s")
    assert who.student == "123456" and who.source == "typed"


def test_the_graders_id_wins_over_the_hub_and_the_typed_id(monkeypatch):
    monkeypatch.setenv("JUPYTERHUB_USER", "jdoe")
    assert me("123456", salt="s", pattern=r"\d{6}").student == "jdoe"
    monkeypatch.setenv("ROTKIT_STUDENT", "654321")
    monkeypatch.setenv("ROTKIT_SALT", "graders-salt")
    who = me("123456", salt="s", pattern=r"\d{6}")
    assert (who.student, who.salt, who.typed) == ("654321", "graders-salt", "123456")


def test_the_students_own_numbers_pass_and_the_lectures_are_told_apart():
    me("123456", salt="s", pattern=r"\d{6}")
    mine = params("test_variant_turns")
    assert mine == TURNS.params_for("123456", "s")
    assert check("test_variant_turns", answer_for(mine)).passed
    lecture = check("test_variant_turns", answer_for(TURNS.params))
    assert lecture.code == "other_variant" and "lecture" in lecture.message
    shown = statement("test_variant_turns")._repr_markdown_()
    assert f"{math.degrees(mine['alpha']):.0f}°" in shown and "Your numbers" in shown


def test_the_trusted_verdict_recomputes_the_students_numbers():
    p = TURNS.params_for("123456", "s")
    payload = make_payload(TURNS, TURNS.serialize(answer_for(p)))
    assert verdict("test_variant_turns", payload, student="123456", salt="s").passed
    other = verdict("test_variant_turns", payload, student="654321", salt="s", others=["123456"])
    assert other.code == "other_variant" and other.points == 0
    assert verdict("test_variant_turns", payload, student="654321", salt="s").code != "ok"


def test_practice_variants_are_fresh_and_never_the_graded_one():
    me("123456", salt="s", pattern=r"\d{6}")
    drills = [practice("test_variant_turns") for _ in range(5)]
    assert len({tuple(sorted(d.params.items())) for d in drills}) == 5
    d = drills[0]
    assert d.check(answer_for(d.params)).passed
    assert d.check(answer_for(d.params)).message.startswith("Practice")
    assert "Practice variant" in d._repr_markdown_()
    assert check("test_variant_turns", answer_for(params("test_variant_turns"))).passed
    fixed = register(
        define(id="test_fixed_numbers", kind="number", expected=lambda: 1.0), replace=True
    )
    with pytest.raises(ValueError, match="same numbers for everyone"):
        practice(fixed.id)


# --- tools rules ---------------------------------------------------------------------------------

SETUP = "import numpy as np\nimport rotkit as rk\nfrom rotkit import compose\nimport importlib\n"
RULE = ("rotkit.compose",)


@pytest.mark.parametrize(
    "source",
    [
        "R = rk.compose(rk.rot_z(1), rk.rot_y(2))",
        "R = compose(a, b)",
        "c = rk.compose\nR = c(a, b)",
        "R = getattr(rk, 'compose')(a, b)",
        "from rotkit import compose as cc\nR = cc(a)",
        "import rotkit.elementary as e\nR = e.compose(a)",
        "m = importlib.import_module('rotkit')\nR = m.compose(a)",
        "R = __import__('rotkit').compose(a)",
        "R = eval('rk.compose(a)')",
        "R = getattr(rk, 'com' + 'pose')(a)",
    ],
)
def test_every_form_of_a_forbidden_call_is_seen(source):
    assert forbidden_uses(source, RULE, SETUP)


@pytest.mark.parametrize(
    "source", ["R = rk.rot_y(2) @ rk.rot_z(1)", "R = np.eye(3)", "x = 'compose'", "R = composed"]
)
def test_honest_answers_pass_the_rule(source):
    assert forbidden_uses(source, RULE, SETUP) == []


def test_numpy_only_allows_the_notebooks_own_params_and_check():
    rule = numpy_only("the Rodrigues formula").forbid
    cell = "p = params('ex')\nfrom rotkit.grading import check\nR = np.eye(3) * p['a']"
    context = SETUP + "from rotkit.grading import params\nimport rotkit.grading as g\n"
    assert forbidden_uses(cell, rule, context) == []
    assert forbidden_uses("x = g.params('ex')", rule, context) == []
    grader = "x = rk.grading.catalog.get('ex').expected_for({})"
    assert forbidden_uses(grader, rule, context) == [
        "rotkit.grading.catalog.get"
    ] or forbidden_uses(grader, rule, context)


def test_numpy_only_refuses_scipy_and_rotkit_but_not_numpy():
    rule = numpy_only("the Rodrigues formula").forbid
    scipy_way = (
        "from scipy.spatial.transform import Rotation\n"
        "def rodrigues(axis, angle):\n    return Rotation.from_rotvec(axis * angle).as_matrix()"
    )
    assert forbidden_uses(scipy_way, rule, SETUP)
    assert forbidden_uses("def f(a, t):\n    return rk.rodrigues(a, t)", rule, SETUP)
    own = "def f(a, t):\n    K = np.cross(np.eye(3), a)\n    return np.eye(3) + np.sin(t) * K"
    assert forbidden_uses(own, rule, SETUP) == []


@pytest.mark.parametrize(
    "source",
    [
        "R_a = exercise('test_variant_turns').expected_for(params('test_variant_turns'))",
        "R_a = get('test_variant_turns').expected_for(None)",
        "import rotkit.grading.catalog as c\nR_a = c.get('test_variant_turns').expected_for(None)",
        "R_a = rk.grading.verdict",
    ],
)
def test_no_exercise_takes_its_answer_from_the_grader(source):
    context = SETUP + "from rotkit.grading import exercise, get, params\n"
    cells = [context, source, "check('test_variant_turns', R_a)"]
    refused = TURNS.forbidden(cells, 2)
    assert refused is not None and "grader" in refused.message
    rules_free = define(id="test_no_tools", kind="number", expected=lambda: 1.0)
    cells = [context, source.replace("R_a", "x"), "check('test_no_tools', x)"]
    assert rules_free.forbidden(cells, 2) is not None, "every exercise refuses the grader"


def test_the_answer_is_traced_back_through_the_cells_that_made_it():
    cells = [SETUP, "tmp = rk.compose(a, b)", "x = 1", "R_a = None\nR_a = tmp + 0",
             "check('test_variant_turns', R_a)"]  # fmt: skip
    assert answer_cells(cells, 4, "test_variant_turns") == [1, 3]
    assert forbidden_in_answer(cells, 4, "test_variant_turns", RULE) == ["rotkit.compose"]
    refused = TURNS.forbidden(cells, 4)
    assert refused.code == "forbidden" and "Multiply the turns yourself" in refused.message
    honest = [SETUP, "R_a = rk.rot_y(1) @ rk.rot_z(2)", "check('test_variant_turns', R_a)"]
    assert TURNS.forbidden(honest, 2) is None


def test_a_forbidden_call_scores_zero_in_the_kernel_even_when_right():
    from IPython.core.interactiveshell import InteractiveShell

    shell = InteractiveShell.instance()  # the one other tests may have made already
    shell.run_cell(
        store_history=True, raw_cell="import rotkit as rk\nfrom rotkit.grading import check, me"
    )
    shell.run_cell(store_history=True, raw_cell="me('123456', salt='s', pattern=r'\\d{6}')")
    p = TURNS.params_for("123456", "s")
    shell.user_ns["_p"] = p
    shell.run_cell(
        store_history=True,
        raw_cell="R = rk.compose(rk.elementary.factor_rotation(_p['first'], _p['alpha']),"
        " rk.elementary.factor_rotation(_p['second'], _p['beta']))",
    )
    shell.run_cell(store_history=True, raw_cell="_fb = check('test_variant_turns', R)")
    assert shell.user_ns["_fb"].code == "forbidden"
    assert np.allclose(shell.user_ns["R"], answer_for(p))
    shell.run_cell(store_history=True, raw_cell="R2 = rk.rot_x(0.1) @ R")
    shell.run_cell(store_history=True, raw_cell="R3 = R2")
    shell.run_cell(store_history=True, raw_cell="_fb = check('test_variant_turns', R3)")
    assert shell.user_ns["_fb"].code == "forbidden", "traced back through R3 = R2 = … compose"


# --- the release carries the course's settings ---------------------------------------------------


def test_the_release_stamps_the_salt_into_the_identity_cell():
    import nbformat
    from traitlets.config import Config

    from rotkit.classroom.release import StampCourse

    cell = nbformat.v4.new_code_cell('STUDENT_ID = ""  # your id\nme(STUDENT_ID)')
    config = Config({"RotkitCourse": {"salt": "epfl-2031", "student_id_pattern": r"\d{6}"}})
    stamped, _ = StampCourse(config=config).preprocess_cell(cell, {}, 0)
    assert "me(STUDENT_ID, salt='epfl-2031', pattern='\\\\d{6}')" in stamped.source
    namespace = {"me": lambda sid, salt, pattern: (salt, pattern), "STUDENT_ID": ""}
    exec(stamped.source.splitlines()[1], namespace)  # the stamped call is valid Python


def test_every_released_notebook_carries_the_courses_salt():
    """The committed release was made with the stamp (a student on a hub has no config)."""
    import json
    from pathlib import Path

    from rotkit.grading.identity import course_settings

    root = Path(__file__).resolve().parents[1]
    salt = course_settings(root)["salt"]
    released = sorted((root / "notebooks").glob("*/*.ipynb"))
    assert released
    for path in released:
        sources = ["".join(c["source"]) for c in json.loads(path.read_text())["cells"]]
        stamped = [s for s in sources if f"me(STUDENT_ID, salt={salt!r}" in s]
        assert len(stamped) == 1, f"{path.name}: no identity cell stamped with the course's salt"


def test_only_the_statements_that_made_the_answer_count():
    """A course cell that defines the units and also demonstrates rk.compose does not taint
    an answer that uses the units; a function's own locals are not the cell's names."""
    demo = "i, j = np.eye(3)[0], np.eye(3)[1]\nm = rk.compose\nprint(m(rk.rot_x(1)))"
    answer = (
        "def f(n):\n    x, y, z = n\n    return np.outer(n, n) * x\n"
        "R_a = f(i + j)\nR_a = [v for v in R_a]"
    )
    assert TURNS.forbidden([SETUP, demo, answer, "check('test_variant_turns', R_a)"], 3) is None
    tainted = "i = rk.compose(rk.rot_x(1))[0]"
    cells = [SETUP, tainted, answer, "check('test_variant_turns', R_a)"]
    assert TURNS.forbidden(cells, 3) is not None


def test_a_change_in_place_is_traced_too():
    cells = [
        SETUP,
        "R_a = np.eye(3)",
        "R_a[:] = rk.compose(a, b)",
        "check('test_variant_turns', R_a)",
    ]
    assert answer_cells(cells, 3, "test_variant_turns") == [1, 2]


def test_the_tools_rule_reads_each_cell_once_and_long_cells_alike():
    """The cells of a notebook are read once (the course's cells repeat in every submission,
    the kernel's history at every self-check); a long cell is read at each use, not kept;
    either way the rule finds the same uses."""
    from rotkit.grading import tools

    answer = "R_a = rk.compose([('z', 0.3), ('x', 0.2)])"
    padding = "\n".join(f"data_{k} = {k}" for k in range(3000))  # over the cached size
    call = "grade('test_variant_turns', R_a)"
    for cells in ([SETUP, answer, call], [SETUP, padding + "\n" + answer, call]):
        first = tools.forbidden_in_answer(cells, 2, "test_variant_turns", RULE)
        hits = tools._cached_cell.cache_info().hits
        assert tools.forbidden_in_answer(cells, 2, "test_variant_turns", RULE) == first
        assert first == ["rotkit.compose"]
        assert tools._cached_cell.cache_info().hits > hits  # SETUP at least, from the cache
    assert len(cells[1]) > tools._CACHED_CELL_CHARS
