"""The key of the student's Rodrigues formula (:mod:`.rodrigues`): its inputs, 7 axes × 8
angles and fresh ones, judged against :func:`rotkit.rodrigues`."""

from __future__ import annotations

import math
import random
from pathlib import Path

import rotkit as rk
from rotkit.grading.catalog.rotations.edge_cases_key import (
    EDGE_WEIGHTS,
    angle_category,
    case_label,
    shown_case,
)
from rotkit.grading.catalog.rotations.rodrigues import ex_rodrigues
from rotkit.grading.checks import check_matrix_data
from rotkit.grading.exercises import answer_key
from rotkit.grading.feedback import Feedback
from rotkit.grading.function_answers import (
    EDGE_ANGLES,
    FunctionSpec,
    RecordedInputs,
    edge_axes,
    random_axis,
)
from rotkit.grading.i18n import N_

#: The fixed inputs as written once (``make inputs``, from :func:`derive_rodrigues_cases`).
rodrigues_cases = RecordedInputs(Path(__file__).with_name("rodrigues_inputs.json"))


def derive_rodrigues_cases() -> list:
    """Inputs (axis, angle) for a student's Rodrigues formula: 7 axes × 8 angles."""
    return [
        (case_label(N_("angle {angle} about {axis}"), a_label, n_label), [list(n), angle])
        for n_label, n in edge_axes()
        for a_label, angle in EDGE_ANGLES
    ]


derive_rodrigues_cases()  # the labels' parts, for shown_case


def rodrigues_fresh(rng: random.Random) -> list:
    """A random axis and an angle in [−2π, 2π]."""
    return [random_axis(rng), rng.uniform(-2 * math.pi, 2 * math.pi)]


def compare_rodrigues(output, args, diagnose: bool = True) -> Feedback:
    axis, angle = args
    factors = [(axis, angle)] if diagnose else None
    return check_matrix_data(output, rk.rodrigues(axis, angle), factors)


answer_key(
    ex_rodrigues,
    function=FunctionSpec(
        reference="rodrigues",
        cases=rodrigues_cases,
        derive=derive_rodrigues_cases,
        compare=compare_rodrigues,
        fresh=rodrigues_fresh,
        forbidden=("quat_to_matrix", "screw_to_transform"),
        signature="def rodrigues(axis, angle)",
        category=lambda label, args: angle_category(args[1]),
        weights=EDGE_WEIGHTS,
        shown=shown_case,
    ),
)
