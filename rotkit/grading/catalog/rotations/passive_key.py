"""The key of the passive-transform scenario (:mod:`.passive`)."""

from rotkit.grading.catalog.rotations.passive import ex_passive
from rotkit.grading.exercises import answer_key

# R_p = R_axis(angle)ᵀ = R_axis(−angle): as a rotation, −angle about the axis
answer_key(ex_passive, factors=lambda angle, axis="z": [(axis, -angle)])
