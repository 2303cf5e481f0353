"""Elementary rotations, composition, direction cosines (Exercice 3.1, Rotations successives)."""

import numpy as np
import pytest
from hypothesis import given

import rotkit as rk
from rotkit import compose, dcm_from_frames, rodrigues, rot_x, rot_y, rot_z
from tests.strategies import angles

PI = np.pi


def test_exercise_3_1_matrices_as_on_the_slides():
    c, s = np.cos(0.3), np.sin(0.3)
    assert np.allclose(rot_x(0.3), [[1, 0, 0], [0, c, -s], [0, s, c]])
    assert np.allclose(rot_y(0.3), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    assert np.allclose(rot_z(0.3), [[c, -s, 0], [s, c, 0], [0, 0, 1]])


@pytest.mark.parametrize(("rot", "axis"), [(rot_x, 0), (rot_y, 1), (rot_z, 2)])
def test_right_hand_rule(rot, axis):
    """A positive quarter turn about an axis takes the next basis vector to the one after."""
    e = np.eye(3)
    assert np.allclose(rot(PI / 2) @ e[(axis + 1) % 3], e[(axis + 2) % 3])


@given(angles)
def test_elementary_rotations_are_rodrigues_about_the_axes(theta):
    for rot, axis in [(rot_x, [1, 0, 0]), (rot_y, [0, 1, 0]), (rot_z, [0, 0, 1])]:
        assert np.allclose(rot(theta), rodrigues(axis, theta), atol=1e-15)


def test_vectorised_over_leading_axes():
    theta = np.linspace(0, 1, 12).reshape(3, 4)
    R = rot_z(theta)
    assert R.shape == (3, 4, 3, 3)
    assert np.allclose(R[1, 2], rot_z(theta[1, 2]))


def test_exercise_3_2_fixed_axes_last_rotation_on_the_left():
    a = compose(rot_z(PI / 2), rot_y(PI / 2))  # 90° about z, then 90° about y
    b = compose(rot_y(PI / 2), rot_z(PI / 2))
    assert np.allclose(a, rot_y(PI / 2) @ rot_z(PI / 2))
    assert np.allclose(b, rot_z(PI / 2) @ rot_y(PI / 2))
    assert np.allclose(a, [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-15)
    assert not np.allclose(a, b)


def test_body_axes_reverse_the_product():
    r1, r2, r3 = rot_z(0.1), rot_y(0.2), rot_x(0.3)
    assert np.allclose(compose(r1, r2, r3, frame="body"), r1 @ r2 @ r3)
    assert np.allclose(compose(r1, r2, r3, frame="fixed"), r3 @ r2 @ r1)


def test_body_axes_equal_fixed_axes_in_reverse_order():
    rs = [rot_z(0.4), rot_x(-1.1), rot_y(2.0)]
    assert np.allclose(compose(*rs, frame="body"), compose(*rs[::-1], frame="fixed"))


def test_compose_refuses_bad_frame_and_nothing():
    with pytest.raises(ValueError, match="'fixed' or 'body'"):
        compose(rot_x(1), frame="world")
    with pytest.raises(TypeError, match="at least one"):
        compose()


def test_dcm_from_frames_maps_frame2_coordinates_to_frame1():
    frame1 = np.eye(3)
    frame2 = rot_z(0.7) @ rot_x(0.2)  # columns: x2, y2, z2 in frame {1}
    R = dcm_from_frames(frame1, frame2)
    v2 = np.array([0.3, -1.0, 2.0])
    v_world = frame2 @ v2
    assert np.allclose(R @ v2, frame1.T @ v_world)
    assert np.allclose(R[0, 1], frame2[:, 1] @ frame1[:, 0])  # y2 · x1
    # The passive transform is the transpose.
    assert np.allclose(R.T @ (R @ v2), v2)


# --- the one rule of successive rotations -------------------------------------------------------


def test_rotation_from_factors_is_compose_of_the_turns():
    turns = [("z", 0.3), ("Y", -1.1), ((1.0, 2.0, -0.5), 0.7)]
    matrices = [rk.elementary.factor_rotation(a, t) for a, t in turns]
    for frame in ("fixed", "body"):
        np.testing.assert_allclose(
            rk.rotation_from_factors(turns, frame), rk.compose(*matrices, frame=frame), atol=1e-15
        )
    # fixed: the last turn on the left; body = the same turns about fixed axes, reversed
    np.testing.assert_allclose(
        rk.rotation_from_factors(turns, "fixed"), matrices[2] @ matrices[1] @ matrices[0]
    )
    np.testing.assert_allclose(
        rk.rotation_from_factors(turns, "body"), rk.rotation_from_factors(turns[::-1], "fixed")
    )


def test_successive_frames_start_at_identity_and_end_on_the_rotation():
    turns = [("x", 0.4), ("z", 1.3)]
    frames = rk.successive_frames(turns, "body")
    assert len(frames) == 3
    np.testing.assert_array_equal(frames[0], np.eye(3))
    np.testing.assert_allclose(frames[-1], rk.rot_x(0.4) @ rk.rot_z(1.3))
    np.testing.assert_array_equal(rk.rotation_from_factors([], "fixed"), np.eye(3))


@pytest.mark.parametrize("bad", ["w", "", "xy", 3, None])
def test_axis_names_are_read_in_one_place(bad):
    with pytest.raises(ValueError, match="expected 'x', 'y' or 'z'"):
        rk.elementary.axis_index(bad)
    assert rk.elementary.axis_index(" Z ") == 2
    np.testing.assert_array_equal(rk.axis_vector("y"), [0.0, 1.0, 0.0])
    np.testing.assert_allclose(rk.axis_vector((0, 0, 2)), [0.0, 0.0, 1.0])


def test_rotation_from_factors_refuses_an_unknown_frame():
    with pytest.raises(ValueError, match="'fixed' or 'body'"):
        rk.rotation_from_factors([("x", 1.0)], "moving")
