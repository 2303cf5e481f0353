"""rotkit.plot as a package: every figure function returns a Figure headless (Agg) that
show_figure releases, the re-exports cover every ``rp.<name>`` the notebooks use, and the
R_z slider names z1 = z2 once."""

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import rotkit as rk  # noqa: E402
import rotkit.plot as rp  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
QUARTER = np.pi / 2
Q35 = rk.quat_from_axis_angle([1.0, 1.0, 0.0], np.pi / 3)

# one call per figure function, with arguments like the notebooks'
CALLS = {
    "frames_figure": lambda: rp.frames_figure([(np.eye(3), "1"), (rk.rot_z(0.5), "2")]),
    "rotation_frame_figure": lambda: rp.rotation_frame_figure(rk.rot_z(0.5), "R_z"),
    "slerp_frame_figure": lambda: rp.slerp_frame_figure([1.0, 0, 0, 0], Q35, 0.3),
    "steps_progress_figure": lambda: rp.steps_progress_figure([[("z", QUARTER)]], 0.5),
    "rotation_2d_3d_figure": lambda: rp.rotation_2d_3d_figure(),
    "active_passive_figure": lambda: rp.active_passive_figure(),
    "axis_angles_figure": lambda: rp.axis_angles_figure(),
    "steps_figure": lambda: rp.steps_figure([("z", QUARTER), ("y", QUARTER)]),
    "axis_rotation_figure": lambda: rp.axis_rotation_figure([1, 1, 1], 2 * np.pi / 3),
    "rodrigues_figure": lambda: rp.rodrigues_figure(),
    "conversion_error_figure": lambda: rp.conversion_error_figure(
        [1e-6, 1e-3], {"a": [1e-9, 0.0]}, {"a": [1e-5, np.nan]}
    ),
    "argand_figure": lambda: rp.argand_figure(np.pi / 3),
    "vector_part_figure": lambda: rp.vector_part_figure([1, 1, 1], np.radians(80)),
    "period_figure": lambda: rp.period_figure(),
    "quaternion_rotation_figure": lambda: rp.quaternion_rotation_figure(Q35, [1, 1, 0]),
    "sgn_error_figure": lambda: rp.sgn_error_figure(
        [1e-2, 0.0], {"sgn": np.array([[1e-15, 1e-3], [1.0, 0.0]]), "robust": np.zeros((2, 2))}
    ),
    "slerp_figure": lambda: rp.slerp_figure([1.0, 0, 0, 0], Q35, title="slerp"),
    "cost_figure": lambda: rp.cost_figure({"R": 1e-4, "Q": 2e-4}, 20_000),
    "rotation_about_point_figure": lambda: rp.rotation_about_point_figure(
        [0, 0, 1], QUARTER, [1.0, 1.0, 0.0]
    ),
    "screw_figure": lambda: rp.screw_figure(
        rk.homogeneous(rk.rodrigues([1, 1, 1], 2 * np.pi / 3), [1.0, 0.0, 0.5])
    ),
    "axial_vector_figure": lambda: rp.axial_vector_figure(
        [1.0, 0.0, 0.6], [0.0, 1.0, 0.3], np.diag([1.0, 1.0, -1.0])
    ),
    "gimbal_figure": lambda: rp.gimbal_figure([0.5, np.pi / 2, 0.3]),
    "jacobian_conditioning_figure": lambda: rp.jacobian_conditioning_figure(
        [0.0, 90.0], [[1.5, 1.0, 0.8], [1.4, 1.0, 0.0]]
    ),
    "euler_extraction_figure": lambda: rp.euler_extraction_figure([1e-9, 1e-3], {"a": [1e-7, 0]}),
    "angular_velocity_figure": lambda: rp.angular_velocity_figure(rk.rot_z(0.5), [0.3, 0, 1]),
    "drift_figure": lambda: rp.drift_figure([0, 1], {"euler": ([1, 1.01], [0, 0.01])}),
    "gyro_lab_figure": lambda: rp.gyro_lab_figure(
        [0, 1], {"exp": ([0, 0.1], [0, 0])}, {"exp": ([0.2, 0.1], [0.1, 0.05])}
    ),
}


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_every_figure_function_is_listed_and_exercised():
    public = {n for n in dir(rp) if n.endswith("_figure") and not n.startswith("_")}
    public.discard("show_figure")  # shows a figure, does not make one
    assert public == set(rp.FIGURES) == set(CALLS)


@pytest.mark.parametrize("name", sorted(CALLS))
def test_figure_function_returns_a_figure_that_show_figure_releases(name):
    assert matplotlib.get_backend().lower() == "agg"
    fig = CALLS[name]()
    assert isinstance(fig, Figure), f"{name} returned {type(fig).__name__}"
    fig.canvas.draw()  # text and layout errors show up when drawn
    assert plt.get_fignums() == [fig.number], f"{name} left other figures open"
    rp.show_figure(fig)
    assert plt.get_fignums() == []


#: The figure functions that leave the layout as matplotlib makes it (one axes each).
NOT_LAID_OUT = {
    "angular_velocity_figure", "argand_figure", "gimbal_figure", "quaternion_rotation_figure",
    "rotation_about_point_figure", "rotation_frame_figure", "screw_figure", "sgn_error_figure",
    "slerp_frame_figure", "vector_part_figure",
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(CALLS))
def test_a_figure_is_laid_out_at_its_first_draw_as_tight_layout_would(name):
    """rp.lay_out: a figure nobody draws (the grader's Agg) is never laid out; its first
    draw lays it out as an eager fig.tight_layout() did, once (a redraw keeps the layout)."""
    from matplotlib.layout_engine import TightLayoutEngine

    built, eager = CALLS[name](), CALLS[name]()
    deferred = isinstance(built.get_layout_engine(), TightLayoutEngine)
    assert deferred == (name not in NOT_LAID_OUT), name  # built, not laid out yet
    if deferred:
        eager.tight_layout()  # what the figure functions did before lay_out
    built.canvas.draw()
    assert not isinstance(built.get_layout_engine(), TightLayoutEngine), name
    laid = [ax.get_position().bounds for ax in built.axes]
    want = [ax.get_position().bounds for ax in eager.axes]
    np.testing.assert_allclose(laid, want, atol=1e-9, err_msg=name)
    built.axes[0].set_title("a much, much longer title than before " * 3)
    built.canvas.draw()
    assert [ax.get_position().bounds for ax in built.axes] == laid, name  # laid out once


def notebook_names():
    names = set()
    for folder in ("solutions", "notebooks"):
        for path in sorted((ROOT / folder).glob("*/*.ipynb")):
            names |= set(re.findall(r"\brp\.([A-Za-z_]\w*)", path.read_text()))
    return names


def test_notebooks_use_rp_names():
    assert {"show_figure", "steps_figure", "argand_figure"} <= notebook_names()


@pytest.mark.parametrize("name", sorted(notebook_names()))
def test_every_name_the_notebooks_use_is_re_exported(name):
    assert hasattr(rp, name), f"rp.{name} is used in a notebook but not exported by rotkit.plot"
    assert name in rp.__all__


def test_all_names_exist():
    assert [name for name in rp.__all__ if not hasattr(rp, name)] == []


def test_the_composition_rule_is_the_kernels():
    from rotkit import elementary

    assert rp.successive_frames is elementary.successive_frames
    assert rp.axis_vector is elementary.axis_vector


@pytest.mark.parametrize("matrix, shared", [(rk.rot_z, "z"), (rk.rot_x, "x"), (rk.rot_y, "y")])
def test_rotation_slider_names_a_shared_axis_once(matrix, shared):
    (ax,) = rp.rotation_frame_figure(matrix(0.5), "R").axes
    labels = [t.get_text() for t in ax.texts]
    assert f"{shared}1 = {shared}2" in labels
    assert f"{shared}2" not in labels and f"{shared}1" not in labels
    others = [a for a in "xyz" if a != shared]
    assert {f"{a}{k}" for a in others for k in "12"} <= set(labels)
    assert len(labels) == 5  # no two labels at the same tip


def test_rotation_slider_at_zero_merges_every_axis_and_redraws_headless():
    (ax,) = rp.rotation_frame_figure(np.eye(3)).axes
    assert sorted(t.get_text() for t in ax.texts) == ["x1 = x2", "y1 = y2", "z1 = z2"]
    plt.close("all")
    widget = rp.rotation_slider(rk.rot_z, "R_z:")
    widget.children[0].value = 45.0  # redraws; headless the figure is closed again
    assert plt.get_fignums() == []
