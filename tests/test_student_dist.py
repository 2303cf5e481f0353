"""``make student-dist``: built from a fresh copy of the course with a roster, the student wheel
installed into a fresh venv (the course's dependencies reached through a ``.pth`` line to this
venv's site-packages, whose own ``.pth`` hooks, the editable rotkit among them, do not run).
There: no key module, no key reachable, no solution source; the self-check, in an assignment
folder after its notebooks' own ``me(...)``, accepts every right answer computed with the key
here, names each mistake as the keyed check does, never says ✓ where the key says ✗, and tells
an id off the roster so."""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from rotkit.grading import catalog
from rotkit.grading.diagnose import factor_candidates, normalize_factors
from rotkit.grading.student_objects import to_plain

REPO = Path(__file__).resolve().parents[1]
ROSTER = ["100001", "234567", "345678"]
OFF_ROSTER = "999999"


def _copy_course(to: Path) -> None:
    files = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
        cwd=REPO, check=True, capture_output=True, text=True,
    ).stdout.split("\0")  # fmt: skip
    for name in filter(None, files):
        src = REPO / name
        if src.is_file():
            (to / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, to / name)


def _env(**extra):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "ROTKIT_"))}
    env.pop("JUPYTERHUB_USER", None)
    return {**env, **extra}


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    return build(tmp_path_factory.mktemp("student-dist"))


def build(tmp: Path) -> dict:
    """The course copied into ``tmp``, its student dist built, the wheel in a fresh venv."""
    course = tmp / "course"
    _copy_course(course)
    roster = tmp / "roster.csv"
    with roster.open("w", newline="") as f:
        csv.writer(f).writerows([["id", "name"], *[[i, f"student {i}"] for i in ROSTER]])
    subprocess.run(
        [sys.executable, "-m", "rotkit.classroom", "--root", str(course), "student-dist",
         "--roster", str(roster), "--pool", "2", "-j", "1"],
        cwd=course, env=_env(PYTHONPATH=str(course)), check=True,
    )  # fmt: skip
    fresh = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(fresh)], check=True)
    python = fresh / "bin" / "python"
    (wheel,) = (course / "dist" / "student").glob("rotkit-*.whl")
    subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--quiet", "--no-deps",
         "--no-index", "--disable-pip-version-check", str(wheel)],
        check=True, env=_env(),
    )  # fmt: skip
    site = subprocess.run(
        [python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True, capture_output=True, text=True,
    ).stdout.strip()  # fmt: skip
    Path(site, "course-dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return {"course": course, "python": python, "site": Path(site), "wheel": wheel}


def _run(dist, folder: Path, script: str, data) -> dict:
    path = folder.parent / "_check.py"
    path.write_text(script)
    (folder.parent / "_data.json").write_text(json.dumps(data))
    done = subprocess.run(
        [dist["python"], str(path), str(folder.parent / "_data.json")],
        cwd=folder, env=_env(), capture_output=True, text=True, timeout=1200,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


NO_KEY = r"""
import importlib, importlib.util, json, pkgutil, sys
import rotkit, rotkit.grading
from rotkit.grading import catalog
from rotkit.grading.exercises import Exercise, Key, KeyMissing
from rotkit.grading.function_answers import FunctionSpec
found = {"rotkit": rotkit.__file__, "problems": []}
problems = found["problems"]
modules = [m.name for m in pkgutil.walk_packages(rotkit.__path__, "rotkit.")]
for name in modules:
    if name.endswith("_key") or name.startswith("rotkit.classroom"):
        problems.append("module " + name)
    try:
        importlib.import_module(name)
    except Exception as error:
        problems.append(f"import {name}: {error!r}")
catalog.load()
for a in catalog.MODULES:
    for scenario in catalog.scenario_modules(a):
        if importlib.util.find_spec(scenario + "_key") is not None:
            problems.append("importable " + scenario + "_key")
for name, module in list(sys.modules.items()):
    if not name.startswith("rotkit"):
        continue
    for attr, value in vars(module).items():
        if getattr(value, "__module__", "") and str(value.__module__).endswith("_key"):
            problems.append(f"{name}.{attr} from a key module")
        if isinstance(value, (Key, FunctionSpec)):
            problems.append(f"{name}.{attr} is a key")
for i in catalog.ids():
    ex = catalog.get(i)
    if ex._key is not None or ex.has_key:
        problems.append(i + " has its key")
    for attr in ("expected", "factors", "mistakes", "function", "reference"):
        if attr in vars(ex):
            problems.append(f"{i}.{attr}")
    for method in ("expected_for", "factors_for", "mistakes_for"):
        try:
            getattr(ex, method)(dict(ex.params))
        except KeyMissing:
            continue
        problems.append(f"{i}.{method}() answered")
print(json.dumps(found))
"""


def test_the_student_install_holds_no_key(dist):
    import zipfile

    names = zipfile.ZipFile(dist["wheel"]).namelist()
    assert not [n for n in names if n.endswith("_key.py") or "/classroom/" in n]
    assert not [n for n in names if n.startswith(("solutions/", "tests/"))]
    assert any(n.endswith("rotkit/grading/notebook.py") for n in names)
    folder = dist["course"] / "dist" / "student" / "notebooks" / "rotations"
    found = _run(dist, folder, NO_KEY, {})
    assert found["rotkit"].startswith(str(dist["site"])), found["rotkit"]
    assert found["problems"] == []


def test_no_solution_in_the_student_notebooks(dist):
    notebooks = dist["course"] / "dist" / "student" / "notebooks"
    texts = [p.read_text() for p in notebooks.rglob("*.ipynb")]
    assert texts
    for marker in ("BEGIN SOLUTION", "END SOLUTION", "BEGIN HIDDEN TESTS"):
        assert not [t for t in texts if marker in t]
    for record in notebooks.glob(f"*/{'rotkit-course.json'}"):
        text = record.read_text()
        assert not [s for s in ROSTER if f'"{s}"' in text], "an id in clear"


CHECK = r"""
import json, re, sys
from pathlib import Path
import rotkit.grading as g
from rotkit.grading import catalog
import sympy
data = json.loads(Path(sys.argv[1]).read_text())


def answer_of(a):
    if isinstance(a, dict) and "function" in a:  # a function's source, and a wrapper of it
        import numpy as np
        space = {"np": np}
        exec(a["function"], space)
        return eval(a["wrap"], space)(space[a["name"]])
    return eval(a["sympy"], vars(sympy)) if isinstance(a, dict) and "sympy" in a else a

notebook = sorted(Path(".").glob("*.ipynb"))[0]
cells = json.loads(notebook.read_text())["cells"]
call = next("".join(c["source"]) for c in cells
            if c["cell_type"] == "code" and "me(STUDENT_ID" in "".join(c["source"]))
line = next(l for l in call.splitlines() if l.startswith("me(STUDENT_ID"))
out = {"verdicts": [], "off": None, "practice": [], "messages": []}
for student, cases in data["students"].items():
    who = eval(line.replace("STUDENT_ID", repr(student)), {"me": g.me})
    assert who.student == student, who
    for c in cases:
        fb = g.check(c["exercise"], answer_of(c["answer"]))
        out["verdicts"].append([c["exercise"], c["what"], c["code"], fb.passed, fb.code,
                                type(fb).__name__])
        if isinstance(c["answer"], dict) and "function" in c["answer"]:
            out["messages"].append([c["exercise"], c["what"], fb.message])
who = eval(line.replace("STUDENT_ID", repr(data["off"])), {"me": g.me})
fb = g.check(data["drawn"], [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
out["off"] = [who.student, who._repr_markdown_(), fb.passed, fb.message]
for i in data["practised"]:
    out["practice"].append(sorted(g.practice(i).params))
print(json.dumps(out))
"""


def _sent(answer):
    """An answer as JSON for the student's process (a SymPy object as its ``srepr``)."""
    import sympy

    if isinstance(answer, sympy.Basic | sympy.MatrixBase):
        return {"sympy": sympy.srepr(answer)}
    if isinstance(answer, list) and all(isinstance(x, str) for x in answer):
        return answer  # a choice's names (to_plain reads numbers only)
    return to_plain(answer)


def _mistakes(ex, p, expected):
    """The wrong answers the keyed check names: the known ones, the kind's generic ones, the
    factors' (other order, inverse, degrees, half angle…), each with the keyed code."""
    rule = ex.rule
    found = [(m.answer, "known") for m in ex.mistakes_for(p)]
    if rule.generic is not None and rule.comparable is not None:
        found += [(a, code) for a, code in rule.generic(expected)]
    factors = ex.factors_for(p)
    if factors is not None and rule.from_rotation is not None:
        for code, _message, M in factor_candidates(normalize_factors(factors), ex.options.frame):
            try:
                found.append((rule.from_rotation(M), code))
            except ValueError:
                continue
    return found


#: Wrong functions made from the solution's (``f``): what the lab names, by the reference.
FUNCTION_MISTAKES = {
    "rodrigues": [
        ("transposed", "lambda f: lambda n, t: np.asarray(f(n, t)).T"),
        ("degrees", "lambda f: lambda n, t: f(n, np.degrees(t))"),
        ("half angle", "lambda f: lambda n, t: f(n, t / 2)"),
    ],
    "axis_angle": [
        ("degrees", "lambda f: lambda R: (f(R)[0], np.degrees(f(R)[1]))"),
        ("half angle", "lambda f: lambda R: (f(R)[0], f(R)[1] / 2)"),
        ("inverse", "lambda f: lambda R: (-np.asarray(f(R)[0]), f(R)[1])"),
    ],
    "quat_multiply": [
        ("other order", "lambda f: lambda a, b: f(b, a)"),
        ("conjugate", "lambda f: lambda a, b: f(a, b) * np.array([1, -1, -1, -1])"),
        ("scalar last", "lambda f: lambda a, b: np.roll(f(a, b), -1)"),
    ],
    "matrix_to_euler": [
        ("degrees", "lambda f: lambda R: np.degrees(f(R))"),
        ("other order", "lambda f: lambda R: np.asarray(f(R))[::-1]"),
    ],
}


def _solution_source(exercise_id: str) -> tuple[str, str]:
    """(source, name): the solution notebook's function of a function exercise, the cell
    that defines the name its ``check("<id>", name)`` passes."""
    import re

    for path in sorted((REPO / "solutions").glob("*/*.ipynb")):
        cells = ["".join(c["source"]) for c in json.loads(path.read_text())["cells"]
                 if c["cell_type"] == "code"]  # fmt: skip
        for src in cells:
            found = re.search(rf'check\("{exercise_id}", (\w+)\)', src)
            if found:
                name = found.group(1)
                (code,) = [c for c in cells if f"def {name}(" in c]
                return code, name
    raise LookupError(exercise_id)


def _function_cases(ex, p) -> list[dict]:
    """The solution's function and the wrong ones made from it, with the keyed codes (the
    keyed check runs the fixed inputs and fresh ones)."""
    import numpy as np

    source, name = _solution_source(ex.id)
    space = {"np": np}
    exec(source, space)
    cases = []
    reference = ex.key.function.reference
    calls = f"lambda f: lambda *a: getattr(__import__('rotkit'), {reference!r})(*a)"
    for what, wrap in [("right", "lambda f: f"), ("forbidden", calls),
                       *FUNCTION_MISTAKES[reference]]:  # fmt: skip
        fb = ex.judge(ex.serialize(eval(wrap, space)(space[name])), p)
        answer = {"function": source, "name": name, "wrap": wrap}
        cases.append({"exercise": ex.id, "what": what, "answer": answer, "code": fb.code})
    return cases


@pytest.mark.parametrize("assignment", catalog.MODULES)
def test_the_key_less_self_check_agrees_with_the_key(dist, assignment):
    from rotkit.classroom import course
    from rotkit.classroom.settings import RotkitCourse

    salt = RotkitCourse(config=course.load_config(dist["course"])).salt
    students, keyed = {}, {}
    for s in ROSTER:
        cases = students.setdefault(s, [])
        for i in catalog.assignment_ids(assignment):
            ex = catalog.get(i)
            p = ex.params_for(s, salt)
            if ex.kind == "function":
                cases += _function_cases(ex, p)
                continue
            expected = ex.expected_for(p)
            answers = [(expected, "right")] + _mistakes(ex, p, expected)
            for answer, what in answers:
                answer = sorted(answer) if isinstance(answer, set) else answer
                fb = ex.judge(ex.serialize(answer), p, [("the lecture's numbers", ex.params)])
                plain = _sent(answer)
                cases.append({"exercise": i, "what": what, "answer": plain, "code": fb.code})
                keyed[(s, i, what, json.dumps(plain))] = fb.passed
    drawn = [i for i in catalog.assignment_ids(assignment) if catalog.get(i).draw is not None]
    folder = dist["course"] / "dist" / "student" / "notebooks" / assignment
    out = _run(dist, folder, CHECK, {
        "students": students, "off": OFF_ROSTER, "drawn": drawn[0], "practised": drawn,
    })  # fmt: skip
    false_pass, false_reject, named_otherwise = [], [], []
    for i, what, code, passed, got, kind in out["verdicts"]:
        unchecked = kind == "Unchecked"  # a choice: checked at grading only
        if passed and code != "ok":
            false_pass.append((i, what, code))
        if what == "right" and not passed and not unchecked:
            false_reject.append((i, got))
        if code != "ok" and not unchecked and got != code:
            named_otherwise.append((i, what, code, got))
    assert false_pass == [], false_pass
    assert false_reject == [], false_reject
    assert named_otherwise == [], named_otherwise
    assert sum(v[3] for v in out["verdicts"]) > 0
    # the function exercises: right for every student, mistakes named, never "unchecked"
    functions = [v for v in out["verdicts"] if catalog.get(v[0]).kind == "function"]
    ids = catalog.assignment_ids(assignment)
    assert len(functions) == len(ROSTER) * sum(
        2 + len(FUNCTION_MISTAKES[catalog.get(i).key.function.reference])
        for i in ids if catalog.get(i).kind == "function"
    )  # fmt: skip
    assert all(v[3] for v in functions if v[1] == "right"), functions
    assert all(v[5] != "Unchecked" for v in functions), functions
    assert len(out["messages"]) == len(functions)
    assert {v[4] for v in functions if v[1] == "forbidden"} == {"forbidden"}
    for i, what, message in out["messages"]:
        assert what == "forbidden" or "checked at grading" in message, (i, what, message)
    assert [v for v in functions if v[4] not in ("ok", "wrong")]
    student, shown, passed, message = out["off"]
    assert student is None and not passed
    assert "not on this course's list" in shown and "not on this course's list" in message
    assert all(out["practice"])


def test_a_self_study_release_says_so_and_an_id_off_the_roster_is_told(tmp_path, monkeypatch):
    """In process: a record (no commitment needed) beside the notebook; the identity cell says
    the release ships the key, and an id off the roster gets no numbers."""
    from rotkit.grading import identity, release_record
    from rotkit.grading.i18n import _

    nonce = "n" * 32
    record = {
        "format": 1, "salt": "s", "language": "en", "self_study": True, "nonce": nonce,
        "roster": {release_record.id_hash("100001", nonce): {}}, "pool": {}, "functions": {},
    }  # fmt: skip
    (tmp_path / release_record.RECORD_NAME).write_text(json.dumps(record))
    monkeypatch.chdir(tmp_path)
    for name in ("ROTKIT_STUDENT", "JUPYTERHUB_USER", "ROTKIT_SALT", "ROTKIT_RECORD"):
        monkeypatch.delenv(name, raising=False)
    try:
        on = identity.me("100001", salt="s", pattern=r"\d{6}", id_source="typed")
        assert on.student == "100001" and _(identity.SELF_STUDY) in on._repr_markdown_()
        off = identity.me(OFF_ROSTER, salt="s", pattern=r"\d{6}", id_source="typed")
        assert off.student is None and "not on this course's list" in off._repr_markdown_()
        assert _(identity.SELF_STUDY) in off._repr_markdown_()
    finally:
        release_record.use_record(None, None)
        identity.forget()
    monkeypatch.chdir(REPO)
    plain = identity.me("100001", salt="s", pattern=r"\d{6}", id_source="typed")
    assert plain.student == "100001" and plain.notes == ()
    identity.forget()


def test_the_record_holds_everyones_commitments_once(dist):
    """The exercises whose numbers are everyone's (the function exercises) are committed once
    per record, not once per roster student; each student's entry still finds them."""
    from rotkit.grading import catalog, release_record

    notebooks = dist["course"] / "dist" / "student" / "notebooks"
    records = sorted(notebooks.glob(f"*/{release_record.RECORD_NAME}"))
    assert [p.parent.name for p in records] == sorted(catalog.MODULES)
    for path in records:
        record = json.loads(path.read_text())
        ids = catalog.assignment_ids(record["assignment"])
        shared = {i for i in ids if catalog.get(i).draw is None}
        assert set(record["everyone"]) == shared, path.parent.name
        assert len(record["roster"]) == len(ROSTER)
        for own in record["roster"].values():
            assert set(own) == set(ids) - shared
        entry = release_record.roster_entry(record, ROSTER[0])
        assert set(entry) == set(ids)
        assert release_record.roster_entry(record, OFF_ROSTER) is None
