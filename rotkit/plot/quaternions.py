"""The figures of assignment ``quaternions`` (part 2, solutions/quaternions/): complex numbers
turning the plane, the vector part of a quaternion along the axis (11b), the 720° period of
Q against the 360° of R, Exercice 3.5, the slides' sgn formula near 180°, slerp, the cost of
matrices and quaternions, rotation about an axis through a point (13), the screw, and polar
and axial vectors.

Each function returns a ``matplotlib.figure.Figure``; show it with
:func:`~rotkit.plot.primitives.show_figure`. Quaternions are scalar first, (4,):
Q = λ0 + iλ1 + jλ2 + kλ3, λ0 = cos(θ/2), λ = sin(θ/2) n. Angles in radians; axes are
3-vectors (normalised here). What a figure plots that the notebook has measured or computed
(timings, errors) is passed in; what is only drawn is computed here with the kernels.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from rotkit._validate import as_axis, as_rotation_matrix, as_vectors
from rotkit.axis_angle import rodrigues
from rotkit.plot.primitives import (
    axes3d,
    draw_arc,
    draw_axis,
    draw_frame,
    draw_screw,
    frames_figure,
    lay_out,
)
from rotkit.transforms import rotation_about_point

# --- 01-quaternions ---------------------------------------------------------------------------


def argand_figure(angle: float = np.pi / 3):
    """Slide "Les quaternions sont une généralisation des nombres complexes": a square z in
    the complex plane and e^{iϑ} z, turned by ϑ = ``angle`` about 0. Returns the figure."""
    square = np.array([1 + 0j, 1.5 + 0j, 1.5 + 0.5j, 1 + 0.5j, 1 + 0j])
    turn = np.exp(1j * angle)
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    ax.plot(square.real, square.imag, "-o", color="tab:blue", label="z")
    label = r"$e^{i\pi/3}\,z$" if np.isclose(angle, np.pi / 3) else r"$e^{i\vartheta}\,z$"
    ax.plot((turn * square).real, (turn * square).imag, "-o", color="tab:orange", label=label)
    arc = np.exp(1j * np.linspace(0, angle, 30))
    ax.plot(1.2 * arc.real, 1.2 * arc.imag, color="tab:purple", label=f"{np.degrees(angle):.0f}°")
    ax.axhline(0, color="gray", lw=0.5)
    ax.axvline(0, color="gray", lw=0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("real part")
    ax.set_ylabel("imaginary part")
    ax.set_title("Argand: multiplying by $e^{i\\vartheta}$ rotates the plane")
    ax.legend(loc="lower left")
    return fig


def vector_part_figure(axis, angle: float):
    """Slide "Comment la rotation est-elle exprimée dans le quaternion?" (11b): the rotation
    by ``angle`` about ``axis`` (3,); the frames {1} (faint) and {2} = R(Q) {1}, the axis n,
    the arc of x1's tip, and the vector part λ = sin(θ/2) n of Q in orange, along n.
    Returns the figure."""
    from rotkit.quaternions import quat_from_axis_angle, quat_to_matrix

    n = as_axis(axis)
    q = quat_from_axis_angle(n, float(angle))
    ax = axes3d(title=f"Rotation by {np.degrees(angle):.0f}° about n: vector part ∥ n")
    draw_frame(ax, np.eye(3), label="1", alpha=0.5, linestyle=":")
    draw_frame(ax, quat_to_matrix(q), label="2")
    draw_axis(ax, n, label="n")
    ax.quiver(0, 0, 0, *q[1:], color="tab:orange", linewidth=3, arrow_length_ratio=0.15)
    ax.text(*(q[1:] * 0.6 + [0.1, -0.2, 0]), "λ", color="tab:orange")
    draw_arc(ax, n, float(angle), [1.0, 0.0, 0.0])
    return ax.figure


def period_figure(axis=(0.0, 0.6, 0.8), samples: int = 400):
    """Slide "Angle et quaternions": against θ from 0 to 720°, the components λ0…λ3 of
    Q(n, θ) (period 720°, Q(θ + 360°) = −Q) beside entries r11, r22, r23 of R(θ) (period
    360°). Returns the figure."""
    from rotkit.quaternions import quat_from_axis_angle, quat_to_matrix

    thetas = np.linspace(0, 4 * np.pi, samples)
    Q = quat_from_axis_angle(np.broadcast_to(as_axis(axis), (samples, 3)), thetas)
    R = quat_to_matrix(Q)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.4))
    for c, name in enumerate(["λ0", "λ1", "λ2", "λ3"]):
        ax1.plot(np.degrees(thetas), Q[:, c], label=name)
    ax1.set_title("Q(n, θ): period 720°")
    for a, b in [(0, 0), (1, 1), (1, 2)]:
        ax2.plot(np.degrees(thetas), R[:, a, b], label=f"r{a + 1}{b + 1}")
    ax2.set_title("R(θ): period 360°")
    for ax in (ax1, ax2):
        ax.set_xlabel("θ (degrees)")
        ax.set_xticks(range(0, 721, 90))
        ax.legend(loc="lower left", fontsize=8)
        ax.grid(alpha=0.3)
    lay_out(fig)
    return fig


# --- 02-combined-rotations --------------------------------------------------------------------


def quaternion_rotation_figure(
    q, axis, title: str | None = None, axis_label: str = "n", start=(0, 0, 1)
):
    """The rotation of the quaternion ``q`` (4,) about ``axis`` (3,), e.g. Exercice 3.5:
    the frames {1} (faint) and {2} = R(Q) {1} (11f), the axis, and the arc travelled by the
    tip of ``start`` (3,) through Q's angle θ = 2 arccos λ0. Returns the figure."""
    from rotkit.quaternions import quat_to_matrix

    q = np.asarray(q, dtype=float)
    n = as_axis(axis)
    half = np.arctan2(np.dot(q[1:], n), q[0])  # θ/2, signed about n as given
    angle = (2.0 * half + np.pi) % (2.0 * np.pi) - np.pi  # q ≡ −q: the short way, |θ| ≤ π
    ax = axes3d(title=title)
    draw_frame(ax, np.eye(3), label="1", alpha=0.3, linestyle=":")
    draw_frame(ax, quat_to_matrix(q), label="2")
    draw_axis(ax, n, label=axis_label)
    draw_arc(ax, n, angle, start)
    return ax.figure


def sgn_error_figure(eps, errors: dict, floor: float = 1e-17):
    """Slide "Passage entre quaternions et matrice des cosinus directeurs" (erratum 6):
    max |R(Q) − R| of matrix → quaternion for rotations by 180° − ε, against ε (log-log, ε
    decreasing to the right; ε = 0 is drawn at 1e-18).

    ``eps`` (N,); ``errors``: ``{name: (N, axes) array}``, one column per axis of rotation,
    drawn in colour C0, C1, … per axis and with "-", ":", … per conversion. Errors of
    exactly 0 are drawn at ``floor``. Returns the figure.
    """
    eps = np.asarray(eps, dtype=float)
    x = np.where(eps > 0, eps, 1e-18)
    curves = {name: np.asarray(e, dtype=float).reshape(eps.size, -1) for name, e in errors.items()}
    count = max(e.shape[1] for e in curves.values())
    fig, ax = plt.subplots(figsize=(8.5, 4.8))
    for k in range(count):
        for j, (name, e) in enumerate(curves.items()):
            style = ("-", ":", "--", "-.")[j % 4]
            ax.loglog(
                x, np.maximum(e[:, k], floor), style, color=f"C{k}", label=f"{name}, axis {k + 1}"
            )
    ax.invert_xaxis()
    ax.set_xlabel("ε, the rotation angle is 180° − ε  (rightmost point: ε = 0)")
    ax.set_ylabel("max |R(Q) − R|")
    ax.set_title("Matrix → quaternion near 180°")
    ax.legend(fontsize=9, ncol=2)
    ax.grid(alpha=0.3)
    return fig


def slerp_figure(q0, q1, count: int = 4, title: str | None = None, size: float = 3.2):
    """slerp(q0, q1, t) (quaternions (4,)) at ``count`` values of t from 0 to 1, one panel
    each (:func:`~rotkit.plot.primitives.frames_figure`), titled "t = …". Returns the figure."""
    from rotkit.quaternions import quat_to_matrix, slerp

    ts = np.linspace(0, 1, count)
    fig = frames_figure(
        [(quat_to_matrix(q), "") for q in slerp(q0, q1, ts)],
        titles=[f"t = {t:.2f}" for t in ts],
        size=size,
    )
    if title:
        fig.suptitle(title)  # made room for at the first draw (frames_figure's lay_out)
    return fig


# --- 03-cost-and-transforms -------------------------------------------------------------------


def cost_figure(timings: dict, count: int):
    """Slide "Effort de calcul", measured: ``timings`` ``{label: seconds}`` for ``count``
    rotations each, as horizontal bars in ns per rotation, alternately blue (matrices) and
    orange (quaternions), in the order given. Returns the figure."""
    fig, ax = plt.subplots(figsize=(8, 3.4))
    names = list(timings)
    ax.barh(
        names,
        [1e9 * timings[n] / count for n in names],
        color=["tab:blue", "tab:orange"] * ((len(names) + 1) // 2),
    )
    ax.invert_yaxis()
    thousands = f"{count:,}".replace(",", " ")
    ax.set_xlabel(f"ns per rotation (N = {thousands}, this machine)")
    ax.set_title("Effort de calcul, measured: matrices (blue) and quaternions (orange)")
    lay_out(fig)
    return fig


def rotation_about_point_figure(axis, angle: float, point, title: str | None = None):
    """Slide "Matrices homogènes 3D" (13): the motion T (4, 4) = [I p; 0 1][R 0; 0 1][I −p; 0 1]
    of the rotation R by ``angle`` about the axis along ``axis`` (3,) through ``point`` p (3,).
    The frame at the origin (faint) and the frame T carries it to, the axis through p, the
    arc of the origin about it. Returns the figure."""
    n = as_axis(axis)
    p = as_vectors(point, 3, "point")
    T = rotation_about_point(rodrigues(n, float(angle)), p)
    if title is None:
        title = f"Rotation by {np.degrees(angle):.0f}° about the axis through p (13)"
    ax = axes3d(limit=2.2, title=title)
    draw_frame(ax, np.eye(3), label="", length=0.8, alpha=0.35, linestyle=":")
    draw_frame(ax, T[:3, :3], origin=T[:3, 3], label="'", length=0.8)
    draw_axis(ax, n, point=p, length=1.6, label="axis through p")
    draw_arc(ax, n, float(angle), -p, point=p)
    ax.scatter(*p, color="black")
    ax.text(*(p + [0.1, 0.1, -0.3]), "p")
    return ax.figure


def screw_figure(T, start=(1.0, -1.0, 0.0), title: str = "The motion T as a screw (Chasles)"):
    """Slide "Mouvement général 3D: Vis": the motion T (4, 4) as a screw (axis n through c,
    angle θ, translation d along n, from :func:`rotkit.screw_from_transform`); the frame at
    the origin (faint), the frame T carries it to, and the helix of the point ``start`` (3,).
    Returns the figure."""
    from rotkit.transforms import screw_from_transform

    T = np.asarray(T, dtype=float)
    n, c, theta, d = screw_from_transform(T)
    s = as_vectors(start, 3, "start")
    ax = axes3d(limit=1.8, title=title, figsize=(5.5, 5.5))
    draw_frame(ax, np.eye(3), label="", length=0.6, alpha=0.35, linestyle=":")
    draw_frame(ax, as_rotation_matrix(T[:3, :3]), origin=T[:3, 3], label="'", length=0.6)
    draw_screw(ax, n, c, theta, d, start=s)
    ax.text(s[0], s[1], s[2] - 0.2, "start", color="tab:purple")
    return ax.figure


def axial_vector_figure(r, F, mirror):
    """Slide "Polar and Axial Vectors": the moment M = r × F of a force F (3,) at r (3,), and
    in the mirror ``mirror`` (3, 3, det −1, e.g. z → −z): r' = S r and F' = S F (polar) give
    r' × F', which is not the mirror image S M (dotted) but −S M: M is axial. Returns the
    figure."""
    r, F = as_vectors(r, 3, "r"), as_vectors(F, 3, "F")
    S = np.asarray(mirror, dtype=float)
    M = np.cross(r, F)
    panels = [
        ("original: M = r × F", r, F, [(M, "M = r×F", "-")]),
        (
            "in the mirror z → −z"
            if np.allclose(S, np.diag([1.0, 1.0, -1.0]))
            else "in the mirror",
            S @ r,
            S @ F,
            [(np.cross(S @ r, S @ F), "r'×F'", "-"), (S @ M, "mirror image of M", ":")],
        ),
    ]
    fig = plt.figure(figsize=(9, 4.2))
    for k, (title, r_, F_, shown) in enumerate(panels):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        axes3d(ax, limit=1.3, title=title)
        ax.quiver(0, 0, 0, *r_, color="tab:blue", linewidth=2)
        ax.text(*(1.05 * r_), "r", color="tab:blue")
        ax.quiver(*r_, *F_, color="tab:orange", linewidth=2)
        ax.text(*(r_ + 1.05 * F_), "F", color="tab:orange")
        for vec, label, style in shown:
            ax.quiver(0, 0, 0, *vec, color="tab:purple", linewidth=2, linestyle=style)
            ax.text(*(1.1 * vec), label, color="tab:purple")
    lay_out(fig)
    return fig
