"""The key of T⁻¹ (:mod:`.transform_inverse`): the translation −t or +Rᵀt, the rotation R."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.transform_inverse import ex_transform_inverse
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_

_INVERSE_MISTAKES = {
    "t": N_("The translation of T⁻¹ is −Rᵀt, not −t: undo the rotation of t as well."),
    "plus": N_("The translation of T⁻¹ is −Rᵀt: the sign is wrong."),
    "R": N_("The rotation part of T⁻¹ is Rᵀ (R⁻¹ = Rᵀ), not R."),
}


def _parts(T):
    T = np.asarray(T, dtype=float)
    R, t = T[:3, :3], T[:3, 3]
    H = rk.homogeneous
    return {"ok": H(R.T, -R.T @ t), "t": H(R.T, -t), "plus": H(R.T, R.T @ t), "R": H(R, -R.T @ t)}


def _mistakes(T):
    parts = _parts(T)
    return [Mistake(np.asarray(T, dtype=float), "inverse")] + [
        Mistake(parts[key], "wrong", message) for key, message in _INVERSE_MISTAKES.items()
    ]


answer_key(ex_transform_inverse, expected=lambda T: _parts(T)["ok"], mistakes=_mistakes)
