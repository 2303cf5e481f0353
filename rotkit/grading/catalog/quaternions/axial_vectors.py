"""Polar and Axial Vectors: which of these quantities are axial vectors? (03-cost-and-transforms)

Each student gets 7 quantities, 2 to 4 of them axial; the lecture's are the slide's own list.
The quantities' names are the answer's data (the student types them): not translated.
"""

from __future__ import annotations

from rotkit.grading.catalog.quaternions import register
from rotkit.grading.catalog.quaternions.common import OPTIONS
from rotkit.grading.exercises import Exercise
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario

#: The slide's examples, then a few more of each kind (the draw takes some of each).
AXIAL = (
    "moment",
    "angular velocity",
    "angular momentum",
    "magnetic flux density",
    "spin",
    "torque",
    "angular acceleration",
    "vorticity",
)
POLAR = (
    "force",
    "velocity",
    "acceleration",
    "momentum",
    "electric field",
    "poynting vector",
    "displacement",
    "electric current density",
)
#: The slide's own list, in its order (the lecture's numbers of this exercise).
AXIAL_CHOICES = (
    "force",
    "velocity",
    "acceleration",
    "momentum",
    "electric field",
    "poynting vector",
    "moment",
    "angular velocity",
    "angular momentum",
    "magnetic flux density",
    "spin",
)


def _draw(rng):
    axial = rng.sample(AXIAL, rng.randint(2, 4))
    polar = rng.sample(POLAR, 7 - len(axial))
    chosen = axial + polar
    rng.shuffle(chosen)
    return {"quantities": tuple(chosen)}


SCENARIO = Scenario(
    "ex_axial_vectors",
    {"quantities": AXIAL_CHOICES},
    _draw,
    families=lambda p: {"axial": f"{sum(q in AXIAL for q in p['quantities'])} axial"},
)

ex_axial_vectors = register(
    Exercise(
        id="ex_axial_vectors",
        kind="choice",
        title=N_("Which of these quantities are axial vectors?"),
        notebook="03-cost-and-transforms",
        scenario=SCENARIO,
        options={**OPTIONS, "choices": AXIAL + POLAR},
        statement=lambda quantities: _(
            "which of these quantities are **axial** vectors: {quantities}? Give the set of "
            "their names (spelling as listed; case does not matter)."
        ).format(quantities=", ".join(quantities)),
        points=1,
    )
)
