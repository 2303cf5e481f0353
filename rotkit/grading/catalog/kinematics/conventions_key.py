"""The key of the foreign conventions (:mod:`.conventions`): (x, y, z, w) reordered scalar
first; SciPy's lower-case sequence about fixed axes (R = R₃R₂R₁), upper case about body axes
(R = R₁R₂R₃); q_a ⊗_JPL q_b = q_b ⊗ q_a (:func:`rotkit.sym.jpl_product`). The known slips:
the four numbers read scalar first, the extrinsic/intrinsic swap, Hamilton's product in the
printed order."""

from __future__ import annotations

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.kinematics.conventions import (
    ex_jpl_product,
    ex_ros_quaternion,
    ex_scipy_euler,
)
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _hamilton(printed) -> np.ndarray:
    return np.roll(np.asarray(printed, dtype=np.float64), 1)


def _ros(q_ros, **_):
    return rk.quat_to_matrix(_hamilton(q_ros))


def _ros_mistakes(q_ros, **_):
    return [
        Mistake(
            rk.quat_to_matrix(np.asarray(q_ros)),
            "scalar_last",
            N_(
                "You read the four numbers scalar first: ROS (like SciPy and Eigen's coeffs()) "
                "prints x, y, z, w, the scalar last. Reorder them to (w, x, y, z) first."
            ),
        )
    ]


def _turns(sequence, angles_deg):
    return [(axis.lower(), np.radians(a)) for axis, a in zip(sequence, angles_deg, strict=True)]


def _euler(sequence, angles_deg, extrinsic=None):
    if extrinsic is None:
        extrinsic = sequence.islower()
    return rk.rotation_from_factors(
        _turns(sequence, angles_deg), frame="fixed" if extrinsic else "body"
    )


def _euler_mistakes(sequence, angles_deg, **_):
    return [
        Mistake(
            _euler(sequence, angles_deg, extrinsic=not sequence.islower()),
            "wrong_order",
            N_(
                "Extrinsic and intrinsic swapped: in SciPy's strings lower case turns about "
                "the fixed axes (R = R₃R₂R₁), upper case about the body's new axes "
                "(R = R₁R₂R₃). That rule is SciPy's: read each library's own documentation."
            ),
        )
    ]


def _jpl(qa_jpl, qb_jpl, **_):
    return rk.quat_multiply(_hamilton(qb_jpl), _hamilton(qa_jpl))


def _jpl_mistakes(qa_jpl, qb_jpl, **_):
    return [
        Mistake(
            rk.quat_multiply(_hamilton(qa_jpl), _hamilton(qb_jpl)),
            "wrong_order",
            N_(
                "This is Hamilton's product in the printed order. With ij = −k the cross "
                "product changes sign: q ⊗_JPL p = p ⊗ q, so q_c is q_b ⊗ q_a in Hamilton's."
            ),
        )
    ]


answer_key(ex_ros_quaternion, expected=_ros, mistakes=_ros_mistakes)
answer_key(
    ex_scipy_euler,
    expected=lambda sequence, angles_deg, **_: _euler(sequence, angles_deg),
    mistakes=_euler_mistakes,
)
answer_key(ex_jpl_product, expected=_jpl, mistakes=_jpl_mistakes)
