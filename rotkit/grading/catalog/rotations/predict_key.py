"""The key of "predict the frame" (:mod:`.predict`): which letter is right, and what each
wrong letter means."""

from __future__ import annotations

import numpy as np

from rotkit.grading.catalog.rotations.common import letter
from rotkit.grading.catalog.rotations.predict import PREDICT_KINDS, candidates, ex3_3_predict
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_

#: The wrong-sign candidate of "predict the frame", by the turn whose sign is wrong.
_WRONG_SIGN = (
    N_(
        "That frame has the first turn the wrong way round: counter-clockwise seen from the "
        "tip of the axis is positive (right-hand rule)."
    ),
    N_(
        "That frame has the second turn the wrong way round: counter-clockwise seen from the "
        "tip of the axis is positive (right-hand rule)."
    ),
    N_(
        "That frame has the third turn the wrong way round: counter-clockwise seen from the "
        "tip of the axis is positive (right-hand rule)."
    ),
)


def _mistakes(**p):
    labels = p["labels"]
    return [
        Mistake(
            {letter(labels, PREDICT_KINDS, "body")},
            "wrong_order",
            N_(
                "That frame is where the turns lead about the body's own axes (R = R₁R₂R₃); "
                "about fixed axes the last turn stands on the left, R = R₃R₂R₁."
            ),
        ),
        Mistake(
            {letter(labels, PREDICT_KINDS, "order")},
            "wrong_order",
            N_(
                "That frame has the first two turns swapped: about fixed axes every turn acts "
                "on the frame the earlier ones left, in the order performed."
            ),
        ),
        Mistake({letter(labels, PREDICT_KINDS, "sign")}, "inverse", _WRONG_SIGN[p["sign_turn"]]),
    ]


def _frames_apart(**p) -> bool:
    """The four frames drawn, and the reference frame, differ at a glance."""
    frames = list(candidates(**p).values()) + [np.eye(3)]
    return all(
        np.abs(frames[i] - frames[j]).max() > 0.5 for i in range(len(frames)) for j in range(i)
    )


answer_key(
    ex3_3_predict,
    expected=lambda **p: {letter(p["labels"], PREDICT_KINDS, "right")},
    mistakes=_mistakes,
    condition=_frames_apart,
)
