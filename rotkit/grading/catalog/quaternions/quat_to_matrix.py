"""Passage entre quaternions et matrice des cosinus directeurs, quaternion → matrix, on the
rotation of Exercice 3.2 a) (α about z, then β about y, fixed axes) (02-combined-rotations).

The angles are the student's own (drawn here, not Exercice 3.2's scenario of the
``rotations`` catalog); the quaternion given is theirs.
"""

from __future__ import annotations

from math import pi

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import (
    CONVERTERS,
    EX3_2_PARAMS,
    OPTIONS,
    not_converter,
)
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg, vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def given_quaternion(alpha, beta) -> tuple:
    """The quaternion the student is given: of R_y(β) R_z(α)."""
    return variants.plain(rk.quat_from_matrix(rk.rot_y(beta) @ rk.rot_z(alpha)))


def _draw(rng):
    alpha, beta = variants.angle(rng), variants.angle(rng)
    return {"alpha": alpha, "beta": beta, "q": given_quaternion(alpha, beta)}


SCENARIO = Scenario(
    "ex_quat_to_matrix_3_2a",
    {**EX3_2_PARAMS, "q": given_quaternion(pi / 2, pi / 2)},
    _draw,
    families=lambda p: {"alpha": sc.angle_band(p["alpha"]), "beta": sc.angle_band(p["beta"])},
)

ex_quat_to_matrix_3_2a = register(
    Exercise(
        id="ex_quat_to_matrix_3_2a",
        kind="matrix",
        options=OPTIONS,
        title=N_("Quaternion → matrix on Exercice 3.2 a)"),
        notebook="02-combined-rotations",
        scenario=SCENARIO,
        statement=lambda alpha, beta, q: _(
            "$Q_a = {q}$ (scalar first; all digits in `params`), the quaternion of "
            "Exercice 3.2 a) with your angles ({alpha} about $z$, then {beta} "
            "about $y$, fixed axes). Give its rotation matrix from the slide's formula."
        ).format(q=vec(q, 4), alpha=deg(alpha), beta=deg(beta)),
        tools=not_converter("rk.quat_to_matrix", *CONVERTERS),
        points=1,
    )
)
