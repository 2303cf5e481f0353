"""Item statistics (rotkit.classroom.items), read by ``make report`` through the same records.

Two synthetic classes of 300 students are written into a gradebook and autograded notebooks
(as ``tests/test_classroom_report.py``'s written class), then reported by
:func:`rotkit.classroom.report.report`, whose ``reports/rotations-items.csv`` is read back.
Each student has an ability a ~ N(0, 1); logit P(right) = 0.9 + 2 a (so that the exercises
discriminate), except ``ex_passive``, answered right at random half the time (discrimination
near zero). In the *unfair* class one family, ``ex3_2a`` with ``axes=xz`` (turns about x,
then z; 1/6 of the class), has 3.5 taken off that logit (a share right of about 0.16 instead
of 0.63); in the *fair* class nobody's chance depends on the variant. Each student's family
comes from the parameters the course's salt draws for them (the catalog's own draw).

Power and false flags, computed by simulating this very model 1,000 times (``_simulate``
below: the same families' sizes, Fisher test, Holm correction and ALPHA = 0.01): the planted
family is flagged in 99.9 % of unfair classes; a fair class flags some family of its three
exercises in 2.6 % of classes (Holm bounds it by 3 × ALPHA = 3 %). The seed is fixed, so the
test is deterministic; those rates say how likely a fixed seed is to mislead.
"""

from __future__ import annotations

import csv
import json
import math
import random

import nbformat
import pytest

from rotkit.classroom import course, items, report, submissions
from rotkit.grading import catalog, scenario

pytestmark = pytest.mark.filterwarnings("ignore::sqlalchemy.exc.SAWarning")

N = 300
EXERCISES = ("ex3_2a", "ex3_4", "ex_passive")  # ex_passive: answered at random
PLANTED = ("ex3_2a", "axes=xz")
SEED = 20261218
#: The model: logit P(right) = BASE + SLOPE × ability (− PENALTY in the planted family).
BASE, SLOPE, PENALTY = 0.9, 2.0, 3.5


def _v(exercise, code):
    return {"exercise": exercise, "passed": code == "ok", "code": code,
            "message": f"{code} message"}  # fmt: skip


def _cell(gid, verdicts):
    cell = nbformat.v4.new_code_cell("grade(...)")
    cell.metadata["nbgrader"] = {"grade": True, "grade_id": gid, "points": 1.0,
                                 "locked": True, "solution": False}  # fmt: skip
    cell.metadata["rotkit"] = {"verdicts": verdicts}
    return cell


def _family(exercise, student, salt):
    ex = catalog.get(exercise)
    return ex.scenario.family(ex.params_for(student, salt))


def _answers(students, salt, unfair: bool, seed=SEED):
    """student -> exercise -> code."""
    rng = random.Random(seed)
    out = {}
    for s in students:
        ability = rng.gauss(0, 1)
        codes = {}
        for e in EXERCISES:
            if e == "ex_passive":
                p = 0.5
            else:
                logit = BASE + SLOPE * ability
                fam = _family(e, s, salt)
                if unfair and (e, f"axes={fam.get('axes')}") == PLANTED:
                    logit -= PENALTY
                p = 1 / (1 + math.exp(-logit))
            if rng.random() < p:
                codes[e] = "ok"
            elif unfair and (e, f"axes={_family(e, s, salt).get('axes')}") == PLANTED:
                codes[e] = "wrong_order" if rng.random() < 0.8 else "inverse"
            else:
                codes[e] = "inverse" if rng.random() < 0.8 else "wrong_order"
        if rng.random() < 0.03:
            codes["ex3_4"] = "no_answer"  # blank: left out of the families
        out[s] = codes
    return out


def _write_class(root, answers):
    cfg = course.load_config(root)
    cd = course.coursedir(cfg)
    with course.gradebook(cd) as gb:
        gb.update_or_create_assignment("rotations")
        gb.add_notebook("nb", "rotations")
        for e in EXERCISES:
            gb.add_grade_cell(f"c_{e}", "nb", "rotations", max_score=1.0, cell_type="code")
        for s, codes in answers.items():
            gb.add_student(s)
            gb.add_submission("rotations", s)
            for e, code in codes.items():
                gb.find_grade(f"c_{e}", "nb", "rotations", s).auto_score = float(code == "ok")
            gb.db.commit()
            folder = submissions.autograded_dir(cd, s, "rotations")
            folder.mkdir(parents=True)
            cells = [_cell(f"c_{e}", [_v(e, code)]) for e, code in codes.items()]
            nbformat.write(nbformat.v4.new_notebook(cells=cells), str(folder / "nb.ipynb"))
            state = {"assignment": "rotations", "student": s, "notebooks": {"nb": {
                "score": 0, "max_score": 3, "notes": [], "aborted": None, "codes": codes,
                "identity": []}}}  # fmt: skip
            (folder / submissions.STATE).write_text(json.dumps(state))
    return cfg


def _salt(cfg):
    from rotkit.classroom.settings import RotkitCourse

    return RotkitCourse(config=cfg).salt


STUDENTS = [f"st{k:04d}" for k in range(N)]


@pytest.fixture(scope="module", params=["unfair", "fair"])
def reported(request, tmp_path_factory):
    root = tmp_path_factory.mktemp(f"items-{request.param}")
    salt = _salt(course.load_config(root))
    answers = _answers(STUDENTS, salt, unfair=request.param == "unfair")
    cfg = _write_class(root, answers)
    ((_, page, _),) = report.report(cfg, ["rotations"])
    with open(root / "reports" / "rotations-items.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return request.param, rows, page.read_text(), answers, cfg


def test_planted_family_flagged_and_nothing_else(reported):
    kind, rows, page, *_ = reported
    assert list(rows[0]) == list(items.CSV_COLUMNS)
    flagged = {(r["exercise"], r["family"]) for r in rows if r["flag"] == "1"}
    if kind == "unfair":
        assert flagged == {PLANTED}
        assert "flagged" in page and "axes=xz" in page
    else:
        assert flagged == set()
    # every family of the drawn exercises is tested: ex3_2a's six pairs of axes, angle bands
    families = {r["family"] for r in rows if r["exercise"] == "ex3_2a"}
    assert {f"axes={a}{b}" for a in "xyz" for b in "xyz" if a != b} <= families
    assert any(f.startswith("alpha=") for f in families)


def test_counts_shares_and_discrimination(reported):
    kind, rows, _, answers, _ = reported
    by = {(r["exercise"], r["family"]): r for r in rows}
    for e in EXERCISES:
        given = [c[e] for c in answers.values() if c[e] != "no_answer"]
        row = by[(e, items.ALL)]
        assert int(row["n"]) == len(given)
        assert float(row["share_right"]) == pytest.approx(given.count("ok") / len(given), 1e-3)
    # ex3_4's blanks are left out of its families: each feature's families add up to n
    n34 = int(by[("ex3_4", items.ALL)]["n"])
    for feature in ("phi", "theta"):
        assert sum(int(r["n"]) for (e, f), r in by.items()
                   if e == "ex3_4" and f.startswith(feature + "=")) == n34  # fmt: skip
    # ability-driven exercises discriminate; the random one does not
    assert float(by[("ex3_2a", items.ALL)]["discrimination"]) > 0.1
    assert float(by[("ex3_4", items.ALL)]["discrimination"]) > 0.1
    assert abs(float(by[("ex_passive", items.ALL)]["discrimination"])) < 0.2
    planted = by[PLANTED]
    if kind == "unfair":
        assert float(planted["share_right"]) < 0.5 < float(by[("ex3_2a", items.ALL)]["share_right"])
        assert float(planted["p_value"]) < items.ALPHA


def test_mistakes_per_family(reported):
    """The shares of each code per family (the planted family's mistake is wrong_order)."""
    kind, _, _, answers, cfg = reported
    salt = _salt(cfg)
    rep = report.collect(course.coursedir(cfg), "rotations")
    stats = {it.exercise: it for it in items.item_stats(rep, salt)}
    families = {f.name: f for f in stats["ex3_2a"].families}
    for axes in ("xz", "xy"):
        expected = [c["ex3_2a"] for s, c in answers.items()
                    if _family("ex3_2a", s, salt)["axes"] == axes]  # fmt: skip
        fam = families[f"axes={axes}"]
        assert fam.n == len(expected)
        assert fam.codes == pytest.approx({c: expected.count(c) / len(expected)
                                           for c in set(expected)})  # fmt: skip
    wrong = {c: v for c, v in families["axes=xz"].codes.items() if c != "ok"}
    assert max(wrong, key=wrong.get) == ("wrong_order" if kind == "unfair" else "inverse")
    assert max(families["axes=xy"].codes, key=families["axes=xy"].codes.get) == "ok"


def test_page_escapes_what_it_shows(tmp_path):
    """The templates escape every value (autoescape, quotes as html.escape does)."""
    rep = report.Report(
        assignment="hw",
        max_score=1.0,
        students=["<b>s1</b>"],
        scores={"<b>s1</b>": 0.0},
        exercises=["ex3_2a"],
        results={("<b>s1</b>", "ex3_2a"): report.Result(
            "<b>s1</b>", "ex3_2a", 0.0, 1.0, "inverse", "it's <script>x</script>")},
    )  # fmt: skip
    rep.stats = [report.exercise_stats(rep, "ex3_2a")]
    page = report.render_html(rep)
    assert "<script>" not in page and "<b>s1" not in page
    assert "it&#x27;s &lt;script&gt;" in page and "&lt;b&gt;s1&lt;/b&gt;" in page


# --- the families every drawn scenario declares ---------------------------------------------


def _drawn_scenarios():
    catalog.load()
    seen = {}
    for e in catalog.ids():
        sc = catalog.get(e).scenario
        if sc.draw is not None:
            seen.setdefault(sc.id, (e, sc))
    return sorted(seen.values(), key=lambda es: es[1].id)


@pytest.mark.parametrize("exercise, sc", _drawn_scenarios(), ids=lambda x: getattr(x, "id", x))
def test_every_drawn_scenario_declares_small_categorical_families(exercise, sc):
    assert sc.families is not None, f"scenario {sc.id} draws but declares no families"
    ex = catalog.get(exercise)
    values: dict[str, set] = {}
    for k in range(40):
        fam = sc.family(ex.params_for(f"fam{k:03d}", "families-test"))
        assert fam, f"{sc.id}: no family for a drawn variant"
        for feature, value in fam.items():
            assert isinstance(value, str) and 0 < len(value) <= 24, (sc.id, feature, value)
            with pytest.raises(ValueError):
                float(value)  # a category, not a drawn number
            values.setdefault(feature, set()).add(value)
    for feature, seen in values.items():
        assert len(seen) <= 12, f"{sc.id}: {feature} has {len(seen)} values in 40 students"


def test_family_helpers():
    assert scenario.angle_band(math.radians(30)) == "0–90°"
    assert scenario.angle_band(math.radians(120)) == "90–180°"
    assert scenario.angle_band(math.radians(-30)) == "−90–0°"
    assert scenario.angle_band(math.radians(-120)) == "−180–−90°"
    assert scenario.angle_band(math.radians(-120), signed=False) == "0–90°"
    assert scenario.angle_band(math.radians(50), (0, 45, 90)) == "45–90°"
    assert scenario.dominant_axis((0.3, -0.9, 0.2)) == "y"
    import rotkit as rk

    R = rk.rodrigues([0.2, 0.1, 0.9], math.radians(100))
    assert scenario.rotation_angle(R) == pytest.approx(math.radians(100))
    assert scenario.dominant_axis(scenario.rotation_axis(R)) == "z"
    q = rk.quat_from_axis_angle([1.0, 0.0, 0.0], math.radians(250))
    assert scenario.quaternion_angle(q, fold=False) == pytest.approx(math.radians(250))
    assert scenario.quaternion_angle(q) == pytest.approx(math.radians(110))


def test_holm_and_correlation():
    assert items.holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert items.holm([0.5, 0.001]) == pytest.approx([0.5, 0.002])
    assert items.correlation([1, 0, 1, 0], [3, 1, 2, 0]) == pytest.approx(0.894427, 1e-5)
    assert items.correlation([1, 1, 1], [1, 2, 3]) is None
    # Fisher's exact test against a table worked by hand (hypergeometric, two-sided)
    assert items.fisher(1, 9, 11, 3) == pytest.approx(0.002759, 1e-3)


def _simulate(runs=2000, seed=1):  # pragma: no cover - how the docstring's rates were computed
    """(power, false-flag rate) of the test's model, by simulation (families drawn as the
    catalog draws them: axes 1/6 each, bands of the signed angles 1/4 each)."""
    rng = random.Random(seed)
    hits = false = 0
    for _ in range(runs):
        for unfair in (True, False):
            flagged = []
            for e, features in (("ex3_2a", (6, 4, 4)), ("ex3_4", (4, 4)), ("x", (4, 4))):
                rows = []
                for _s in range(N):
                    a = rng.gauss(0, 1)
                    fam = [rng.randrange(k) for k in features]
                    planted = unfair and e == "ex3_2a" and fam[0] == 0
                    logit = BASE + SLOPE * a - (PENALTY if planted else 0)
                    p = 0.5 if e == "x" else 1 / (1 + math.exp(-logit))
                    rows.append((fam, rng.random() < p))
                ps, names = [], []
                total = sum(r for _, r in rows)
                for i, k in enumerate(features):
                    for v in range(k):
                        inn = [r for f, r in rows if f[i] == v]
                        ri = sum(inn)
                        ps.append(items.fisher(ri, len(inn) - ri, total - ri,
                                               N - len(inn) - (total - ri)))  # fmt: skip
                        names.append((e, i, v))
                adjusted = items.holm(ps)
                flagged += [n for n, p in zip(names, adjusted, strict=True) if p < items.ALPHA]
            if unfair:
                hits += ("ex3_2a", 0, 0) in flagged
            else:
                false += bool(flagged)
    return hits / runs, false / runs
