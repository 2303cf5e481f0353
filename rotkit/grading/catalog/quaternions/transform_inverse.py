"""The inverse T⁻¹ of a homogeneous transform (12), by blocks: [Rᵀ, −Rᵀt; 0, 1]
(03-cost-and-transforms)."""

from __future__ import annotations

from math import pi

import rotkit as rk
from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import OPTIONS, not_allowed, random_transform
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import bmatrix
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

SCENARIO = Scenario(
    "ex_transform_inverse",
    {"T": variants.plain(rk.homogeneous(rk.rodrigues([1, 1, 1], 2 * pi / 3), [1.0, 0.0, 0.5]))},
    lambda rng: {"T": variants.plain(random_transform(rng))},
    families=lambda p: {
        "axis": sc.dominant_axis(sc.rotation_axis(p["T"])),
        "angle": sc.angle_band(sc.rotation_angle(p["T"]), signed=False),
    },
)

ex_transform_inverse = register(
    Exercise(
        id="ex_transform_inverse",
        kind="transform",
        options=OPTIONS,
        title=N_("The inverse T⁻¹ of a homogeneous transform (12)"),
        notebook="03-cost-and-transforms",
        scenario=SCENARIO,
        statement=lambda T: _(
            "$T = {T}$ (all digits in `params`). Give $T^{{-1}}$ by blocks, from $R$ and $t$."
        ).format(T=bmatrix(T)),
        tools=not_allowed(
            "numpy.linalg.inv",
            "numpy.linalg.pinv",
            "numpy.linalg.solve",
            "numpy.linalg.lstsq",
            "numpy.linalg.tensorinv",
            "scipy.linalg",
            why=N_(
                "T⁻¹ is to be written by blocks from R and t (R⁻¹ = Rᵀ): not with "
                "np.linalg.inv or another solver."
            ),
        ),
        points=1,
    )
)
