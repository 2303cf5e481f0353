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

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
AXIS_NAMES = ("x", "y", "z")


def axes3d(ax=None, limit: float = 1.2, title: str | None = None, figsize=(4.2, 4.2)):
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
            tip = o + 1.08 * length * R[:, k]
            ax.text(*tip, f"{AXIS_NAMES[k]}{label}", color=AXIS_COLOURS[k])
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
        ax.text(*(p + 1.05 * length * n), label, color=style["color"])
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
        value=30.0, min=angle_range[0], max=angle_range[1], step=5.0, description="θ (°)"
    )
    return ipywidgets.interactive(show, angle_deg=slider)
