"""The figures of part 1 (solutions/rotations/): they render headless (Agg) with the
arguments the notebooks use, and they draw what they say."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import rotkit as rk  # noqa: E402
from rotkit import plot  # noqa: E402

QUARTER = np.pi / 2


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def render(fig):
    """Draw the figure to pixels, as the inline backend does (errors of text or layout show
    up here, not when the artists are created)."""
    fig.canvas.draw()
    return fig


def texts(ax):
    return {t.get_text() for t in ax.texts}


def dashed_lines(ax):
    return [line for line in ax.lines if line.get_linestyle() == "--"]


# --- successive rotations ----------------------------------------------------------------------


@pytest.mark.parametrize("frame", ["fixed", "body"])
def test_successive_frames_end_on_the_composed_rotation(frame):
    factors = [("z", 0.4), ("y", -1.1), ([1.0, 2.0, 2.0], 0.7)]
    frames = plot.successive_frames(factors, frame)
    assert len(frames) == 4 and np.allclose(frames[0], np.eye(3))
    matrices = [rk.rot_z(0.4), rk.rot_y(-1.1), rk.rodrigues([1.0, 2.0, 2.0], 0.7)]
    assert np.allclose(frames[-1], rk.compose(*matrices, frame=frame))
    assert np.allclose(frames[2], rk.compose(*matrices[:2], frame=frame))


def test_successive_frames_refuse_an_unknown_frame():
    with pytest.raises(ValueError, match="fixed"):
        plot.successive_frames([("z", 1.0)], "moving")


def test_steps_figure_has_a_panel_per_step_with_primed_axes():
    fig = render(plot.steps_figure([("z", QUARTER), ("y", QUARTER)], suptitle="3.2 a)"))
    assert len(fig.axes) == 3
    assert [ax.get_title() for ax in fig.axes] == ["start", "1: +90° about z", "2: +90° about y"]
    assert {"x", "y", "z"} <= texts(fig.axes[0])
    assert {"x'", "y'", "z'"} <= texts(fig.axes[1])
    assert {"x''", "y''", "z''"} <= texts(fig.axes[2])
    assert fig._suptitle.get_text() == "3.2 a)"


def test_steps_figure_about_body_axes_turns_about_the_carried_axis():
    fig = render(plot.steps_figure([("y", QUARTER), ("z", QUARTER)], frame="body"))
    assert fig.axes[2].get_title() == "2: +90° about z'"
    # the body's z' after 90° about y is the fixed x: the dashed axis of step 2 lies along x
    (axis_line,) = dashed_lines(fig.axes[2])
    xs, ys, zs = axis_line.get_data_3d()
    direction = np.array([xs[1] - xs[0], ys[1] - ys[0], zs[1] - zs[0]])
    assert np.allclose(direction / np.linalg.norm(direction), [1, 0, 0], atol=1e-12)


def test_steps_figure_arcs_end_where_the_axes_go():
    fig = render(plot.steps_figure([("z", QUARTER)]))
    arcs = [line for line in fig.axes[1].lines if line.get_linestyle() == "-"]
    ends = {tuple(np.round([c[-1] for c in line.get_data_3d()], 9)) for line in arcs}
    assert (0.0, 1.0, 0.0) in ends and (-1.0, 0.0, 0.0) in ends  # x → y, y → −x


def test_steps_figure_carries_the_vector_w():
    phi = np.pi / 4
    w = [np.cos(phi), np.sin(phi), 0.0]
    steps = [("z", -phi), ("x", np.pi / 3), ("z", phi)]
    fig = render(plot.steps_figure(steps, carry=w, carry_label="w"))
    assert len(fig.axes) == 4
    assert all("w" in texts(ax) for ax in fig.axes)
    labels = {t.get_text(): t.get_position() for t in fig.axes[1].texts}
    assert np.allclose(labels["w"], (1.12, 0.0))  # at 1.12 R_z(−φ) w = 1.12 x̂ (x and y shown)


def test_steps_slider_performs_the_sequences_side_by_side():
    sequences = [[("z", QUARTER), ("y", QUARTER)], [("y", QUARTER), ("z", QUARTER)]]
    widget = plot.steps_slider(sequences, titles=["a", "b"])
    slider = widget.children[0]
    assert slider.description == "step" and slider.max == 2.0
    slider.value = 1.5  # redraws; headless the figure is closed again
    assert plt.get_fignums() == []


@pytest.mark.parametrize(
    "progress, expected",
    [
        (0.0, np.eye(3)),
        (1.0, rk.rot_z(QUARTER)),
        (1.5, rk.rot_y(QUARTER / 2) @ rk.rot_z(QUARTER)),
        (2.0, rk.rot_y(QUARTER) @ rk.rot_z(QUARTER)),
    ],
)
def test_partial_frames_of_the_slider(progress, expected):
    got = plot.widgets._partial_frame([("z", QUARTER), ("y", QUARTER)], "fixed", progress)
    assert np.allclose(got, expected)


def test_body_slider_panel_follows_body_axes():
    got = plot.widgets._partial_frame([("z", QUARTER), ("y", QUARTER)], "body", 2.0)
    assert np.allclose(got, rk.rot_z(QUARTER) @ rk.rot_y(QUARTER))


# --- the single figures of the notebooks -------------------------------------------------------


def test_rotation_2d_3d_figure():
    fig = render(plot.rotation_2d_3d_figure(np.radians(70), axis=(1, 1, 2), angle=np.radians(80)))
    plane, space = fig.axes
    assert plane.get_title() == "2D: a centre and an angle" and "centre" in texts(plane)
    assert "70°" in texts(plane)
    assert space.get_title() == "3D: an axis and an angle" and "axis n" in texts(space)


def test_active_passive_figure_states_the_coordinates():
    theta, v = np.radians(45), np.array([1.1, 0.35])
    fig = render(plot.active_passive_figure(theta, v))
    active, passive = fig.axes
    c, s = np.cos(theta), np.sin(theta)
    v2 = np.array([[c, s], [-s, c]]) @ v  # Rᵀ v
    assert f"V2 = Rᵀ V1 = ({v2[0]:.2f}, {v2[1]:.2f})" in " ".join(texts(passive))
    assert {"x2", "y2", "V"} <= texts(passive) and "R V" in texts(active)


def test_axis_angles_figure_names_the_angles():
    fig = render(plot.axis_angles_figure(np.radians(30)))
    (ax,) = fig.axes
    assert {"θ", "π/2 − θ", "π/2 + θ", "x1", "y1", "x2", "y2"} <= texts(ax)
    assert "30°" in ax.get_title()


def test_axis_rotation_figure_turns_the_frame_about_the_axis():
    axis, angle = rk.axis_angle(rk.rot_y(QUARTER) @ rk.rot_z(QUARTER))
    fig = render(plot.axis_rotation_figure(axis, angle, title="3.2 a)", axis_label="n"))
    (ax,) = fig.axes
    assert "n" in texts(ax) and ax.get_title() == "3.2 a)"
    arcs = [line for line in ax.lines if line.get_linestyle() == "-"]
    ends = {tuple(np.round([c[-1] for c in line.get_data_3d()], 9)) for line in arcs}
    assert {(0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)} <= ends  # x → y → z → x


def test_rodrigues_figure_turns_v_perp_into_the_rotated_vector():
    n, theta, v = np.array([0.15, 0.1, 1.0]), np.radians(110), np.array([1.0, 0.2, 0.7])
    fig = render(plot.rodrigues_figure(n, theta, v))
    (ax,) = fig.axes
    assert {"v", "v∥", "v⊥", "n × v", "v'", "θ", "n"} <= texts(ax)
    arc = [line for line in ax.lines if line.get_linestyle() == "--"][-1]
    end = np.array([c[-1] for c in arc.get_data_3d()])
    assert np.allclose(end, rk.rodrigues(n, theta) @ v)


def test_conversion_error_figure_floors_zeros_and_leaves_gaps_for_nan():
    offsets = np.logspace(-12, -1, 5)
    near_zero = {"(11)": [np.nan, 1e-9, 1e-10, 1e-12, 1e-14], "robust": np.zeros(5)}
    near_pi = {"(11)": [1e-4, 1e-8, 1e-12, 1e-14, 1e-15], "robust": np.full(5, 2e-16)}
    fig = render(plot.conversion_error_figure(offsets, near_zero, near_pi))
    left, right = fig.axes
    assert left.get_xscale() == right.get_xscale() == left.get_yscale() == "log"
    (textbook, robust) = left.get_lines()[:2]
    assert np.isnan(textbook.get_ydata()[0]) and np.all(robust.get_ydata() == 1e-17)
    assert [t.get_text() for t in right.get_legend().get_texts()] == ["(11)", "robust"]
    assert left.get_title() == "near θ = 0" and right.get_title() == "near θ = 180°"


def test_show_figure_releases_the_figure_headless():
    fig = plot.steps_figure([("x", 1.0)])
    plot.show_figure(fig)
    assert plt.get_fignums() == []
