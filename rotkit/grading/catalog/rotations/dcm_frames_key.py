"""The key of the direction-cosine scenario (:mod:`.dcm_frames`)."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.rotations.dcm_frames import columns, ex_dcm_frames
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _mistakes(frame1, frame2):
    F1, F2 = columns(frame1), columns(frame2)
    return [
        Mistake(
            F2 @ F1.T,
            "wrong_order",
            N_(
                "This is the turn from {1} to {2} written in the reference {0} (F2 F1ᵀ), not in "
                "{1}: entry (i, j) of R is (basis vector j of {2})·(basis vector i of {1}), "
                "R = F1ᵀ F2."
            ),
        ),
    ]


def _apart_in_print(frame1, frame2) -> bool:
    """The statement prints three decimals: the answer must differ from its transpose, from
    the turn written in {0} both ways and from the identity by more than that rounding."""
    F1, F2 = columns(frame1), columns(frame2)
    E = F1.T @ F2
    others = [E.T, F2 @ F1.T, F1 @ F2.T, np.eye(3)]
    return all(np.abs(E - M).max() > 0.05 for M in others) and (
        np.abs(E.T - F2 @ F1.T).max() > 0.05
    )


answer_key(
    ex_dcm_frames,
    expected=lambda frame1, frame2: rk.dcm_from_frames(columns(frame1), columns(frame2)),
    mistakes=_mistakes,
    condition=_apart_in_print,
)
