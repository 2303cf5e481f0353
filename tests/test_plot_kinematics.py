"""The figures of assignment `kinematics`: headless, and they show what they say (the turn
axes of the gimbal figure align at lock, the drift figure plots the data given)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import rotkit as rk  # noqa: E402
import rotkit.plot as rp  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def _dashed_directions(fig):
    ax = fig.axes[0]
    out = []
    for line in ax.lines:
        if line.get_linestyle() == "--":
            x, y, z = line.get_data_3d()
            d = np.array([x[1] - x[0], y[1] - y[0], z[1] - z[0]])
            out.append(d / np.linalg.norm(d))
    return out


def test_gimbal_figure_draws_three_turn_axes_that_align_at_lock():
    free = _dashed_directions(rp.gimbal_figure([0.5, 0.4, 0.3]))
    assert len(free) == 3
    assert abs(abs(free[0] @ free[2]) - 1) > 1e-3
    locked_fig = rp.gimbal_figure([0.5, np.pi / 2, 0.3])
    locked = _dashed_directions(locked_fig)
    assert abs(abs(locked[0] @ locked[2]) - 1) < 1e-9
    assert "rank 2" in locked_fig.axes[0].get_title()


def test_gimbal_figure_for_zyz_locks_at_beta_zero():
    locked = _dashed_directions(rp.gimbal_figure([0.5, 0.0, 0.3], "ZYZ"))
    assert abs(abs(locked[0] @ locked[2]) - 1) < 1e-9


def test_gimbal_slider_draws_a_figure():
    slider = rp.gimbal_slider()
    assert slider.children[0].max == 90.0
    assert rp.gimbal_slider("ZYZ").children[0].min == 0.0


def test_data_figures_plot_what_they_are_given():
    fig = rp.drift_figure([0, 1, 2], {"euler": ([1, 1.1, 1.2], [0, 0.1, 0.2])})
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), [1e-17, 0.1, 0.2])
    fig = rp.jacobian_conditioning_figure([0, 45, 90], np.ones((3, 3)))
    assert len(fig.axes[0].lines) == 3
    fig = rp.euler_extraction_figure([1e-9, 1e-6], {"naive": [1e-7, 1e-10], "rotkit": [0, 0]})
    assert len(fig.axes[0].lines) == 2


def test_angular_velocity_figure_headless():
    fig = rp.angular_velocity_figure(rk.rot_x(0.3), [0.0, 0.5, 1.0])
    fig.canvas.draw()
    rp.show_figure(fig)
    assert plt.get_fignums() == []
