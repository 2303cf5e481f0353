"""The student's own Hamilton product (11g), quat_multiply(q_m, q_l) → Q_M Q_L
(02-combined-rotations)."""

from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import OPTIONS
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_
from rotkit.grading.tools import numpy_only

ex_quat_multiply = register(
    Exercise(
        id="ex_quat_multiply",
        kind="function",
        options=OPTIONS,
        title=N_("Your Hamilton product (11g): quat_multiply(q_m, q_l) → Q_M Q_L"),
        notebook="02-combined-rotations",
        tools=numpy_only(N_("the Hamilton product (11g)")),
        points=2,
    )
)
