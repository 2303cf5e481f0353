"""The key of the gyro lab (:mod:`.gyro_lab`): the runs themselves, made here with plain NumPy
(the same five methods the statements name), the slope of log(error) against log(Δt), and
how the second method behaves."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from rotkit.grading.catalog.kinematics.gyro_lab import (
    ORDERS,
    RUNS,
    ex_gyro_drift,
    ex_gyro_order,
)
from rotkit.grading.exercises import Mistake, answer_key
from rotkit.grading.i18n import N_


def _mul(p, q):
    p0, p1, p2, p3 = p
    q0, q1, q2, q3 = q
    return np.array(
        [
            p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
            p0 * q1 + q0 * p1 + p2 * q3 - p3 * q2,
            p0 * q2 + q0 * p2 + p3 * q1 - p1 * q3,
            p0 * q3 + q0 * p3 + p1 * q2 - p2 * q1,
        ]
    )


def _exp(v):
    theta = float(np.sqrt(v @ v))
    if theta < 1e-12:
        return np.array([1.0, *(0.5 * v)])
    return np.array([np.cos(0.5 * theta), *(np.sin(0.5 * theta) / theta * v)])


def _conj(q):
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def _rotate(q, v):
    return _mul(_mul(q, np.array([0.0, *v])), _conj(q))[1:]


def _angle(q1, q2):
    r = _mul(_conj(q1), q2)
    return 2.0 * float(np.arctan2(np.sqrt(r[1:] @ r[1:]), abs(r[0])))


class Motion:
    """R(t) = Exp(a t u) Exp(b t v): ω_b(t) and the true q(t)."""

    def __init__(self, axis_a, rate_a, axis_b, rate_b):
        self.u, self.a = np.asarray(axis_a, dtype=np.float64), float(rate_a)
        self.v, self.b = np.asarray(axis_b, dtype=np.float64), float(rate_b)

    def omega(self, t):
        return _rotate(_exp(-self.b * t * self.v), self.a * self.u) + self.b * self.v

    def truth(self, t):
        return _mul(_exp(self.a * t * self.u), _exp(self.b * t * self.v))


def integrate(motion: Motion, method: str, duration: float, steps: int, frozen: bool = False):
    """q(T) after ``steps`` steps of ``method`` from q = 1; ``frozen``: every stage reads ω at
    the start of the step (a slip that makes any method first order)."""
    dt = duration / steps
    q = np.array([1.0, 0.0, 0.0, 0.0])

    def rate(t, s, t0):
        return 0.5 * _mul(s, np.array([0.0, *motion.omega(t0 if frozen else t)]))

    for k in range(steps):
        t = k * dt
        if method == "euler":
            q = q + dt * rate(t, q, t)
        elif method == "exp":
            q = _mul(q, _exp(dt * motion.omega(t)))
        elif method == "exp_mid":
            q = _mul(q, _exp(dt * motion.omega(t if frozen else t + 0.5 * dt)))
        elif method == "midpoint":
            k1 = rate(t, q, t)
            q = q + dt * rate(t + 0.5 * dt, q + 0.5 * dt * k1, t)
        elif method == "rk4":
            k1 = rate(t, q, t)
            k2 = rate(t + 0.5 * dt, q + 0.5 * dt * k1, t)
            k3 = rate(t + 0.5 * dt, q + 0.5 * dt * k2, t)
            k4 = rate(t + dt, q + dt * k3, t)
            q = q + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        else:
            raise ValueError(f"unknown method {method!r}")
        q = q / np.sqrt(q @ q)
    return q


def errors(axis_a, rate_a, axis_b, rate_b, duration, steps, method, frozen=False):
    """The errors (rad) of the runs at N, 2N, 4N, 8N steps, and their Δt."""
    dts, errs = _errors(
        tuple(axis_a), rate_a, tuple(axis_b), rate_b, duration, steps, method, frozen
    )
    return np.array(dts), np.array(errs)


@lru_cache(maxsize=256)
def _errors(axis_a, rate_a, axis_b, rate_b, duration, steps, method, frozen):
    # the well-posedness check, both exercises and their mistakes ask for the same runs
    motion = Motion(axis_a, rate_a, axis_b, rate_b)
    truth = motion.truth(duration)
    ns = [steps * r for r in RUNS]
    errs = tuple(_angle(integrate(motion, method, duration, n, frozen), truth) for n in ns)
    return tuple(duration / n for n in ns), errs


def slope(dts, errs) -> float:
    """The least-squares slope of log(error) against log(Δt)."""
    return float(np.polyfit(np.log(dts), np.log(errs), 1)[0])


def _order(axis_a, rate_a, axis_b, rate_b, duration, steps, method, other):
    return slope(*errors(axis_a, rate_a, axis_b, rate_b, duration, steps, method))


def _order_mistakes(axis_a, rate_a, axis_b, rate_b, duration, steps, method, other):
    motion = (axis_a, rate_a, axis_b, rate_b, duration, steps)
    found = [
        Mistake(
            -_order(*motion, method, other),
            "wrong",
            N_(
                "This is the slope against the number of steps (or 1/Δt): against log Δt the "
                "error falls as Δt falls, a positive slope."
            ),
        )
    ]
    if ORDERS[method] > 1:
        found.append(
            Mistake(
                slope(*errors(*motion, method, frozen=True)),
                "wrong",
                N_(
                    "A first-order slope: your stages all read ω at the start of the step. A "
                    "method is only of its order if each stage reads ω_b at its own time "
                    "(t_k + Δt/2 for the midpoint, t_k, t_k + Δt/2, t_k + Δt for RK4)."
                ),
            )
        )
    if method == "rk4":
        found.append(
            Mistake(
                slope(*errors(*motion, "midpoint")),
                "wrong",
                N_(
                    "A second-order slope, the midpoint rule's: RK4 averages four slopes, "
                    "(k₁ + 2k₂ + 2k₃ + k₄)/6, each from the one before."
                ),
            )
        )
    if method == "exp":
        found.append(
            Mistake(
                slope(*errors(*motion, "exp_mid")),
                "wrong",
                N_(
                    "A second-order slope: this is the exponential step with ω read at the "
                    "middle of the step; yours reads it at the start, t_k."
                ),
            )
        )
    return found


def _ratio_name(method):
    return {1: "halves", 2: "quarters", 4: "sixteenths"}[ORDERS[method]]


def _drift(axis_a, rate_a, axis_b, rate_b, duration, steps, method, other):
    motion = (axis_a, rate_a, axis_b, rate_b, duration, steps)
    names = {_ratio_name(other)}
    if other.startswith("exp"):
        names.add("unit by itself")
    if errors(*motion, other)[1][-1] < errors(*motion, method)[1][-1]:
        names.add("beats first")
    return names


def _drift_mistakes(axis_a, rate_a, axis_b, rate_b, duration, steps, method, other):
    expected = _drift(axis_a, rate_a, axis_b, rate_b, duration, steps, method, other)
    found = []
    if other.startswith("exp"):
        found.append(
            Mistake(
                (expected - {_ratio_name(other)}) | {"exact"},
                "wrong",
                N_(
                    "The exponential step is exact only for a constant ω: here ω_b(t) turns "
                    "with the body, and Exp(ω_b Δt) holds it fixed over each step. Measure "
                    "its error."
                ),
            )
        )
    else:
        found.append(
            Mistake(
                expected | {"unit by itself"},
                "wrong",
                N_(
                    "Only a product of unit quaternions, q ⊗ Exp(·), keeps ‖q‖ = 1 by itself; "
                    "this method adds slopes to q and needs the normalisation, which restores "
                    "‖q‖ = 1, not the accuracy."
                ),
            )
        )
    found.append(
        Mistake(
            expected ^ {"beats first"},
            "wrong",
            N_("Compare the errors of your two methods at 8N steps, from your runs."),
        )
    )
    return found


def _well_measured(axis_a, rate_a, axis_b, rate_b, duration, steps, method, other):
    """Every run in the asymptotic range (slopes within 0.15 of the orders) and above
    rounding, and the two methods' errors at 8N a factor 2 or more apart."""
    motion = (axis_a, rate_a, axis_b, rate_b, duration, steps)
    first, second = errors(*motion, method), errors(*motion, other)
    for m, (dts, errs) in ((method, first), (other, second)):
        if errs.min() < 1e-11 or abs(slope(dts, errs) - ORDERS[m]) > 0.15:
            return False
    ratio = first[1][-1] / second[1][-1]
    return not 0.5 < ratio < 2.0


answer_key(ex_gyro_order, expected=_order, mistakes=_order_mistakes, condition=_well_measured)
answer_key(ex_gyro_drift, expected=_drift, mistakes=_drift_mistakes, condition=_well_measured)
