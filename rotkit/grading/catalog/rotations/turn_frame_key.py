"""The key of the frame turned by hand (:mod:`.turn_frame`): the frame after the turns about
body axes, and its known wrong frames (the same turns about fixed axes, one turn or every
turn the wrong way round, the inverse), told within the exercise's angle."""

import math

from rotkit.elementary import rotation_from_factors
from rotkit.grading.catalog.rotations.predict import turns_3
from rotkit.grading.catalog.rotations.turn_frame import ex3_3_turn_frame
from rotkit.grading.checks import FRAME_CLOSE, FRAME_WITHIN, frame_mistakes, geodesic_angle
from rotkit.grading.exercises import answer_key


def _expected(**p):
    return rotation_from_factors(turns_3(**p), "body")


def _away_from_the_start(**p) -> bool:
    """The untouched frame (the identity) is far from the answer: it is not "close"."""
    import numpy as np

    return geodesic_angle(_expected(**p), np.eye(3)) > FRAME_CLOSE * FRAME_WITHIN + math.radians(5)


answer_key(
    ex3_3_turn_frame,
    expected=_expected,
    mistakes=lambda **p: frame_mistakes(turns_3(**p), "body"),
    condition=_away_from_the_start,
)
