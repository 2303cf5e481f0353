"""Drawing primitives: 3D axes, frames as coloured triads, axes of rotation, arcs, screws,
the 2D helpers, :func:`show_figure`, the one way a notebook shows a figure, and
:func:`lab_figures`, the one way a notebook chooses how figures are shown.

How a figure is shown depends on matplotlib's backend, chosen once by the set-up cell's
``rp.lab_figures()``: in JupyterLab the widget backend (ipympl), where a 3D figure is a live
canvas the student turns with the mouse and a 2D figure an image; under ``MPLBACKEND``
(the tests and the grader set ``Agg``) that backend, untouched: headless, nothing is shown.

Colours: x red, y green, z blue (the usual RGB ↔ xyz), ``AXIS_COLOURS``; a turn (arc, path
of a tip) is purple, ``TURN_COLOUR``. A frame is drawn from a rotation matrix R (3, 3) whose
columns are its basis vectors in the fixed frame (slide "Matrice des Cosinus directeurs":
V1 = R V2), at an origin (3,). Angles in radians; an axis is a nonzero 3-vector (or, where a
function says so, a name "x", "y", "z"). Nothing here composes rotations: the rule of
successive rotations lives in :mod:`rotkit.elementary`.
"""

from __future__ import annotations

import io
import os
import sys

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.layout_engine import TightLayoutEngine

from rotkit._validate import as_axis, as_rotation_matrix, as_vectors
from rotkit.axis_angle import rodrigues
from rotkit.elementary import AXIS_NAMES

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
TURN_COLOUR = "tab:purple"


class _TightAtFirstDraw(TightLayoutEngine):
    """``tight_layout()`` run by the figure's first draw, after which the figure keeps its
    layout (the engine replaced by none, as ``Figure.tight_layout`` leaves it)."""

    def execute(self, fig):
        super().execute(fig)
        fig.set_layout_engine("none")


def lay_out(fig) -> None:
    """Lay ``fig`` out as ``fig.tight_layout()`` does, at its first draw rather than now.

    Every figure function ends with this. A figure that is never drawn (the grader's and the
    tests' headless Agg backend, where :func:`show_figure` only closes it) then costs no
    layout, which measures every text of the figure (about 0.15 s a figure, the largest part
    of building one); a figure drawn again and again (a live 3D view turned with the mouse,
    a slider's frames) is laid out once, at its first draw, as an eager ``tight_layout()``
    would leave it, and what was added before that draw (a suptitle) is made room for."""
    fig.set_layout_engine(_TightAtFirstDraw())


#: The backend ipykernel writes into ``MPLBACKEND`` when it starts without one: not a choice.
KERNEL_DEFAULT_BACKEND = "module://matplotlib_inline.backend_inline"


def lab_figures() -> None:
    """Choose how the notebook shows figures; its set-up cell calls this once.

    In a Jupyter kernel (JupyterLab) select the widget backend (ipympl, as ``%matplotlib
    widget`` does): a 3D figure is then a live canvas, turned with the mouse, and a slider
    redraws it in place, keeping the view the student chose. If ``MPLBACKEND`` names a
    backend (the tests and the grader's sandbox set ``Agg``), keep it and never import
    ipympl: graded kernels stay headless and fast. ipykernel itself sets ``MPLBACKEND`` to
    the inline backend when it starts without one (:data:`KERNEL_DEFAULT_BACKEND`): that is
    no one's choice, and the widget backend is selected. Outside a kernel (a script, a
    terminal) nothing is done; without ipympl, figures are inline images. A plain
    ``%matplotlib widget`` magic would instead override ``MPLBACKEND`` and load ipympl in
    the tests and in every graded submission: hence this one call.
    """
    chosen = os.environ.get("MPLBACKEND", "")
    if chosen and chosen != KERNEL_DEFAULT_BACKEND:
        return
    shell = _kernel_shell()
    if shell is None:
        return
    try:
        import ipympl  # noqa: F401 - only to know it is there
    except ImportError:
        shell.run_line_magic("matplotlib", "inline")
        return
    shell.run_line_magic("matplotlib", "widget")


def _kernel_shell():
    """The IPython shell of a Jupyter kernel we run in, or None (a script, a terminal)."""
    if "IPython" not in sys.modules:
        return None
    from IPython import get_ipython

    shell = get_ipython()
    return shell if getattr(shell, "kernel", None) is not None else None


def is_live(fig) -> bool:
    """True if ``fig`` is drawn on a live canvas of the widget backend (ipympl): its artists
    can be changed and redrawn in place (``fig.canvas.draw_idle()``), and the mouse turns its
    3D axes."""
    return type(fig.canvas).__module__.startswith("ipympl")


def is_3d(fig) -> bool:
    """True if ``fig`` has a 3D axes."""
    return any(ax.name == "3d" for ax in fig.axes)


#: The live canvases shown so far (weak references, in order): a test in the browser asks
#: the kernel for their view angles.
_LIVE: list = []


def live_figures() -> list:
    """The figures shown as live canvases (3D, widget backend) that are still alive, in the
    order shown; a slider's figure once, however often it moved."""
    return [f for f in (ref() for ref in _LIVE) if f is not None]


def show_live(fig):
    """Prepare the 3D figure ``fig`` of the widget backend to be shown once as a live canvas
    (no title bar, a fixed size) and detach it from pyplot: the cell's end does not show it
    a second time, ``plt.close("all")`` does not close it, a click on it does not make it
    pyplot's current figure. Returns the canvas, a widget to display (or put in a box)."""
    import weakref

    from matplotlib._pylab_helpers import Gcf

    canvas = fig.canvas
    manager = canvas.manager
    if manager is not None:
        cid = getattr(manager, "_cidgcf", None)
        if cid is not None:
            canvas.mpl_disconnect(cid)
        Gcf.figs.pop(manager.num, None)
    backend = sys.modules.get("ipympl.backend_nbagg")
    pending = getattr(getattr(backend, "_Backend_ipympl", None), "_to_show", [])
    if fig in pending:
        pending.remove(fig)
    canvas.header_visible = False
    canvas.resizable = False
    _LIVE.append(weakref.ref(fig))
    return canvas


def show_figure(fig) -> None:
    """Show ``fig`` (a ``matplotlib.figure.Figure``) and release it.

    With the widget backend (``rp.lab_figures()`` in JupyterLab) a figure with 3D axes is
    shown as a live canvas: drag it to turn the view. A 2D figure is shown as an image,
    as it is inline in Jupyter; with the headless Agg backend (the tests, the grader) it is
    only closed. Every figure function of :mod:`rotkit.plot` returns a Figure for this, so
    a notebook never piles up open figures: ``rp.show_figure(rp.some_figure(...))``."""
    import matplotlib

    if is_live(fig):
        from IPython.display import display

        if is_3d(fig):
            display(show_live(fig))
            return
        from IPython.display import Image

        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", bbox_inches="tight")
        plt.close(fig)
        display(Image(buffer.getvalue(), format="png"))
        return
    if matplotlib.get_backend().lower() != "agg":
        plt.show()
    plt.close(fig)


def redraw_keeping_view(fig, draw) -> None:
    """Redraw ``fig`` in place: clear its axes, call ``draw()`` (which draws into them
    again), give each 3D axes back the view it had (angles and limits: the student's turn
    and zoom), and ask the canvas to redraw (``draw_idle``; a live canvas sends the new
    image to the page)."""
    views = [
        (ax, ax.elev, ax.azim, ax.roll, ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d())
        for ax in fig.axes
        if ax.name == "3d"
    ]
    for ax in fig.axes:
        ax.cla()
    draw()
    for ax, elev, azim, roll, xlim, ylim, zlim in views:
        ax.view_init(elev=elev, azim=azim, roll=roll)
        ax.set_xlim3d(xlim)
        ax.set_ylim3d(ylim)
        ax.set_zlim3d(zlim)
    fig.canvas.draw_idle()


def axes3d(ax=None, limit: float = 1.2, title: str | None = None, figsize=(5.0, 5.0)):
    """A 3D axes with equal scale, labelled x, y, z, from -limit to limit (or ``ax`` itself,
    set up the same way). Returns the axes; its figure is ``ax.figure``."""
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


def bare3d(ax, limit: float, title: str | None):
    """A 3D panel without ticks or axis labels (the faint fixed frame says where x, y, z are)."""
    axes3d(ax, limit, title)
    for name in "xyz":
        getattr(ax, f"set_{name}ticks")([])
        getattr(ax, f"set_{name}label")("")
    return ax


def draw_frame(
    ax, R=None, origin=(0, 0, 0), label: str | None = "", length: float = 1.0, names=None, **style
):
    """Draw the frame with basis vectors R[:, 0], R[:, 1], R[:, 2] (R (3, 3), identity by
    default) at ``origin`` (3,).

    ``label`` is appended to the axis names (e.g. "2" gives x2, y2, z2); ``None`` draws no
    names. ``names``: three texts that replace them one by one ("" leaves an axis unnamed),
    e.g. to merge the names of two frames that share an axis. Extra keyword arguments go to
    ``ax.quiver`` (e.g. ``alpha``, ``linestyle``). Returns ``ax``.
    """
    R = np.eye(3) if R is None else as_rotation_matrix(R)
    o = as_vectors(origin, 3, "origin")
    if names is None:
        names = [None] * 3 if label is None else [f"{a}{label}" for a in AXIS_NAMES]
    style = {"arrow_length_ratio": 0.12, "linewidth": 2.0} | style
    for k in range(3):
        ax.quiver(*o, *(length * R[:, k]), color=AXIS_COLOURS[k], **style)
        if names[k]:
            # a little beyond the arrow's tip, so that the labels clear the arrow heads
            tip = o + 1.18 * length * R[:, k]
            ax.text(*tip, names[k], color=AXIS_COLOURS[k], ha="center", va="center")
    return ax


def shared_axis_names(R, fixed_label: str = "1", label: str = "2", tol: float = 1e-9):
    """The axis names of the fixed frame {fixed_label} and of the frame R (3, 3) {label},
    merged where an axis of R is the same axis of the fixed frame (z2 = z1 for R_z): that
    name reads "z1 = z2" once, on the fixed frame, instead of two texts printed over each
    other. Returns ``(fixed_names, names)``, three texts each, for ``draw_frame(names=...)``.
    """
    R = as_rotation_matrix(R)
    fixed, turned = [], []
    for k, a in enumerate(AXIS_NAMES):
        if np.abs(R[:, k] - np.eye(3)[:, k]).max() <= tol:
            fixed.append(f"{a}{fixed_label} = {a}{label}")
            turned.append("")
        else:
            fixed.append(f"{a}{fixed_label}")
            turned.append(f"{a}{label}")
    return fixed, turned


def draw_axis(ax, axis, point=(0, 0, 0), length: float = 1.4, label: str | None = "n", **style):
    """Draw a rotation axis: the dashed line through ``point`` (3,) along ``axis`` (3,), from
    −length to +length, with an arrow at its tip and ``label`` beyond it. Returns ``ax``."""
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
    """Draw the path of the tip of ``start`` (3,) rotated about ``axis`` (3,) through
    ``point`` from 0 to ``angle`` (rad, right-hand rule), by Rodrigues (10). Returns ``ax``."""
    ts = np.linspace(0.0, float(angle), steps)
    path = rodrigues(np.broadcast_to(as_axis(axis), (steps, 3)), ts) @ as_vectors(start, 3, "start")
    path = path + as_vectors(point, 3, "point")
    style = {"color": TURN_COLOUR, "linewidth": 1.5} | style
    ax.plot(*path.T, **style)
    return ax


def draw_screw(ax, axis, point, angle: float, translation: float, start, steps: int = 60, **style):
    """Draw a screw motion (slide "Mouvement général 3D: Vis"): the screw axis through
    ``point`` (3,) along ``axis`` (3,), and the helix traced by the point ``start`` (3,) as the
    motion goes from rest to the rotation by ``angle`` (rad) with ``translation`` along the
    axis (both grow together). Returns the path, shape (steps, 3); its last point is where
    the full motion takes ``start``.
    """
    n = as_axis(axis)
    c = as_vectors(point, 3, "point")
    s = as_vectors(start, 3, "start")
    ts = np.linspace(0.0, 1.0, steps)
    Rs = rodrigues(np.broadcast_to(n, (steps, 3)), ts * float(angle))
    path = (Rs @ (s - c)) + c + (ts * float(translation))[:, None] * n
    reach = max(1.0, float(np.abs(path - c).max()) + 0.3)
    draw_axis(ax, n, point=c, length=reach, label="screw axis", color="black")
    style = {"color": TURN_COLOUR, "linewidth": 1.8} | style
    ax.plot(*path.T, **style)
    ax.scatter(*s, color=style["color"], marker="o")
    ax.scatter(*path[-1], color=style["color"], marker="^")
    return path


def frames_figure(frames, titles=None, limit: float = 1.2, size: float = 3.2):
    """One 3D panel per (R, label) in ``frames`` (R (3, 3), label a str as in
    :func:`draw_frame`), side by side. Each panel shows the fixed frame faintly and the frame
    R in full colour; ``titles`` label the panels. Returns the figure."""
    fig = plt.figure(figsize=(size * len(frames), size + 0.3))
    for k, (R, label) in enumerate(frames):
        ax = fig.add_subplot(1, len(frames), k + 1, projection="3d")
        axes3d(ax, limit, titles[k] if titles else None)
        for name in "xyz":  # three ticks per axis: side by side, more would run together
            getattr(ax, f"set_{name}ticks")([-1, 0, 1])
        draw_frame(ax, np.eye(3), label=None, alpha=0.25, linestyle=":")
        draw_frame(ax, R, label=label)
    lay_out(fig)
    return fig


def axis_text(axis) -> str:
    """An axis for a title: its name ("z") or its unit vector to two digits ("(0.58, …)")."""
    if isinstance(axis, str):
        return axis
    n = as_axis(axis)
    return "(" + ", ".join(f"{c:.2g}" for c in n) + ")"


# --- 2D ---------------------------------------------------------------------------------------


def arc_2d(ax, start_angle: float, end_angle: float, radius: float, text: str, **style):
    """A circular arc of ``radius`` about the origin from ``start_angle`` to ``end_angle``
    (rad, counter-clockwise positive), ``text`` beside its middle."""
    ts = np.linspace(start_angle, end_angle, 40)
    style = {"color": TURN_COLOUR, "linewidth": 1.3} | style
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


def arrow_2d(ax, tip, colour, text=None, origin=(0.0, 0.0), **style):
    """An arrow from ``origin`` (2,) by ``tip`` (2,), ``text`` a little beyond its head."""
    o = np.asarray(origin, dtype=float)
    d = np.asarray(tip, dtype=float)
    ax.annotate(
        "", xy=o + d, xytext=o, arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 2.0} | style
    )
    if text:
        ax.text(*(o + 1.12 * d), text, color=colour, ha="center", va="center")


def plane_axes(ax, limits=1.35, title: str | None = None):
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
