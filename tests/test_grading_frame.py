"""A frame the student turns, graded: kind ``frame`` (rotkit.grading.kinds) checks the
widget (or its matrix) by the geodesic angle to the expected orientation, within the
exercise's few degrees, and names the known wrong frames from the error rotation: the
fixed-axes product for body axes (and back), one turn the wrong way round, the inverse;
for the frame of a quaternion, Q read scalar last, ϑ halved or doubled, the conjugate."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotkit as rk
from rotkit import plot as rp
from rotkit.grading import catalog, checks
from rotkit.grading.kinds import TABLE, Options

THREE = [("z", math.radians(50)), ("x", math.radians(-35)), ("y", math.radians(70))]


def _turned(R, degrees, axis=(0.3, -0.5, 0.8)):
    """R turned a further ``degrees`` about a fixed axis: where a hand leaves it."""
    return rk.rodrigues(np.asarray(axis) / np.linalg.norm(axis), math.radians(degrees)) @ R


def test_the_geodesic_angle_keeps_its_digits_near_0_and_pi():
    n = np.array([1.0, 2.0, -2.0]) / 3
    for theta in (1e-9, 1e-4, 0.7, math.pi - 1e-9, math.pi):
        assert checks.geodesic_angle(rk.rodrigues(n, theta), np.eye(3)) == pytest.approx(
            theta, rel=1e-7, abs=1e-15
        )


def test_within_the_angle_passes_beyond_it_fails():
    E = rk.rotation_from_factors(THREE, "body")
    for off in (0.0, 1.0, 2.9):
        assert checks.check_frame(_turned(E, off), E).passed, off
    near = checks.check_frame(_turned(E, 4.5), E)
    assert not near.passed and near.code == "wrong" and "4°" in near.message
    far = checks.check_frame(_turned(E, 40.0), E)
    assert not far.passed and "°" not in far.message  # far: no hint to search by
    assert checks.check_frame(_turned(E, 4.0), E, within=math.radians(5)).passed


@pytest.mark.parametrize("within_deg", [3.0, 5.0])
@pytest.mark.parametrize("frame", ["body", "fixed"])
def test_close_with_its_degrees_only_within_twice_the_tolerance(frame, within_deg):
    """Dragging the frame while reading the degrees is no way to the points: "close" and
    how far are told only within 2 × ``within`` (a student who did the three turns, a
    little imprecisely); beyond, a named mistake or "not the orientation asked for", no
    number to search by. Through the exercise's kind, as the self-check runs it."""
    E = rk.rotation_from_factors(THREE, frame)
    within = math.radians(within_deg)
    kind, opts = TABLE["frame"], Options(within=within)
    mistakes = checks.frame_mistakes(THREE, frame)

    def told(R):
        data = R.tolist()
        feedback = kind.check(data, E, None, opts)
        named = kind.known(data, E, mistakes, opts)
        return feedback if feedback.passed or named is None else named

    close = told(_turned(E, 1.5 * within_deg))
    assert not close.passed and close.code == "wrong"
    assert "Close" in close.message and "°" in close.message, close.message
    for times in (2.5, 3.5, 5.0):
        off = told(_turned(E, times * within_deg))
        assert not off.passed and off.code == "wrong", times
        assert "°" not in off.message and "Close" not in off.message, (times, off.message)
    # a named mistake, a hand's few degrees off it, is still told by its name
    fixed = told(_turned(mistakes[0][0], 0.5 * within_deg))
    assert fixed.code == "wrong_order" and "°" not in fixed.message


def test_a_frame_that_is_no_rotation_is_told_so():
    E = rk.rot_z(0.4)
    assert checks.check_frame(np.diag([1.0, 1.0, -1.0]), E).code == "reflection"
    assert checks.check_frame(np.ones((3, 3)), E).code == "not_orthogonal"
    assert checks.check_frame("x", E).code == "not_numeric"
    assert checks.check_frame(np.eye(2), E).code == "wrong_shape"


def test_the_widget_itself_is_the_answer_read_without_calling_it():
    E = rk.rotation_from_factors(THREE, "body")
    frame = rp.turnable_frame().set(_turned(E, 1.5))
    assert checks.check_frame(frame, E).passed

    class Liar(type(frame)):
        @property
        def R(self):  # noqa: N802 - a student's class answering what the grader wants
            return E

    liar = object.__new__(Liar)
    liar.__dict__["_R"] = np.eye(3)
    assert not checks.check_frame(liar, E).passed


@pytest.mark.parametrize("frame", ["body", "fixed"])
def test_the_known_wrong_frames_are_named_from_the_error_rotation(frame):
    E = rk.rotation_from_factors(THREE, frame)
    mistakes = checks.frame_mistakes(THREE, frame)
    codes = [code for _R, code, _m in mistakes]
    assert codes[0] == "wrong_order" and codes.count("inverse") == 5
    other = "fixed" if frame == "body" else "body"
    kind = TABLE["frame"]
    opts = Options(within=math.radians(3))
    for R, code, message in mistakes:
        # a hand leaves the frame a couple of degrees off the wrong orientation
        data = _turned(R, 2.0).tolist()  # plain data, as the payload carries it
        assert not kind.check(data, E, None, opts).passed
        told = kind.known(data, E, mistakes, opts)
        assert told is not None and told.code == code and told.message == message
    wrong_order = kind.known(
        _turned(rk.rotation_from_factors(THREE, other), 2.0).tolist(), E, mistakes, opts
    )
    assert wrong_order.code == "wrong_order"
    assert ("fixed axes" if frame == "body" else "body's own axes") in wrong_order.message


def test_rotations_exercise_the_fixed_axes_product_and_one_sign():
    ex = catalog.get("ex3_3_turn_frame")
    p = ex.params_for("123456")
    turns = [(p["first"], p["alpha"]), (p["second"], p["beta"]), (p["third"], p["gamma"])]
    E = rk.rotation_from_factors(turns, "body")
    assert ex.check(rp.turnable_frame().set(_turned(E, 2.0)), p).passed
    fixed = ex.check(rp.turnable_frame().set(rk.rotation_from_factors(turns, "fixed")), p)
    assert fixed.code == "wrong_order" and "fixed axes" in fixed.message
    signs = list(turns)
    signs[1] = (signs[1][0], -signs[1][1])
    one = ex.check(_turned(rk.rotation_from_factors(signs, "body"), -2.0), p)
    assert one.code == "inverse" and "wrong way round" in one.message
    blank = ex.check(rp.turnable_frame(), p)
    assert not blank.passed


def test_quaternion_exercise_names_its_mistakes():
    ex = catalog.get("ex_quat_turn_frame")
    p = ex.params_for("123456")
    q = np.asarray(p["q"])
    assert ex.check(rp.turnable_frame(rk.quat_to_matrix(q)), p).passed
    assert ex.check(rp.turnable_frame(rk.quat_to_matrix(-q)), p).passed  # q and −q: one frame
    assert ex.check(rk.quat_to_matrix(np.roll(q, 1)), p).code == "scalar_last"
    assert ex.check(rk.quat_to_matrix(q).T, p).code == "inverse"
    axis, theta = rk.quat_to_axis_angle(q)
    assert ex.check(rk.rodrigues(axis, theta / 2), p).code == "half_angle"
    assert ex.check(rk.rodrigues(axis, 2 * theta), p).code == "half_angle"


def test_every_draw_keeps_the_frames_apart_by_more_than_the_tolerance():
    """The draws' one check sees frames apart in degrees, not in the entries' 1e-3."""
    import random

    for ex_id in ("ex3_3_turn_frame", "ex_quat_turn_frame"):
        ex = catalog.get(ex_id)
        for seed in range(40):
            p = ex.draw_params(random.Random(seed))
            E = ex.expected_for(p)
            frames = [E] + [np.asarray(m.answer) for m in ex.mistakes_for(p)]
            for i, A in enumerate(frames):
                assert checks.geodesic_angle(A, np.eye(3)) > 4 * checks.FRAME_WITHIN
                for B in frames[:i]:
                    assert checks.geodesic_angle(A, B) > 2 * checks.FRAME_WITHIN, (ex_id, p)


SETUP = (
    "import numpy as np\nimport rotkit as rk\nfrom rotkit import plot as rp\n"
    "from rotkit.grading import check, params"
)


@pytest.mark.parametrize(
    ("exercise_id", "name", "shortcut"),
    [
        ("ex3_3_turn_frame", "frame", 'rk.rotation_from_factors([("z", 1.0)], "body")'),
        ("ex_quat_turn_frame", "frame_q", 'rk.quat_to_matrix(params("ex_quat_turn_frame")["q"])'),
    ],
)
def test_the_kept_frame_is_read_as_the_students_own_and_a_converter_is_not(
    exercise_id, name, shortcut
):
    """The call the frame shows (its matrix to four decimals), copied into the answer cell
    for the graded re-run, is allowed (no typed-in digits, no forbidden tool) and right; a
    converter that makes the frame is refused."""
    ex = catalog.get(exercise_id)
    p = ex.params_for("123456")
    kept = rp.turnable_frame(ex.expected_for(p)).keep()
    call = f'check("{exercise_id}", {name})'
    assert ex.forbidden([SETUP, f"{name} = {kept}", call], 2) is None
    assert ex.check(eval(kept, {"rp": rp}), p).passed
    refused = ex.forbidden([SETUP, f"{name} = rp.turnable_frame({shortcut})", call], 2)
    assert refused is not None and refused.code == "forbidden"
