"""The key of Exercice 3.2 and its (11) exercises (:mod:`.two_turns`)."""

from __future__ import annotations

from math import pi

import rotkit as rk
from rotkit.grading.catalog.rotations.two_turns import (
    ex3_2a,
    ex3_2a_axis_angle,
    ex3_2b,
    ex3_2b_axis_angle,
    turns_a,
    turns_b,
)
from rotkit.grading.exercises import answer_key


def angle_inside(frame: str):
    """The condition that both rotations (a's and b's turns, about ``frame`` axes) turn by an
    angle away from 0 and π: a near-identity or a half turn is guessed, and (11) is
    ill-conditioned there."""

    def condition(**p) -> bool:
        angles = [
            float(rk.axis_angle(rk.rotation_from_factors(turns(**p), frame))[1])
            for turns in (turns_a, turns_b)
        ]
        return all(0.3 < t < pi - 0.3 for t in angles)

    return condition


answer_key(ex3_2a, factors=turns_a, condition=angle_inside("fixed"))
answer_key(ex3_2b, factors=turns_b)
answer_key(
    ex3_2a_axis_angle, expected=lambda **p: rk.axis_angle(rk.rotation_from_factors(turns_a(**p)))
)
answer_key(
    ex3_2b_axis_angle, expected=lambda **p: rk.axis_angle(rk.rotation_from_factors(turns_b(**p)))
)
