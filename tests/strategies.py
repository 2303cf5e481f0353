"""Hypothesis strategies and edge cases shared by the numeric tests."""

import numpy as np
from hypothesis import strategies as st

PI = np.pi
#: The angles the issue names as first-class edge cases.
EDGE_ANGLES = [0.0, 1e-12, 1e-8, PI - 1e-8, PI - 1e-12, PI]
#: Axes along and near the coordinate axes, and a few generic ones.
EDGE_AXES = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [-1.0, 0.0, 0.0],
    [1.0, 1e-9, 0.0],
    [1e-9, 1e-12, 1.0],
    [0.0, -1.0, 1e-7],
    [1.0, 1.0, 1.0],
    [0.3, -0.5, 0.8],
    [-0.2, 0.9, -0.4],
]


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


finite = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
axes = (
    st.tuples(finite, finite, finite)
    .map(np.array)
    .filter(lambda v: np.linalg.norm(v) > 1e-3)
    .map(unit)
)
angles = st.one_of(st.floats(-2 * PI, 2 * PI, allow_nan=False), st.sampled_from(EDGE_ANGLES))
half_open_angles = st.one_of(st.floats(0.0, PI), st.sampled_from(EDGE_ANGLES))
unit_quaternions = (
    st.tuples(finite, finite, finite, finite)
    .map(np.array)
    .filter(lambda q: np.linalg.norm(q) > 1e-3)
    .map(unit)
)
