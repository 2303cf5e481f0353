"""Beyond the slides: slerp from Q0 to Q1 at t, along the shorter arc (Q0·Q1 < 0 on purpose)
(02-combined-rotations)."""

from __future__ import annotations

import math
from math import pi

import numpy as np

from rotkit.grading import variants
from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import OPTIONS, not_allowed, quaternion, rk_names
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import num, vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario


def arc_apart(q0, q1) -> bool:
    """The two orientations are 40° to 150° apart: far enough for slerp and nlerp to differ,
    not so far that the shorter arc is hard to tell."""
    between = 2 * math.degrees(math.acos(min(1.0, abs(float(np.dot(q0, q1))))))
    return 40 <= between <= 150


def _draw(rng):
    q0 = quaternion(variants.unit_axis(rng), variants.angle(rng, 20, 160, signed=False))
    q1 = quaternion(variants.unit_axis(rng), variants.angle(rng, 20, 160, signed=False))
    if q0 @ q1 > 0:
        q1 = -q1
    drawn = {"q0": variants.plain(q0), "q1": variants.plain(q1)}
    if arc_apart(q0, q1):
        # otherwise the key's condition refuses the candidate; t is not drawn for it (the
        # pinned draws)
        drawn["t"] = rng.choice([k for k in range(3, 18) if k != 10]) / 20
    return drawn


SCENARIO = Scenario(
    "ex_slerp",
    {
        "q0": (1.0, 0.0, 0.0, 0.0),
        "q1": variants.plain(-quaternion([1, 1, 1], 2 * pi / 3)),
        "t": 0.25,
    },
    _draw,
    families=lambda p: {"t": "t < 0.5" if p["t"] < 0.5 else "t > 0.5"},
)

ex_slerp = register(
    Exercise(
        id="ex_slerp",
        kind="quaternion",
        options=OPTIONS,
        title=N_("slerp(Q0, Q1, t) along the shorter arc"),
        notebook="02-combined-rotations",
        scenario=SCENARIO,
        statement=lambda q0, q1, t: _(
            "$Q_0 = {q0}$, $Q_1 = {q1}$ (scalar first; all digits in `params`), "
            "$t = {t}$. Give the orientation slerp$(Q_0, Q_1, t)$ on the **shorter** "
            "arc, as a unit quaternion."
        ).format(q0=vec(q0, 4), q1=vec(q1, 4), t=num(t, 2)),
        tools=not_allowed(
            *rk_names("slerp"),
            why=N_(
                "This exercise is the slerp formula, written by you with NumPy: not rk.slerp, "
                "SciPy's Slerp or another library's interpolation."
            ),
        ),
        points=1,
    )
)
