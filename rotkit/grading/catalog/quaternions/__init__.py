"""Part 2, the quaternion assignment ``quaternions`` (``solutions/quaternions/``): Hamilton's
rules (11e), the quaternion of an axis/angle (11b') and back (11b) (01-quaternions); the
Hamilton product (11g), Exercice 3.5, rotating a vector with Q {0, v} Q*, quaternion ↔ matrix,
slerp (02-combined-rotations); the computational effort, T⁻¹, a chain of frames, rotation
about an axis off the origin (13), screws, polar and axial vectors (03-cost-and-transforms).

One module per scenario (the numbers a group of exercises shares), its key beside it
(``<scenario>_key.py``); :data:`SCENARIOS` lists them so that, notebook by notebook, the
exercises come in the order of the notebooks' graded cells. ``params`` are the lecture's
numbers (the worked example of the text); each student draws their own (whole degrees, not
multiples of 45°, axes off the coordinate planes), well posed by the one check of
:mod:`rotkit.grading.scenario`. Exercice 3.5 has its own numbers and axis here (it does not
follow Exercice 3.4 of the ``rotations`` catalog).
"""

from rotkit.grading import registry

register = registry.registrar("quaternions")

SCENARIOS = (
    "unit_products",
    "from_axis_angle",
    "to_axis_angle",
    "multiply",
    "about_axis",
    "rotate_vector",
    "quat_to_matrix",
    "matrix_to_quat",
    "half_turn",
    "quat_frame",
    "slerp",
    "ops_matrix",
    "ops_quaternion",
    "ops_rotate_vector",
    "transform_inverse",
    "transform_chain",
    "about_point",
    "screw",
    "axial_vectors",
)
