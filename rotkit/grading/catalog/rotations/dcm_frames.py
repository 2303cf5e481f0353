"""Matrice des Cosinus directeurs: R with V1 = R V2 from two given frames (01-direction-cosines).

Both frames are given by their basis vectors (the columns) in one common reference frame {0}.
"""

from __future__ import annotations

from math import sqrt

import numpy as np

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.rotations import register
from rotkit.grading.catalog.rotations.common import GRADING_INSIDES, OTHER_LIBRARIES
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

_H = 1 / sqrt(2)
FRAMES = {
    # {1}: {0} turned by 90° about z0
    "frame1": ((0.0, 1.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    # {2}: x2 = z0, y2 = (x0 + y0)/√2, z2 = x2 × y2 = (−x0 + y0)/√2
    "frame2": ((0.0, 0.0, 1.0), (_H, _H, 0.0), (-_H, _H, 0.0)),
}


def columns(basis) -> np.ndarray:
    """The 3×3 matrix whose columns are the given basis vectors."""
    return np.array(basis, dtype=np.float64).T


def _draw(rng):
    F1 = rk.rodrigues(np.array(variants.unit_axis(rng)), variants.angle(rng))
    F2 = rk.rodrigues(np.array(variants.unit_axis(rng)), variants.angle(rng))
    return {"frame1": variants.plain(F1.T), "frame2": variants.plain(F2.T)}


def _statement(frame1, frame2):
    x1, y1, z1 = (vec(v) for v in frame1)
    x2, y2, z2 = (vec(v) for v in frame2)
    return _(
        "both frames (*repères*) are given by their basis vectors in a common reference {{0}} "
        '(rounded here; `params("ex_dcm_frames")` has all the digits): '
        "{{1}}: $\\underline x_1 = {x1}$, $\\underline y_1 = {y1}$, $\\underline z_1 = {z1}$; "
        "{{2}}: $\\underline x_2 = {x2}$, $\\underline y_2 = {y2}$, $\\underline z_2 = {z2}$. "
        "Give the direction cosine matrix $R$ of {{2}} relative to {{1}}, $V_1 = R\\,V_2$."
    ).format(x1=x1, y1=y1, z1=z1, x2=x2, y2=y2, z2=z2)


SCENARIO = Scenario(
    "ex_dcm_frames",
    FRAMES,
    _draw,
    families=lambda p: {
        "frame1": sc.angle_band(sc.rotation_angle(p["frame1"]), signed=False),
        "frame2": sc.angle_band(sc.rotation_angle(p["frame2"]), signed=False),
    },
)

ex_dcm_frames = register(
    Exercise(
        id="ex_dcm_frames",
        kind="matrix",
        title=N_("Matrice des Cosinus directeurs: R with V1 = R V2 from two given frames"),
        notebook="01-direction-cosines",
        scenario=SCENARIO,
        statement=_statement,
        tools=Tools(
            ("rotkit.dcm_from_frames", "rotkit.sym.dcm", "rotkit.sym.dcm_passive")
            + OTHER_LIBRARIES
            + GRADING_INSIDES,
            N_(
                "This exercise asks for the dot products written by you (NumPy's @ or np.dot): "
                "not dcm_from_frames, the converter being practised."
            ),
        ),
        points=2,
    )
)
