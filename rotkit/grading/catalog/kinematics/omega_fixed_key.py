"""The key of ω from R and Ṙ in the fixed frame (:mod:`.omega_fixed`), and the mistakes it
shares with the body frame's (:mod:`.omega_body_key`)."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.frames_key import FRAME_BODY, FRAME_FIXED
from rotkit.grading.catalog.kinematics.omega_fixed import ex_omega_fixed
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import _


def omega_of(R, R_dot, frame):
    return rk.angular_velocity(np.array(R), np.array(R_dot), frame)


def omega_mistakes(R, R_dot, frame):
    """ω with the sign reversed, in the other frame, and both."""
    other = "body" if frame == "fixed" else "fixed"
    right, wrong_frame = omega_of(R, R_dot, frame), omega_of(R, R_dot, other)
    product = "Ṙ Rᵀ" if frame == "fixed" else "Rᵀ Ṙ"
    frame_message = FRAME_BODY if frame == "fixed" else FRAME_FIXED
    # called when the answer is checked: the messages with parts are made in the current
    # language here (the constant ones are translated when shown)
    return [
        Mistake(
            -right,
            "inverse",
            _(
                "The sign is reversed: this is the vector of the transpose of {product} (or of "
                "{transposed}), which is −[ω]×. Read ω = (W32, W13, W21) from W = {product}."
            ).format(product=product, transposed="R Ṙᵀ" if frame == "fixed" else "Ṙᵀ R"),
        ),
        Mistake(wrong_frame, "wrong_order", frame_message),
        Mistake(
            -wrong_frame,
            "wrong_order",
            _("The frame is wrong and so is the sign. {why}").format(why=_(frame_message)),
        ),
    ]


answer_key(
    ex_omega_fixed,
    expected=lambda R, R_dot: omega_of(R, R_dot, "fixed"),
    mistakes=lambda R, R_dot: omega_mistakes(R, R_dot, "fixed"),
)
