"""Mouse drags that turn a :class:`rotkit.plot.turn.TurnableFrame` to a given orientation,
as a student's hand does: pure NumPy, planned from what the kernel says of the frame (its
``R`` and its arcball's ``geometry()``) and played by Playwright's mouse on the canvas.

A drag from p0 to p1 (points of the unit sphere on the screen's disc) turns the body about
p0 × p1 by the angle between them (rotkit.plot.turn). To turn by D = T Rᵀ (axis n, angle
ϑ), the drags are steps of at most :data:`STEP` about n, each from the point of the sphere
perpendicular to n that faces the viewer most, half a step before it to half a step after:
both ends stay on the front half of the sphere, where a pixel reads back as the same point.
A small turn is a longer one and a turn back (:data:`SMALL`).
"""

from __future__ import annotations

import math

import numpy as np

STEP = math.radians(40.0)
#: A turn smaller than this is made as a longer turn and a turn back (two drags of some
#: length: a drag of a pixel or two is all rounding).
SMALL = math.radians(12.0)

#: What the kernel prints about the frame ``name``: its matrix, the arcball's disc and the
#: camera's axes, the figure's size in pixels.
STATE = (
    "import json as _j\n"
    "_g = {name}.geometry()\n"
    "print(_j.dumps({{'R': {name}.R.tolist(), 'centre': _g['centre'].tolist(),"
    " 'radius': _g['radius'], 'right': _g['right'].tolist(), 'up': _g['up'].tolist(),"
    " 'eye': _g['eye'].tolist(), 'size': [{name}.figure.bbox.width,"
    " {name}.figure.bbox.height]}}))"
)


def _rodrigues(n, angle):
    K = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def axis_angle(D):
    """The unit axis and the angle (radians, [0, π]) of the rotation D (3, 3)."""
    w = np.array([D[2, 1] - D[1, 2], D[0, 2] - D[2, 0], D[1, 0] - D[0, 1]])
    s, c = 0.5 * np.linalg.norm(w), 0.5 * (np.trace(D) - 1.0)
    angle = math.atan2(s, c)
    if s > 1e-9:
        return w / (2 * s), angle
    if c > 0:
        return np.array([1.0, 0.0, 0.0]), 0.0
    # a half turn: the axis is the column of D + I of largest norm
    M = D + np.eye(3)
    k = int(np.argmax(np.linalg.norm(M, axis=0)))
    return M[:, k] / np.linalg.norm(M[:, k]), math.pi


def plan(state: dict, target) -> list[tuple[np.ndarray, np.ndarray]]:
    """The drags ``[(p0, p1)]`` (points of the unit sphere, fixed frame) that turn the
    frame of ``state`` (:data:`STATE`) from its ``R`` to ``target`` (3, 3)."""
    R, T = np.asarray(state["R"]), np.asarray(target, dtype=float)
    eye = np.asarray(state["eye"])
    n, angle = axis_angle(T @ R.T)
    if angle < 1e-6:
        return []
    facing = eye - np.dot(eye, n) * n
    if np.linalg.norm(facing) < 1e-6:  # a turn about the line of sight: on the rim
        facing = np.asarray(state["right"]) - np.dot(state["right"], n) * n
    mid = facing / np.linalg.norm(facing)
    if angle < SMALL:
        return [_drag(n, mid, angle + 2 * SMALL), _drag(n, mid, -2 * SMALL)]
    steps = max(1, math.ceil(angle / STEP))
    return [_drag(n, mid, angle / steps)] * steps


def _drag(n, mid, angle):
    """The drag that turns by ``angle`` about ``n``, centred on the sphere point ``mid``."""
    return _rodrigues(n, -angle / 2) @ mid, _rodrigues(n, angle / 2) @ mid


def pixel(state: dict, p) -> np.ndarray:
    """The canvas pixel (Matplotlib's, from the lower left) of the sphere point ``p``."""
    c, r = np.asarray(state["centre"]), state["radius"]
    return c + r * np.array([np.dot(p, state["right"]), np.dot(p, state["up"])])


def on_page(state: dict, box: dict, px) -> tuple[float, float]:
    """A canvas pixel as a point of the page, in ``box`` (the canvas's bounding box)."""
    width, height = state["size"]
    return (
        box["x"] + px[0] * box["width"] / width,
        box["y"] + (height - px[1]) * box["height"] / height,
    )


def angle_between(A, B) -> float:
    """The geodesic angle (radians) between the rotations A and B."""
    return axis_angle(np.asarray(A) @ np.asarray(B).T)[1]
