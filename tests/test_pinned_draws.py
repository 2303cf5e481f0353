"""The draws are a contract: the numbers every student drew before the scenarios layout
(``tests/fixtures/draws/pinned-2026.json.gz``: 300 ids per drawn exercise, the course's salt,
made once from the catalog as it was) are drawn again, except where the one well-posedness
check of :mod:`rotkit.grading.scenario` rejects the old draw. Each change is listed."""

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


@pytest.mark.parametrize("exercise_id", sorted(PINS["draws"]))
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
