"""The draws are a contract: the numbers every student drew before the scenarios layout
(``tests/fixtures/draws/pinned-2026.json.gz``: 300 ids per drawn exercise, the course's salt,
made once from the catalog as it was) are drawn again, except where the one well-posedness
check of :mod:`rotkit.grading.scenario` rejects the old draw. Each change is listed.

An edition may change some exercises' draws on purpose: those are declared in
:data:`EDITION_CHANGES` with the reason, their entries of the fixture are made again from
the catalog (:func:`repin`, ``python tests/test_pinned_draws.py ID …``, for the same 300
ids) and from then on pinned exactly like the others. Any change to an exercise not
declared still fails.
"""

from __future__ import annotations

import gzip
import json
import math
from pathlib import Path

import pytest

from rotkit.grading import catalog
from rotkit.grading.exercises import plain_params

PINNED = Path(__file__).parent / "fixtures" / "draws" / "pinned-2026.json.gz"


def _pinned():
    with gzip.open(PINNED, "rt") as f:
        return json.load(f)


PINS = _pinned()

#: Exercises whose draws an edition changed on purpose, and why (their fixture entries are
#: the new draws, made by :func:`repin`).
EDITION_CHANGES = {
    # third edition (issue 21 §1.5): ω of three decimals, not one, so that an answer that is
    # ω itself is no rounder than one that is Rᵀω (rotkit/grading/catalog/kinematics/common.py)
    "ex_gimbal_rates": "third edition: ω drawn with three decimals",
    "ex_quat_rate": "third edition: ω drawn with three decimals",
    "ex_drift_det": "third edition: ω drawn with three decimals",
    "ex_quat_drift": "third edition: ω drawn with three decimals",
    "ex_exact_step": "third edition: ω drawn with three decimals",
    "ex_project": "third edition: the drifted M made with an ω of three decimals",
    "ex_omega_fixed": "third edition: ω of three decimals, given in the fixed or body frame",
    "ex_omega_body": "third edition: a new question, ω_body from Euler angles of time",
    "ex_so3_log": "third edition: one draw in three near π (170°–179.9°)",
    "ex_lock_direction": "third edition: a new exercise, pinned from its first draws",
}


def _plain(params) -> dict:
    return json.loads(json.dumps(plain_params(params)))


def _same(old, new) -> bool:
    """The same numbers, to the last few ulps (a kernel computing a drawn quaternion may
    round its last digit otherwise: not another variant)."""
    if isinstance(old, dict) and isinstance(new, dict):
        return old.keys() == new.keys() and all(_same(old[k], new[k]) for k in old)
    if isinstance(old, list) and isinstance(new, list):
        return len(old) == len(new) and all(_same(a, b) for a, b in zip(old, new, strict=True))
    if isinstance(old, float | int) and isinstance(new, float | int):
        return math.isclose(old, new, rel_tol=1e-12, abs_tol=1e-12)
    return old == new


@pytest.mark.parametrize("exercise_id", sorted(EDITION_CHANGES))
def test_a_declared_edition_change_is_pinned_again_exactly(exercise_id):
    ex = catalog.get(exercise_id)
    assert exercise_id in PINS["draws"], f"{exercise_id}: declared but not repinned"
    pinned = PINS["draws"][exercise_id]
    assert len(pinned) == 300
    differ = [
        s for s, old in pinned.items() if not _same(old, _plain(ex.params_for(s, PINS["salt"])))
    ]
    assert not differ, f"{exercise_id}: {len(differ)} draws differ from the repinned ones"


@pytest.mark.parametrize("exercise_id", sorted(set(PINS["draws"]) - set(EDITION_CHANGES)))
def test_a_changed_draw_is_one_the_check_rejects(exercise_id):
    ex = catalog.get(exercise_id)
    salt = PINS["salt"]
    changed, unexplained = [], []
    for student, old in PINS["draws"][exercise_id].items():
        new = _plain(ex.params_for(student, salt))
        if _same(old, new):
            continue
        why = ex.scenario.problems(old)
        changed.append(student)
        if not why:
            unexplained.append((student, old, new))
    assert not unexplained, (
        f"{exercise_id}: {len(unexplained)} of {len(changed)} changed draws were well posed "
        f"before, e.g. {unexplained[:2]}"
    )


def test_every_pinned_exercise_is_still_drawn():
    drawn = {i for i in catalog.ids() if catalog.get(i).draw is not None}
    assert set(PINS["draws"]) <= drawn, "a pinned exercise is gone or no longer drawn"


def repin(ids) -> None:
    """Make the fixture's entries of ``ids`` again from the catalog, for the same student ids
    (a new exercise gets the ids of ``ex3_1``), and write the fixture."""
    for exercise_id in ids:
        if exercise_id not in EDITION_CHANGES:
            raise SystemExit(f"{exercise_id}: declare it in EDITION_CHANGES first, with the reason")
        ex = catalog.get(exercise_id)
        students = PINS["draws"].get(exercise_id, PINS["draws"]["ex3_1"])
        PINS["draws"][exercise_id] = {s: _plain(ex.params_for(s, PINS["salt"])) for s in students}
    PINS["draws"] = dict(sorted(PINS["draws"].items()))
    text = json.dumps(PINS, separators=(",", ":"))
    with open(PINNED, "wb") as raw, gzip.GzipFile("pinned-2026.json", "wb", 9, raw, 0) as f:
        f.write(text.encode())


if __name__ == "__main__":
    import sys

    repin(sys.argv[1:])
