"""The key of the proper Euler angles (:mod:`.euler_zyz`): the turns about body axes."""

from rotkit.grading.catalog.kinematics.euler_zyz import ex_euler_zyz, zyz_factors
from rotkit.grading.exercises import answer_key


def _outer_angles_differ(alpha, beta, gamma) -> bool:
    """α ≠ γ: with equal outer angles the turns read the same in either order, so the
    product about fixed axes (the wrong order) is the right matrix. The core does not see
    it, as it takes a tie between angles for the exercise's structure."""
    return abs(alpha - gamma) > 1e-9


answer_key(ex_euler_zyz, factors=zyz_factors, condition=_outer_angles_differ)
