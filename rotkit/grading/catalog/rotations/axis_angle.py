"""The student's own matrix → axis/angle (11), robust near 0 and π (03-axis-angle)."""

from rotkit.grading.catalog.rotations import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_
from rotkit.grading.tools import numpy_only

ex_axis_angle = register(
    Exercise(
        id="ex_axis_angle",
        kind="function",
        title=N_(
            "Your matrix → axis/angle (11), robust near 0 and π: axis_angle(R) → (axis, angle)"
        ),
        notebook="03-axis-angle",
        tools=numpy_only(N_("the conversion matrix → axis/angle (11)")),
        points=2,
    )
)
