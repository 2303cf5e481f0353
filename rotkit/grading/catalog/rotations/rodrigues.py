"""The student's own Rodrigues formula (10), robust at 0 and π (03-axis-angle)."""

from rotkit.grading.catalog.rotations import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_
from rotkit.grading.tools import numpy_only

ex_rodrigues = register(
    Exercise(
        id="ex_rodrigues",
        kind="function",
        title=N_("Your Rodrigues formula (10): rodrigues(axis, angle) → 3×3"),
        notebook="03-axis-angle",
        tools=numpy_only(N_("the Rodrigues formula (10)")),
        points=2,
    )
)
