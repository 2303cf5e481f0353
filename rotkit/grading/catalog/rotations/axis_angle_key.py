"""The key of the student's matrix → axis/angle (:mod:`.axis_angle`): rotations by 0 … π
about 7 axes and fresh ones, judged against :func:`rotkit.axis_angle`."""

from __future__ import annotations

import math
import random
from pathlib import Path

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.rotations.axis_angle import ex_axis_angle
from rotkit.grading.catalog.rotations.edge_cases_key import (
    EDGE_WEIGHTS,
    angle_category,
    case_label,
    shown_case,
)
from rotkit.grading.checks import check_axis_angle_data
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

#: The fixed inputs as written once (``make inputs``, from :func:`derive_axis_angle_cases`).
axis_angle_cases = RecordedInputs(Path(__file__).with_name("axis_angle_inputs.json"))


def derive_axis_angle_cases() -> list:
    """Inputs R for a student's matrix → axis/angle (11): rotations by 0 … π about 7 axes."""
    out = []
    for n_label, n in edge_axes():
        for a_label, angle in EDGE_ANGLES[:6]:
            R = rk.rodrigues(n, angle).tolist()
            label = case_label(N_("R = rotation by {angle} about {axis}"), a_label, n_label)
            out.append((label, [R]))
    return out


derive_axis_angle_cases()  # the labels' parts, for shown_case


def axis_angle_fresh(rng: random.Random) -> list:
    """The matrix of a rotation by a random angle in [0, π] about a random axis."""
    return [rk.rodrigues(random_axis(rng), rng.uniform(0.0, math.pi)).tolist()]


def compare_axis_angle(output, args, diagnose: bool = True) -> Feedback:
    (R,) = args
    axis, angle = rk.axis_angle(np.array(R))
    return check_axis_angle_data(output, axis, angle)


answer_key(
    ex_axis_angle,
    function=FunctionSpec(
        reference="axis_angle",
        cases=axis_angle_cases,
        derive=derive_axis_angle_cases,
        compare=compare_axis_angle,
        fresh=axis_angle_fresh,
        forbidden=("quat_from_matrix", "quat_to_axis_angle", "screw_from_transform"),
        signature="def axis_angle(R)",
        category=lambda label, args: angle_category(rk.axis_angle(np.array(args[0]))[1]),
        weights=EDGE_WEIGHTS,
        shown=shown_case,
    ),
)
