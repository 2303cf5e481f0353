"""Gimbal lock, a reasoning exercise before the lab shows it: at which middle angles, and
which turn axes align (01-euler-angles). Each student draws a convention."""

from __future__ import annotations

from rotkit.grading.catalog.kinematics import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
PROPER_EULER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
#: The options' names are the answer's data: not translated.
LOCK_CHOICES = (
    "middle minus 90",
    "middle 0",
    "middle plus 90",
    "middle 180",
    "axes 1 and 2",
    "axes 1 and 3",
    "axes 2 and 3",
)

# the notebook's worked conventions, ZYX and ZYZ, are not drawn
SCENARIO = Scenario(
    "ex_gimbal_lock",
    {"convention": "ZYX"},
    lambda rng: {"convention": rng.choice(TAIT_BRYAN[:-1] + PROPER_EULER[:-1])},
    families=lambda p: {
        "convention": p["convention"],
        "kind": "Tait–Bryan" if len(set(p["convention"])) == 3 else "proper Euler",
    },
)

ex_gimbal_lock = register(
    Exercise(
        id="ex_gimbal_lock",
        kind="choice",
        title=N_("Gimbal lock: at which middle angles, and which axes align"),
        notebook="01-euler-angles",
        scenario=SCENARIO,
        options={"choices": LOCK_CHOICES},
        statement=lambda convention: _(
            "the convention **{convention}** (intrinsic: about {first}, then "
            "the new {second}′, then the newest {third}″), "
            "middle angles taken in (−180°, 180°]. Give `lock`, the set of the options that "
            "are true at gimbal lock: the middle angles where the Jacobian from angle rates to "
            "ω loses rank, and the pair of turn axes that are then aligned."
        ).format(
            convention=convention,
            first=convention[0].lower(),
            second=convention[1].lower(),
            third=convention[2].lower(),
        ),
        points=1,
    )
)
