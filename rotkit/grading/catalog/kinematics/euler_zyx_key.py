"""The key of roll–pitch–yaw (:mod:`.euler_zyx`): the turns about body axes (the diagnosis of
their products, the other frame, the signs, degrees, is the core's)."""

from rotkit.grading.catalog.kinematics.euler_zyx import ex_euler_zyx, zyx_factors
from rotkit.grading.exercises import answer_key

answer_key(ex_euler_zyx, factors=zyx_factors)
