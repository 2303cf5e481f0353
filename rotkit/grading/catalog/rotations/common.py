"""What the scenarios of part 1 share: the tools rules and the letters of the choices."""

from __future__ import annotations

from rotkit.grading.i18n import N_
from rotkit.grading.tools import NOTEBOOK_API, ROTATION_LIBRARIES, Tools

#: What an answer reached through the catalog would be (every exercise refuses it).
GRADING_INSIDES = (
    "rotkit.grading.exercise",
    "rotkit.grading.notebook.exercise",
    "rotkit.grading.catalog",
    "rotkit.grading.registry",
    "rotkit.grading.exercises",
)
#: Libraries that turn and compose rotations for you.
OTHER_LIBRARIES = tuple(lib for lib in ROTATION_LIBRARIES if lib not in ("rotkit", "sympy"))
#: What does the ordering of successive rotations for you.
COMPOSERS = (
    "rotkit.compose",
    "rotkit.rotation_from_factors",
    "rotkit.successive_frames",
    "rotkit.euler_to_matrix",
    "rotkit.euler",
    "rotkit.rodrigues",
    "rotkit.so3_exp",
    "rotkit.quat_to_matrix",
    "rotkit.quat_multiply",
    "rotkit.quat_from_axis_angle",
    "rotkit.rotation_about_point",
    "rotkit.sym",
)

PRODUCT_BY_HAND = Tools(
    COMPOSERS + OTHER_LIBRARIES + GRADING_INSIDES,
    N_(
        "This exercise asks for the product of elementary rotations written by you, with "
        "rk.rot_x / rk.rot_y / rk.rot_z and @ (or NumPy): not compose, rotation_from_factors, "
        "successive_frames or Euler angles, which do the ordering for you, nor SciPy's Rotation."
    ),
)
CONJUGATION_BY_HAND = Tools(
    COMPOSERS + ("rotkit.axis_angle", "rotkit.skew") + OTHER_LIBRARIES + GRADING_INSIDES,
    N_(
        "Exercise 3.4 asks for a product of elementary rotations (bring w onto x, turn, bring "
        "it back), written by you with rk.rot_x / rk.rot_y / rk.rot_z and @: not rodrigues, nor "
        "compose, quaternions or SciPy's Rotation."
    ),
)
BY_REASONING = Tools(
    GRADING_INSIDES,
    N_(
        "Answer from the drawing and your own products of rk.rot_x / rk.rot_y / rk.rot_z, not "
        "from the grader's catalog."
    ),
    # the question's own data (the candidate frames, the four options) comes through the
    # notebook's API, rotkit.grading.data
    allow=NOTEBOOK_API,
)

#: The letters of a choice among four.
LETTERS = ("A", "B", "C", "D")


def decode(labels: str, kinds: tuple) -> tuple:
    """The kinds shown as A, B, C, D: ``labels`` is a string of four digits, digit i the
    index in ``kinds`` of the option lettered LETTERS[i] (a shuffle per student)."""
    return tuple(kinds[int(c)] for c in labels)


def shuffled(rng) -> str:
    """Four labels in an order drawn with ``rng`` (for :func:`decode`)."""
    order = list("0123")
    rng.shuffle(order)
    return "".join(order)


def letter(labels: str, kinds: tuple, kind: str) -> str:
    """The letter the option ``kind`` is shown under."""
    return LETTERS[decode(labels, kinds).index(kind)]
