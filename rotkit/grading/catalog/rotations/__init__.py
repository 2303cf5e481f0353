"""Part 1, the rotation-matrix assignment ``rotations`` (``solutions/rotations/``):
direction cosines, passive transform, elementary rotations (Exercice 3.1), successive
rotations about fixed and body axes (Exercices 3.2, 3.3, with "predict the frame", the order
that makes a given matrix and three turns about body axes), rotation about an axis
(Exercice 3.4, in the plane and tilted), Rodrigues (10) and matrix → axis/angle (11).

One module per scenario (the numbers a group of exercises shares), its key beside it
(``<scenario>_key.py``); :data:`SCENARIOS` lists them so that, notebook by notebook, the
exercises come in the order of the notebooks' graded cells (01-direction-cosines,
02-successive-rotations, 03-axis-angle; a test compares). ``params`` are the lecture's
numbers (the worked example of the text); each student draws their own (whole degrees, not
multiples of 45°, axes and order drawn), well posed by the one check of
:mod:`rotkit.grading.scenario`.
"""

from rotkit.grading import registry

register = registry.registrar("rotations")

SCENARIOS = (
    "dcm_frames",
    "passive",
    "elementary",
    "rodrigues",
    "two_turns",
    "predict",
    "body_turns",
    "order",
    "three_body",
    "turn_frame",
    "about_axis",
    "tilted",
    "axis_angle",
)
