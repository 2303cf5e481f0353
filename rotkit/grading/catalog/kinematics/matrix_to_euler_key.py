"""The key of the student's matrix → ZYX angles (:mod:`.matrix_to_euler`): general angles,
quarter and half turns, at gimbal lock exactly and within 1e-9 … 1e-4 of it, and fresh ones,
judged by what the returned angles give back; partial credit by how close to the lock."""

from __future__ import annotations

import math
import random
from pathlib import Path

import numpy as np

import rotkit as rk
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics.matrix_to_euler import ex_matrix_to_euler
from rotkit.grading.checks import ATOL
from rotkit.grading.exercises import answer_key
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.function_answers import FunctionSpec, RecordedInputs
from rotkit.grading.i18n import N_, _
from rotkit.grading.plain_arrays import Invalid, as_array

rad = variants.radians
#: |cos θ| = hypot(r11, r21) below which a matrix counts as "near the lock" for partial
#: credit (a pitch within about 2.6° of ±90°), and "at the lock" (exact zeros, rounded).
NEAR_LOCK = 0.045
AT_LOCK = 1e-14


def _rounded(psi: float, theta: float, phi: float) -> np.ndarray:
    """R_z(ψ) R_y(θ) R_x(φ) rounded through its quaternion (R → q → R)."""
    return rk.quat_to_matrix(rk.quat_from_matrix(rk.euler_to_matrix([psi, theta, phi], "ZYX")))


def _locked_matrix(psi: float, theta: float, phi: float) -> np.ndarray:
    """R_z(ψ) R_y(θ) R_x(φ) with the entries that are exactly 0 at θ = ±90° set to 0 (the
    product in floating point leaves ~6e-17 there, which hides the lock from atan2)."""
    R = rk.euler_to_matrix([psi, theta, phi], "ZYX")
    return np.where(np.abs(R) < 1e-15, 0.0, R)


#: The fixed inputs as written once (``make inputs``, from :func:`derive_euler_cases`).
euler_cases = RecordedInputs(Path(__file__).with_name("matrix_to_euler_inputs.json"))


def derive_euler_cases() -> list:
    """Inputs R for a student's matrix → ZYX angles: general angles, quarter and half turns,
    at gimbal lock exactly (θ = ±90°, with exact zeros) and within 1e-12 … 1e-4 of it,
    rounded through a quaternion."""
    out = [
        (N_("the identity"), np.eye(3)),
        (N_("yaw 30°, pitch 20°, roll 10°"), rk.euler_to_matrix([rad(30), rad(20), rad(10)])),
        (
            N_("yaw −150°, pitch −70°, roll 120°"),
            rk.euler_to_matrix([rad(-150), rad(-70), rad(120)]),
        ),
        (N_("yaw 180°, pitch 0°, roll 0°"), _locked_matrix(math.pi, 0.0, 0.0)),
        (N_("roll 180° only"), _locked_matrix(0.0, 0.0, math.pi)),
        (N_("pitch exactly +90°, yaw 40°, roll 0°"), _locked_matrix(rad(40), math.pi / 2, 0.0)),
        (
            N_("pitch exactly +90°, yaw 70°, roll 25°"),
            _locked_matrix(rad(70), math.pi / 2, rad(25)),
        ),
        (
            N_("pitch exactly −90°, yaw −30°, roll 60°"),
            _locked_matrix(rad(-30), -math.pi / 2, rad(60)),
        ),
        # near the lock the matrices are rounded through a quaternion, as a matrix computed
        # in floating point is: r11, r21 (≈ d) keep only their absolute accuracy (~1e-16), and
        # atan2 of them is noise below d ≈ 1e-8 (the textbook formula's ψ, φ drift by 1e-16/d)
        (N_("pitch 1e-12 below +90°"), _rounded(rad(50), math.pi / 2 - 1e-12, rad(-20))),
        (N_("pitch 1e-10 above −90°"), _rounded(rad(-110), -math.pi / 2 + 1e-10, rad(35))),
        (N_("pitch 1e-9 below +90°"), _rounded(rad(25), math.pi / 2 - 1e-9, rad(-65))),
        (N_("pitch 1e-9 above −90°"), _rounded(rad(-140), -math.pi / 2 + 1e-9, rad(10))),
        (N_("pitch 1e-7 below +90°"), _rounded(rad(-80), math.pi / 2 - 1e-7, rad(15))),
        (N_("pitch 1e-4 above −90°"), _rounded(rad(130), -math.pi / 2 + 1e-4, rad(-75))),
    ]
    return [(label, [[list(row) for row in variants.plain(R)]]) for label, R in out]


def euler_fresh(rng: random.Random) -> list:
    """The matrix of random ZYX angles; half of the time within 1e-12 … 1e-3 of the lock,
    rounded through a quaternion."""
    psi, phi = rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi)
    if rng.random() < 0.5:
        theta = rng.choice((-1, 1)) * (math.pi / 2 - 10 ** rng.uniform(-12, -3))
        return [_rounded(psi, theta, phi).tolist()]
    theta = rng.uniform(-math.pi / 2, math.pi / 2)
    return [rk.euler_to_matrix([psi, theta, phi], "ZYX").tolist()]


def _lock_category(label, args) -> str:
    """Partial credit of ``matrix_to_euler``: how close the pitch of R is to ±90°, by
    |cos θ| = hypot(r11, r21), accurate at any distance (1 − |r31| ≈ d²/2 rounds to 0 below
    d ≈ 1e-8 and would file 1e-9 from the lock as "at" it)."""
    (R,) = args
    gap = math.hypot(float(R[0][0]), float(R[1][0]))
    if gap < AT_LOCK:
        return "at the lock"
    return "near the lock" if gap < NEAR_LOCK else "generic"


#: Half for general matrices, a quarter each at gimbal lock exactly and near it.
LOCK_WEIGHTS = {
    "generic": (0.5, N_("general matrices")),
    "at the lock": (0.25, N_("pitch exactly ±90° (gimbal lock)")),
    "near the lock": (0.25, N_("pitch near ±90°")),
}


def compare_matrix_to_euler(output, args, diagnose: bool = True) -> Feedback:
    """Right if R_z(ψ) R_y(θ) R_x(φ) of the returned angles is R (within ATOL) and the pitch
    is in [−90°, 90°]; any split of the outer angles at the lock is right."""
    (R,) = args
    R = np.array(R, dtype=np.float64)
    try:
        angles = as_array(output, (3,), _("the angles"))
    except Invalid as invalid:
        return fail(invalid.code, invalid.message[0].upper() + invalid.message[1:] + ".")

    def gives(a, convention="ZYX"):
        return bool(np.all(np.abs(rk.euler_to_matrix(a, convention) - R) <= ATOL))

    if gives(angles):
        if abs(angles[1]) > math.pi / 2 + ATOL:
            return fail(
                "wrong",
                _(
                    "These angles give R, but the pitch is outside [−90°, 90°]: take "
                    "θ = −asin(r31) (or its atan2 form), which lies in that range."
                ),
            )
        return ok(_("Correct."))
    if not diagnose:
        return fail("wrong", _("Not the angles of R."))
    if gives(np.radians(angles)):
        return fail("degrees", _("These angles are in degrees; return radians."))
    if gives(angles[::-1]):
        return fail(
            "wrong_order",
            _("The angles are returned in the order (φ, θ, ψ): return (ψ, θ, φ), yaw first."),
        )
    if gives(angles, "zyx"):
        return fail(
            "wrong_order",
            _(
                "These are the angles of R = R_x(φ) R_y(θ) R_z(ψ), turns about the fixed axes "
                "(extrinsic); ZYX is intrinsic, R = R_z(ψ) R_y(θ) R_x(φ)."
            ),
        )
    if abs(abs(R[2, 0]) - 1.0) < ATOL:
        return fail(
            "wrong",
            _(
                "At or near gimbal lock (|r31| ≈ 1) only ψ − φ (or ψ + φ) is defined, and r11, "
                "r21, r32, r33 are ≈ 0: atan2 of them is noise. Take the combination from r12, "
                "r22 (or r13, r23) there, and set φ = 0."
            ),
        )
    return fail("wrong", _("R_z(ψ) R_y(θ) R_x(φ) of these angles is not R."))


answer_key(
    ex_matrix_to_euler,
    function=FunctionSpec(
        reference="matrix_to_euler",
        cases=euler_cases,
        derive=derive_euler_cases,
        compare=compare_matrix_to_euler,
        fresh=euler_fresh,
        forbidden=("quat_from_matrix", "axis_angle", "so3_log"),
        signature="def matrix_to_euler(R)",
        category=_lock_category,
        weights=LOCK_WEIGHTS,
    ),
)
