"""ω in the body frame from ZYX Euler angles given as functions of time, a reasoning
exercise (02-angular-velocity): the student differentiates the angles, places the turn
axes at the angles of that instant and reads ω in the body frame, ω_body = J_body · rates
with J_body = Rᵀ J (no formula to plug numbers into is printed above it). The pitch at
that instant is drawn at least 15° away from ±90°, off the lock."""

from __future__ import annotations

import math
import random

from rotkit.grading import scenario as sc
from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import deg, num
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

rad = variants.radians

#: ψ(t) = ψ₀ + a t, θ(t) = θ₀ + b t², φ(t) = φ₀ + c t, at t = t1.
OMEGA_EXAMPLE = {
    "psi0": rad(30),
    "theta0": rad(20),
    "phi0": rad(10),
    "a": 0.5,
    "b": -0.3,
    "c": 1.2,
    "t1": 1.5,
}


def angles_at(psi0, theta0, phi0, a, b, c, t1, t=None) -> tuple:
    """(ψ, θ, φ) at time ``t`` (``t1`` when None), radians."""
    t = t1 if t is None else t
    return (psi0 + a * t, theta0 + b * t * t, phi0 + c * t)


def _rate(rng: random.Random, low: float, high: float) -> float:
    return rng.choice((-1, 1)) * round(rng.uniform(low, high), 2)


def _draw(rng: random.Random) -> dict:
    while True:
        p = {
            "psi0": variants.angle(rng, 20, 160),
            "theta0": variants.angle(rng, 10, 50),
            "phi0": variants.angle(rng, 20, 160),
            "a": _rate(rng, 0.2, 1.5),
            "b": _rate(rng, 0.1, 0.6),
            "c": _rate(rng, 0.2, 1.5),
            "t1": rng.choice((0.5, 0.8, 1.2, 1.5, 2.0)),
        }
        pitch = angles_at(**p)[1]
        if abs(math.cos(pitch)) >= math.sin(rad(15)):
            return p


SCENARIO = Scenario(
    "ex_omega_body",
    OMEGA_EXAMPLE,
    _draw,
    families=lambda p: {"pitch": sc.angle_band(angles_at(**p)[1], edges=(0, 45, 90))},
)

ex_omega_body = register(
    Exercise(
        id="ex_omega_body",
        kind="vector",
        title=N_("ω in the body frame from ZYX Euler angles that vary in time"),
        notebook="02-angular-velocity",
        scenario=SCENARIO,
        statement=lambda psi0, theta0, phi0, a, b, c, t1: _(
            "A body turns with the ZYX angles (yaw $\\psi$, pitch $\\theta$, roll "
            "$\\varphi$, $R = R_z(\\psi)\\,R_y(\\theta)\\,R_x(\\varphi)$) "
            "$\\psi(t) = \\psi_0 + a\\,t$, $\\theta(t) = \\theta_0 + b\\,t^2$, "
            "$\\varphi(t) = \\varphi_0 + c\\,t$, with $\\psi_0 = {psi0}$, "
            "$\\theta_0 = {theta0}$, $\\varphi_0 = {phi0}$, $a = {a}$ rad/s, "
            "$b = {b}$ rad/s², $c = {c}$ rad/s. Give `omega_body`, its angular velocity in "
            "the body frame (axes liés au corps) at $t = {t1}$ s, in rad/s."
        ).format(
            psi0=deg(psi0),
            theta0=deg(theta0),
            phi0=deg(phi0),
            a=num(a),
            b=num(b),
            c=num(c),
            t1=num(t1),
        ),
        tools=Tools(
            (
                "rotkit.euler_rates_matrix",
                "rotkit.sym.euler_rates_jacobian",
                "rotkit.angular_velocity",
                "rotkit.sym.angular_velocity",
                "scipy",
            ),
            N_(
                "ω is asked from the rates you differentiate and the turn axes you place (the "
                "columns of J, built with rk.rot_z, rk.rot_y and the unit vectors): not "
                "euler_rates_matrix or angular_velocity."
            ),
        ),
        points=2,
    )
)
