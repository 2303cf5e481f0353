"""Matplotlib figures of the course: frames as coloured triads, axes of rotation, arcs,
sliders, and the figures of each assignment.

One way to choose how figures are shown: the set-up cell of every notebook calls
:func:`lab_figures` once, after ``from rotkit import plot as rp``. In JupyterLab it selects
the widget backend (ipympl, as ``%matplotlib widget`` would): a 3D figure is a live canvas
that the student turns with the mouse (drag; the toolbar's buttons pan and zoom), a 2D
figure is an image. When ``MPLBACKEND`` is set (``Agg`` in the tests and in the grader's
sandbox) it keeps that backend and does not import ipympl. Not a ``%matplotlib widget``
magic: a magic overrides ``MPLBACKEND`` and would load ipympl in the tests and in every
graded submission.

One way to make and show a figure: a figure function returns a ``matplotlib.figure.Figure``
and the notebook shows it with :func:`show_figure` (a live canvas if it is 3D under the
widget backend, else an image; headless under Agg, as in the tests, it is only closed)::

    import rotkit.plot as rp            # or: from rotkit import plot as rp
    rp.lab_figures()                    # the set-up cell, once
    rp.show_figure(rp.steps_figure([("z", np.pi / 2), ("y", np.pi / 2)]))

A slider is the last expression of its cell (or ``display(...)``): a box of the slider above
its figure (:func:`figure_slider`). With the widget backend the figure is one live canvas,
redrawn in place on each move (``fig.canvas.draw_idle()``), keeping the view the student
turned it to; otherwise each move shows a new Figure the same way as :func:`show_figure`.

The map (every name is re-exported here, ``rp.<name>``):

``primitives``
    ``AXIS_COLOURS`` (x red, y green, z blue), ``TURN_COLOUR``, ``lab_figures``,
    ``show_figure``, ``live_figures``, ``is_live``, ``redraw_keeping_view``, ``axes3d``,
    ``bare3d``, ``draw_frame``, ``shared_axis_names``, ``draw_axis``, ``draw_arc``,
    ``draw_screw``, ``frames_figure``, ``axis_text``; 2D: ``plane_axes``, ``arrow_2d``,
    ``arc_2d``.
``widgets``
    ``figure_slider`` (a slider above its figure), ``rotation_slider`` (with
    ``rotation_frame_figure``), ``slerp_slider`` (with ``slerp_frame_figure``),
    ``steps_slider`` (with ``steps_progress_figure``).
``turn``
    ``turnable_frame`` (a ``TurnableFrame``: a body frame the student turns with the mouse,
    arcball, the answer of a kind ``frame`` exercise; its ``.R``, ``set``, ``reset``).
``rotations`` — assignment ``rotations`` (solutions/rotations/)
    ``rotation_2d_3d_figure``, ``active_passive_figure``, ``axis_angles_figure``,
    ``steps_figure``, ``axis_rotation_figure``, ``rodrigues_figure``,
    ``conversion_error_figure``.
``quaternions`` — assignment ``quaternions`` (solutions/quaternions/)
    ``argand_figure``, ``vector_part_figure``, ``period_figure``,
    ``quaternion_rotation_figure``, ``sgn_error_figure``, ``slerp_figure``, ``cost_figure``,
    ``rotation_about_point_figure``, ``screw_figure``, ``axial_vector_figure``.
``kinematics`` — assignment ``kinematics`` (solutions/kinematics/, beyond the slides)
    ``gimbal_figure`` (and ``gimbal_slider``), ``jacobian_conditioning_figure``,
    ``euler_extraction_figure``, ``angular_velocity_figure``, ``drift_figure``,
    ``gyro_lab_figure``.

A module per assignment: a new assignment (e.g. ``kinematics``) adds its module beside these
and its names to ``__all__`` below. Successive rotations are composed by the kernels
(:func:`rotkit.elementary.successive_frames`, re-exported as ``successive_frames``), never
in here. Conventions: see the README (radians; R's columns are the frame's axes, V1 = R V2;
quaternions scalar first).
"""

from rotkit.elementary import AXIS_NAMES, axis_vector, successive_frames
from rotkit.plot import kinematics, primitives, quaternions, rotations, turn, widgets
from rotkit.plot.kinematics import (
    angular_velocity_figure,
    drift_figure,
    euler_extraction_figure,
    gimbal_figure,
    gimbal_slider,
    gyro_lab_figure,
    jacobian_conditioning_figure,
)
from rotkit.plot.primitives import (
    AXIS_COLOURS,
    TURN_COLOUR,
    arc_2d,
    arrow_2d,
    axes3d,
    axis_text,
    bare3d,
    draw_arc,
    draw_axis,
    draw_frame,
    draw_screw,
    frames_figure,
    is_live,
    lab_figures,
    live_figures,
    plane_axes,
    redraw_keeping_view,
    shared_axis_names,
    show_figure,
)
from rotkit.plot.quaternions import (
    argand_figure,
    axial_vector_figure,
    cost_figure,
    period_figure,
    quaternion_rotation_figure,
    rotation_about_point_figure,
    screw_figure,
    sgn_error_figure,
    slerp_figure,
    vector_part_figure,
)
from rotkit.plot.rotations import (
    active_passive_figure,
    axis_angles_figure,
    axis_rotation_figure,
    conversion_error_figure,
    rodrigues_figure,
    rotation_2d_3d_figure,
    steps_figure,
)
from rotkit.plot.turn import TurnableFrame, turnable_frame
from rotkit.plot.widgets import (
    figure_slider,
    rotation_frame_figure,
    rotation_slider,
    slerp_frame_figure,
    slerp_slider,
    steps_progress_figure,
    steps_slider,
)

#: The figure functions: each returns a ``matplotlib.figure.Figure`` for :func:`show_figure`.
FIGURES = (
    "frames_figure",
    "rotation_frame_figure",
    "slerp_frame_figure",
    "steps_progress_figure",
    "rotation_2d_3d_figure",
    "active_passive_figure",
    "axis_angles_figure",
    "steps_figure",
    "axis_rotation_figure",
    "rodrigues_figure",
    "conversion_error_figure",
    "argand_figure",
    "vector_part_figure",
    "period_figure",
    "quaternion_rotation_figure",
    "sgn_error_figure",
    "slerp_figure",
    "cost_figure",
    "rotation_about_point_figure",
    "screw_figure",
    "axial_vector_figure",
    "gimbal_figure",
    "jacobian_conditioning_figure",
    "euler_extraction_figure",
    "angular_velocity_figure",
    "drift_figure",
    "gyro_lab_figure",
)

__all__ = [
    "AXIS_COLOURS",
    "AXIS_NAMES",
    "FIGURES",
    "TURN_COLOUR",
    "TurnableFrame",
    "active_passive_figure",
    "angular_velocity_figure",
    "arc_2d",
    "argand_figure",
    "arrow_2d",
    "axes3d",
    "axial_vector_figure",
    "axis_angles_figure",
    "axis_rotation_figure",
    "axis_text",
    "axis_vector",
    "bare3d",
    "conversion_error_figure",
    "cost_figure",
    "draw_arc",
    "draw_axis",
    "draw_frame",
    "draw_screw",
    "drift_figure",
    "euler_extraction_figure",
    "figure_slider",
    "frames_figure",
    "gimbal_figure",
    "gimbal_slider",
    "gyro_lab_figure",
    "is_live",
    "jacobian_conditioning_figure",
    "kinematics",
    "lab_figures",
    "live_figures",
    "period_figure",
    "plane_axes",
    "primitives",
    "quaternion_rotation_figure",
    "quaternions",
    "redraw_keeping_view",
    "rodrigues_figure",
    "rotation_2d_3d_figure",
    "rotation_about_point_figure",
    "rotation_frame_figure",
    "rotation_slider",
    "rotations",
    "screw_figure",
    "sgn_error_figure",
    "shared_axis_names",
    "show_figure",
    "slerp_figure",
    "slerp_frame_figure",
    "slerp_slider",
    "steps_figure",
    "steps_progress_figure",
    "steps_slider",
    "successive_frames",
    "turn",
    "turnable_frame",
    "vector_part_figure",
    "widgets",
]
