"""Angular velocity, the quaternion rate, and one step of integration (beyond the slides).

Conventions (docs/DESIGN.md): active rotations; R(t) maps body coordinates to fixed ones,
V_fixed = R V_body; radians and seconds (any consistent unit of time); quaternions scalar
first, products as :func:`rotkit.quat_multiply` (Q_M Q_L applies Q_L first).

``frame`` says in which frame ω is written:

- ``"fixed"``: ω in the fixed frame (repère fixe): Ṙ = [ω]× R, i.e. [ω]× = Ṙ Rᵀ,
  and q̇ = ½ {0, ω} ⊗ q;
- ``"body"``: ω in the body frame (axes liés au corps): Ṙ = R [ω]×, i.e. [ω]× = Rᵀ Ṙ,
  and q̇ = ½ q ⊗ {0, ω}. The two are related by ω_fixed = R ω_body.

Derived in :mod:`rotkit.sym.kinematics` (Ṙ Rᵀ is skew because R Rᵀ = I; q̇ = ½ ω ⊗ q from
q(t + dt) = {1, ½ ω dt} ⊗ q(t)).
"""

from __future__ import annotations

import numpy as np

from rotkit._validate import as_float_array, as_quaternion, as_rotation_matrix, as_vectors
from rotkit.axis_angle import skew
from rotkit.elementary import FRAMES
from rotkit.quaternions import quat_exp, quat_multiply
from rotkit.so3 import project_to_so3, quat_normalize, so3_exp, vee

METHODS = ("euler", "exact")


def _check_frame(frame: str) -> None:
    if frame not in FRAMES:
        raise ValueError(f"frame: expected 'fixed' or 'body', got {frame!r}")


def _as_matrix(M, name: str) -> np.ndarray:
    M = as_float_array(M, name)
    if M.ndim < 2 or M.shape[-2:] != (3, 3):
        raise ValueError(f"{name}: expected a matrix of shape (..., 3, 3), got shape {M.shape}")
    return M


def _pure(omega: np.ndarray) -> np.ndarray:
    return np.concatenate([np.zeros(omega.shape[:-1] + (1,)), omega], axis=-1)


def angular_velocity(R, R_dot, frame: str = "fixed") -> np.ndarray:
    """ω from a rotation R (..., 3, 3) and its time derivative Ṙ (..., 3, 3) → (..., 3).

    ``frame="fixed"``: ω = vee(Ṙ Rᵀ); ``frame="body"``: ω = vee(Rᵀ Ṙ) (module docstring).
    Differentiating R Rᵀ = I gives Ṙ Rᵀ + (Ṙ Rᵀ)ᵀ = 0: Ṙ Rᵀ is skew for a true derivative.
    The skew part is read, so a finite-difference Ṙ (with a small symmetric part) gives the
    nearest ω. R must be a rotation (within TOL); Ṙ any finite 3×3; the two broadcast.
    """
    _check_frame(frame)
    R = as_rotation_matrix(R)
    R_dot = _as_matrix(R_dot, "R_dot")
    Rt = np.swapaxes(R, -1, -2)
    return vee(R_dot @ Rt if frame == "fixed" else Rt @ R_dot)


def quat_derivative(q, omega, frame: str = "fixed") -> np.ndarray:
    """q̇ of a quaternion q (..., 4) turning at ω (..., 3) → (..., 4).

    ``frame="fixed"``: q̇ = ½ {0, ω} ⊗ q; ``frame="body"``: q̇ = ½ q ⊗ {0, ω} (Hamilton
    product, scalar first). Linear in q, so any finite q is accepted (a drifted one too), and
    q · q̇ = 0: the exact flow keeps ‖q‖.
    """
    _check_frame(frame)
    q = as_quaternion(q, unit=False)
    w = _pure(as_vectors(omega, 3, "omega"))
    product = quat_multiply(w, q) if frame == "fixed" else quat_multiply(q, w)
    return 0.5 * product


def integrate_step(
    state, omega, dt, method: str = "exact", frame: str = "fixed", normalize: bool = False
) -> np.ndarray:
    """One step of Ṙ = [ω]× R (or q̇ = ½ ω ⊗ q) at constant ω over ``dt`` (beyond the slides).

    ``state``: rotation matrices (..., 3, 3) or quaternions (..., 4), told apart by shape;
    ``omega`` (..., 3) in rad per unit of time, in ``frame`` ("fixed" or "body", module
    docstring); ``dt`` (...) a time step; all broadcast. Returns the new state, same kind.

    ``method="euler"`` (explicit Euler): R + dt Ṙ, i.e. (I + dt[ω]×) R (fixed) or
    R (I + dt[ω]×) (body); q + dt q̇. It leaves SO(3): each step multiplies det R by
    1 + dt²‖ω‖² and ‖q‖ by √(1 + dt²‖ω‖²/4), so det R and ‖RᵀR − I‖ grow with the steps.
    ``method="exact"``: the exact solution for constant ω, exp(dt[ω]×) R (fixed) or
    R exp(dt[ω]×) (body) with :func:`rotkit.so3_exp`; q ← {cos(θ/2), sin(θ/2) n} ⊗ q (fixed)
    or q ⊗ {…} (body), θ n = dt ω. It stays on SO(3) to rounding.

    ``normalize=True`` brings the result back afterwards: :func:`rotkit.project_to_so3` for a
    matrix, :func:`rotkit.quat_normalize` for a quaternion. The input state is only checked
    for shape and finiteness, not for being a rotation: a drifted state is what the drift
    experiment feeds back in.
    """
    _check_frame(frame)
    if method not in METHODS:
        raise ValueError(f"method: expected 'euler' or 'exact', got {method!r}")
    state = as_float_array(state, "state")
    omega = as_vectors(omega, 3, "omega")
    dt = as_float_array(dt, "dt")
    if state.ndim >= 2 and state.shape[-2:] == (3, 3):
        step = dt[..., None] * omega
        if method == "euler":
            increment = np.eye(3) + skew(step)
        else:
            increment = so3_exp(step)
        new = increment @ state if frame == "fixed" else state @ increment
        return project_to_so3(new) if normalize else new
    if state.ndim >= 1 and state.shape[-1] == 4:
        if method == "euler":
            new = state + dt[..., None] * quat_derivative(state, omega, frame)
        else:
            increment = quat_exp(dt[..., None] * omega)
            new = (
                quat_multiply(increment, state)
                if frame == "fixed"
                else quat_multiply(state, increment)
            )
        return quat_normalize(new) if normalize else new
    raise ValueError(
        "state: expected rotation matrices (..., 3, 3) or quaternions (..., 4), "
        f"got shape {state.shape}"
    )
