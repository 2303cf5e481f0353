"""What the scenarios of part 3 share: an angular velocity drawn per student, and the tools
rule of the Euler-angle products."""

from __future__ import annotations

import random

from rotkit.grading.i18n import N_
from rotkit.grading.tools import Tools


def omega(rng: random.Random, low: float = 0.3, high: float = 2.0) -> tuple:
    """An angular velocity in rad/s: three components of three decimals, ``low`` ≤ |c| ≤
    ``high``, of different sizes (no swap of components gives it back). Three decimals, not
    one: an answer that is ω itself is then no rounder than one that is Rᵀω."""
    while True:
        w = tuple(rng.choice((-1, 1)) * round(rng.uniform(low, high), 3) for _ in range(3))
        if len({abs(c) for c in w}) == 3:
            return w


EULER_TOOLS = Tools(
    (
        "rotkit.euler_to_matrix",
        "rotkit.rotation_from_factors",
        "rotkit.compose",
        "rotkit.successive_frames",
        "rotkit.sym.euler_to_matrix",
        "scipy",
    ),
    N_(
        "Euler angles → matrix is asked as a product of rk.rot_x, rk.rot_y, rk.rot_z written "
        "by you, in the order you work out: euler_to_matrix (and compose, rotation_from_factors, "
        "SciPy's Rotation) do the ordering for you."
    ),
)
