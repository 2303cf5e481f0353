"""Exercises of part 3, the assignment ``kinematics`` (solutions/kinematics/), beyond the
slides: Euler angles and roll–pitch–yaw with gimbal lock (01-euler-angles), angular
velocity, the quaternion rate and Rodrigues as exp/log (02-angular-velocity), and
integration with its drift off SO(3) (03-integration-drift).

Registered in the order of the notebooks; ids and total are computed (:data:`IDS`,
:data:`TOTAL_POINTS`). Every exercise with numbers draws them per student (``draw``: whole
degrees, not multiples of 45°, via :mod:`rotkit.grading.variants`), and its ``params`` are
the numbers of the notebook's worked example. Mistakes the generic checks cannot know about
(ω read in the other frame, the ½ of q̇ forgotten, the drift of one column for the drift of
the determinant) are listed in ``mistakes``; messages never contain the expected answer. The
inputs of the write-your-own ``matrix_to_euler`` stand beside it.
"""

from __future__ import annotations

import functools
import math
import random

import numpy as np

import rotkit as rk
from rotkit.grading import registry, variants
from rotkit.grading.catalog._legacy import legacy_exercise as Exercise
from rotkit.grading.checks import ATOL
from rotkit.grading.coerce import Invalid, as_array
from rotkit.grading.diagnose import compose_factors, factor_candidates, normalize_factors
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.functions import FunctionSpec
from rotkit.grading.i18n import N_, _, current
from rotkit.grading.tools import Tools, numpy_only

register = registry.registrar("kinematics")

rad = variants.radians


def _deg(angle: float) -> str:
    """An angle in radians as the whole degrees it was drawn in: "−35°"."""
    return f"{math.degrees(angle):.0f}°".replace("-", "−")


def _num(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}f}".replace("-", "−")


def _vec(v, digits: int = 4) -> str:
    return "(" + ", ".join(_num(float(c), digits) for c in v) + ")"


def _bmatrix(M, digits: int = 4) -> str:
    rows = [" & ".join(_num(float(c), digits) for c in row) for row in np.asarray(M)]
    return r"\begin{bmatrix}" + r" \\ ".join(rows) + r"\end{bmatrix}"


def _frozen(a) -> tuple:
    """An array as nested tuples of floats (parameters the student cannot alter by mistake)."""
    a = np.asarray(a, dtype=np.float64)
    if a.ndim == 1:
        return tuple(float(x) for x in a)
    return tuple(_frozen(row) for row in a)


def _omega(rng: random.Random, low: float = 0.3, high: float = 2.0) -> tuple:
    """An angular velocity in rad/s: three components of one decimal, ``low`` ≤ |c| ≤ ``high``,
    of different sizes (no swap of components gives it back)."""
    while True:
        w = tuple(rng.choice((-1, 1)) * round(rng.uniform(low, high), 1) for _ in range(3))
        if len({abs(c) for c in w}) == 3:
            return w


_FRAME_BODY = N_(
    "This is ω in the body frame (axes liés au corps), [ω]× = Rᵀ Ṙ; the question asks for ω "
    "in the fixed frame (repère fixe), [ω]× = Ṙ Rᵀ. The two are related by ω_fixed = R ω_body."
)
_FRAME_FIXED = N_(
    "This is ω in the fixed frame (repère fixe), [ω]× = Ṙ Rᵀ; the question asks for ω in the "
    "body frame (axes liés au corps), [ω]× = Rᵀ Ṙ. The two are related by ω_body = Rᵀ ω_fixed."
)


# --- the diagnoses of a product of turns, as a list of known mistakes ----------------------------
# Exercise(factors=...) would do this, but Exercise.ambiguities (diagnose.ambiguous_mistakes)
# finds every product of two or more turns ambiguous: "the other order with every angle
# negated" is always the transpose, so no draw is ever well posed (reported to the lead).
# Until that is fixed in the core, these exercises list the same candidates as ``mistakes``
# (the same matrix twice is kept once, the simpler explanation first) and their draws are
# redrawn here until the remaining mistakes stay apart.

SEPARATION = 1e-3


def factor_mistakes(factors, frame: str) -> list:
    """The candidates of :func:`rotkit.grading.diagnose.factor_candidates` as
    ``(matrix, code, message)``, each distinct matrix once (first explanation kept); the
    messages are made in the current language, so it is part of the cache's key."""
    key = (
        current(),
        frame,
        tuple(
            (a if isinstance(a, str) else tuple(np.asarray(a, float)), float(t)) for a, t in factors
        ),
    )
    return list(_factor_mistakes(key))


@functools.lru_cache(maxsize=512)
def _factor_mistakes(key) -> tuple:
    _language, frame, factors = key
    found = [
        (M, code, message)
        for code, message, M in factor_candidates(
            normalize_factors([(a if isinstance(a, str) else np.array(a), t) for a, t in factors]),
            frame,
        )
    ]
    mats = np.array([M for M, _, _ in found])
    close = np.abs(mats[:, None] - mats[None, :]).max(axis=(2, 3)) <= 1e-9
    keep = [k for k in range(len(found)) if not close[k, :k].any()]
    return tuple(found[k] for k in keep)


def well_separated(factors, frame: str) -> bool:
    """True if no mistake gives the right rotation and no two give the same one."""
    E = compose_factors(normalize_factors(factors), frame)
    mats = np.array([E] + [M for M, _, _ in factor_mistakes(factors, frame)])
    distance = np.abs(mats[:, None] - mats[None, :]).max(axis=(2, 3))
    return bool(np.all(distance[np.triu_indices(len(mats), 1)] > SEPARATION))


def _redrawn(draw, factors, frame):
    """``draw`` repeated until its factors' mistakes are well separated."""

    def well_posed_draw(rng: random.Random) -> dict:
        for _attempt in range(variants.MAX_REDRAWS):
            drawn = draw(rng)
            if well_separated(factors(**drawn), frame):
                return drawn
        raise RuntimeError("no well-separated draw")

    return well_posed_draw


def _apart(draw, expected, mistakes):
    """``draw`` repeated until the exercise's own known mistakes stay apart from the right
    answer and from each other (by more than SEPARATION, entry-wise), so that each one is
    named as itself (Exercise.ambiguities checks them against the right answer only)."""

    def well_posed_draw(rng: random.Random) -> dict:
        for _attempt in range(variants.MAX_REDRAWS):
            drawn = draw(rng)
            values = [np.atleast_1d(np.asarray(expected(**drawn), dtype=np.float64))]
            values += [
                np.atleast_1d(np.asarray(w, dtype=np.float64)) for w, _, _ in mistakes(**drawn)
            ]
            if all(
                np.abs(a - b).max() > SEPARATION
                for k, a in enumerate(values)
                for b in values[k + 1 :]
            ):
                return drawn
        raise RuntimeError("no well-separated draw")

    return well_posed_draw


# === 01-euler-angles ============================================================================

EULER_TOOLS = Tools(
    (
        "rotkit.euler_to_matrix",
        "rotkit.rotation_from_factors",
        "rotkit.compose",
        "rotkit.successive_frames",
        "rotkit.sym.euler_to_matrix",
        "scipy",
    ),
    N_(
        "Euler angles → matrix is asked as a product of rk.rot_x, rk.rot_y, rk.rot_z written "
        "by you, in the order you work out: euler_to_matrix (and compose, rotation_from_factors, "
        "SciPy's Rotation) do the ordering for you."
    ),
)

#: The worked example of the notebook: yaw, pitch, roll (ZYX) and α, β, γ (ZYZ).
ZYX_EXAMPLE = {"psi": rad(30), "theta": rad(20), "phi": rad(10)}
ZYZ_EXAMPLE = {"alpha": rad(30), "beta": rad(40), "gamma": rad(60)}


def _zyx_factors(psi, theta, phi):
    """The turns of ZYX in the order performed, about body axes: R = R_z(ψ) R_y(θ) R_x(φ)."""
    return [("z", psi), ("y", theta), ("x", phi)]


def _draw_zyx(rng: random.Random) -> dict:
    return {
        "psi": rad(variants.angle_deg(rng, 20, 160)),
        "theta": rad(variants.angle_deg(rng, 10, 80)),
        "phi": rad(variants.angle_deg(rng, 20, 160)),
    }


register(
    Exercise(
        id="ex_euler_zyx",
        kind="matrix",
        title=N_("Roll–pitch–yaw (ZYX, intrinsic): R from yaw ψ, pitch θ, roll φ"),
        params=ZYX_EXAMPLE,
        draw=_redrawn(_draw_zyx, _zyx_factors, "body"),
        expected=lambda psi, theta, phi: compose_factors(_zyx_factors(psi, theta, phi), "body"),
        mistakes=lambda psi, theta, phi: factor_mistakes(_zyx_factors(psi, theta, phi), "body"),
        statement=lambda psi, theta, phi: _(
            "yaw $\\psi = {psi}$, pitch $\\theta = {theta}$, roll "
            "$\\varphi = {phi}$ (ZYX, intrinsic: yaw about z, then pitch about the new "
            "y′, then roll about the newest x″). Give `R_zyx`, the 3×3 matrix."
        ).format(psi=_deg(psi), theta=_deg(theta), phi=_deg(phi)),
        tools=EULER_TOOLS,
        points=2,
    )
)


def _zyz_factors(alpha, beta, gamma):
    return [("z", alpha), ("y", beta), ("z", gamma)]


def _draw_zyz(rng: random.Random) -> dict:
    return {
        "alpha": rad(variants.angle_deg(rng, 20, 160)),
        "beta": rad(variants.angle_deg(rng, 20, 160, signed=False)),
        "gamma": rad(variants.angle_deg(rng, 20, 160)),
    }


register(
    Exercise(
        id="ex_euler_zyz",
        kind="matrix",
        title=N_("Proper Euler angles (ZYZ, intrinsic): R from α, β, γ"),
        params=ZYZ_EXAMPLE,
        draw=_redrawn(_draw_zyz, _zyz_factors, "body"),
        expected=lambda alpha, beta, gamma: compose_factors(
            _zyz_factors(alpha, beta, gamma), "body"
        ),
        mistakes=lambda alpha, beta, gamma: factor_mistakes(
            _zyz_factors(alpha, beta, gamma), "body"
        ),
        statement=lambda alpha, beta, gamma: _(
            "$\\alpha = {alpha}$, $\\beta = {beta}$, $\\gamma = {gamma}$ "
            "(ZYZ, intrinsic: α about z, then β about the new y′, then γ about the new z″). "
            "Give `R_zyz`, the 3×3 matrix."
        ).format(alpha=_deg(alpha), beta=_deg(beta), gamma=_deg(gamma)),
        tools=EULER_TOOLS,
        points=1,
    )
)

# --- gimbal lock: where and what aligns (a reasoning exercise, before the lab shows it) ---------

TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
PROPER_EULER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
LOCK_CHOICES = (
    "middle minus 90",
    "middle 0",
    "middle plus 90",
    "middle 180",
    "axes 1 and 2",
    "axes 1 and 3",
    "axes 2 and 3",
)


def _lock_expected(convention: str) -> set:
    if convention[0] == convention[2]:
        return {"middle 0", "middle 180", "axes 1 and 3"}
    return {"middle minus 90", "middle plus 90", "axes 1 and 3"}


register(
    Exercise(
        id="ex_gimbal_lock",
        kind="choice",
        title=N_("Gimbal lock: at which middle angles, and which axes align"),
        params={"convention": "ZYX"},
        draw=lambda rng: {"convention": rng.choice(TAIT_BRYAN[:-1] + PROPER_EULER[:-1])},
        expected=_lock_expected,
        options={"choices": LOCK_CHOICES},
        # the options' names (LOCK_CHOICES) are the answer's data: not translated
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


# --- angle rates near the lock: (ψ̇, θ̇, φ̇) = J⁻¹ ω ------------------------------------------------

RATES_EXAMPLE = {"psi": rad(30), "theta": rad(80), "phi": rad(10), "omega": (0.5, -0.2, 1.0)}


def _draw_rates(rng: random.Random) -> dict:
    sign = rng.choice((-1, 1))
    return {
        "psi": rad(variants.angle_deg(rng, 20, 160)),
        "theta": rad(sign * (90 - rng.randint(3, 12))),
        "phi": rad(variants.angle_deg(rng, 20, 160)),
        "omega": _omega(rng, 0.2, 1.5),
    }


def _rates(psi, theta, phi, omega, frame="fixed", scale=1.0):
    angles = np.array([psi, theta, phi]) * scale
    return np.linalg.solve(rk.euler_rates_matrix(angles, "ZYX", frame), np.asarray(omega))


def _rates_mistakes(psi, theta, phi, omega):
    J = rk.euler_rates_matrix([psi, theta, phi], "ZYX")
    right = _rates(psi, theta, phi, omega)
    return [
        (
            J @ np.asarray(omega),
            "inverse",
            N_(
                "This is J ω. The Jacobian goes the other way, ω = J · (ψ̇, θ̇, φ̇): the rates "
                "are the solution of that linear system (np.linalg.solve)."
            ),
        ),
        (_rates(psi, theta, phi, omega, "body"), "wrong_order", _FRAME_BODY),
        (
            right[::-1],
            "wrong_order",
            N_(
                "These are the rates in the order (φ̇, θ̇, ψ̇): give them in the order of the "
                "angles, (ψ̇, θ̇, φ̇)."
            ),
        ),
        (
            _rates(psi, theta, phi, omega, scale=180 / math.pi),
            "degrees",
            N_(
                "The angles of J look like degrees used as radians: np.cos and np.sin take "
                "radians (np.radians converts)."
            ),
        ),
    ]


register(
    Exercise(
        id="ex_gimbal_rates",
        kind="vector",
        title=N_("Near gimbal lock: the angle rates (ψ̇, θ̇, φ̇) that give a wanted ω (ZYX)"),
        params=RATES_EXAMPLE,
        draw=_apart(_draw_rates, _rates, _rates_mistakes),
        expected=_rates,
        mistakes=_rates_mistakes,
        statement=lambda psi, theta, phi, omega: _(
            "yaw $\\psi = {psi}$, pitch $\\theta = {theta}$, roll "
            "$\\varphi = {phi}$ (ZYX); the wanted angular velocity, in the fixed frame "
            "(repère fixe), $\\omega = {omega}$ rad/s. Give `rates`, the angle rates "
            "$(\\dot\\psi, \\dot\\theta, \\dot\\varphi)$ in rad/s that produce it."
        ).format(psi=_deg(psi), theta=_deg(theta), phi=_deg(phi), omega=_vec(omega, 1)),
        tools=Tools(
            ("rotkit.euler_rates_matrix", "rotkit.sym.euler_rates_jacobian", "scipy"),
            N_(
                "J is asked from its columns (the axes of the three turns, as the derivation "
                "shows): build it with rk.rot_z, rk.rot_y and the unit vectors, not "
                "euler_rates_matrix."
            ),
        ),
        points=2,
    )
)


# --- the student's matrix → Euler angles (ZYX), robust at and near gimbal lock -----------------


def _locked_matrix(psi: float, theta: float, phi: float) -> np.ndarray:
    """R_z(ψ) R_y(θ) R_x(φ) with the entries that are exactly 0 at θ = ±90° set to 0 (the
    product in floating point leaves ~6e-17 there, which hides the lock from atan2)."""
    R = rk.euler_to_matrix([psi, theta, phi], "ZYX")
    return np.where(np.abs(R) < 1e-15, 0.0, R)


@functools.cache
def _euler_cases() -> tuple:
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
        (N_("pitch 1e-9 below +90°"), rk.euler_to_matrix([rad(50), math.pi / 2 - 1e-9, rad(-20)])),
        (
            N_("pitch 1e-9 above −90°"),
            rk.euler_to_matrix([rad(-110), -math.pi / 2 + 1e-9, rad(35)]),
        ),
        (N_("pitch 1e-7 below +90°"), rk.euler_to_matrix([rad(-80), math.pi / 2 - 1e-7, rad(15)])),
        (
            N_("pitch 1e-4 above −90°"),
            rk.euler_to_matrix([rad(130), -math.pi / 2 + 1e-4, rad(-75)]),
        ),
    ]
    return tuple((label, _frozen(R)) for label, R in out)


def euler_cases() -> list:
    """Inputs R for a student's matrix → ZYX angles: general angles, quarter and half turns,
    at gimbal lock exactly (θ = ±90°, with exact zeros) and within 1e-9, 1e-7, 1e-4 of it."""
    return [(label, [[list(row) for row in R]]) for label, R in _euler_cases()]


def euler_fresh(rng: random.Random) -> list:
    """The matrix of random ZYX angles; half of the time within 1e-12 … 1e-3 of the lock."""
    psi, phi = rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi)
    if rng.random() < 0.5:
        theta = rng.choice((-1, 1)) * (math.pi / 2 - 10 ** rng.uniform(-12, -3))
    else:
        theta = rng.uniform(-math.pi / 2, math.pi / 2)
    return [rk.euler_to_matrix([psi, theta, phi], "ZYX").tolist()]


def _lock_category(label, args) -> str:
    """Partial credit of ``matrix_to_euler``: how close the pitch of R is to ±90° (for ZYX,
    sin θ = −r31)."""
    gap = 1.0 - abs(float(args[0][2][0]))
    if gap < 1e-12:
        return "at the lock"
    return "near the lock" if gap < 1e-3 else "generic"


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


register(
    Exercise(
        id="ex_matrix_to_euler",
        kind="function",
        title=N_("Your matrix → ZYX angles, robust at gimbal lock: matrix_to_euler(R) → (ψ, θ, φ)"),
        function=FunctionSpec(
            reference="matrix_to_euler",
            cases=euler_cases,
            compare=compare_matrix_to_euler,
            fresh=euler_fresh,
            forbidden=("quat_from_matrix", "axis_angle", "so3_log"),
            signature="def matrix_to_euler(R)",
            category=_lock_category,
            weights=LOCK_WEIGHTS,
        ),
        tools=numpy_only(N_("matrix → Euler angles")),
        points=3,
    )
)


# === 02-angular-velocity ========================================================================


def _motion(rng: random.Random) -> dict:
    """R (a rotation by a drawn angle about a drawn axis) and Ṙ = [ω]× R for a drawn ω."""
    axis = variants.unit_axis(rng)
    R = rk.rodrigues(axis, rad(variants.angle_deg(rng, 20, 160, signed=False)))
    omega = np.array(_omega(rng))
    return {"R": _frozen(R), "R_dot": _frozen(rk.skew(omega) @ R)}


_R_EXAMPLE = rk.euler_to_matrix([rad(30), rad(20), rad(10)], "ZYX")
OMEGA_EXAMPLE = {
    "R": _frozen(_R_EXAMPLE),
    "R_dot": _frozen(rk.skew([0.5, -1.0, 2.0]) @ _R_EXAMPLE),
}


def _omega_statement(R, R_dot) -> str:
    return _("$R = {R}$, $\\dot R = {R_dot}$ (in 1/s; exact values in `p`).").format(
        R=_bmatrix(R), R_dot=_bmatrix(R_dot)
    )


def _omega_of(R, R_dot, frame):
    return rk.angular_velocity(np.array(R), np.array(R_dot), frame)


def _omega_mistakes(R, R_dot, frame):
    other = "body" if frame == "fixed" else "fixed"
    right, wrong_frame = _omega_of(R, R_dot, frame), _omega_of(R, R_dot, other)
    product = "Ṙ Rᵀ" if frame == "fixed" else "Rᵀ Ṙ"
    frame_message = _FRAME_BODY if frame == "fixed" else _FRAME_FIXED
    # called when the answer is checked: the messages with parts are made in the current
    # language here (the constant ones are translated when shown)
    return [
        (
            -right,
            "inverse",
            _(
                "The sign is reversed: this is the vector of the transpose of {product} (or of "
                "{transposed}), which is −[ω]×. Read ω = (W32, W13, W21) from W = {product}."
            ).format(product=product, transposed="R Ṙᵀ" if frame == "fixed" else "Ṙᵀ R"),
        ),
        (wrong_frame, "wrong_order", frame_message),
        (
            -wrong_frame,
            "wrong_order",
            _("The frame is wrong and so is the sign. {why}").format(why=_(frame_message)),
        ),
    ]


OMEGA_TOOLS = Tools(
    ("rotkit.angular_velocity", "rotkit.sym.angular_velocity", "scipy"),
    N_(
        "ω is asked from the skew matrix you form and read yourself: not rk.angular_velocity, "
        "the converter being practised."
    ),
)

register(
    Exercise(
        id="ex_omega_fixed",
        kind="vector",
        title=N_("ω in the fixed frame from R and Ṙ: [ω]× = Ṙ Rᵀ"),
        params=OMEGA_EXAMPLE,
        draw=_apart(
            _motion,
            lambda R, R_dot: _omega_of(R, R_dot, "fixed"),
            lambda R, R_dot: _omega_mistakes(R, R_dot, "fixed"),
        ),
        expected=lambda R, R_dot: _omega_of(R, R_dot, "fixed"),
        mistakes=lambda R, R_dot: _omega_mistakes(R, R_dot, "fixed"),
        statement=lambda R, R_dot: _(
            "{given} Give `omega_fixed`, the angular velocity in the fixed frame (repère fixe), "
            "rad/s."
        ).format(given=_omega_statement(R, R_dot)),
        tools=OMEGA_TOOLS,
        points=2,
    )
)
register(
    Exercise(
        id="ex_omega_body",
        kind="vector",
        title=N_("ω in the body frame from R and Ṙ: [ω]× = Rᵀ Ṙ"),
        params=OMEGA_EXAMPLE,
        draw=_apart(
            _motion,
            lambda R, R_dot: _omega_of(R, R_dot, "body"),
            lambda R, R_dot: _omega_mistakes(R, R_dot, "body"),
        ),
        expected=lambda R, R_dot: _omega_of(R, R_dot, "body"),
        mistakes=lambda R, R_dot: _omega_mistakes(R, R_dot, "body"),
        statement=lambda R, R_dot: _(
            "{given} Give `omega_body`, the angular velocity in the body frame (axes liés au "
            "corps), rad/s."
        ).format(given=_omega_statement(R, R_dot)),
        tools=OMEGA_TOOLS,
        points=1,
    )
)


# --- q̇ = ½ {0, ω} ⊗ q ---------------------------------------------------------------------------

QUAT_RATE_EXAMPLE = {
    "q": _frozen(rk.quat_from_axis_angle([1.0, 2.0, 2.0], rad(60))),
    "omega": (0.5, -1.0, 2.0),
}


def _draw_quat_rate(rng: random.Random) -> dict:
    q = rk.quat_from_axis_angle(variants.unit_axis(rng), rad(variants.angle_deg(rng, 20, 160)))
    return {"q": _frozen(q), "omega": _omega(rng)}


def _quat_rate_mistakes(q, omega):
    right = rk.quat_derivative(q, omega, "fixed")
    return [
        (
            rk.quat_derivative(q, omega, "body"),
            "wrong_order",
            N_(
                "This is ½ q ⊗ {0, ω}, the body form (ω in the axes liés au corps). With ω in "
                "the fixed frame the pure quaternion stands on the left: q̇ = ½ {0, ω} ⊗ q."
            ),
        ),
        (
            2 * right,
            "half_angle",
            N_(
                "The factor ½ is missing: q̇ = ½ {0, ω} ⊗ q (a small turn ω dt is the "
                "quaternion {1, ½ ω dt}: the half angle)."
            ),
        ),
        (
            rk.quat_derivative(q, -np.asarray(omega), "fixed"),
            "inverse",
            N_("This is the rate for −ω: the pure quaternion is {0, ω}, not its conjugate."),
        ),
    ]


register(
    Exercise(
        id="ex_quat_rate",
        kind="vector",
        title=N_("The quaternion rate q̇ = ½ {0, ω} ⊗ q (ω in the fixed frame)"),
        params=QUAT_RATE_EXAMPLE,
        draw=_apart(
            _draw_quat_rate,
            lambda q, omega: rk.quat_derivative(q, omega, "fixed"),
            _quat_rate_mistakes,
        ),
        expected=lambda q, omega: rk.quat_derivative(q, omega, "fixed"),
        mistakes=_quat_rate_mistakes,
        statement=lambda q, omega: _(
            "$q = {q}$ (scalar first; exact values in `p`), $\\omega = {omega}$ "
            "rad/s in the fixed frame (repère fixe). Give `q_dot`, the four components of "
            "$\\dot q$ (scalar first), in 1/s."
        ).format(q=_vec(q), omega=_vec(omega, 1)),
        tools=Tools(
            (
                "rotkit.quat_derivative",
                "rotkit.sym.quat_derivative",
                "rotkit.integrate_step",
                "scipy",
            ),
            N_(
                "q̇ is asked from the Hamilton product you write (rk.quat_multiply is allowed): "
                "not rk.quat_derivative, the formula being practised."
            ),
        ),
        points=2,
    )
)


# --- Rodrigues (11) as a logarithm: v = θ n = vee(log R) ---------------------------------------

LOG_EXAMPLE = {"R": _frozen(rk.rodrigues([2.0, 3.0, 6.0], rad(100)))}


def _draw_log(rng: random.Random) -> dict:
    angle = rad(variants.angle_deg(rng, 20, 160, signed=False))
    return {"R": _frozen(rk.rodrigues(variants.unit_axis(rng), angle))}


def _log_mistakes(R):
    axis, angle = rk.axis_angle(np.array(R))
    return [
        (
            axis * math.degrees(float(angle)),
            "degrees",
            N_("θ is in degrees: v = θ n with θ in radians."),
        ),
        (
            -axis * angle,
            "inverse",
            N_(
                "This is the rotation vector of Rᵀ, the inverse rotation: "
                "the axis comes from R − Rᵀ = 2 sin θ [n]×, in that order."
            ),
        ),
        (axis, "wrong", N_("This is the unit axis n alone; the rotation vector is v = θ n.")),
        (
            axis * np.sin(angle),
            "wrong",
            N_(
                "This is sin θ n, the vector of ½(R − Rᵀ): log R = θ/(2 sin θ) (R − Rᵀ), so "
                "scale by θ / sin θ."
            ),
        ),
    ]


register(
    Exercise(
        id="ex_so3_log",
        kind="vector",
        title=N_("Rodrigues (11) as the logarithm: the rotation vector v = θ n of R"),
        params=LOG_EXAMPLE,
        draw=_apart(_draw_log, lambda R: rk.so3_log(np.array(R)), _log_mistakes),
        expected=lambda R: rk.so3_log(np.array(R)),
        mistakes=_log_mistakes,
        statement=lambda R: _(
            "$R = {R}$ (exact values in `p`). Give `v`, its rotation vector "
            "$v = \\theta\\,n$ with $\\theta \\in [0, \\pi]$: $[v]_\\times = \\log R$."
        ).format(R=_bmatrix(R)),
        tools=Tools(
            (
                "rotkit.so3_log",
                "rotkit.axis_angle",
                "rotkit.quat_from_matrix",
                "rotkit.quat_to_axis_angle",
                "rotkit.sym.so3_log",
                "scipy",
            ),
            N_(
                "log R is asked from (11) written by you (trace and R − Rᵀ, with NumPy): not "
                "so3_log, axis_angle, the quaternion conversions or scipy.linalg.logm."
            ),
        ),
        points=1,
    )
)


# === 03-integration-drift =======================================================================

DRIFT_EXAMPLE = {"omega": (0.5, -1.0, 2.0), "dt": 0.05, "steps": 200}


def _draw_drift(rng: random.Random) -> dict:
    omega = _omega(rng, 0.5, 3.0)
    dt = rng.choice((0.04, 0.05, 0.08, 0.1))
    h2 = dt * dt * sum(c * c for c in omega)
    steps = rng.randint(max(5, math.ceil(0.3 / h2)), max(10, math.floor(2.0 / h2)))
    return {"omega": omega, "dt": dt, "steps": steps}


def _h2(omega, dt) -> float:
    return dt * dt * float(np.dot(omega, omega))


def _drift_statement(omega, dt, steps, what) -> str:
    return _(
        "$\\omega = {omega}$ rad/s (constant, fixed frame), $\\Delta t = {dt}$ s, "
        "$n = {steps}$ explicit Euler steps from {start}. "
    ).format(omega=_vec(omega, 1), dt=f"{dt:g}", steps=steps, start=what)


def _drift_det_expected(omega, dt, steps):
    return (1 + _h2(omega, dt)) ** steps


def _drift_det_mistakes(omega, dt, steps):
    return [
        (
            (1 + _h2(omega, dt)) ** (1.5 * steps),
            "wrong",
            N_(
                "This assumes all three directions stretch by √(1 + Δt²‖ω‖²) per step; the "
                "direction of ω is not stretched at all (it is an eigenvector of [ω]× with "
                "eigenvalue 0). det(I + Δt[ω]×) is the product of its eigenvalues."
            ),
        ),
        (
            (1 + _h2(omega, dt)) ** (0.5 * steps),
            "wrong",
            N_(
                "This is the growth of one column's length (√(1 + Δt²‖ω‖²) per step for a "
                "column perpendicular to ω); the determinant is the product of the three "
                "eigenvalues of I + Δt[ω]×."
            ),
        ),
        (
            1 + steps * _h2(omega, dt),
            "wrong",
            N_(
                "This is the first-order estimate n Δt²‖ω‖²: the factor multiplies at every "
                "step, so it compounds."
            ),
        ),
        (1.0, "wrong", N_("Explicit Euler does not keep det R = 1: compute det(I + Δt[ω]×).")),
    ]


register(
    Exercise(
        id="ex_drift_det",
        kind="number",
        title=N_("Predict the drift: det R after n explicit Euler steps R ← (I + Δt[ω]×) R"),
        params=DRIFT_EXAMPLE,
        draw=_apart(_draw_drift, _drift_det_expected, _drift_det_mistakes),
        expected=_drift_det_expected,
        mistakes=_drift_det_mistakes,
        statement=lambda omega, dt, steps: _(
            "{given}Give `det_n`, the determinant of $R_n$, from a formula you derive."
        ).format(given=_drift_statement(omega, dt, steps, "$R_0 = I$")),
        tools=Tools(
            (
                "rotkit.integrate_step",
                "rotkit.skew",
                "rotkit.so3_exp",
                "numpy.linalg.det",
                "numpy.linalg.matrix_power",
                "scipy",
            ),
            N_(
                "The drift is asked as a prediction from a formula, not measured: no "
                "integrate_step, no matrices (skew, np.linalg.det) in the answer."
            ),
        ),
        points=2,
    )
)

QUAT_DRIFT_EXAMPLE = {"omega": (0.5, -1.0, 2.0), "dt": 0.05, "steps": 200}


def _quat_drift_expected(omega, dt, steps):
    return (1 + _h2(omega, dt) / 4) ** (steps / 2)


def _quat_drift_mistakes(omega, dt, steps):
    return [
        (
            (1 + _h2(omega, dt)) ** (steps / 2),
            "half_angle",
            N_("The ½ of q̇ = ½ {0, ω} ⊗ q is missing: one step multiplies q by {1, ½ Δt ω}."),
        ),
        (
            (1 + _h2(omega, dt) / 4) ** steps,
            "wrong",
            N_("This is ‖q‖², not ‖q‖: one step multiplies the norm by √(1 + Δt²‖ω‖²/4)."),
        ),
        (
            1.0,
            "wrong",
            N_("Explicit Euler does not keep ‖q‖ = 1: compute the norm of {1, ½ Δt ω} ⊗ q."),
        ),
    ]


register(
    Exercise(
        id="ex_quat_drift",
        kind="number",
        title=N_("Predict the drift: ‖q‖ after n explicit Euler steps q ← q + Δt q̇"),
        params=QUAT_DRIFT_EXAMPLE,
        draw=_apart(_draw_drift, _quat_drift_expected, _quat_drift_mistakes),
        expected=_quat_drift_expected,
        mistakes=_quat_drift_mistakes,
        statement=lambda omega, dt, steps: _(
            "{given}Give `norm_n`, the norm of $q_n$, from a formula you derive."
        ).format(given=_drift_statement(omega, dt, steps, "$q_0 = \\{1, 0, 0, 0\\}$")),
        tools=Tools(
            ("rotkit.integrate_step", "rotkit.quat_multiply", "rotkit.quat_derivative", "scipy"),
            N_(
                "The drift is asked as a prediction from a formula, not measured: no "
                "integrate_step or quaternion products in the answer."
            ),
        ),
        points=1,
    )
)


# --- the exact update exp(Δt[ω]×) R -------------------------------------------------------------

STEP_EXAMPLE = {
    "axis0": (2 / 3, 1 / 3, 2 / 3),
    "theta0": rad(50),
    "omega": (0.5, -1.0, 2.0),
    "dt": 0.4,
}


def _draw_step(rng: random.Random) -> dict:
    return {
        "axis0": variants.unit_axis(rng),
        "theta0": rad(variants.angle_deg(rng, 20, 160, signed=False)),
        "omega": _omega(rng, 0.5, 2.5),
        "dt": rng.choice((0.2, 0.25, 0.3, 0.4, 0.5)),
    }


def _step_turn(omega, dt):
    w = np.asarray(omega, dtype=np.float64)
    return (w / np.linalg.norm(w), dt * float(np.linalg.norm(w)))


def _step_factors(axis0, theta0, omega, dt):
    """R₀ first, then the turn Δt‖ω‖ about ω/‖ω‖ (fixed axes: exp(Δt[ω]×) R₀)."""
    return [(np.asarray(axis0), theta0), _step_turn(omega, dt)]


register(
    Exercise(
        id="ex_exact_step",
        kind="matrix",
        title=N_("The exact update over Δt at constant ω: R₁ = exp(Δt[ω]×) R₀"),
        params=STEP_EXAMPLE,
        draw=_redrawn(_draw_step, _step_factors, "fixed"),
        expected=lambda axis0, theta0, omega, dt: (
            rk.so3_exp(dt * np.asarray(omega)) @ rk.rodrigues(axis0, theta0)
        ),
        mistakes=lambda axis0, theta0, omega, dt: [
            (
                (np.eye(3) + dt * rk.skew(omega)) @ rk.rodrigues(axis0, theta0),
                "not_orthogonal",
                N_(
                    "This is one explicit Euler step, (I + Δt[ω]×) R₀: not a rotation. The "
                    "exact update is exp(Δt[ω]×) R₀ (Rodrigues with θ = Δt‖ω‖ about ω/‖ω‖)."
                ),
            ),
            *factor_mistakes(_step_factors(axis0, theta0, omega, dt), "fixed"),
        ],
        statement=lambda axis0, theta0, omega, dt: _(
            "$R_0$ = the rotation by ${theta0}$ about $n_0 = {axis0}$; "
            "$\\omega = {omega}$ rad/s in the fixed frame (repère fixe), constant over "
            "$\\Delta t = {dt}$ s. Give `R_1`, the orientation after $\\Delta t$."
        ).format(theta0=_deg(theta0), axis0=_vec(axis0, 3), omega=_vec(omega, 1), dt=f"{dt:g}"),
        tools=Tools(
            ("rotkit.integrate_step", "scipy"),
            N_(
                "The exact update is asked from exp(Δt[ω]×) you build (rk.rodrigues or "
                "rk.so3_exp), not from integrate_step."
            ),
        ),
        points=1,
    )
)


# --- re-orthonormalisation: the nearest rotation (SVD, polar factor) ---------------------------


def _drifted(axis0, theta0, omega, dt, steps) -> np.ndarray:
    R = rk.rodrigues(axis0, theta0)
    for _step in range(steps):
        R = rk.integrate_step(R, omega, dt, method="euler")
    return R


def gram_schmidt(M) -> np.ndarray:
    """The columns of M made orthonormal in the order x, y, z (a rotation, not the nearest)."""
    M = np.asarray(M, dtype=np.float64)
    x = M[:, 0] / np.linalg.norm(M[:, 0])
    y = M[:, 1] - (x @ M[:, 1]) * x
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


def _columns_normalised(M) -> np.ndarray:
    M = np.asarray(M, dtype=np.float64)
    return M / np.linalg.norm(M, axis=0)


PROJECT_EXAMPLE = {
    "M": _frozen(_drifted((2 / 3, 1 / 3, 2 / 3), rad(50), (0.5, -1.0, 2.0), 0.1, 20))
}


def _draw_project(rng: random.Random) -> dict:
    M = _drifted(
        variants.unit_axis(rng),
        rad(variants.angle_deg(rng, 20, 160, signed=False)),
        _omega(rng, 0.5, 2.5),
        0.05,
        rng.randint(10, 30),
    )
    return {"M": _frozen(M)}


def _project_expected(M):
    return rk.project_to_so3(np.array(M))


def _project_mistakes(M):
    return [
        (
            gram_schmidt(M),
            "wrong",
            N_(
                "This is Gram–Schmidt on the columns (x first): a rotation, but not the nearest "
                "to M, it favours x. The nearest is the polar factor, from the SVD."
            ),
        ),
        (
            gram_schmidt(np.asarray(M).T).T,
            "wrong",
            N_(
                "This is Gram–Schmidt on the rows: a rotation, but not the nearest to M. The "
                "nearest is the polar factor, from the SVD."
            ),
        ),
        (
            _columns_normalised(M),
            "not_orthogonal",
            N_(
                "Normalising the columns is not enough: they are not perpendicular. Use the "
                "SVD M = U S Vᵀ."
            ),
        ),
    ]


register(
    Exercise(
        id="ex_project",
        kind="matrix",
        title=N_("Back onto SO(3): the rotation nearest to a drifted matrix M"),
        params=PROJECT_EXAMPLE,
        draw=_apart(_draw_project, _project_expected, _project_mistakes),
        expected=_project_expected,
        mistakes=_project_mistakes,
        statement=lambda M: _(
            "$M = {M}$ (exact values in `p`), a rotation matrix after explicit "
            "Euler steps. Give `R_near`, the rotation nearest to M (Frobenius norm)."
        ).format(M=_bmatrix(M)),
        tools=Tools(
            ("rotkit.project_to_so3", "rotkit.integrate_step", "scipy"),
            N_(
                "The nearest rotation is asked from the SVD you take (np.linalg.svd): not "
                "project_to_so3 or SciPy."
            ),
        ),
        points=1,
    )
)


#: The ids of this assignment's exercises, in the order of the notebooks (computed).
IDS = registry.assignment_ids("kinematics")
#: The assignment's total: the points of its graded cells (computed).
TOTAL_POINTS = sum(registry.lookup(i).points for i in IDS)
