"""The frame the student turns (rotkit.plot.turn), headless: a mouse drag, sent through the
canvas's own callbacks as Matplotlib sends it, turns the body (arcball: about p0 × p1 by the
angle between them, the point under the mouse follows it) and leaves the camera alone;
``set``, ``reset`` and the line that makes the frame again."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.backend_bases import MouseEvent

import rotkit as rk
from rotkit import plot as rp
from rotkit.grading.checks import geodesic_angle
from rotkit.plot.turn import TurnableFrame, keep_line


def _send(frame, name, xy, button=1):
    event = MouseEvent(name, frame.figure.canvas, float(xy[0]), float(xy[1]), button=button)
    frame.figure.canvas.callbacks.process(name, event)


def drag(frame, start, end, steps=5):
    """Press at pixel ``start``, move to ``end`` in ``steps``, release there."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    _send(frame, "button_press_event", start)
    for t in np.linspace(0, 1, steps + 1)[1:]:
        _send(frame, "motion_notify_event", start + t * (end - start))
    _send(frame, "button_release_event", end)


@pytest.fixture
def frame():
    f = rp.turnable_frame()
    f.figure.canvas.draw()  # a layout, so that pixels map to the axes
    yield f
    import matplotlib.pyplot as plt

    plt.close(f.figure)


def test_it_starts_at_the_identity_and_is_re_exported(frame):
    assert rp.turnable_frame is not None and isinstance(frame, TurnableFrame)
    assert np.array_equal(frame.R, np.eye(3))
    frame.R[0, 0] = 5.0  # a copy: the frame is not changed through it
    assert frame.R[0, 0] == 1.0


def test_dragging_the_tip_of_x_moves_it_under_the_mouse(frame):
    g = frame.geometry()
    tip = frame.pixel((1, 0, 0))
    # the point of the sphere a third of the way from x towards the viewer, under the mouse
    target = rk.rodrigues(np.cross((1, 0, 0), g["eye"]), np.radians(30)) @ np.array([1.0, 0, 0])
    target_px = frame.pixel(target)
    drag(frame, tip, target_px)
    assert np.allclose(frame.R[:, 0], target, atol=0.02), (frame.R[:, 0], target)
    assert not np.allclose(frame.R, np.eye(3))


def test_a_drag_turns_about_p0_cross_p1_by_their_angle(frame):
    frame.set(rk.rot_z(0.3) @ rk.rot_x(0.4))
    before = frame.R
    a, b = frame.geometry()["centre"] + (20, -15), frame.geometry()["centre"] + (70, 40)
    # Matplotlib's mouse events carry whole pixels
    p0, p1 = frame.sphere_point(*np.trunc(a)), frame.sphere_point(*np.trunc(b))
    drag(frame, a, b)
    axis = np.cross(p0, p1)
    angle = np.arctan2(np.linalg.norm(axis), np.dot(p0, p1))
    expected = rk.rodrigues(axis / np.linalg.norm(axis), angle) @ before
    assert geodesic_angle(frame.R, expected) < 1e-9
    assert np.allclose(frame.R.T @ frame.R, np.eye(3), atol=1e-12)


def test_the_mouse_turns_the_body_not_the_camera(frame):
    ax = frame.axes
    view = (ax.elev, ax.azim, ax.roll)
    centre = frame.geometry()["centre"]
    drag(frame, centre, centre + (80, 30))
    assert (ax.elev, ax.azim, ax.roll) == view, "the camera moved"
    assert not np.allclose(frame.R, np.eye(3)), "the body did not turn"


def test_a_drag_with_another_button_or_outside_the_axes_does_nothing(frame):
    centre = frame.geometry()["centre"]
    _send(frame, "button_press_event", centre, button=3)
    _send(frame, "motion_notify_event", centre + (80, 30), button=3)
    _send(frame, "button_release_event", centre + (80, 30), button=3)
    assert np.array_equal(frame.R, np.eye(3))
    drag(frame, (1, 1), (60, 60))
    assert np.array_equal(frame.R, np.eye(3))


def test_set_reset_and_the_line_that_keeps_it(frame):
    R = rk.rot_y(0.7) @ rk.rot_z(-1.1)
    frame.set(R)
    assert np.allclose(frame.R, R)
    assert f"{R[0, 0]:+.3f}" in frame.figure.texts[0].get_text()  # R shown under the frame
    line = frame.keep()
    assert line == keep_line(R) and line in repr(frame)
    kept = eval(line, {"rp": rp})  # the student copies it into the answer cell
    assert geodesic_angle(kept.R, R) < np.radians(0.05)
    frame.reset()
    assert np.array_equal(frame.R, np.eye(3))
    with pytest.raises(ValueError):
        frame.set(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError):
        rp.turnable_frame(2 * np.eye(3))
    rounded = rp.turnable_frame(np.round(R, 4))  # four decimals, back onto SO(3)
    assert np.allclose(rounded.R.T @ rounded.R, np.eye(3), atol=1e-12)


def test_in_a_kernel_the_frame_is_a_live_canvas_with_its_matrix_and_reset(tmp_path, monkeypatch):
    """As in JupyterLab (the widget backend): the frame shows a box of its live canvas, the
    matrix with the call that keeps it, and *Reset*; mplot3d's own turning of the view is
    off, and the button brings the body back to the identity."""
    from tests.test_plot_live import SETUP, WIDGET, _mimes, _printed, _run

    monkeypatch.delenv("MPLBACKEND", raising=False)
    cells = _run(
        tmp_path,
        SETUP,
        "import numpy as np\nimport rotkit as rk\nframe = rp.turnable_frame(rk.rot_z(0.5))\nframe",
        "import json\nbox = frame.widget()\n"
        "canvas, (button, html) = box.children[0], box.children[1].children\n"
        "ax = frame.axes\nshown = html.value\nbutton.click()\n"
        "print(json.dumps({'live': rp.is_live(frame.figure), 'canvas': canvas is frame.figure"
        ".canvas, 'rotate': list(ax._rotate_btn), 'shown': shown, 'after': frame.R.tolist(),"
        " 'keep': frame.keep()}))",
    )
    _, shown, state = cells
    assert any(WIDGET in m for m in _mimes(shown)), "the frame is a live canvas"
    state = _printed(state)
    assert state["live"] and state["canvas"]
    assert state["rotate"] == [], "mplot3d would turn the camera with the mouse"
    assert "keep it: rp.turnable_frame([[0.8776, -0.4794, 0.0000]" in state["shown"]
    assert state["after"] == np.eye(3).tolist(), "Reset did not bring the body back"
    assert state["keep"].startswith("rp.turnable_frame([[1.0000, 0.0000, 0.0000]")
