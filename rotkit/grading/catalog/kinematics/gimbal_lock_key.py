"""The key of gimbal lock (:mod:`.gimbal_lock`): proper Euler angles lock at 0° and 180°,
Tait–Bryan angles at ±90°; either way the first and third turn axes align."""

from __future__ import annotations

from rotkit.grading.catalog.kinematics.gimbal_lock import ex_gimbal_lock
from rotkit.grading.exercises import answer_key


def _lock_expected(convention: str) -> set:
    if convention[0] == convention[2]:
        return {"middle 0", "middle 180", "axes 1 and 3"}
    return {"middle minus 90", "middle plus 90", "axes 1 and 3"}


answer_key(ex_gimbal_lock, expected=_lock_expected)
