"""The key of the chain of three frames (:mod:`.transform_chain`)."""

from __future__ import annotations

import numpy as np

from rotkit.grading.catalog.quaternions.transform_chain import ex_transform_chain
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _parts(T01, T02):
    A, B = np.asarray(T01, dtype=float), np.asarray(T02, dtype=float)
    inv = np.linalg.inv
    return {
        "ok": inv(A) @ B,
        "order": B @ inv(A),
        "inverse": inv(B) @ A,
        "composed": A @ B,
        "no_inverse": B,
    }


def _mistakes(T01, T02):
    parts = _parts(T01, T02)
    return [
        Mistake(parts["order"], "wrong_order"),
        Mistake(parts["inverse"], "inverse"),
        Mistake(
            parts["composed"],
            "wrong",
            N_(
                "This is ⁰T₁ ⁰T₂, the two poses composed; ¹T₂ relates them: ⁰T₂ = ⁰T₁ ¹T₂, so "
                "¹T₂ = (⁰T₁)⁻¹ ⁰T₂."
            ),
        ),
        Mistake(
            parts["no_inverse"],
            "wrong",
            N_("This is ⁰T₂ itself, the pose of {2} in {0}; ¹T₂ = (⁰T₁)⁻¹ ⁰T₂ is its pose in {1}."),
        ),
    ]


answer_key(
    ex_transform_chain,
    expected=lambda T01, T02: _parts(T01, T02)["ok"],
    # in the order performed, so that the reversed product is ⁰T₂ (⁰T₁)⁻¹
    factors=lambda T01, T02: [np.asarray(T02, dtype=float), np.linalg.inv(T01)],
    mistakes=_mistakes,
)
