"""The figures of assignment ``kinematics`` (part 3, solutions/kinematics/, beyond the slides):
the three turn axes of Euler angles and gimbal lock (with a slider on the middle angle), the
conditioning of the rate Jacobian, the accuracy of matrix → angles near the lock, angular
velocity on a turning frame, and the drift of explicit Euler off SO(3).

Each ``*_figure`` function returns a ``matplotlib.figure.Figure``; show it with
:func:`~rotkit.plot.primitives.show_figure`. Angles in radians (the slider reads degrees and
says so). What a figure plots that the notebook computed (errors, determinants, singular
values) is passed in as data; what is only drawn (frames, axes) is computed here with the
kernels (:func:`rotkit.euler_rates_matrix`, :func:`rotkit.euler_to_matrix`).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from rotkit._validate import as_rotation_matrix, as_vectors
from rotkit.euler import euler_rates_matrix, euler_to_matrix
from rotkit.plot.primitives import AXIS_COLOURS, TURN_COLOUR, axes3d, draw_frame, lay_out

#: The colours of the three turn axes (first, second, third), apart from the frame's x, y, z.
TURN_AXIS_COLOURS = ("tab:orange", "tab:olive", "tab:purple")


def _turn_names(convention: str) -> list[str]:
    letters = convention.lower()
    primes = ("", "′", "″")
    if convention.isupper():
        return [f"{c}{p}" for c, p in zip(letters, primes, strict=True)]
    return list(letters)


def _draw_gimbal(ax, angles, convention, title):
    angles = as_vectors(angles, 3, "angles")
    R = euler_to_matrix(angles, convention)
    J = euler_rates_matrix(angles, convention, "fixed")
    axes3d(ax, limit=1.3)
    draw_frame(ax, np.eye(3), label="", alpha=0.25, linestyle=":")
    draw_frame(ax, R, label="b", length=0.8)
    names = _turn_names(convention)
    for k in range(3):
        n = J[:, k] / np.linalg.norm(J[:, k])
        offset = 0.04 * (k - 1)  # the aligned axes stay visible side by side
        ends = np.array([-1.25 * n, 1.25 * n]) + offset
        ax.plot(*ends.T, linestyle="--", linewidth=2.0, color=TURN_AXIS_COLOURS[k])
        ax.text(*(1.35 * n), f"turn {k + 1} ({names[k]})", color=TURN_AXIS_COLOURS[k])
    det = float(np.linalg.det(J))
    rank = int(np.linalg.matrix_rank(J, tol=1e-9))
    degrees = ", ".join(f"{np.degrees(a):.0f}°" for a in angles)
    ax.set_title(title or f"{convention} ({degrees}): det J = {det:+.3f}, rank {rank}")


def gimbal_figure(angles, convention: str = "ZYX", title: str | None = None):
    """The body frame of Euler ``angles`` (3,) in ``convention`` (default ZYX, yaw–pitch–roll),
    the fixed frame faintly, and the three axes the turns are about (the columns of the rate
    Jacobian J, ω = J · rates, in the fixed frame), each a dashed line in its own colour. At
    gimbal lock (pitch ±90° for ZYX) the first and the third lie on one line, and the title's
    det J is 0. Returns the figure."""
    ax = axes3d(limit=1.3, title=None, figsize=(5.2, 5.2))
    _draw_gimbal(ax, angles, convention, title)
    return ax.figure


def gimbal_slider(convention: str = "ZYX", outer=(0.5236, 0.3491)):
    """An ipywidgets slider on the middle angle of ``convention`` (degrees, −90° … 90° for
    Tait–Bryan such as ZYX, 0° … 180° for proper Euler angles such as ZYZ, start 60°), the
    first and third angles fixed at ``outer`` (rad, default 30° and 20°), above
    :func:`gimbal_figure`. Move it to the end of its range: two turn axes merge, det J → 0.
    Returns the box of :func:`rotkit.plot.widgets.figure_slider`."""
    import ipywidgets

    from rotkit.plot.widgets import figure_slider

    proper = convention[0].lower() == convention[2].lower()
    low, high = (0.0, 180.0) if proper else (-90.0, 90.0)
    first, third = (float(a) for a in outer)

    def angles(middle_deg):
        return [first, np.radians(middle_deg), third]

    slider = ipywidgets.FloatSlider(
        value=60.0, min=low, max=high, step=1.0, description="middle (°)", readout_format=".0f"
    )
    return figure_slider(
        slider,
        lambda middle: gimbal_figure(angles(middle), convention),
        lambda fig, middle: _draw_gimbal(fig.axes[0], angles(middle), convention, None),
    )


def jacobian_conditioning_figure(middle_deg, singular_values, convention: str = "ZYX"):
    """The three singular values of the rate Jacobian J against the middle angle (degrees,
    (N,); ``singular_values`` (N, 3), computed in the notebook), log scale: the smallest goes
    to 0 at gimbal lock, and the rates needed for a given ω grow like its inverse."""
    middle = np.asarray(middle_deg, dtype=np.float64)
    s = np.asarray(singular_values, dtype=np.float64)
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for k, name in enumerate(("σ₁ (largest)", "σ₂", "σ₃ (smallest)")):
        ax.semilogy(middle, np.maximum(s[:, k], 1e-17), label=name, color=TURN_AXIS_COLOURS[k])
    ax.set_xlabel("middle angle (°)")
    ax.set_ylabel("singular value of J")
    ax.set_title(f"{convention}: the rate Jacobian loses rank at gimbal lock")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    lay_out(fig)
    return fig


def euler_extraction_figure(distances, errors: dict):
    """Round-trip error ‖R(angles(R)) − R‖ against the distance of the pitch to the lock
    (rad, (N,)), one line per method in ``errors`` (label → (N,), computed in the notebook),
    log–log; a 0 error is drawn at 1e-17."""
    d = np.asarray(distances, dtype=np.float64)
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for (label, e), colour in zip(
        errors.items(), ("tab:red", "tab:blue", "tab:green"), strict=False
    ):
        ax.loglog(
            d, np.maximum(np.asarray(e, dtype=np.float64), 1e-17), "o-", label=label, color=colour
        )
    ax.set_xlabel("distance of the pitch to ±90° (rad)")
    ax.set_ylabel("round-trip error of R")
    ax.set_title("Matrix → ZYX angles near gimbal lock")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    lay_out(fig)
    return fig


def angular_velocity_figure(R, omega, title: str | None = None):
    """A body frame R (3, 3) turning at ω (3,) in the fixed frame: ω as a purple arrow, and at
    the tip of each body axis e_k its velocity ω × e_k (the columns of Ṙ = [ω]× R), in the
    axis's colour. Returns the figure."""
    R = as_rotation_matrix(R)
    w = as_vectors(omega, 3, "omega")
    ax = axes3d(
        limit=1.4, title=title or "Ṙ = [ω]× R: each axis tip moves at ω × e", figsize=(5.2, 5.2)
    )
    draw_frame(ax, np.eye(3), label="", alpha=0.25, linestyle=":")
    draw_frame(ax, R, label="b")
    scale = 0.5 / max(float(np.linalg.norm(w)), 1e-12)
    ax.quiver(0, 0, 0, *(w * scale * 2.6), color=TURN_COLOUR, linewidth=3.0, arrow_length_ratio=0.1)
    ax.text(*(w * scale * 2.85), "ω", color=TURN_COLOUR, fontsize=13)
    ax.view_init(elev=18, azim=-25)
    for k in range(3):
        tip = R[:, k]
        v = np.cross(w, tip) * scale
        ax.quiver(
            *tip, *v, color=AXIS_COLOURS[k], linewidth=1.5, linestyle="-", arrow_length_ratio=0.2
        )
    return ax.figure


def drift_figure(steps, series: dict):
    """The drift of an integration off SO(3): ``series`` maps a label to (det R (N,),
    ‖RᵀR − I‖ (N,)) computed in the notebook at the ``steps`` (N,). Left det R − 1, right the
    loss of orthogonality, both against the number of steps (log scale, 0 drawn at 1e-17)."""
    n = np.asarray(steps, dtype=np.float64)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10.0, 3.8))
    colours = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange")
    for (label, (det, ortho)), colour in zip(series.items(), colours, strict=False):
        det = np.abs(np.asarray(det, dtype=np.float64) - 1.0)
        ortho = np.asarray(ortho, dtype=np.float64)
        left.semilogy(n, np.maximum(det, 1e-17), label=label, color=colour)
        right.semilogy(n, np.maximum(ortho, 1e-17), label=label, color=colour)
    left.set_title("|det R − 1|")
    right.set_title("‖RᵀR − I‖ (orthogonality)")
    for ax in (left, right):
        ax.set_xlabel("steps")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")
    fig.suptitle("Integrating a constant ω: explicit Euler leaves SO(3)")
    lay_out(fig)
    return fig


def gyro_lab_figure(times, series: dict, convergence: dict):
    """The gyro lab: ``series`` maps a method's label to (orientation error (N,) in rad,
    constraint error |‖q‖ − 1| (N,)) at the ``times`` (N,) of one run, and ``convergence``
    maps a label to (Δt (M,), final error (M,)) over several runs, all computed in the
    notebook. Left the orientation error against t, middle the constraint beside it (a
    normalised method sits at rounding level there whatever its error on the left), right
    the final error against Δt on log–log axes, where a method of order p is a line of slope
    p. An error of exactly 0 is not drawn on the left, a constraint of 0 is drawn at 1e-17.
    Returns the figure."""
    t = np.asarray(times, dtype=np.float64)
    fig, (left, middle, right) = plt.subplots(1, 3, figsize=(13.5, 3.9))
    colours = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown")
    for (label, (error, constraint)), colour in zip(series.items(), colours, strict=False):
        error = np.asarray(error, dtype=np.float64)
        # the start, exact by construction, is left out rather than drawn at 1e-17
        left.semilogy(t, np.where(error > 0, error, np.nan), label=label, color=colour)
        middle.semilogy(
            t,
            np.maximum(np.asarray(constraint, dtype=np.float64), 1e-17),
            label=label,
            color=colour,
        )
    for (label, (dts, errors)), colour in zip(convergence.items(), colours, strict=False):
        right.loglog(
            np.asarray(dts, dtype=np.float64),
            np.maximum(np.asarray(errors, dtype=np.float64), 1e-17),
            "o-",
            label=label,
            color=colour,
        )
    left.set_title("orientation error (rad)")
    left.set_xlabel("t (s)")
    middle.set_title("constraint |‖q‖ − 1|")
    middle.set_xlabel("t (s)")
    right.set_title("error at T against Δt")
    right.set_xlabel("Δt (s)")
    for ax in (left, middle, right):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")
    fig.suptitle("A varying ω: normalising restores the constraint, not the accuracy")
    lay_out(fig)
    return fig
