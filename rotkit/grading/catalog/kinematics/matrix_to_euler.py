"""The student's own matrix → ZYX angles, robust at and near gimbal lock:
``matrix_to_euler(R) → (ψ, θ, φ)`` (01-euler-angles)."""

from rotkit.grading.catalog.kinematics import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_
from rotkit.grading.tools import numpy_only

ex_matrix_to_euler = register(
    Exercise(
        id="ex_matrix_to_euler",
        kind="function",
        title=N_("Your matrix → ZYX angles, robust at gimbal lock: matrix_to_euler(R) → (ψ, θ, φ)"),
        notebook="01-euler-angles",
        tools=numpy_only(N_("matrix → Euler angles")),
        points=3,
    )
)
