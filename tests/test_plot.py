"""Figures render headless and draw what they say."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from rotkit import plot, rot_z  # noqa: E402


def test_frames_figure_has_one_panel_per_frame():
    fig = plot.frames_figure([(np.eye(3), "1"), (rot_z(0.5), "2")], titles=["before", "after"])
    assert len(fig.axes) == 2
    assert fig.axes[1].get_title() == "after"
    texts = [t.get_text() for t in fig.axes[1].texts]
    assert {"x2", "y2", "z2"} <= set(texts)
    matplotlib.pyplot.close(fig)


def test_axis_and_arc_draw_lines():
    ax = plot.axes3d()
    plot.draw_axis(ax, [1, 1, 0], point=[0.2, 0, 0])
    plot.draw_arc(ax, [0, 0, 1], np.pi / 2, [1, 0, 0])
    assert len(ax.lines) == 2
    path = ax.lines[1].get_data_3d()
    assert np.allclose([path[0][-1], path[1][-1]], [0, 1], atol=1e-12)
    matplotlib.pyplot.close(ax.figure)


def test_rotation_slider_is_a_widget():
    widget = plot.rotation_slider(rot_z, "R_z")
    assert widget.children[0].description == "θ (°)"
    matplotlib.pyplot.close("all")
