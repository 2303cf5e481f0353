"""Sliders (ipywidgets): a frame turning with an angle, slerp between two orientations,
successive rotations performed step by step.

Each slider is a box (``ipywidgets.VBox``): the slider (``children[0]``) above its figure.
With the widget backend (``rp.lab_figures()`` in JupyterLab) the figure is one live canvas,
made once: a move redraws its axes in place (:func:`~rotkit.plot.primitives.
redraw_keeping_view`, then ``fig.canvas.draw_idle()``) and keeps the view the student turned
it to with the mouse. Otherwise each move makes the figure again and shows it with
:func:`~rotkit.plot.primitives.show_figure` in an ``Output`` below the slider (an image
inline; headless under Agg it is only closed). ``box.update()`` redraws at the slider's
value, ``box.figure`` is the live figure (None otherwise). A notebook displays the box (the
last expression of a cell, or ``display(...)``). ipywidgets is imported on first use.
Angles in radians in the API, degrees on the angle slider (its readout says so).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from rotkit.elementary import successive_frames
from rotkit.plot.primitives import (
    axes3d,
    bare3d,
    draw_frame,
    is_live,
    lay_out,
    redraw_keeping_view,
    shared_axis_names,
    show_figure,
    show_live,
)


def figure_slider(slider, make, draw):
    """A box of ``slider`` (an ipywidgets value widget) above the figure of its value.

    ``make(value)`` returns a new Figure for a value; ``draw(fig, value)`` draws a value
    into the (cleared) axes of a figure ``make`` made. With a live canvas (widget backend)
    the figure is made once and each move calls ``draw`` on it, keeping its view; otherwise
    each move shows ``make(value)`` in an ``Output``. Returns the ``ipywidgets.VBox``, with
    ``update()`` (redraw at the current value) and ``figure`` (the live figure, or None).
    """
    import ipywidgets
    from IPython.display import clear_output

    fig = make(slider.value)
    if is_live(fig):
        box = ipywidgets.VBox([slider, show_live(fig)])

        def update(value):
            redraw_keeping_view(fig, lambda: draw(fig, value))

    else:
        out = ipywidgets.Output()
        box = ipywidgets.VBox([slider, out])

        def update(value):
            with out:
                clear_output(wait=True)
                show_figure(make(value))

        with out:  # the figure made above, not made again
            show_figure(fig)
        fig = None
    slider.observe(lambda change: update(change["new"]), names="value")
    box.update = lambda: update(slider.value)
    box.figure = fig
    return box


def _draw_rotation_frame(ax, R, title, label, fixed_label):
    fixed_names, names = shared_axis_names(R, fixed_label, label)
    axes3d(ax, title=title)
    draw_frame(ax, np.eye(3), names=fixed_names, alpha=0.3, linestyle=":")
    draw_frame(ax, R, names=names)


def rotation_frame_figure(R, title: str | None = None, label: str = "2", fixed_label: str = "1"):
    """The fixed frame {fixed_label} faintly and the frame R (3, 3) {label} (its columns are
    x2, y2, z2 in {1}: V1 = R V2, slide "Matrice des Cosinus directeurs"). An axis that R
    leaves in place (z2 = z1 for R_z) is named once, "z1 = z2", instead of two names printed
    over each other. Returns the figure."""
    ax = axes3d()
    _draw_rotation_frame(ax, R, title, label, fixed_label)
    return ax.figure


def rotation_slider(matrix_of_angle, title: str = "", angle_range=(-180.0, 180.0), label="2"):
    """An ipywidgets slider θ in degrees (``angle_range``, start 30°) above
    :func:`rotation_frame_figure` of ``matrix_of_angle(θ in rad)`` (e.g. ``rk.rot_z``, slide
    "Calcul de la matrice de rotation autour de l'axe Z"). Returns the box of
    :func:`figure_slider`."""
    import ipywidgets

    def caption(angle_deg):
        return f"{title} θ = {angle_deg:.0f}°"

    def make(angle_deg):
        R = matrix_of_angle(np.radians(angle_deg))
        return rotation_frame_figure(R, caption(angle_deg), label=label)

    def draw(fig, angle_deg):
        R = matrix_of_angle(np.radians(angle_deg))
        _draw_rotation_frame(fig.axes[0], R, caption(angle_deg), label, "1")

    slider = ipywidgets.FloatSlider(
        value=30.0,
        min=angle_range[0],
        max=angle_range[1],
        step=5.0,
        description="θ (°)",
        readout_format=".0f",
    )
    return figure_slider(slider, make, draw)


def _draw_slerp_frame(ax, q0, q1, t, title, limit):
    from rotkit.quaternions import quat_to_matrix, slerp

    axes3d(ax, limit=limit, title=f"{title}, t = {t:.2f}")
    draw_frame(ax, quat_to_matrix(q0), label="0", alpha=0.3, linestyle=":")
    draw_frame(ax, quat_to_matrix(q1), label="1", alpha=0.3, linestyle="--")
    draw_frame(ax, quat_to_matrix(slerp(q0, q1, t)), label="")


def slerp_frame_figure(q0, q1, t: float, title: str = "slerp", limit: float = 1.2):
    """The frame of slerp(q0, q1, t) (quaternions (4,), scalar first) between the frames of
    q0 (t = 0, dotted, "0") and q1 (t = 1, dashed, "1"), drawn faintly. Returns the figure."""
    ax = axes3d(limit=limit)
    _draw_slerp_frame(ax, q0, q1, t, title, limit)
    return ax.figure


def slerp_slider(q0, q1, title: str = "slerp", limit: float = 1.2):
    """An ipywidgets slider t ∈ [0, 1] (start 0.5) above :func:`slerp_frame_figure`.
    Returns the box of :func:`figure_slider`; display it in a notebook."""
    import ipywidgets

    slider = ipywidgets.FloatSlider(
        value=0.5, min=0.0, max=1.0, step=0.05, description="t", readout_format=".2f"
    )
    return figure_slider(
        slider,
        lambda t: slerp_frame_figure(q0, q1, t, title=title, limit=limit),
        lambda fig, t: _draw_slerp_frame(fig.axes[0], q0, q1, t, title, limit),
    )


def _partial_frame(factors, frame: str, progress: float) -> np.ndarray:
    """The frame (3, 3) after ``progress`` steps of ``factors`` [(axis, angle), ...] (a float:
    1.5 = step 1 done, step 2 half-way), composed by :func:`rotkit.elementary.successive_frames`.
    """
    done = int(np.floor(progress))
    partial = [(a, t) for a, t in factors[:done]]
    if done < len(factors):
        axis, angle = factors[done]
        partial.append((axis, (progress - done) * float(angle)))
    return successive_frames(partial, frame)[-1]


def _draw_steps_progress(axes, sequences, progress, titles, frames):
    for k, (ax, factors) in enumerate(zip(axes, sequences, strict=True)):
        bare3d(ax, 1.05, titles[k] if titles else None)
        draw_frame(ax, np.eye(3), label=None, alpha=0.25, linestyle=":")
        draw_frame(ax, _partial_frame(factors, frames[k], progress), label="'")


def steps_progress_figure(sequences, progress: float, titles=None, frames=None, size: float = 3.4):
    """Several sequences of rotations side by side, each ``progress`` steps performed (see
    :func:`steps_slider`): the fixed frame faintly, the frame reached in full colour. Returns
    the figure."""
    frames = frames or ["fixed"] * len(sequences)
    fig = plt.figure(figsize=(size * len(sequences), size + 0.4))
    axes = [
        fig.add_subplot(1, len(sequences), k + 1, projection="3d") for k in range(len(sequences))
    ]
    _draw_steps_progress(axes, sequences, progress, titles, frames)
    lay_out(fig)
    return fig


def steps_slider(sequences, titles=None, frames=None, size: float = 3.4):
    """One slider that performs several sequences of rotations side by side (slide
    "Rotations successives": about fixed axes R = R_n ⋯ R_1, about body axes R = R_1 ⋯ R_n).

    ``sequences``: lists of ``(axis, angle)`` with the same number of steps (e.g. the two
    orders of Exercice 3.2); ``frames``: "fixed" or "body" for each (default fixed);
    ``titles``: one per panel. The slider runs from 0 (start) to the number of steps: at
    1.5 the first turn is done and the second half-way. Returns the box of
    :func:`figure_slider`.
    """
    import ipywidgets

    sequences = [list(s) for s in sequences]
    steps = max(len(s) for s in sequences)
    frames = frames or ["fixed"] * len(sequences)

    slider = ipywidgets.FloatSlider(
        value=0.0, min=0.0, max=float(steps), step=0.05, description="step", readout_format=".2f"
    )
    return figure_slider(
        slider,
        lambda progress: steps_progress_figure(sequences, progress, titles, frames, size),
        lambda fig, progress: _draw_steps_progress(fig.axes, sequences, progress, titles, frames),
    )
