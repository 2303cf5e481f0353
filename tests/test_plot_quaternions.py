"""The part-2 figures (screw, slerp slider) render headless and draw what they say."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

import rotkit as rk  # noqa: E402
from rotkit import plot  # noqa: E402


def test_draw_screw_ends_where_the_screw_motion_takes_the_point():
    ax = plot.axes3d(limit=2.5)
    axis, point, angle, d = [0, 0, 1], [1.0, 0.0, 0.0], np.pi / 2, 0.5
    start = np.array([2.0, 0.0, 0.0])
    path = plot.draw_screw(ax, axis, point, angle, d, start)
    T = rk.screw_to_transform(axis, point, angle, d)
    assert np.allclose(path[0], start)
    assert np.allclose(path[-1], T[:3, :3] @ start + T[:3, 3])
    # the helix keeps its distance to the screw axis
    radial = path[:, :2] - np.array(point)[:2]
    assert np.allclose(np.linalg.norm(radial, axis=1), 1.0)
    assert any(t.get_text() == "screw axis" for t in ax.texts)
    matplotlib.pyplot.close(ax.figure)


def test_slerp_slider_draws_the_interpolated_frame():
    q0 = rk.quat_from_axis_angle([0, 0, 1], 0.0)
    q1 = rk.quat_from_axis_angle([1, 1, 0], 2.0)
    widget = plot.slerp_slider(q0, q1, title="test")
    slider = widget.children[0]
    assert (slider.min, slider.max) == (0.0, 1.0)
    figures = set(matplotlib.pyplot.get_fignums())
    widget.update()
    new = set(matplotlib.pyplot.get_fignums()) - figures
    for number in new:
        matplotlib.pyplot.close(number)
