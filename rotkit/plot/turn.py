"""A frame the student turns with the mouse: the answer of a "give the frame" exercise.

:func:`turnable_frame` returns a :class:`TurnableFrame`: a 3D figure with the fixed frame
(x, y, z, faint) and a body frame (x′, y′, z′) whose orientation is the rotation matrix
``frame.R`` (3, 3), its columns the body's axes in the fixed frame (V1 = R V2, slide
"Matrice des Cosinus directeurs"). The mouse turns the **body**, not the camera: mplot3d's
own rotation of the view is switched off, and a drag is an arcball (Shoemake): the press
point p0 and the current point p1 of the mouse are lifted onto the sphere of the frame's
unit axes (a point off the sphere onto its rim), and the body turns about the fixed axis
p0 × p1 by the angle between p0 and p1, R ← Rot(p0 × p1, ∠(p0, p1)) R₀ (a rotation about a
fixed axis multiplies on the left): the point of the sphere under the mouse follows it.
The camera is orthographic, so that the sphere is a disc on the screen.

``frame.R`` is the current matrix (a copy), shown under the figure to three decimals with
the call that makes the frame again (``rp.turnable_frame([[…], …])``, :func:`keep_line`:
the grader runs the notebook again without the mouse, so the student copies it into the
answer cell before submitting); ``frame.set(R)`` sets it (a solution cell sets the computed
answer; tests set it too), ``frame.reset()`` (and the *Reset* button beside it in Lab) goes
back to the identity. ``frame.pixel(v)`` is where the point ``v`` (3,) of the fixed frame is on the
canvas (pixels from its lower left corner), ``frame.geometry()`` the arcball's disc and the
camera's axes: what a test needs to drag the mouse to a given orientation.

In JupyterLab with the widget backend (``rp.lab_figures()``) the frame, the last expression
of its cell, shows a live canvas, the matrix and the *Reset* button; under Agg (the tests,
the grader) it shows nothing and is turned with ``set`` or with synthetic mouse events
through ``fig.canvas.callbacks``.
"""

from __future__ import annotations

import numpy as np

from rotkit._validate import as_rotation_matrix
from rotkit.axis_angle import rodrigues
from rotkit.plot.primitives import axes3d, draw_frame, is_live, show_figure, show_live

#: How far from orthogonal a matrix given to the frame may be (a kept one has four decimals).
KEPT_TOL = 5e-4
#: Elevation and azimuth (degrees) of the camera: the usual oblique view of the course.
VIEW = (25.0, 35.0)
LIMIT = 1.25


def keep_line(R) -> str:
    """The call that makes this frame again, ``rp.turnable_frame([[…], […], […]])``: the
    matrix to four decimals (≈ 0.01°; fewer digits than the grader counts as typed in),
    put back onto SO(3) when it is read."""
    R = as_rotation_matrix(R)
    rows = ", ".join("[" + ", ".join(f"{x:.4f}" for x in row) + "]" for row in R)
    return "rp.turnable_frame([" + rows.replace("-0.0000", "0.0000") + "])"


def _text(R: np.ndarray) -> str:
    rows = [("R = " if i == 0 else "    ") + "[" + "  ".join(f"{x:+.3f}" for x in row) + "]"
            for i, row in enumerate(R)]  # fmt: skip
    return "\n".join(rows)


class TurnableFrame:
    """A body frame turned with the mouse (see the module). ``R``: its orientation (3, 3);
    ``figure``: the Matplotlib figure; ``title``: shown above it."""

    def __init__(self, R=None, title: str | None = None, size: float = 4.6):
        if R is None:
            self._R = np.eye(3)
        else:
            # a kept matrix has four decimals: put back onto SO(3) (nearest rotation, SVD)
            U, _, Vt = np.linalg.svd(as_rotation_matrix(R, tol=KEPT_TOL))
            self._R = U @ Vt
        self.title = title
        self._drag = None
        self._widget = None
        self._html = None
        ax = axes3d(figsize=(size, size))
        self.figure = ax.figure
        self.axes = ax
        self._caption = self.figure.text(
            0.02, 0.02, "", family="monospace", fontsize=8, va="bottom"
        )
        canvas = self.figure.canvas
        canvas.mpl_connect("button_press_event", self._press)
        canvas.mpl_connect("motion_notify_event", self._move)
        canvas.mpl_connect("button_release_event", self._release)
        self._draw()

    # the orientation ------------------------------------------------------------------------

    @property
    def R(self) -> np.ndarray:
        """The body frame's orientation (3, 3), a copy: its columns are x′, y′, z′ in the
        fixed frame."""
        return self._R.copy()

    def set(self, R) -> TurnableFrame:
        """Turn the body to the rotation ``R`` (3, 3); returns the frame."""
        self._R = as_rotation_matrix(R).copy()
        self._drag = None
        self._draw()
        return self

    def keep(self) -> str:
        """The call that makes this frame again (:func:`keep_line`), shown beside it in Lab."""
        return keep_line(self._R)

    def reset(self) -> TurnableFrame:
        """Back to the identity (the body frame on the fixed one)."""
        return self.set(np.eye(3))

    # the camera and the arcball -------------------------------------------------------------

    def pixel(self, v) -> np.ndarray:
        """Where the point ``v`` (3,) of the fixed frame is drawn: pixels (2,) of the canvas
        from its lower left corner (Matplotlib's display coordinates)."""
        ax = self.axes
        x, y, z = np.asarray(v, dtype=np.float64)
        h = ax.get_proj() @ np.array([x, y, z, 1.0])
        return np.asarray(ax.transData.transform((h[0] / h[3], h[1] / h[3])), dtype=np.float64)

    def geometry(self) -> dict:
        """The arcball's disc and the camera: ``centre`` (pixels, the origin), ``radius``
        (pixels, a unit length across the screen), ``right``, ``up``, ``eye`` (unit vectors
        of the fixed frame along the screen's x, its y, and towards the viewer)."""
        o = self.pixel((0.0, 0.0, 0.0))
        P = np.stack([self.pixel(e) - o for e in np.eye(3)], axis=1)  # (2, 3): screen of x, y, z
        sizes = np.linalg.norm(P, axis=1)
        right, up = P[0] / sizes[0], P[1] / sizes[1]
        return {
            "centre": o,
            "radius": float(sizes.mean()),
            "right": right,
            "up": up,
            "eye": np.cross(right, up),
        }

    def sphere_point(self, x: float, y: float) -> np.ndarray:
        """The point (3,) of the unit sphere under the pixel (x, y): on the front half of
        the sphere inside its disc, on its rim outside."""
        g = self.geometry()
        u, v = (np.array([x, y]) - g["centre"]) / g["radius"]
        w2 = 1.0 - u * u - v * v
        p = u * g["right"] + v * g["up"] + np.sqrt(max(w2, 0.0)) * g["eye"]
        return p / np.linalg.norm(p)

    def _press(self, event):
        if event.inaxes is not self.axes or event.button != 1 or event.x is None:
            return
        self._drag = (self.sphere_point(event.x, event.y), self._R.copy())

    def _move(self, event):
        if self._drag is None or event.x is None:
            return
        p0, R0 = self._drag
        p1 = self.sphere_point(event.x, event.y)
        axis = np.cross(p0, p1)
        s = float(np.linalg.norm(axis))
        if s < 1e-12:
            self._R = R0.copy()
        else:
            angle = np.arctan2(s, float(np.dot(p0, p1)))
            turn = rodrigues(axis / s, angle)
            # rounding is kept off the group: the product of two rotations, re-orthonormalised
            U, _, Vt = np.linalg.svd(turn @ R0)
            self._R = U @ Vt
        self._draw()

    def _release(self, event):
        if self._drag is None:
            return
        self._move(event)
        self._drag = None

    # drawing --------------------------------------------------------------------------------

    def _draw(self):
        ax = self.axes
        for artist in list(ax.collections) + list(ax.texts) + list(ax.lines):
            artist.remove()
        axes3d(ax, limit=LIMIT, title=self.title)
        ax.set_proj_type("ortho")
        ax.view_init(elev=VIEW[0], azim=VIEW[1], roll=0.0)
        ax.disable_mouse_rotation()
        draw_frame(ax, np.eye(3), alpha=0.3, linestyle=":")
        draw_frame(ax, self._R, label="′", linewidth=2.6)
        text = _text(self._R)
        self._caption.set_text(text)
        if self._html is not None:
            self._html.value = (
                "<pre style='margin:0'>" + text + "\nkeep it: " + self.keep() + "</pre>"
            )
        self.figure.canvas.draw_idle()

    def widget(self):
        """The box shown in Lab (live canvas, the matrix and *Reset*), made once; None when
        the figure is not on a live canvas."""
        if self._widget is None and is_live(self.figure):
            import ipywidgets

            button = ipywidgets.Button(description="Reset", tooltip="back to the identity")
            button.on_click(lambda _button: self.reset())
            self._html = ipywidgets.HTML()
            self._widget = ipywidgets.VBox(
                [show_live(self.figure), ipywidgets.HBox([button, self._html])]
            )
            self._draw()
        return self._widget

    def _ipython_display_(self):
        box = self.widget()
        if box is None:
            show_figure(self.figure)  # headless: only closed, still turned by set()
            return
        from IPython.display import display

        display(box)

    def __repr__(self) -> str:
        return "TurnableFrame(\n" + _text(self._R) + "\nkeep it: " + self.keep() + "\n)"


def turnable_frame(R=None, title: str | None = None, size: float = 4.6) -> TurnableFrame:
    """A body frame the student turns with the mouse, starting at ``R`` (3, 3; default the
    identity; orthogonal within :data:`KEPT_TOL`, then put back onto SO(3)). Make it the last
    expression of its cell to show it; read ``frame.R``. The grader runs the notebook again,
    without the mouse: the call printed under the frame (:func:`keep_line`), copied into the
    answer cell in place of ``rp.turnable_frame()``, makes the frame the student turned again."""
    return TurnableFrame(R, title=title, size=size)
