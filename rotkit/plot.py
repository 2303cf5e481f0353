"""Matplotlib drawings for the course: frames as coloured triads, axes of rotation, arcs, sliders.

Colours: x red, y green, z blue (the usual RGB ↔ xyz). A frame is drawn from a rotation
matrix R (3, 3) whose columns are its basis vectors in the fixed frame, at an origin (3,).
Figures work headless (Agg backend, as in the tests) and interactively in JupyterLab.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from rotkit._validate import as_axis, as_rotation_matrix, as_vectors
from rotkit.axis_angle import rodrigues
from rotkit.elementary import AXIS_NAMES, axis_vector, successive_frames

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")


def axes3d(ax=None, limit: float = 1.2, title: str | None = None, figsize=(5.0, 5.0)):
    """A 3D axes with equal scale, labelled x, y, z, from -limit to limit (or ``ax`` itself)."""
    if ax is None:
        fig = plt.figure(figsize=figsize)
        ax = fig.add_subplot(projection="3d")
    ax.set_xlim(-limit, limit)
    ax.set_ylim(-limit, limit)
    ax.set_zlim(-limit, limit)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    if title:
        ax.set_title(title)
    return ax


def draw_frame(ax, R=None, origin=(0, 0, 0), label: str = "", length: float = 1.0, **style):
    """Draw the frame with basis vectors R[:, 0], R[:, 1], R[:, 2] at ``origin``.

    ``label`` is appended to the axis names (e.g. "2" gives x2, y2, z2). Extra keyword
    arguments go to ``ax.quiver`` (e.g. ``alpha``, ``linestyle``).
    """
    R = np.eye(3) if R is None else as_rotation_matrix(R)
    o = as_vectors(origin, 3, "origin")
    style = {"arrow_length_ratio": 0.12, "linewidth": 2.0} | style
    for k in range(3):
        ax.quiver(*o, *(length * R[:, k]), color=AXIS_COLOURS[k], **style)
        if label is not None:
            # a little beyond the arrow's tip, so that the labels clear the arrow heads
            tip = o + 1.18 * length * R[:, k]
            ax.text(
                *tip, f"{AXIS_NAMES[k]}{label}", color=AXIS_COLOURS[k], ha="center", va="center"
            )
    return ax


def draw_axis(ax, axis, point=(0, 0, 0), length: float = 1.4, label: str | None = "n", **style):
    """Draw the rotation axis: the line through ``point`` along ``axis``, arrow at its tip."""
    n = as_axis(axis)
    p = as_vectors(point, 3, "point")
    style = {"color": "black", "linewidth": 1.5} | style
    ends = np.array([p - length * n, p + length * n])
    ax.plot(*ends.T, linestyle="--", **style)
    ax.quiver(*p, *(length * n), arrow_length_ratio=0.08, **style)
    if label:
        ax.text(*(p + 1.1 * length * n), label, color=style["color"])
    return ax


def draw_arc(ax, axis, angle: float, start, point=(0, 0, 0), steps: int = 40, **style):
    """Draw the path of the tip of ``start`` (3,) rotated about ``axis`` from 0 to ``angle``."""
    ts = np.linspace(0.0, float(angle), steps)
    path = rodrigues(np.broadcast_to(as_axis(axis), (steps, 3)), ts) @ as_vectors(start, 3, "start")
    path = path + as_vectors(point, 3, "point")
    style = {"color": "tab:purple", "linewidth": 1.5} | style
    ax.plot(*path.T, **style)
    return ax


def frames_figure(frames, titles=None, limit: float = 1.2, size: float = 3.2):
    """One 3D panel per (R, label) in ``frames``, side by side; returns the figure.

    Each panel shows the fixed frame faintly and the frame R in full colour; ``titles``
    label the panels (e.g. the steps of a successive rotation).
    """
    fig = plt.figure(figsize=(size * len(frames), size + 0.3))
    for k, (R, label) in enumerate(frames):
        ax = fig.add_subplot(1, len(frames), k + 1, projection="3d")
        axes3d(ax, limit, titles[k] if titles else None)
        for name in "xyz":  # three ticks per axis: side by side, more would run together
            getattr(ax, f"set_{name}ticks")([-1, 0, 1])
        draw_frame(ax, np.eye(3), label=None, alpha=0.25, linestyle=":")
        draw_frame(ax, R, label=label)
    fig.tight_layout()
    return fig


def rotation_slider(matrix_of_angle, title: str = "", angle_range=(-180.0, 180.0), label="2"):
    """An ipywidgets slider (in degrees) that redraws the frame ``matrix_of_angle(θ rad)``.

    Returns the ``ipywidgets.interactive`` object; in a notebook, display it. The figure
    is redrawn on each move of the slider.
    """
    import ipywidgets

    def show(angle_deg=30.0):
        ax = axes3d(title=f"{title} θ = {angle_deg:.0f}°")
        draw_frame(ax, np.eye(3), label="1", alpha=0.3, linestyle=":")
        draw_frame(ax, matrix_of_angle(np.radians(angle_deg)), label=label)
        plt.show()

    slider = ipywidgets.FloatSlider(
        value=30.0,
        min=angle_range[0],
        max=angle_range[1],
        step=5.0,
        description="θ (°)",
        readout_format=".0f",
    )
    return ipywidgets.interactive(show, angle_deg=slider)


# --- part 2 (quaternions, screws) ----------------------------------------------------------------


def draw_screw(ax, axis, point, angle: float, translation: float, start, steps: int = 60, **style):
    """Draw a screw motion (slide "Mouvement général 3D: Vis"): the screw axis through
    ``point`` along ``axis``, and the helix traced by the point ``start`` (3,) as the motion
    goes from rest to the rotation by ``angle`` (rad) with ``translation`` along the axis
    (both grow together). Returns the path, shape (steps, 3); its last point is where the
    full motion takes ``start``.
    """
    n = as_axis(axis)
    c = as_vectors(point, 3, "point")
    s = as_vectors(start, 3, "start")
    ts = np.linspace(0.0, 1.0, steps)
    Rs = rodrigues(np.broadcast_to(n, (steps, 3)), ts * float(angle))
    path = (Rs @ (s - c)) + c + (ts * float(translation))[:, None] * n
    reach = max(1.0, float(np.abs(path - c).max()) + 0.3)
    draw_axis(ax, n, point=c, length=reach, label="screw axis", color="black")
    style = {"color": "tab:purple", "linewidth": 1.8} | style
    ax.plot(*path.T, **style)
    ax.scatter(*s, color=style["color"], marker="o")
    ax.scatter(*path[-1], color=style["color"], marker="^")
    return path


def slerp_slider(q0, q1, title: str = "slerp", limit: float = 1.2):
    """An ipywidgets slider t ∈ [0, 1] drawing the frame of slerp(q0, q1, t) between the
    frames of q0 (t = 0) and q1 (t = 1), drawn faintly. Returns the ``ipywidgets.interactive``
    object; display it in a notebook."""
    import ipywidgets

    from rotkit.quaternions import quat_to_matrix, slerp

    R0, R1 = quat_to_matrix(q0), quat_to_matrix(q1)

    def show(t=0.5):
        ax = axes3d(limit=limit, title=f"{title}, t = {t:.2f}")
        draw_frame(ax, R0, label="0", alpha=0.3, linestyle=":")
        draw_frame(ax, R1, label="1", alpha=0.3, linestyle="--")
        draw_frame(ax, quat_to_matrix(slerp(q0, q1, t)), label="")
        plt.show()

    slider = ipywidgets.FloatSlider(
        value=0.5, min=0.0, max=1.0, step=0.05, description="t", readout_format=".2f"
    )
    return ipywidgets.interactive(show, t=slider)


# --- Part 1 (solutions/rotations/): the figures of the rotation-matrix notebooks --------------
#
# Each returns a matplotlib Figure (or, for the sliders, an ipywidgets object) and draws with
# the primitives above. Angles in radians; an axis is "x", "y", "z" or a 3-vector.

_TURN_COLOUR = "tab:purple"


def show_figure(fig) -> None:
    """Show ``fig`` (inline in Jupyter) and release it; with the headless Agg backend (the
    tests) it is only closed, so that a notebook never piles up open figures."""
    import matplotlib

    if matplotlib.get_backend().lower() != "agg":
        plt.show()
    plt.close(fig)


def _axis_text(axis) -> str:
    if isinstance(axis, str):
        return axis
    n = as_axis(axis)
    return "(" + ", ".join(f"{c:.2g}" for c in n) + ")"


def _bare3d(ax, limit: float, title: str | None):
    """A 3D panel without ticks or axis labels (the faint fixed frame says where x, y, z are)."""
    axes3d(ax, limit, title)
    for name in "xyz":
        getattr(ax, f"set_{name}ticks")([])
        getattr(ax, f"set_{name}label")("")
    return ax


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
    """The frame before and after each step of successive rotations, one panel per step.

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
            title = f"{k}: {np.degrees(float(angle)):+.0f}° about {_axis_text(axis)}{prime}"
        _bare3d(ax, 1.05, title)
        if k > 0:
            axis, angle = factors[k - 1]
            previous = frames[k - 1]
            n = _step_axis(axis, previous, frame)
            draw_frame(ax, previous, label=None, alpha=0.3, linestyle=":")
            draw_axis(ax, n, length=1.1, label=None, color="0.25", linewidth=1.0)
            for j in range(3):
                if abs(float(np.dot(previous[:, j], n))) < 1 - 1e-9:
                    draw_arc(ax, n, float(angle), previous[:, j], color=_TURN_COLOUR, linewidth=1.2)
        draw_frame(ax, R, label="'" * k if k else "")
        if w is not None:
            tip = R @ w
            ax.quiver(0, 0, 0, *tip, color="black", linewidth=2.2, arrow_length_ratio=0.12)
            ax.text(*(1.12 * tip), carry_label, color="black", fontweight="bold")
    if suptitle:
        fig.suptitle(suptitle)
    fig.tight_layout()
    return fig


def _partial_frame(factors, frame: str, progress: float) -> np.ndarray:
    """The frame after ``progress`` steps (a float: 1.5 = step 1 done, step 2 half-way)."""
    done = int(np.floor(progress))
    partial = [(a, t) for a, t in factors[:done]]
    if done < len(factors):
        axis, angle = factors[done]
        partial.append((axis, (progress - done) * float(angle)))
    return successive_frames(partial, frame)[-1]


def steps_slider(sequences, titles=None, frames=None, size: float = 3.4):
    """One slider that performs several sequences of rotations side by side.

    ``sequences``: lists of ``(axis, angle)`` with the same number of steps (e.g. the two
    orders of Exercice 3.2); ``frames``: "fixed" or "body" for each (default fixed);
    ``titles``: one per panel. The slider runs from 0 (start) to the number of steps: at
    1.5 the first turn is done and the second half-way. Returns ``ipywidgets.interactive``.
    """
    import ipywidgets

    sequences = [list(s) for s in sequences]
    frames = frames or ["fixed"] * len(sequences)
    steps = max(len(s) for s in sequences)

    def show_progress(progress=0.0):
        fig = plt.figure(figsize=(size * len(sequences), size + 0.4))
        for k, factors in enumerate(sequences):
            ax = fig.add_subplot(1, len(sequences), k + 1, projection="3d")
            _bare3d(ax, 1.05, titles[k] if titles else None)
            draw_frame(ax, np.eye(3), label=None, alpha=0.25, linestyle=":")
            draw_frame(ax, _partial_frame(factors, frames[k], progress), label="'")
        fig.tight_layout()
        show_figure(fig)

    slider = ipywidgets.FloatSlider(
        value=0.0, min=0.0, max=float(steps), step=0.05, description="step", readout_format=".2f"
    )
    return ipywidgets.interactive(show_progress, progress=slider)


def _arc_2d(ax, start_angle: float, end_angle: float, radius: float, text: str, **style):
    ts = np.linspace(start_angle, end_angle, 40)
    style = {"color": _TURN_COLOUR, "linewidth": 1.3} | style
    ax.plot(radius * np.cos(ts), radius * np.sin(ts), **style)
    middle = 0.5 * (start_angle + end_angle)
    ax.text(
        1.12 * radius * np.cos(middle),
        1.12 * radius * np.sin(middle),
        text,
        color=style["color"],
        ha="center",
        va="center",
    )


def _arrow_2d(ax, tip, colour, text=None, origin=(0.0, 0.0), **style):
    o = np.asarray(origin, dtype=float)
    d = np.asarray(tip, dtype=float)
    ax.annotate(
        "", xy=o + d, xytext=o, arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 2.0} | style
    )
    if text:
        ax.text(*(o + 1.12 * d), text, color=colour, ha="center", va="center")


def _plane_axes(ax, limits=1.35, title: str | None = None):
    """A 2D panel, equal scale, no ticks; ``limits``: a half-width or (x0, x1, y0, y1)."""
    if np.isscalar(limits):
        limits = (-limits, limits, -limits, limits)
    ax.set_xlim(*limits[:2])
    ax.set_ylim(*limits[2:])
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        ax.set_title(title)
    return ax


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
    _plane_axes(ax, (-1.0, 1.5, -0.8, 1.3), "2D: a centre and an angle")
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
    ax.plot(c[0] + r * np.cos(ts), c[1] + r * np.sin(ts), color=_TURN_COLOUR, linestyle="--")
    for point in (corner, turned[1]):
        ax.plot(*np.stack([c, point]).T, color=_TURN_COLOUR, linewidth=0.8)
    ax.text(
        c[0] + 0.45 * np.cos(start + angle_2d / 2),
        c[1] + 0.45 * np.sin(start + angle_2d / 2),
        f"{np.degrees(angle_2d):.0f}°",
        color=_TURN_COLOUR,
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
    fig.tight_layout()
    return fig


def active_passive_figure(theta: float = np.radians(45), v=(1.1, 0.35)):
    """Active and passive, seen from the tip of z (a rotation by θ about z).

    Left, active: the vector V is turned into R V, in the same frame {1}. Right, passive:
    V stays where it is and the frame is turned, {1} → {2}; V's coordinates in {2} are
    V2 = Rᵀ V1 (= R_p V1), its projections on x2 and y2 drawn dotted. Returns the figure.
    """
    v = np.asarray(v, dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    R = np.array([[c, -s], [s, c]])
    fig, (left, right) = plt.subplots(1, 2, figsize=(8.6, 4.3))
    _plane_axes(left, (-1.1, 1.6, -0.65, 1.55), "active: the vector turns")
    _arrow_2d(left, (1.3, 0), AXIS_COLOURS[0], "x1")
    _arrow_2d(left, (0, 1.3), AXIS_COLOURS[1], "y1")
    _arrow_2d(left, v, "black", "V")
    _arrow_2d(left, R @ v, "tab:orange", "R V")
    start = np.arctan2(v[1], v[0])
    _arc_2d(left, start, start + theta, 0.6 * np.linalg.norm(v), "θ")
    _plane_axes(right, (-1.1, 1.6, -0.65, 1.55), "passive: the frame turns, V stays")
    _arrow_2d(right, (1.3, 0), AXIS_COLOURS[0], "x1", alpha=0.5)
    _arrow_2d(right, (0, 1.3), AXIS_COLOURS[1], "y1", alpha=0.5)
    x2, y2 = R[:, 0], R[:, 1]
    _arrow_2d(right, 1.3 * x2, AXIS_COLOURS[0], "x2")
    _arrow_2d(right, 1.3 * y2, AXIS_COLOURS[1], "y2")
    _arrow_2d(right, v, "black", "V")
    v2 = R.T @ v
    for direction in (x2, y2):
        right.plot(
            *np.stack([-1.6 * direction, 1.6 * direction]).T, color="0.8", linewidth=0.8, zorder=0
        )
    for coordinate, direction in zip(v2, (x2, y2), strict=True):
        foot = coordinate * direction
        right.plot([v[0], foot[0]], [v[1], foot[1]], ":", color="0.4")
    _arc_2d(right, 0.0, theta, 0.45, "θ")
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
    fig.tight_layout()
    return fig


def axis_angles_figure(theta: float = np.radians(30)):
    """ "Calcul de la matrice de rotation autour de l'axe Z", seen from the tip of z: the
    angles between x2, y2 and x1, y1 (θ, π/2 − θ, π/2 + θ, θ); z2 = z1 points out of the
    page. Returns the figure."""
    c, s = np.cos(theta), np.sin(theta)
    fig, ax = plt.subplots(figsize=(4.8, 3.9))
    _plane_axes(
        ax,
        (-1.05, 1.45, -0.3, 1.45),
        f"R_z: {np.degrees(theta):.0f}° about z (z1 = z2 out of the page)",
    )
    _arrow_2d(ax, (1.2, 0), AXIS_COLOURS[0], "x1", alpha=0.55)
    _arrow_2d(ax, (0, 1.2), AXIS_COLOURS[1], "y1", alpha=0.55)
    _arrow_2d(ax, (1.2 * c, 1.2 * s), AXIS_COLOURS[0], "x2")
    _arrow_2d(ax, (-1.2 * s, 1.2 * c), AXIS_COLOURS[1], "y2")
    ax.plot(0, 0, "o", color=AXIS_COLOURS[2], markersize=9, markerfacecolor="white")
    ax.plot(0, 0, ".", color=AXIS_COLOURS[2])
    _arc_2d(ax, 0.0, theta, 0.45, "θ")
    _arc_2d(ax, theta, np.pi / 2, 0.75, "π/2 − θ", color="tab:brown")
    _arc_2d(ax, 0.0, np.pi / 2 + theta, 0.3, "", color="tab:gray", linestyle="--")
    ax.text(-0.5, 0.12, "π/2 + θ", color="tab:gray", fontsize=9)
    _arc_2d(ax, np.pi / 2, np.pi / 2 + theta, 0.95, "θ")
    fig.tight_layout()
    return fig


def axis_rotation_figure(
    axis, angle: float, title: str | None = None, axis_label: str = "n", limit: float = 1.3
):
    """A rotation by ``angle`` about ``axis`` through the origin: the frame before (faint)
    and after, the axis, and the arcs of the tips. Returns the figure."""
    n = as_axis(axis)
    R = rodrigues(n, float(angle))
    ax = axes3d(limit=limit, title=title, figsize=(5.0, 5.0))
    draw_frame(ax, np.eye(3), label="", alpha=0.3, linestyle=":")
    draw_frame(ax, R, label="'")
    draw_axis(ax, n, length=limit, label=axis_label)
    for k in range(3):
        draw_arc(ax, n, float(angle), np.eye(3)[:, k], linewidth=1.0)
    ax.figure.tight_layout()
    return ax.figure


def rodrigues_figure(axis=(0.15, 0.1, 1.0), angle: float = np.radians(110), v=(1.0, 0.2, 0.7)):
    """The derivation of (10): v = v∥ + v⊥ along and across the unit axis n; v⊥ turns by θ
    in the plane ⟂ n, towards n × v⊥: v' = v∥ + cos θ v⊥ + sin θ (n × v). Returns the figure."""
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
    ax.figure.tight_layout()
    return ax.figure


def conversion_error_figure(offsets, near_zero: dict, near_pi: dict, floor: float = 1e-17):
    """The error of matrix → axis/angle conversions against the angle, near 0 and near 180°.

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
    fig.tight_layout()
    return fig
