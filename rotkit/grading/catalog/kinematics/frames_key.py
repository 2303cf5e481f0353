"""What the keys of part 3 share: the messages of ω read in the other frame (shared by
:mod:`.omega_fixed_key` and :mod:`.omega_body_key`)."""

from rotkit.grading.i18n import N_

FRAME_BODY = N_(
    "This is ω in the body frame (axes liés au corps), [ω]× = Rᵀ Ṙ; the question asks for ω "
    "in the fixed frame (repère fixe), [ω]× = Ṙ Rᵀ. The two are related by ω_fixed = R ω_body."
)
FRAME_FIXED = N_(
    "This is ω in the fixed frame (repère fixe), [ω]× = Ṙ Rᵀ; the question asks for ω in the "
    "body frame (axes liés au corps), [ω]× = Rᵀ Ṙ. The two are related by ω_body = Rᵀ ω_fixed."
)
