"""Matrix → quaternion on the rotation of Exercice 3.2 b) (α about y, then β about z, fixed
axes) (02-combined-rotations); the angles are the student's own, the matrix given is theirs."""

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
from rotkit.grading.formatting import bmatrix, deg
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def given_matrix(alpha, beta) -> tuple:
    """The matrix the student is given: R_z(β) R_y(α)."""
    return variants.plain(rk.rot_z(beta) @ rk.rot_y(alpha))


def _draw(rng):
    alpha, beta = variants.angle(rng), variants.angle(rng)
    return {"alpha": alpha, "beta": beta, "R": given_matrix(alpha, beta)}


SCENARIO = Scenario(
    "ex_matrix_to_quat_3_2b",
    {**EX3_2_PARAMS, "R": given_matrix(pi / 2, pi / 2)},
    _draw,
    families=lambda p: {"alpha": sc.angle_band(p["alpha"]), "beta": sc.angle_band(p["beta"])},
)

ex_matrix_to_quat_3_2b = register(
    Exercise(
        id="ex_matrix_to_quat_3_2b",
        kind="quaternion",
        options=OPTIONS,
        title=N_("Matrix → quaternion on Exercice 3.2 b)"),
        notebook="02-combined-rotations",
        scenario=SCENARIO,
        statement=lambda alpha, beta, R: _(
            "the matrix of Exercice 3.2 b) with your angles ({alpha} about $y$, then "
            "{beta} about $z$, fixed axes), $R_b = {R}$ (all digits in "
            "`params`). Give its quaternion, scalar first."
        ).format(alpha=deg(alpha), beta=deg(beta), R=bmatrix(R)),
        tools=not_converter("rk.quat_from_matrix", *CONVERTERS),
        points=1,
    )
)
