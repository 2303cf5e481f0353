"""Matrix → quaternion of a half turn (ϑ = 180°), given by its matrix: the slide's sgn formula
has nothing to go on (erratum 6) (02-combined-rotations)."""

from __future__ import annotations

import numpy as np

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import CONVERTERS, OPTIONS, not_converter
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import bmatrix
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def half_turn_matrix(axis) -> np.ndarray:
    """The half turn about ``axis``, R = 2 n nᵀ − I: exactly symmetric, so that the slide's
    differences r32 − r23, … are exactly 0, as on paper."""
    n = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return 2.0 * np.outer(n, n) - np.eye(3)


#: The lecture's half turn: 180° about x, then −90° about z (fixed axes), R_z(−90°) R_x(180°),
#: the half turn about (1, −1, 0)/√2.
HALF_TURN_AXIS = (2**-0.5, -(2**-0.5), 0.0)


def _draw(rng):
    axis = variants.unit_axis(rng)
    return {"axis": axis, "R": variants.plain(half_turn_matrix(axis))}


SCENARIO = Scenario(
    "ex_matrix_to_quat_half_turn",
    {"axis": HALF_TURN_AXIS, "R": variants.plain(half_turn_matrix(HALF_TURN_AXIS))},
    _draw,
    families=lambda p: {"axis": sc.dominant_axis(p["axis"])},
)

ex_matrix_to_quat_half_turn = register(
    Exercise(
        id="ex_matrix_to_quat_half_turn",
        kind="quaternion",
        options=OPTIONS,
        title=N_("Matrix → quaternion of a half turn (ϑ = 180°)"),
        notebook="02-combined-rotations",
        scenario=SCENARIO,
        statement=lambda axis, R: _(
            "$R_h = {R}$ (all digits in `params`), a half turn ($\\vartheta = 180°$). "
            "Give its quaternion, scalar first."
        ).format(R=bmatrix(R)),
        tools=not_converter("rk.quat_from_matrix", *CONVERTERS),
        points=1,
    )
)
