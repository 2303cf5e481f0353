"""The gyro lab (04-gyro-lab): integrate a body-frame ω(t) that varies in time and measure
how fast each method converges. The body turns as R(t) = Exp(a t u) Exp(b t v) (a spin about
v carried round a precession about u, a coning motion), so its true orientation is known in
closed form and the gyro reads ω_b(t) = Exp(−b t v) a u + b v. Each student draws the motion,
the base number of steps N, the method whose order they measure and a second method whose
behaviour they describe (of another order than the first)."""

from __future__ import annotations

import random

from rotkit.grading import variants
from rotkit.grading.catalog.kinematics import register
from rotkit.grading.exercises import Exercise
from rotkit.grading.formatting import num, vec
from rotkit.grading.i18n import N_, _
from rotkit.grading.scenario import Scenario
from rotkit.grading.tools import Tools

#: Each method (the answer's data: not translated) and its order of convergence.
ORDERS = {"euler": 1, "exp": 1, "exp_mid": 2, "midpoint": 2, "rk4": 4}
#: How the statement names each method.
METHOD_NAMES = {
    "euler": N_("explicit Euler, q ← q + Δt·½ q ⊗ (0, ω_b(t_k)), then q/‖q‖"),
    "exp": N_("the exponential step q ← q ⊗ Exp(ω_b(t_k) Δt), ω read at the start of the step"),
    "exp_mid": N_(
        "the exponential step q ← q ⊗ Exp(ω_b(t_k + Δt/2) Δt), ω read at the middle of the step"
    ),
    "midpoint": N_(
        "the midpoint rule on q̇ = ½ q ⊗ (0, ω_b(t)) (k₁ at t_k, k₂ at t_k + Δt/2 from "
        "q + Δt/2·k₁, q ← q + Δt·k₂), then q/‖q‖"
    ),
    "rk4": N_(
        "classical RK4 on q̇ = ½ q ⊗ (0, ω_b(t)) (k₁ … k₄ at t_k, t_k + Δt/2 twice, t_k + Δt), "
        "then q/‖q‖"
    ),
}
#: The options of the drift exercise (the answer's data: not translated).
DRIFT_CHOICES = ("halves", "quarters", "sixteenths", "exact", "unit by itself", "beats first")
#: The runs: N, 2N, 4N and 8N steps over [0, T].
RUNS = (1, 2, 4, 8)

GYRO_EXAMPLE = {
    "axis_a": (0.0, 0.0, 1.0),
    "rate_a": 1.0,
    "axis_b": (0.6, 0.0, 0.8),
    "rate_b": 2.0,
    "duration": 2.0,
    "steps": 10,
    "method": "rk4",
    "other": "euler",
}


def _draw(rng: random.Random) -> dict:
    method = rng.choice(sorted(ORDERS))
    other = rng.choice(sorted(m for m in ORDERS if ORDERS[m] != ORDERS[method]))
    return {
        "axis_a": variants.unit_axis(rng),
        "rate_a": round(rng.uniform(0.5, 1.5), 2),
        "axis_b": variants.unit_axis(rng),
        "rate_b": round(rng.uniform(1.0, 3.0), 2),
        "duration": 2.0,
        "steps": rng.choice((10, 12, 16, 20)),
        "method": method,
        "other": other,
    }


SCENARIO = Scenario(
    "ex_gyro_order",
    GYRO_EXAMPLE,
    _draw,
    families=lambda p: {"method": p["method"], "other": p["other"]},
)


def motion(axis_a, rate_a, axis_b, rate_b, duration, steps) -> str:
    """The drawn motion and runs, as the statements give them."""
    return _(
        "The body turns as R(t) = Exp(a t u) Exp(b t v) with "
        "$u = {u}$, $a = {a}$ rad/s, $v = {v}$, $b = {b}$ rad/s, from $q(0) = 1$ to "
        "$T = {T}$ s; the gyro reads ω_b(t) = Exp(−b t v) (a u) + b v (body frame). "
        "Your runs: $N = {N}$, $2N$, $4N$ and $8N$ steps ($\\Delta t = T/N$ …), "
        "each error the angle between your $q(T)$ and the true one. "
    ).format(
        u=vec(axis_a, 3), a=num(rate_a), v=vec(axis_b, 3), b=num(rate_b), T=num(duration), N=steps
    )


_TOOLS = Tools(
    ("rotkit.integrate_step", "scipy"),
    N_(
        "The integrators are yours to write (rk.quat_multiply, rk.quat_exp, rk.quat_distance "
        "are fine): integrate_step and SciPy's integrators are not."
    ),
)

ex_gyro_order = register(
    Exercise(
        id="ex_gyro_order",
        kind="number",
        title=N_("The gyro lab: the order of convergence, read off your own runs"),
        notebook="04-gyro-lab",
        scenario=SCENARIO,
        options={"atol": 0.3},
        statement=lambda axis_a, rate_a, axis_b, rate_b, duration, steps, method, other: _(
            "{motion}Your method: {method}. Give `order`, the slope of log(error) against "
            "log(Δt) over your four runs (a least-squares line)."
        ).format(
            motion=motion(axis_a, rate_a, axis_b, rate_b, duration, steps),
            method=_(METHOD_NAMES[method]),
        ),
        tools=_TOOLS,
        points=2,
    )
)

ex_gyro_drift = register(
    Exercise(
        id="ex_gyro_drift",
        kind="choice",
        title=N_("The gyro lab: how your second method drifts"),
        notebook="04-gyro-lab",
        scenario=SCENARIO,
        options={"choices": DRIFT_CHOICES},
        statement=lambda axis_a, rate_a, axis_b, rate_b, duration, steps, method, other: _(
            "{motion}Your second method: {other}. Run it as you ran the first, and give "
            "`drift`, the set of the options of the exercise that are true of it."
        ).format(
            motion=motion(axis_a, rate_a, axis_b, rate_b, duration, steps),
            other=_(METHOD_NAMES[other]),
        ),
        tools=_TOOLS,
        points=1,
    )
)
