"""The key of ω from R and Ṙ in the body frame (:mod:`.omega_body`)."""

from rotkit.grading.catalog.kinematics.omega_body import ex_omega_body
from rotkit.grading.catalog.kinematics.omega_fixed_key import omega_mistakes, omega_of
from rotkit.grading.exercises import answer_key

answer_key(
    ex_omega_body,
    expected=lambda R, R_dot: omega_of(R, R_dot, "body"),
    mistakes=lambda R, R_dot: omega_mistakes(R, R_dot, "body"),
)
