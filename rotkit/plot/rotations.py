"""The figures of assignment ``rotations`` (part 1, solutions/rotations/): the plane and space
(slide "Rotations en 3D"), active and passive ("Transformation passive"), the angles of R_z
("Calcul de la matrice de rotation autour de l'axe Z"), successive rotations step by step
("Rotations successives", "Rotation autour d'axes liés au corps", Exercices 3.2–3.4), a
rotation about an axis and Rodrigues (10), and the accuracy of matrix → axis/angle (11).

Each function returns a ``matplotlib.figure.Figure``; show it with
:func:`~rotkit.plot.primitives.show_figure`. Angles in radians; an axis is "x", "y", "z"
(where a turn is named) or a 3-vector. Successive rotations are composed by
:func:`rotkit.elementary.successive_frames` (fixed axes R = R_n ⋯ R_1, body axes
R = R_1 ⋯ R_n), never here.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from rotkit._validate import as_axis, as_vectors
from rotkit.axis_angle import rodrigues
from rotkit.elementary import axis_vector, successive_frames
from rotkit.plot.primitives import (
    AXIS_COLOURS,
    TURN_COLOUR,
    arc_2d,
    arrow_2d,
    axes3d,
    axis_text,
    bare3d,
    draw_arc,
    draw_axis,
    draw_frame,
    lay_out,
    plane_axes,
)


def _step_axis(axis, previous: np.ndarray, frame: str) -> np.ndarray:
    """The axis of a step in fixed coordinates: itself (fixed), or carried by the body."""
    n = axis_vector(axis)
    return n if frame == "fixed" else previous @ n


def steps_figure(
    factors,
    frame: str = "fixed",
    titles=None,
    carry=None,
    carry_label: str = "w",
    size: float = 2.9,
    suptitle: str | None = None,
):
    """The frame before and after each step of successive rotations, one panel per step
    (slides "Rotations successives", "Rotation autour d'axes liés au corps", Exercices
    3.2–3.4). ``factors``: ``[(axis, angle), ...]`` in the order performed, axis "x"/"y"/"z"
    or (3,), angle in rad; ``frame``: "fixed" (R = R_n ⋯ R_1) or "body" (R = R_1 ⋯ R_n),
    composed by :func:`rotkit.elementary.successive_frames`.

    Panel 0 is the start; panel k shows the frame before step k faintly, the frame after it
    in full colour (its axes primed k times: x', x'', ...), the axis of the turn (dashed;
    about a body axis it is the axis as the body carries it) and the arcs travelled by the
    tips. ``carry``: a vector drawn in black as the rotations carry it (e.g. the axis w of
    Exercice 3.4). Returns the figure.
    """
    frames = successive_frames(factors, frame)
    count = len(frames)
    fig = plt.figure(figsize=(size * count, size + 0.5))
    w = None if carry is None else as_vectors(carry, 3, "carry")
    for k, R in enumerate(frames):
        ax = fig.add_subplot(1, count, k + 1, projection="3d")
        if titles is not None:
            title = titles[k]
        elif k == 0:
            title = "start"
        else:
            axis, angle = factors[k - 1]
            prime = "'" * (k - 1) if frame == "body" and isinstance(axis, str) else ""
            title = f"{k}: {np.degrees(float(angle)):+.0f}° about {axis_text(axis)}{prime}"
        bare3d(ax, 1.05, title)
        if k > 0:
            axis, angle = factors[k - 1]
            previous = frames[k - 1]
            n = _step_axis(axis, previous, frame)
            draw_frame(ax, previous, label=None, alpha=0.3, linestyle=":")
            draw_axis(ax, n, length=1.1, label=None, color="0.25", linewidth=1.0)
            for j in range(3):
                if abs(float(np.dot(previous[:, j], n))) < 1 - 1e-9:
                    draw_arc(ax, n, float(angle), previous[:, j], color=TURN_COLOUR, linewidth=1.2)
        draw_frame(ax, R, label="'" * k if k else "")
        if w is not None:
            tip = R @ w
            ax.quiver(0, 0, 0, *tip, color="black", linewidth=2.2, arrow_length_ratio=0.12)
            ax.text(*(1.12 * tip), carry_label, color="black", fontweight="bold")
    if suptitle:
        fig.suptitle(suptitle)
    lay_out(fig)
    return fig


def rotation_2d_3d_figure(
    angle_2d: float = np.radians(70),
    centre=(-0.3, -0.4),
    axis=(1.0, 1.0, 2.0),
    angle: float = np.radians(80),
):
    """ "Rotations en 3D": in the plane a rotation is a centre and an angle; in space it is
    an axis and an angle. Left: a triangle turned about a centre; right: a frame and a
    vector turned about an axis n. Returns the figure."""
    fig = plt.figure(figsize=(8.6, 4.2))
    ax = fig.add_subplot(1, 2, 1)
    plane_axes(ax, (-1.0, 1.5, -0.8, 1.3), "2D: a centre and an angle")
    c = np.asarray(centre, dtype=float)
    shape = np.array([[0.5, -0.4], [1.2, -0.4], [1.2, -0.1], [0.8, -0.1], [0.8, 0.3], [0.5, 0.3]])
    cs, sn = np.cos(angle_2d), np.sin(angle_2d)
    turned = (shape - c) @ np.array([[cs, sn], [-sn, cs]]) + c
    ax.fill(*shape.T, color="0.75", label="before")
    ax.fill(*turned.T, color="tab:orange", alpha=0.8, label="after")
    ax.plot(*c, "ko")
    ax.text(c[0] - 0.08, c[1] - 0.16, "centre", ha="center")
    corner = shape[1]
    r = np.linalg.norm(corner - c)
    start = np.arctan2(*(corner - c)[::-1])
    ts = np.linspace(start, start + angle_2d, 40)
    ax.plot(c[0] + r * np.cos(ts), c[1] + r * np.sin(ts), color=TURN_COLOUR, linestyle="--")
    for point in (corner, turned[1]):
        ax.plot(*np.stack([c, point]).T, color=TURN_COLOUR, linewidth=0.8)
    ax.text(
        c[0] + 0.45 * np.cos(start + angle_2d / 2),
        c[1] + 0.45 * np.sin(start + angle_2d / 2),
        f"{np.degrees(angle_2d):.0f}°",
        color=TURN_COLOUR,
        ha="center",
    )
    ax.legend(loc="upper left", fontsize=9)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    axes3d(ax3, 1.3, "3D: an axis and an angle")
    n = as_axis(axis)
    R = rodrigues(n, angle)
    draw_frame(ax3, np.eye(3), label="", alpha=0.3, linestyle=":")
    draw_frame(ax3, R, label="'")
    draw_axis(ax3, n, length=1.3, label="axis n")
    for k in range(3):
        draw_arc(ax3, n, angle, np.eye(3)[:, k], linewidth=1.0)
    lay_out(fig)
    return fig


def active_passive_figure(theta: float = np.radians(45), v=(1.1, 0.35)):
    """Active and passive (slide "Transformation passive"), seen from the tip of z (a
    rotation by θ about z, R (2, 2) of its x–y block; ``v`` (2,)).

    Left, active: the vector V is turned into R V, in the same frame {1}. Right, passive:
    V stays where it is and the frame is turned, {1} → {2}; V's coordinates in {2} are
    V2 = Rᵀ V1 (= R_p V1), its projections on x2 and y2 drawn dotted. Returns the figure.
    """
    v = np.asarray(v, dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    R = np.array([[c, -s], [s, c]])
    fig, (left, right) = plt.subplots(1, 2, figsize=(8.6, 4.3))
    plane_axes(left, (-1.1, 1.6, -0.65, 1.55), "active: the vector turns")
    arrow_2d(left, (1.3, 0), AXIS_COLOURS[0], "x1")
    arrow_2d(left, (0, 1.3), AXIS_COLOURS[1], "y1")
    arrow_2d(left, v, "black", "V")
    arrow_2d(left, R @ v, "tab:orange", "R V")
    start = np.arctan2(v[1], v[0])
    arc_2d(left, start, start + theta, 0.6 * np.linalg.norm(v), "θ")
    plane_axes(right, (-1.1, 1.6, -0.65, 1.55), "passive: the frame turns, V stays")
    arrow_2d(right, (1.3, 0), AXIS_COLOURS[0], "x1", alpha=0.5)
    arrow_2d(right, (0, 1.3), AXIS_COLOURS[1], "y1", alpha=0.5)
    x2, y2 = R[:, 0], R[:, 1]
    arrow_2d(right, 1.3 * x2, AXIS_COLOURS[0], "x2")
    arrow_2d(right, 1.3 * y2, AXIS_COLOURS[1], "y2")
    arrow_2d(right, v, "black", "V")
    v2 = R.T @ v
    for direction in (x2, y2):
        right.plot(
            *np.stack([-1.6 * direction, 1.6 * direction]).T, color="0.8", linewidth=0.8, zorder=0
        )
    for coordinate, direction in zip(v2, (x2, y2), strict=True):
        foot = coordinate * direction
        right.plot([v[0], foot[0]], [v[1], foot[1]], ":", color="0.4")
    arc_2d(right, 0.0, theta, 0.45, "θ")
    right.text(
        0.03,
        0.03,
        f"V1 = ({v[0]:.2f}, {v[1]:.2f}),  V2 = Rᵀ V1 = ({v2[0]:.2f}, {v2[1]:.2f})",
        fontsize=9,
        transform=right.transAxes,
    )
    left.text(
        0.03,
        0.03,
        f"V1 = ({v[0]:.2f}, {v[1]:.2f}),  R V1 = ({(R @ v)[0]:.2f}, {(R @ v)[1]:.2f})",
        fontsize=9,
        transform=left.transAxes,
    )
    lay_out(fig)
    return fig


def axis_angles_figure(theta: float = np.radians(30)):
    """ "Calcul de la matrice de rotation autour de l'axe Z", seen from the tip of z: the
    angles between x2, y2 and x1, y1 (θ, π/2 − θ, π/2 + θ, θ); z2 = z1 points out of the
    page. Returns the figure."""
    c, s = np.cos(theta), np.sin(theta)
    fig, ax = plt.subplots(figsize=(4.8, 3.9))
    plane_axes(
        ax,
        (-1.05, 1.45, -0.3, 1.45),
        f"R_z: {np.degrees(theta):.0f}° about z (z1 = z2 out of the page)",
    )
    arrow_2d(ax, (1.2, 0), AXIS_COLOURS[0], "x1", alpha=0.55)
    arrow_2d(ax, (0, 1.2), AXIS_COLOURS[1], "y1", alpha=0.55)
    arrow_2d(ax, (1.2 * c, 1.2 * s), AXIS_COLOURS[0], "x2")
    arrow_2d(ax, (-1.2 * s, 1.2 * c), AXIS_COLOURS[1], "y2")
    ax.plot(0, 0, "o", color=AXIS_COLOURS[2], markersize=9, markerfacecolor="white")
    ax.plot(0, 0, ".", color=AXIS_COLOURS[2])
    arc_2d(ax, 0.0, theta, 0.45, "θ")
    arc_2d(ax, theta, np.pi / 2, 0.75, "π/2 − θ", color="tab:brown")
    arc_2d(ax, 0.0, np.pi / 2 + theta, 0.3, "", color="tab:gray", linestyle="--")
    ax.text(-0.5, 0.12, "π/2 + θ", color="tab:gray", fontsize=9)
    arc_2d(ax, np.pi / 2, np.pi / 2 + theta, 0.95, "θ")
    lay_out(fig)
    return fig


def axis_rotation_figure(
    axis, angle: float, title: str | None = None, axis_label: str = "n", limit: float = 1.3
):
    """A rotation by ``angle`` (rad) about ``axis`` (3,) through the origin, e.g. the axis and
    angle (11) of Exercice 3.2's result (slide "Application de (11) à l'ex. 3.2"): the frame
    before (faint) and after (R = Rodrigues (10)), the axis, and the arcs of the tips.
    Returns the figure."""
    n = as_axis(axis)
    R = rodrigues(n, float(angle))
    ax = axes3d(limit=limit, title=title, figsize=(5.0, 5.0))
    draw_frame(ax, np.eye(3), label="", alpha=0.3, linestyle=":")
    draw_frame(ax, R, label="'")
    draw_axis(ax, n, length=limit, label=axis_label)
    for k in range(3):
        draw_arc(ax, n, float(angle), np.eye(3)[:, k], linewidth=1.0)
    lay_out(ax.figure)
    return ax.figure


def rodrigues_figure(axis=(0.15, 0.1, 1.0), angle: float = np.radians(110), v=(1.0, 0.2, 0.7)):
    """Slide "Passage Axe/Angle => Matrice de cos. dir.", the derivation of (10), for
    ``axis`` (3,), ``angle`` (rad), ``v`` (3,): v = v∥ + v⊥ along and across the unit axis
    n; v⊥ turns by θ in the plane ⟂ n, towards n × v⊥: v' = v∥ + cos θ v⊥ + sin θ (n × v).
    Returns the figure."""
    n = as_axis(axis)
    v = as_vectors(v, 3, "v")
    par = np.dot(n, v) * n
    perp = v - par
    w = np.cross(n, perp)
    turned = par + np.cos(angle) * perp + np.sin(angle) * w
    ax = axes3d(limit=1.2, title="Rodrigues (10): v∥ stays, v⊥ turns by θ", figsize=(5.0, 5.0))
    draw_axis(ax, n, length=1.2, label="n")
    arrows = [
        ((0, 0, 0), v, "black", "v"),
        ((0, 0, 0), par, "tab:gray", "v∥"),
        (par, perp, "tab:orange", "v⊥"),
        (par, w, "tab:cyan", "n × v"),
        ((0, 0, 0), turned, "tab:purple", "v'"),
    ]
    for origin, d, colour, text in arrows:
        ax.quiver(*origin, *d, color=colour, linewidth=2.0, arrow_length_ratio=0.1)
        ax.text(*(np.asarray(origin) + 1.08 * np.asarray(d)), text, color=colour)
    draw_arc(ax, n, 2 * np.pi, perp, point=par, color="0.6", linestyle=":", linewidth=1.0)
    draw_arc(ax, n, angle, perp, point=par, color="tab:purple", linestyle="--")
    ax.text(
        *(par + 0.6 * (np.cos(angle / 2) * perp + np.sin(angle / 2) * w)), "θ", color="tab:purple"
    )
    lay_out(ax.figure)
    return ax.figure


def conversion_error_figure(offsets, near_zero: dict, near_pi: dict, floor: float = 1e-17):
    """The error of matrix → axis/angle conversions against the angle, near 0 and near 180°
    (slide "Utilisation de la relation (11)"; DESIGN erratum 6: (11) keeps half the digits).

    ``offsets``: distances from the singular angle (θ for the left panel, π − θ for the
    right), positive; ``near_zero``/``near_pi``: ``{label: errors}`` of the same length.
    Errors of exactly 0 are drawn at ``floor``; NaN (no answer at all) leaves a gap.
    Log-log axes, machine epsilon dotted. Returns the figure.
    """
    offsets = np.asarray(offsets, dtype=float)
    fig, axes = plt.subplots(1, 2, figsize=(9.6, 3.9), sharey=True)
    panels = [
        (axes[0], near_zero, "near θ = 0", "θ (rad)"),
        (axes[1], near_pi, "near θ = 180°", "π − θ (rad)"),
    ]
    for ax, curves, title, xlabel in panels:
        for k, (label, errors) in enumerate(curves.items()):
            style = ("o-", "s-", "^-", "v-")[k % 4]
            errors = np.asarray(errors, dtype=float)
            ax.loglog(offsets, np.maximum(errors, floor), style, markersize=3, label=label)
        ax.axhline(np.finfo(float).eps, color="0.5", linestyle=":", linewidth=1)
        ax.set_title(title)
        ax.set_xlabel(xlabel)
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=9)
    axes[0].set_ylabel("error of the recovered rotation")
    lay_out(fig)
    return fig
