"""The checks: a student's answer against the expected one, returning a :class:`Feedback`.

Every check accepts the answer in any form a student may type — list, tuple, NumPy array,
SymPy matrix, ints, exact SymPy values (``sqrt(2)/2``) or floats — reads it with
:mod:`rotkit.grading.plain_arrays` (never trusting the object), compares what is equal *as a
rotation*, and names the mistake when it fails (:mod:`rotkit.grading.diagnose`). No check
raises on a malformed answer: it returns a Feedback with ``not_numeric``, ``wrong_shape`` or
``not_finite``. Messages never contain the expected answer.

Tolerances: entries of matrices, quaternions, transforms and vectors must agree to an
absolute ``atol`` = :data:`rotkit._validate.TOL` (what float64 hand work gives; rounded
decimals such as 0.707 are refused with a "keep all the digits" hint); orthogonality is
tested as max |AᵀA − I| ≤ 1e-5; a unit axis or quaternion must have norm 1 within TOL.

Each ``check_x(answer, ...)`` has a ``check_x_data(data, ...)`` twin taking the plain data of
:func:`rotkit.grading.student_objects.to_plain` (what the payload holds); the former calls
the latter.
"""

from __future__ import annotations

import math

import numpy as np

import rotkit as rk
from rotkit._validate import UNIT_TOL
from rotkit.grading.diagnose import (
    ATOL,
    NEAR_TOL,
    diagnose_matrix,
    diagnose_quaternion,
    near_miss,
    structure,
)
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.i18n import N_, _, join_and, ngettext
from rotkit.grading.plain_arrays import Invalid, as_array, as_parts, raise_if_invalid, shape_of
from rotkit.grading.student_objects import choice_plain, normalize_choice, plain, to_plain


def _invalid(invalid: Invalid) -> Feedback:
    return fail(invalid.code, invalid.message[0].upper() + invalid.message[1:] + ".")


def _close(a, b, atol) -> bool:
    return bool(np.all(np.abs(np.asarray(a) - np.asarray(b)) <= atol))


# --- rotation matrices -------------------------------------------------------------------------


def check_matrix(answer, expected, factors=None, *, frame: str = "fixed", atol: float = ATOL):
    """A 3×3 rotation matrix.

    ``expected``: the rotation (3, 3), any numeric form. ``factors``: the elementary
    rotations in the order performed, ``[(axis, angle), ...]``, axis ``"x"``, ``"y"``,
    ``"z"`` or a 3-vector, angle in radians; ``frame``: ``"fixed"`` (R = Rₙ⋯R₁) or
    ``"body"`` (R = R₁⋯Rₙ). Entries must agree within ``atol`` (``TOL``). Codes: ok,
    not_numeric, wrong_shape, not_finite, wrong_order, inverse, degrees, half_angle,
    wrong_axis, not_unit, reflection, not_orthogonal, wrong.
    """
    return check_matrix_data(to_plain(answer), expected, factors, frame=frame, atol=atol)


def check_matrix_data(data, expected, factors=None, *, frame="fixed", atol=ATOL) -> Feedback:
    try:
        A = as_array(data, (3, 3), _("the matrix"))
    except Invalid as invalid:
        return _invalid(invalid)
    E = plain(expected, (3, 3), "expected")
    return diagnose_matrix(A, E, factors, frame, atol=atol)


# --- quaternions -------------------------------------------------------------------------------


def check_quaternion(
    answer, expected, factors=None, *, frame: str = "fixed", atol: float = ATOL, symbol="θ"
):
    """A unit quaternion, scalar first (λ0, λ1, λ2, λ3); q and −q are the same rotation.

    ``expected``: (4,) scalar first; ``factors``/``frame`` as for :func:`check_matrix` (the
    quaternion of the composed rotation). Components must agree within ``atol`` (``TOL``), up to
    the global sign; ``symbol``: the letter the messages write the angle with (θ; ϑ in the
    quaternion chapter, as its lecture). Codes: ok, not_numeric, wrong_shape, not_finite,
    scalar_last, inverse (conjugate), half_angle, degrees, wrong_order, wrong_axis, not_unit,
    wrong.
    """
    return check_quaternion_data(
        to_plain(answer), expected, factors, frame=frame, atol=atol, symbol=symbol
    )


def check_quaternion_data(
    data, expected, factors=None, *, frame="fixed", atol=ATOL, symbol="θ"
) -> Feedback:
    try:
        q = as_array(data, (4,), _("the quaternion"))
    except Invalid as invalid:
        return _invalid(invalid)
    e = plain(expected, (4,), "expected")
    return diagnose_quaternion(q, e, factors, frame, atol=atol, symbol=symbol)


# --- axis and angle ----------------------------------------------------------------------------


def check_axis_angle(
    axis, angle, expected_axis, expected_angle, *, atol: float = ATOL, symbol: str = "θ"
):
    """A unit axis (3,) and an angle (radians) of a rotation.

    Equal as rotations: (n, θ) ≡ (−n, −θ) ≡ (n, θ + 2πk); at θ = π, n ≡ −n; at θ = 0 any
    unit axis. Compared through their Rodrigues matrices, entries within ``atol`` (``TOL``); the
    axis must have norm 1 within ``UNIT_TOL``. ``symbol``: the letter the messages write the
    angle with (θ; ϑ in the quaternion chapter). Codes: ok, not_numeric, wrong_shape,
    not_finite, not_unit, degrees, half_angle, inverse, wrong_axis, wrong.
    """
    return check_axis_angle_data(
        [to_plain(axis), to_plain(angle)], expected_axis, expected_angle, atol=atol, symbol=symbol
    )


def _axis_and_angle(data) -> tuple[np.ndarray, float]:
    axis_data, angle_data = as_parts(data, 2, _("the answer (axis, angle)"))
    n = as_array(axis_data, (3,), _("the axis"))
    theta = float(as_array(angle_data, (), _("the angle")))
    return n, theta


def check_axis_angle_data(
    data, expected_axis, expected_angle, *, atol=ATOL, symbol="θ"
) -> Feedback:
    try:
        n, theta = _axis_and_angle(data)
    except Invalid as invalid:
        return _invalid(invalid)
    e_axis = plain(expected_axis, (3,), "expected axis")
    e_angle = float(plain(expected_angle, (), "expected angle"))
    E = rk.rodrigues(e_axis, e_angle)
    norm = float(np.linalg.norm(n))
    if norm < 1e-12:
        return fail("not_unit", _("The axis is the zero vector: a rotation axis has length 1."))
    if abs(norm - 1.0) > UNIT_TOL:
        if _close(rk.rodrigues(n, theta), E, atol):
            return fail(
                "not_unit",
                _("The axis points the right way but has length {norm}: normalise it.").format(
                    norm=f"{norm:.4g}"
                ),
            )
        return fail(
            "not_unit",
            _("The axis has length {norm}, not 1 (and is not the right rotation either).").format(
                norm=f"{norm:.4g}"
            ),
        )
    A = rk.rodrigues(n, theta)
    if _close(A, E, atol):
        return ok()
    if _close(rk.rodrigues(n, np.radians(theta)), E, atol):
        return fail("degrees", _("The angle is in degrees; give it in radians (np.radians)."))
    # Before the halved angle: at 120°, 2·(−θ) ≡ θ would hide a sign error.
    if _close(A, E.T, atol):
        return fail(
            "inverse",
            _(
                "This is the inverse rotation: the axis or the angle has the wrong sign "
                "(right-hand rule)."
            ),
        )
    if _close(rk.rodrigues(n, 2 * theta), E, atol):
        return fail(
            "half_angle",
            _("The angle is halved: give {theta}, not {theta}/2.").format(theta=symbol),
        )
    if _close(rk.rodrigues(n, theta / 2), E, atol):
        return fail(
            "half_angle",
            _("The angle is doubled: give {theta}, not 2{theta}.").format(theta=symbol),
        )
    two_pi = 2 * math.pi
    reduced = math.remainder(theta, two_pi)
    if float(rk.axis_angle(E)[1]) > ATOL and abs(abs(reduced) - float(rk.axis_angle(E)[1])) < ATOL:
        return fail("wrong_axis", _("The angle is right, but the axis is not."))
    if _close(A, E, NEAR_TOL):
        return near_miss()
    return fail("wrong", _("This is not the rotation asked for."))


# --- homogeneous transforms --------------------------------------------------------------------


def check_transform(answer, expected, factors=None, *, atol: float = ATOL):
    """A 4×4 homogeneous transform T = [[R, t], [0 0 0, 1]] (eq. 12).

    ``factors``: optional list of the 4×4 transforms in the order performed (T = Tₙ⋯T₁),
    to recognise the reversed product. Entries within ``atol`` (``TOL``). Codes: ok,
    not_numeric, wrong_shape, not_finite, wrong_order, inverse, the codes of the rotation
    part (reflection, not_orthogonal, ...), wrong.
    """
    return check_transform_data(to_plain(answer), expected, factors, atol=atol)


def check_transform_data(data, expected, factors=None, *, atol=ATOL) -> Feedback:
    try:
        T = as_array(data, (4, 4), _("the transform"))
    except Invalid as invalid:
        if invalid.code == "wrong_shape" and _is_3x3(data):
            return fail(
                "wrong_shape",
                _("This is a 3×3 matrix; a homogeneous transform is 4×4, [[R, t], [0 0 0, 1]]."),
            )
        return _invalid(invalid)
    E = plain(expected, (4, 4), "expected")
    if _close(T, E, atol):
        return ok()
    if factors:
        mats = [plain(F, (4, 4), "factor") for F in factors]
        reverse = mats[0]
        for M in mats[1:]:
            reverse = reverse @ M
        if _close(T, reverse, atol):
            return fail(
                "wrong_order",
                _(
                    "The transforms are multiplied in the wrong order: the last one performed "
                    "stands on the left."
                ),
            )
    if _close(T, np.linalg.inv(E), atol):
        return fail("inverse", _("This is the inverse transform."))
    if _close(T, E.T, atol):
        return fail("wrong", _("This is the transpose: t belongs in the last column (eq. 12)."))
    if not _close(T[3], [0, 0, 0, 1], atol):
        return fail("wrong", _("The last row of a homogeneous transform is [0, 0, 0, 1] (eq. 12)."))
    R, t = T[:3, :3], T[:3, 3]
    R_e, t_e = E[:3, :3], E[:3, 3]
    if not _close(R, R_e, atol):
        verdict = structure(R)
        if verdict is None:
            verdict = diagnose_matrix(R, R_e, atol=atol)
        return fail(verdict.code, _("The rotation part: {message}").format(message=verdict.message))
    if _close(t, -t_e, atol):
        return fail(
            "wrong",
            _(
                "The rotation part is right; the translation has the wrong sign (for a rotation "
                "about an axis through p it is p − Rp, eq. 13)."
            ),
        )
    return fail("wrong", _("The rotation part is right; the translation is not."))


def _is_3x3(data) -> bool:
    try:
        as_array(data, (3, 3), finite=False)
        return True
    except Invalid:
        return False


# --- screws ------------------------------------------------------------------------------------


def check_screw(answer, expected, *, atol: float = ATOL, symbol: str = "θ"):
    """Screw parameters ``(axis, point, angle, translation)`` of a rigid motion.

    axis: unit (3,); point: any point of the screw axis (3,); angle in radians; translation
    d along the axis. Equal as motions: the point may be anywhere on the axis, (n, θ, d) ≡
    (−n, −θ, −d), θ mod 2π; compared through their 4×4 transforms within ``atol`` (``TOL``).
    ``expected``: the same 4-tuple; ``symbol``: the letter the messages write the angle with
    (θ; ϑ in the quaternion chapter). Codes: ok, not_numeric, wrong_shape, not_finite,
    not_unit, degrees, inverse, wrong_axis, wrong.
    """
    return check_screw_data(to_plain(answer), expected, atol=atol, symbol=symbol)


def _screw_parts(data):
    axis, point, angle, d = as_parts(data, 4, _("the answer (axis, point, angle, translation)"))
    return (
        as_array(axis, (3,), _("the axis")),
        as_array(point, (3,), _("the point")),
        float(as_array(angle, (), _("the angle"))),
        float(as_array(d, (), _("the translation"))),
    )


def check_screw_data(data, expected, *, atol=ATOL, symbol="θ") -> Feedback:
    try:
        n, p, theta, d = _screw_parts(data)
    except Invalid as invalid:
        return _invalid(invalid)
    e_n, e_p, e_theta, e_d = _screw_parts(to_plain(expected))
    E = rk.screw_to_transform(e_n, e_p, e_theta, e_d)
    norm = float(np.linalg.norm(n))
    if norm < 1e-12 or abs(norm - 1.0) > UNIT_TOL:
        return fail(
            "not_unit",
            _("The screw axis has length {norm}; it must be a unit vector.").format(
                norm=f"{norm:.4g}"
            ),
        )

    def motion(n_, p_, theta_, d_):
        return rk.screw_to_transform(n_, p_, theta_, d_)

    if _close(motion(n, p, theta, d), E, atol):
        return ok()
    if _close(motion(n, p, np.radians(theta), d), E, atol):
        return fail("degrees", _("The angle is in degrees; give it in radians."))
    if _close(motion(n, p, theta, d), np.linalg.inv(E), atol):
        return fail("inverse", _("This is the inverse motion."))
    if _close(motion(n, p, -theta, d), E, atol):
        return fail(
            "inverse",
            _(
                "The sense of rotation is reversed relative to the translation "
                "((n, {theta}, d) ≡ (−n, −{theta}, −d): flip all three together, or none)."
            ).format(theta=symbol),
        )
    if _close(motion(n, p, theta, -d), E, atol):
        return fail("wrong", _("The translation along the axis has the wrong sign."))
    if _close(motion(n, e_p, theta, d), E, atol):
        return fail(
            "wrong_axis", _("The direction is right, but the point is not on the screw axis.")
        )
    R_e = E[:3, :3]
    R = motion(n, p, theta, d)[:3, :3]
    if not _close(R, R_e, atol):
        verdict = diagnose_matrix(R, R_e, atol=atol)
        code = "wrong_axis" if verdict.code == "wrong_axis" else verdict.code
        return fail(code, _("The rotation of the screw: {message}").format(message=verdict.message))
    return fail("wrong", _("The rotation is right; the translation along the axis is not."))


# --- numbers, vectors, choices -----------------------------------------------------------------


def check_number(answer, expected, *, atol: float = ATOL, rtol: float = 1e-9, angle: bool = False):
    """A single number within ``atol`` (``TOL``) + ``rtol`` (1e-9) × |expected|.

    ``angle=True``: the number is an angle in radians, and degrees or a halved/doubled angle
    are diagnosed. Codes: ok, not_numeric, wrong_shape, not_finite, degrees, half_angle, wrong.
    """
    return check_number_data(to_plain(answer), expected, atol=atol, rtol=rtol, angle=angle)


def check_number_data(data, expected, *, atol=ATOL, rtol=1e-9, angle=False) -> Feedback:
    try:
        x = float(as_array(data, (), _("the answer")))
    except Invalid as invalid:
        return _invalid(invalid)
    e = float(plain(expected, (), "expected"))
    tol = atol + rtol * abs(e)
    if abs(x - e) <= tol:
        return ok()
    if angle and e != 0:
        if abs(np.radians(x) - e) <= tol:
            return fail("degrees", _("This angle is in degrees; give it in radians."))
        if abs(2 * x - e) <= tol or abs(x / 2 - e) <= tol:
            return fail("half_angle", _("This angle is halved or doubled."))
    if e != 0 and abs(x + e) <= tol:
        return fail("wrong", _("The sign is wrong."))
    return fail("wrong", _("This is not the number asked for."))


def check_vector(answer, expected, *, atol: float = ATOL):
    """An array of numbers of the expected shape (e.g. a rotated vector, operation counts),
    entries within ``atol`` (``TOL``). Codes: ok, not_numeric, wrong_shape, not_finite, wrong."""
    return check_vector_data(to_plain(answer), expected, atol=atol)


def check_vector_data(data, expected, *, atol=ATOL) -> Feedback:
    e_data = to_plain(expected)
    e = as_array(e_data, shape_of(e_data), "expected")
    try:
        x = as_array(data, e.shape, _("the answer"))
    except Invalid as invalid:
        return _invalid(invalid)
    if _close(x, e, atol):
        return ok()
    if _close(x, -e, atol):
        return fail("wrong", _("The sign is wrong."))
    wrong = int(np.sum(np.abs(x - e) > atol))
    if e.size > 1:
        # the English says "are" for one number too (as it always has); French agrees
        text = ngettext(
            "{wrong} of the {size} numbers are not right.",
            "{wrong} of the {size} numbers are not right.",
            wrong,
        )
        return fail("wrong", text.format(wrong=wrong, size=e.size))
    return fail("wrong", _("This is not the value asked for."))


def check_choice(answer, expected, choices=None):
    """A set of names (e.g. which quantities are axial vectors), compared as a set.

    Names are normalised (:func:`normalize_choice`); ``choices``, when given, is the list of
    valid names, and a name outside it is pointed out. Codes: ok, wrong_shape, wrong.
    """
    return check_choice_data(choice_plain(answer), expected, choices)


def check_choice_data(data, expected, choices=None) -> Feedback:
    try:
        raise_if_invalid(data)
        if type(data) is not list or not all(type(x) is str for x in data):
            raise Invalid("wrong_shape", _("give your choice as a set of names"))
    except Invalid as invalid:
        return _invalid(invalid)
    got = set(data)
    want = {normalize_choice(x) for x in expected}
    if choices is not None:
        valid = {normalize_choice(x) for x in choices}
        unknown = sorted(got - valid)
        if unknown:
            return fail(
                "wrong",
                _("Not among the options: {unknown}. The options are: {options}.").format(
                    unknown=", ".join(unknown), options=", ".join(sorted(valid))
                ),
            )
    if got == want:
        return ok()
    extra, missing = len(got - want), len(want - got)
    parts = []
    if extra:
        parts.append(
            ngettext(
                "{n} of your choices does not belong", "{n} of your choices do not belong", extra
            ).format(n=extra)
        )
    if missing:
        parts.append(ngettext("{n} is missing", "{n} are missing", missing).format(n=missing))
    return fail("wrong", _("Not quite: {what}.").format(what=join_and(parts)))


# --- a frame the student turns -----------------------------------------------------------------

#: How far (the geodesic angle, radians) a turned frame may be from the asked orientation.
FRAME_WITHIN = math.radians(3.0)
#: A wrong frame at most this many tolerances away is told how far it is ("close"): a
#: student who did the right turns, a little imprecisely. Beyond it the check tells no number
#: (a named mistake, or "not the orientation asked for"), so that dragging the frame while
#: reading the degrees is no way to the answer.
FRAME_HINT = 2.0
#: The start of a frame exercise (the identity) is kept more than this many tolerances (and
#: 5°) from every frame the exercise asks for or names (its keys' draw conditions): 4 since the
#: first term, when the hint reached that far; it stays, so that no student's numbers change.
FRAME_CLOSE = 4.0

_FRAME_OTHER_AXES = {
    "body": N_(
        "This is the frame after the same turns about the fixed axes: about body axes each "
        "turn is about the axis of the frame as the turns before left it (R = R₁R₂⋯Rₙ)."
    ),
    "fixed": N_(
        "This is the frame after the same turns about the body's own axes: about fixed axes "
        "each turn is about an axis of the fixed frame, wherever the body is (R = Rₙ⋯R₂R₁)."
    ),
}
_FRAME_ONE_SIGN = N_(
    "One turn is the wrong way round: {name}. By the right-hand rule a positive angle turns "
    "counter-clockwise seen from the tip of its axis."
)
_FRAME_EVERY_SIGN = N_(
    "Every turn is the wrong way round: by the right-hand rule a positive angle turns "
    "counter-clockwise seen from the tip of its axis."
)
_FRAME_INVERSE = N_(
    "This is the inverse orientation (the transpose of the right matrix): the frame seen from "
    "the body instead of the body seen from the fixed frame."
)


def geodesic_angle(A, B) -> float:
    """The angle (radians, in [0, π]) of the rotation that takes B to A, ‖log(BᵀA)‖ (the
    geodesic distance on SO(3)); A, B (3, 3) rotations. Computed from both the sine and the
    cosine of the angle, so that it keeps its digits near 0 and near π alike (arccos of the
    trace alone would not, DESIGN erratum 6)."""
    M = np.asarray(B, dtype=np.float64).T @ np.asarray(A, dtype=np.float64)
    s = 0.5 * float(np.linalg.norm([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]]))
    c = 0.5 * (float(np.trace(M)) - 1.0)
    return math.atan2(s, c)


def frame_mistakes(factors, frame: str = "body") -> list[tuple[np.ndarray, str, str]]:
    """The known wrong frames of "the frame after these turns" (``factors``: ``[(axis,
    angle), …]`` in the order performed, about ``frame`` axes), ``(R, code, message)``
    records for an exercise's key: the same turns about the other axes (``wrong_order``),
    one turn the wrong way round, each in turn (``inverse``), every turn the wrong way
    round, and the inverse orientation."""
    from rotkit.grading.diagnose import _factor_name, compose_factors, normalize_factors

    factors = normalize_factors(factors)
    other = "fixed" if frame == "body" else "body"
    found = [(compose_factors(factors, other), "wrong_order", _FRAME_OTHER_AXES[frame])]
    if len(factors) >= 2:
        for k in range(len(factors)):
            one = list(factors)
            one[k] = (factors[k][0], -factors[k][1])
            # the turn's name is data here (made when the key is called), the sentence is not
            found.append(
                (
                    compose_factors(one, frame),
                    "inverse",
                    _(_FRAME_ONE_SIGN).format(name=_factor_name(factors, k)),
                )
            )
        negated = [(a, -t) for a, t in factors]
        found.append((compose_factors(negated, frame), "inverse", _FRAME_EVERY_SIGN))
    found.append((compose_factors(factors, frame).T, "inverse", _FRAME_INVERSE))
    return found


def frame_plain(answer, spec=None):
    """A frame answer as plain data: a :class:`rotkit.plot.turn.TurnableFrame`'s matrix, read
    from the instance's own dict (no property or method of the object is called), or any
    other answer as :func:`~rotkit.grading.student_objects.to_plain` reads a matrix."""
    cls = type(answer)
    if (cls.__module__, cls.__qualname__) == ("rotkit.plot.turn", "TurnableFrame"):
        try:
            answer = object.__getattribute__(answer, "__dict__").get("_R")
        except Exception:  # noqa: BLE001 - never raise on a student's object
            answer = None
    return to_plain(answer)


def check_frame(answer, expected, *, within: float = FRAME_WITHIN):
    """A frame turned to an orientation: the widget's ``R`` (or any 3×3 rotation matrix),
    right when its geodesic angle to ``expected`` (3, 3) is at most ``within`` (radians, a
    few degrees: a hand on a mouse is not exact). Codes: ok, not_numeric, wrong_shape,
    not_finite, not_orthogonal, reflection, inverse, wrong. A wrong frame within
    :data:`FRAME_HINT` × ``within`` is told how far it is; beyond, no number. The exercise's
    known mistakes (:func:`frame_mistakes`) are told by the kind's ``known``, within the same
    angle."""
    return check_frame_data(frame_plain(answer), expected, within=within)


def read_frame(data) -> tuple[np.ndarray | None, Feedback | None]:
    """A turned frame's answer as ``(A, None)``, ``A`` its 3×3 matrix; ``(None, verdict)``
    when it is malformed; ``(A, verdict)`` when it is no rotation
    (:func:`~rotkit.grading.diagnose.structure` names what it is)."""
    try:
        A = as_array(data, (3, 3), _("the frame's matrix"))
    except Invalid as invalid:
        return None, _invalid(invalid)
    return A, structure(A)


def check_frame_data(data, expected, *, within=FRAME_WITHIN) -> Feedback:
    A, bad = read_frame(data)
    if bad is not None:
        return bad
    E = plain(expected, (3, 3), "expected")
    off = geodesic_angle(A, E)
    if off <= within:
        return ok(
            _("Correct: the frame is {off}° from the asked orientation (within {within}°).").format(
                off=f"{math.degrees(off):.1f}", within=f"{math.degrees(within):.0f}"
            )
        )
    if geodesic_angle(A, E.T) <= within:
        return fail("inverse", _(_FRAME_INVERSE))
    if off <= FRAME_HINT * within:
        return fail(
            "wrong",
            _(
                "Close: the frame is {off}° from the asked orientation; it must be within "
                "{within}°. Turn it a little more carefully."
            ).format(off=f"{math.degrees(off):.0f}", within=f"{math.degrees(within):.0f}"),
        )
    return fail("wrong", _("This is not the orientation asked for."))
