"""Item statistics: how hard each exercise was, whether it told strong students from weak
ones, and whether one kind of variant (a *variant family*) was harder than the others.

``make report`` adds them to ``reports/<assignment>.html`` and writes
``reports/<assignment>-items.csv``. Per exercise, from the results :mod:`rotkit.classroom.report`
reads (the gradebook's points and the recorded codes, through :mod:`rotkit.classroom.records`):

- **difficulty**: the share of the exercise's points the class got (every student with a
  result, blank answers scoring zero);
- **discrimination**: the point-biserial correlation between the exercise's points (as a share
  of its maximum) and the rest of the assignment's points (the sum over its other exercises),
  over the same students (``None`` when either is constant); an exercise that good students
  fail as often as the others has a discrimination near zero;
- per **variant family**, feature → category as the exercise's scenario declares it
  (:meth:`rotkit.grading.scenario.Scenario.family`: which axes, which angle band, which
  order…): how many answered (blank answers left out: they say nothing about the variant),
  the share right (code ``ok``), the share of each code, and Fisher's exact test of the 2 × 2
  table right / not right × this family / the other answers (two-sided,
  :func:`scipy.stats.fisher_exact`), Holm-corrected over all the families of the exercise
  (every category of every feature), flagged when the corrected p-value is below
  :data:`ALPHA`. A flag says that a family's share right differs from the rest beyond
  chance: look at its variants (an unfair draw, a check that is harder on them).

A student's family is read from the parameters the grader recomputes for them
(:meth:`rotkit.grading.exercises.Exercise.params_for` with the course's salt), or from
``params_of(student, exercise)`` when the caller has a record of the released parameters.

SciPy is used on the instructor's side only (the grader's machine), never in the student's
kernel.
"""

from __future__ import annotations

import csv
import io
import math
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field

#: Family-wise error rate of the flags of one exercise (Holm): at most this chance that a fair
#: exercise shows a flag (0.01, not 0.05: an assignment has some twenty exercises).
ALPHA = 0.01
CSV_COLUMNS = (
    "exercise",
    "family",
    "n",
    "share_right",
    "discrimination",
    "p_value",
    "flag",
    "difficulty",
)
#: The ``family`` column of an exercise's own row (the whole class).
ALL = "all"


@dataclass
class FamilyStats:
    """One variant family of one exercise: ``feature=value``."""

    feature: str
    value: str
    n: int  # students who answered (blank answers left out)
    right: int
    share_rest: float  # share right of the other answers of the exercise
    p_value: float  # Fisher's exact, two-sided, before the correction
    p_holm: float  # Holm-corrected over the exercise's families
    flag: bool
    codes: dict[str, float]  # code -> share of this family's answers, most frequent first
    discrimination: float | None = None  # within the family

    @property
    def name(self) -> str:
        return f"{self.feature}={self.value}"

    @property
    def share_right(self) -> float:
        return self.right / self.n if self.n else 0.0


@dataclass
class ItemStats:
    """One exercise's item statistics."""

    exercise: str
    students: int  # with a result
    answered: int  # of them, not blank
    right: int
    difficulty: float  # share of the points, 0..1
    discrimination: float | None
    families: list[FamilyStats] = field(default_factory=list)

    @property
    def share_right(self) -> float:
        return self.right / self.answered if self.answered else 0.0

    @property
    def flagged(self) -> list[FamilyStats]:
        return [f for f in self.families if f.flag]


def correlation(x, y) -> float | None:
    """Pearson's correlation of two equal-length sequences (the point-biserial one when
    ``x`` takes two values); ``None`` when fewer than three pairs or either is constant."""
    n = len(x)
    if n < 3:
        return None
    mx, my = math.fsum(x) / n, math.fsum(y) / n
    sxx = math.fsum((a - mx) ** 2 for a in x)
    syy = math.fsum((b - my) ** 2 for b in y)
    if sxx <= 1e-12 or syy <= 1e-12:
        return None
    sxy = math.fsum((a - mx) * (b - my) for a, b in zip(x, y, strict=True))
    return sxy / math.sqrt(sxx * syy)


def holm(p_values: list[float]) -> list[float]:
    """Holm's step-down adjusted p-values, in the order given (family-wise error rate:
    reject where the adjusted p-value is below α)."""
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    adjusted = [1.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted


def fisher(right_in: int, wrong_in: int, right_out: int, wrong_out: int) -> float:
    """Fisher's exact test of the 2 × 2 table (this family / the rest × right / not right),
    two-sided p-value."""
    from scipy.stats import fisher_exact

    return float(fisher_exact([[right_in, wrong_in], [right_out, wrong_out]]).pvalue)


def student_families(
    exercise: str, students, salt: str, params_of: Callable | None = None
) -> dict[str, dict[str, str]]:
    """student → the variant families of ``exercise``'s numbers for them (``{}`` each for an
    exercise the catalog does not know, or whose scenario draws nothing or declares no
    families). ``params_of(student, exercise)``: the released parameters when the caller has
    them (``None``: recompute them)."""
    from rotkit.grading import catalog

    try:
        ex = catalog.get(exercise)
    except KeyError:
        return {s: {} for s in students}
    scenario = ex.scenario
    if scenario.draw is None or scenario.families is None:
        return {s: {} for s in students}
    out = {}
    for s in students:
        params = params_of(s, exercise) if params_of else None
        if params is None:
            params = ex.params_for(s, salt)
        out[s] = scenario.family(params)
    return out


def item_stats(
    rep, salt: str, params_of: Callable | None = None, alpha: float = ALPHA
) -> list[ItemStats]:
    """The item statistics of every exercise of a :class:`rotkit.classroom.report.Report`."""
    results = rep.results
    students = rep.students

    def points(s, e):
        r = results.get((s, e))
        return r.points if r is not None else 0.0

    totals = {s: math.fsum(points(s, e) for e in rep.exercises) for s in students}
    out = []
    for e in rep.exercises:
        rows = [(s, results[(s, e)]) for s in students if (s, e) in results]
        top = max((r.max for _, r in rows), default=0.0)
        share = {s: (r.points / top if top else 0.0) for s, r in rows}
        rest = {s: totals[s] - r.points for s, r in rows}

        def discrimination(who, share=share, rest=rest):
            return correlation([share[s] for s in who], [rest[s] for s in who])

        answered = [(s, r) for s, r in rows if not r.blank]
        right = {s: r.code == "ok" for s, r in answered}
        item = ItemStats(
            exercise=e,
            students=len(rows),
            answered=len(answered),
            right=sum(right.values()),
            difficulty=(math.fsum(share.values()) / len(rows)) if rows else 0.0,
            discrimination=discrimination([s for s, _ in rows]),
        )
        fams = student_families(e, [s for s, _ in answered], salt, params_of)
        cells = {}  # (feature, value) -> the students of the family
        for s, _ in answered:
            for feature, value in fams[s].items():
                cells.setdefault((feature, value), []).append(s)
        tested = []
        for (feature, value), who in sorted(cells.items()):
            values = {v for (f, v) in cells if f == feature}
            n_out = item.answered - len(who)
            if len(values) < 2 or n_out <= 0:
                continue  # one category only: nothing to compare it with
            r_in = sum(right[s] for s in who)
            r_out = item.right - r_in
            codes = Counter(results[(s, e)].code for s in who)
            tested.append(
                FamilyStats(
                    feature=feature,
                    value=value,
                    n=len(who),
                    right=r_in,
                    share_rest=r_out / n_out,
                    p_value=fisher(r_in, len(who) - r_in, r_out, n_out - r_out),
                    p_holm=1.0,
                    flag=False,
                    codes={
                        c: k / len(who)
                        for c, k in sorted(codes.items(), key=lambda ck: (-ck[1], ck[0]))
                    },
                    discrimination=discrimination(who),
                )  # fmt: skip
            )
        for fam, adjusted in zip(tested, holm([f.p_value for f in tested]), strict=True):
            fam.p_holm = adjusted
            fam.flag = adjusted < alpha
        item.families = tested
        out.append(item)
    return out


def _g(x: float | None) -> str:
    return "" if x is None else f"{x:.4g}"


def csv_rows(items: list[ItemStats]) -> list[dict]:
    """One row per exercise (``family`` :data:`ALL`) and one per family of it; ``p_value``
    is Holm-corrected (the one the flag compares with :data:`ALPHA`)."""
    rows = []
    for it in items:
        rows.append(
            {"exercise": it.exercise, "family": ALL, "n": it.answered,
             "share_right": _g(it.share_right), "discrimination": _g(it.discrimination),
             "p_value": "", "flag": "", "difficulty": _g(it.difficulty)}
        )  # fmt: skip
        rows += [
            {"exercise": it.exercise, "family": f.name, "n": f.n,
             "share_right": _g(f.share_right), "discrimination": _g(f.discrimination),
             "p_value": _g(f.p_holm), "flag": "1" if f.flag else "0", "difficulty": ""}
            for f in it.families
        ]  # fmt: skip
    return rows


def csv_text(items: list[ItemStats]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
    w.writeheader()
    w.writerows(csv_rows(items))
    return buf.getvalue()


__all__ = [
    "ALPHA",
    "CSV_COLUMNS",
    "FamilyStats",
    "ItemStats",
    "correlation",
    "csv_rows",
    "csv_text",
    "fisher",
    "holm",
    "item_stats",
    "student_families",
]
