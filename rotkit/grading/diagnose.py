"""Name the mistake: compare a wrong rotation with the ones a student most likely computed.

Given the answer A and the expected rotation E (float64, already of the right shape and
finite) and, when the exercise has them, its ``factors`` (the elementary rotations in the
order performed, each ``(axis, angle)`` with axis ``"x"``, ``"y"``, ``"z"`` or a 3-vector),
the functions here build the plausible wrong answers and return the first that matches A
within ``atol`` (entries, absolute). The order of the candidates is the order of specificity:

1. the factors composed in the other order (``wrong_order``);
2. the transpose / conjugate, one factor or every factor with its angle negated (``inverse``);
3. angles in degrees fed to radian functions, each factor or all (``degrees``);
4. angles halved or doubled (``half_angle``: θ/2 belongs in a quaternion, not in R);
5. a factor about another coordinate axis (``wrong_axis``);
6. the Rodrigues formula or (11b') fed an axis that is not unit length (``not_unit``);
7. two mistakes at once: the other order and a sign error or degrees (``wrong_order``);

single mistakes before double ones, since the simpler explanation is the likelier (at 90°
different mistakes can give the same matrix). Then the structure of A (``reflection``,
``not_orthogonal``), then candidates built from the axis and angle of E alone (right angle
about another axis, degrees, half angle), and a "close, but rounded" hint. Messages describe
the mistake, never the expected answer.
"""

from __future__ import annotations

import contextlib
import contextvars
import functools
import inspect
from collections.abc import Iterator, Sequence

import numpy as np

import rotkit as rk
from rotkit._validate import TOL
from rotkit.elementary import AXIS_NAMES, axis_index
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.i18n import _, current

#: Entry-wise tolerance for "A is this matrix / quaternion".
ATOL = TOL
#: Tolerance on max |AᵀA − I| for "A is orthogonal", looser than ATOL for hand-rounded values.
ORTHO_TOL = 1e-5
#: A near miss within this tolerance gets the "keep all the digits" hint.
NEAR_TOL = 2e-3

_UNIT = np.eye(3)

#: What the helpers marked :func:`_remembered` computed, while :func:`remembering` holds, in
#: this thread (or task) only: None outside.
_REMEMBERED: contextvars.ContextVar[dict | None] = contextvars.ContextVar(
    "rotkit_diagnose_remembered", default=None
)


@contextlib.contextmanager
def remembering():
    """Within it, :func:`compose_factors`, :func:`factor_candidates` and
    :func:`generic_candidates` remember their results, for a caller that judges many answers
    to one draw (:func:`rotkit.grading.commitments.commit`: hundreds of candidates, each
    verdict rebuilding the same wrong rotations). The same values, each call its own copy of
    every array; keyed by every argument as given and by the language (the candidates word
    messages). A context variable: other threads never see it; a nested use shares the outer
    memory, which is dropped when the outer one ends."""
    if _REMEMBERED.get() is not None:
        yield
        return
    token = _REMEMBERED.set({})
    try:
        yield
    finally:
        _REMEMBERED.reset(token)


def _key(x):
    """A hashable stand-in for an argument: arrays by their bytes, sequences item by item."""
    if isinstance(x, np.ndarray):
        return ("array", x.dtype.str, x.shape, x.tobytes())
    if isinstance(x, (list, tuple)):
        return tuple(_key(v) for v in x)
    hash(x)  # anything else must be hashable as it is (TypeError: not remembered)
    return x


def _remembered(fn):
    """``fn`` (pure; an array, or a generator of ``(code, message, matrix)``) remembered
    while :func:`remembering` holds."""
    lazy = inspect.isgeneratorfunction(fn)

    @functools.wraps(fn)
    def remembered(*args, **kwargs):
        memory = _REMEMBERED.get()
        if memory is None:
            return fn(*args, **kwargs)
        try:
            key = (fn.__name__, _key(args), _key(tuple(sorted(kwargs.items()))), current())
        except TypeError:  # an argument that cannot be a key: computed afresh
            return fn(*args, **kwargs)
        if key not in memory:
            memory[key] = list(fn(*args, **kwargs)) if lazy else fn(*args, **kwargs)
        if lazy:
            return iter([(code, message, M.copy()) for code, message, M in memory[key]])
        return memory[key].copy()

    return remembered


def _nth_rotation(k: int) -> str:
    if k == 0:
        return _("the first rotation")
    if k == 1:
        return _("the second rotation")
    if k == 2:
        return _("the third rotation")
    if k == 3:
        return _("the fourth rotation")
    if k == 4:
        return _("the fifth rotation")
    return _("the {n}th rotation").format(n=k + 1)


def _named_by_axis(factors, k: int) -> bool:
    """Whether factor k is the only one about its coordinate axis (so named by it)."""
    axis = factors[k][0]
    return isinstance(axis, str) and sum(isinstance(a, str) and a == axis for a, _ in factors) == 1


def _factor_name(factors, k: int) -> str:
    if _named_by_axis(factors, k):
        return _("the rotation about {axis}").format(axis=factors[k][0])
    if len(factors) == 1:
        return _("the rotation")
    return _nth_rotation(k)


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]


def normalize_factors(factors) -> list[tuple[object, float]]:
    """Factors as ``(axis, angle)`` with axis a lower-case letter or a float64 3-vector."""
    out = []
    for axis, angle in factors:
        if isinstance(axis, str):
            out.append((AXIS_NAMES[axis_index(axis)], float(angle)))
        else:
            out.append((np.asarray(axis, dtype=np.float64).reshape(3), float(angle)))
    return out


def _raw_turn(axis, angle: float) -> np.ndarray:
    """Rodrigues (10) applied to the axis as given, unnormalised (what a student gets who
    forgets to normalise); a named axis is already unit."""
    if isinstance(axis, str):
        return rk.elementary.factor_rotation(axis, angle)
    w = np.asarray(axis, dtype=np.float64)
    return (1 - np.cos(angle)) * np.outer(w, w) + np.cos(angle) * _UNIT + np.sin(angle) * rk.skew(w)


@_remembered
def compose_factors(factors, frame: str = "fixed", *, raw: bool = False) -> np.ndarray:
    """R of the factors performed in order (:func:`rotkit.rotation_from_factors`);
    ``raw``: with each vector axis left unnormalised."""
    if raw:
        return rk.rotation_from_factors(factors, frame, turn=_raw_turn)
    return rk.rotation_from_factors(factors, frame)


def _order_message(frame: str) -> str:
    if frame == "body":
        return _(
            "The rotations are composed in the wrong order: about the body's own (moving) "
            "axes the first rotation stands on the left, R = R₁R₂⋯Rₙ (the reverse of fixed axes)."
        )
    return _(
        "The rotations are composed in the wrong order: about fixed axes the last rotation "
        "performed stands on the left, R = Rₙ⋯R₂R₁."
    )


def _inverse_message(rep: str) -> str:
    if rep == "quaternion":
        return _(
            "This is the conjugate of the right quaternion, i.e. the inverse rotation "
            "(the vector part has the wrong sign: active and passive confused?)."
        )
    return _(
        "This is the transpose of the right matrix, i.e. the inverse rotation "
        "(active and passive confused, or every angle's sign reversed)."
    )


def _which_angle(n: int, name: str | None = None) -> str:
    """ "The angle" (one factor), "Every angle", or "The angle of <name>"."""
    if name is not None:
        return _("The angle of {name}").format(name=name)
    return _("The angle") if n == 1 else _("Every angle")


def _degrees_message(which: str) -> str:
    return _(
        "{which} looks like degrees used as radians: NumPy's and SymPy's sin and cos take "
        "radians (90° is π/2; np.radians converts)."
    ).format(which=which)


def _half_message(rep: str, doubled: bool, which: str, symbol: str = "θ") -> str:
    if rep == "quaternion":
        if doubled:
            return _(
                "The full angle {theta} is used where the half angle belongs: "
                "λ0 = cos({theta}/2), λ = sin({theta}/2) n (eq. 11b')."
            ).format(theta=symbol)
        return _(
            "The angle is halved twice: λ0 = cos({theta}/2), λ = sin({theta}/2) n, not "
            "{theta}/4 (eq. 11b')."
        ).format(theta=symbol)
    if doubled:
        return _("{which} is doubled: twice the angle where the angle belongs.").format(which=which)
    return _(
        "{which} is halved: the half angle belongs in a quaternion, not in a rotation matrix."
    ).format(which=which)


@_remembered
def factor_candidates(
    factors, frame: str = "fixed", rep: str = "matrix", *, symbol: str = "θ"
) -> Iterator[tuple[str, str, np.ndarray]]:
    """The plausible wrong rotations (code, message, matrix), most specific first;
    ``symbol``: the letter the messages write the angle with (θ; ϑ in the quaternion
    chapter, as its lecture)."""
    n = len(factors)
    other = "body" if frame == "fixed" else "fixed"
    E = compose_factors(factors, frame)
    if n >= 2:
        yield "wrong_order", _order_message(frame), compose_factors(factors, other)
    yield "inverse", _inverse_message(rep), E.T
    if n >= 2:
        negated = [(a, -t) for a, t in factors]
        yield (
            "inverse",
            _(
                "Every angle has the wrong sign: by the right-hand rule, counter-clockwise seen "
                "from the tip of the axis is positive."
            ),
            compose_factors(negated, frame),
        )
        for k in range(n):
            one = list(factors)
            one[k] = (factors[k][0], -factors[k][1])
            name = _factor_name(factors, k)
            yield (
                "inverse",
                _(
                    "{name} has the wrong sign: check the signs of its sin terms with the "
                    "right-hand rule (counter-clockwise seen from the axis tip is positive)."
                ).format(name=_capital(name)),
                compose_factors(one, frame),
            )
    to_degrees = 180.0 / np.pi
    yield (
        "degrees",
        _degrees_message(_which_angle(n)),
        compose_factors([(a, t * to_degrees) for a, t in factors], frame),
    )
    if n >= 2:
        for k in range(n):
            one = list(factors)
            one[k] = (factors[k][0], factors[k][1] * to_degrees)
            name = _factor_name(factors, k)
            yield "degrees", _degrees_message(_which_angle(n, name)), compose_factors(one, frame)
    for scale, doubled in ((2.0, True), (0.5, False)):
        which = _which_angle(n)
        yield (
            "half_angle",
            _half_message(rep, doubled, which, symbol),
            compose_factors([(a, t * scale) for a, t in factors], frame),
        )
        if n >= 2 and rep == "matrix":
            for k in range(n):
                one = list(factors)
                one[k] = (factors[k][0], factors[k][1] * scale)
                which = _which_angle(n, _factor_name(factors, k))
                yield (
                    "half_angle",
                    _half_message(rep, doubled, which, symbol),
                    compose_factors(one, frame),
                )
    for k, (axis, angle) in enumerate(factors):
        if not isinstance(axis, str):
            continue
        for letter in "xyz":
            if letter == axis:
                continue
            one = list(factors)
            one[k] = (letter, angle)
            name = _factor_name(factors, k)
            yield (
                "wrong_axis",
                _("The rotation that should be about {axis} is about another axis.").format(
                    axis=axis
                )
                if n == 1 or _named_by_axis(factors, k)
                else _("{name} is about another axis than {axis}.").format(
                    name=_capital(name), axis=axis
                ),
                compose_factors(one, frame),
            )
    if rep == "matrix" and any(
        not isinstance(a, str) and abs(np.linalg.norm(a) - 1.0) > 1e-9 for a, _ in factors
    ):
        yield (
            "not_unit",
            _(
                "The axis is not a unit vector: normalise it (n = w / ‖w‖) before using it in "
                "the Rodrigues formula (10)."
            ),
            compose_factors(factors, frame, raw=True),
        )
    # two mistakes at once come after every single one (the simpler explanation wins)
    if n >= 2:
        for k in range(n):
            one = list(factors)
            one[k] = (factors[k][0], -factors[k][1])
            also = " " + _("Also, {name} has the wrong sign.").format(name=_factor_name(factors, k))
            yield "wrong_order", _order_message(frame) + also, compose_factors(one, other)
        yield (
            "wrong_order",
            _order_message(frame) + " " + _("Also, every angle has the wrong sign."),
            compose_factors([(a, -t) for a, t in factors], other),
        )
        yield (
            "wrong_order",
            _order_message(frame) + " " + _("Also, the angles look like degrees used as radians."),
            compose_factors([(a, t * to_degrees) for a, t in factors], other),
        )


def _close(a: np.ndarray, b: np.ndarray, atol: float) -> bool:
    return bool(np.all(np.abs(a - b) <= atol))


def is_rotation(A: np.ndarray) -> bool:
    return bool(np.abs(A.T @ A - _UNIT).max() <= ORTHO_TOL and np.linalg.det(A) > 0)


def structure(A: np.ndarray) -> Feedback | None:
    """``reflection`` or ``not_orthogonal`` for a 3×3 matrix that is not a rotation."""
    gram = A.T @ A
    if np.abs(gram - _UNIT).max() > ORTHO_TOL:
        norms = np.sqrt(np.diag(gram))
        if np.any(np.abs(norms - 1.0) > ORTHO_TOL):
            detail = _("its columns are not all unit vectors")
        else:
            detail = _("its columns are not perpendicular to each other")
        return fail(
            "not_orthogonal",
            _("This is not a rotation matrix: {detail} (a rotation has RᵀR = I).").format(
                detail=detail
            ),
        )
    if np.linalg.det(A) < 0:
        return fail(
            "reflection",
            _(
                "This matrix is orthogonal but its determinant is −1: a reflection, not a "
                "rotation (a sign error in one row or column, or a left-handed frame?)."
            ),
        )
    return None


@_remembered
def generic_candidates(
    E: np.ndarray, rep: str = "matrix", *, symbol: str = "θ"
) -> Iterator[tuple[str, str, np.ndarray]]:
    """Wrong rotations built from E alone (no factors): transpose, degrees, half angle
    (``symbol`` as for :func:`factor_candidates`)."""
    yield "inverse", _inverse_message(rep), E.T
    axis, angle = rk.axis_angle(E)
    angle = float(angle)
    if angle > ATOL:
        which = _which_angle(1)
        yield "degrees", _degrees_message(which), rk.rodrigues(axis, angle * 180 / np.pi)
        yield "half_angle", _half_message(rep, True, which, symbol), rk.rodrigues(axis, 2 * angle)
        yield "half_angle", _half_message(rep, False, which, symbol), rk.rodrigues(axis, angle / 2)


def _axis_angle_hint(A: np.ndarray, E: np.ndarray) -> Feedback | None:
    """Right angle but another axis, or right axis but another angle (A a rotation within
    ORTHO_TOL, which is looser than rotkit's own check: A is read as its nearest rotation)."""
    axis_a, angle_a = rk.axis_angle(rk.project_to_so3(A))
    axis_e, angle_e = rk.axis_angle(E)
    angle_a, angle_e = float(angle_a), float(angle_e)
    if angle_e < ATOL or angle_a < ATOL:
        return None
    if abs(angle_a - angle_e) <= ATOL:
        return fail("wrong_axis", _("The rotation angle is right, but the axis is not."))
    if abs(abs(float(np.dot(axis_a, axis_e))) - 1.0) <= 1e-9:
        return fail("wrong", _("The axis of rotation is right, but the angle is not."))
    return None


def near_miss() -> Feedback:
    return fail(
        "wrong",
        _(
            "Close, but not within the tolerance {tol}: keep all the digits (write "
            "np.sqrt(2)/2 or np.cos(np.pi/4), not 0.707)."
        ).format(tol=f"{ATOL:g}"),
    )


def _near(A, E) -> Feedback | None:
    return near_miss() if _close(A, E, NEAR_TOL) else None


def diagnose_matrix(
    A: np.ndarray,
    E: np.ndarray,
    factors: Sequence | None = None,
    frame: str = "fixed",
    *,
    atol: float = ATOL,
) -> Feedback:
    """The verdict on a 3×3 float answer A against the rotation E (see the module docstring)."""
    if _close(A, E, atol):
        return ok()
    candidates = []
    if factors:
        candidates.append(factor_candidates(normalize_factors(factors), frame))
    for source in candidates:
        for code, message, M in source:
            if _close(A, M, atol):
                return fail(code, message)
    near = _near(A, E)
    if near is not None:
        return near
    bad = structure(A)
    if bad is not None:
        return bad
    for code, message, M in generic_candidates(E):
        if _close(A, M, atol):
            return fail(code, message)
    hint = _axis_angle_hint(A, E)
    if hint is not None:
        return hint
    return fail("wrong", _("This is a rotation, but not the one asked for."))


def _qclose(q, e, atol) -> bool:
    return _close(q, e, atol) or _close(q, -e, atol)


def diagnose_quaternion(
    q: np.ndarray,
    e: np.ndarray,
    factors: Sequence | None = None,
    frame: str = "fixed",
    *,
    atol: float = ATOL,
    symbol: str = "θ",
) -> Feedback:
    """The verdict on a (4,) float answer q against the unit quaternion e (q ≡ −q);
    ``symbol``: the letter the messages write the angle with (θ; ϑ in the quaternion
    chapter)."""
    if _qclose(q, e, atol):
        return ok()
    if _qclose(q, np.roll(e, -1), atol):
        return fail(
            "scalar_last",
            _(
                "The quaternion is written scalar last (λ1, λ2, λ3, λ0), as SciPy does; this "
                "course puts the scalar first: (λ0, λ1, λ2, λ3) with λ0 = cos({theta}/2)."
            ).format(theta=symbol),
        )
    norm = float(np.linalg.norm(q))
    E = rk.quat_to_matrix(e)
    if abs(norm - 1.0) <= ATOL:
        A = rk.quat_to_matrix(q / norm)
        sources = []
        if factors:
            sources.append(
                factor_candidates(
                    normalize_factors(factors), frame, rep="quaternion", symbol=symbol
                )
            )
        sources.append(generic_candidates(E, rep="quaternion", symbol=symbol))
        for source in sources:
            for code, message, M in source:
                if _close(A, M, atol):
                    return fail(code, message)
    else:
        if norm > 1e-12 and _qclose(q / norm, e, atol):
            return fail(
                "not_unit",
                _(
                    "The direction is right but the norm is {norm}: a rotation quaternion has "
                    "λ0² + λ1² + λ2² + λ3² = 1 (eq. 11c). Normalise the axis before using it."
                ).format(norm=f"{norm:.4g}"),
            )
        if factors:
            for axis, angle in normalize_factors(factors):
                if isinstance(axis, str) or len(factors) != 1:
                    continue
                raw = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])
                if _qclose(q, raw, atol):
                    return fail(
                        "not_unit",
                        _(
                            "The axis is not a unit vector: normalise it (n = w / ‖w‖) before "
                            "λ = sin({theta}/2) n (eq. 11b')."
                        ).format(theta=symbol),
                    )
        return fail(
            "not_unit",
            _(
                "This quaternion has norm {norm}; a rotation quaternion has norm 1 (eq. 11c)."
            ).format(norm=f"{norm:.4g}"),
        )
    if _close(q, e, NEAR_TOL) or _close(q, -e, NEAR_TOL):
        return near_miss()
    hint = _axis_angle_hint(rk.quat_to_matrix(q / norm), E)
    if hint is not None:
        return hint
    return fail("wrong", _("This is a unit quaternion, but not of the rotation asked for."))


def _collisions(factors, frame, rep, separation) -> dict:
    """(i, j) → description, for the candidates i > j of :func:`factor_candidates` that give
    the same rotation with other messages, and (i, -1) for a candidate that is right."""
    factors = normalize_factors(factors)
    E = compose_factors(factors, frame)
    found_candidates = list(factor_candidates(factors, frame, rep))
    stack = np.array([candidate[2] for candidate in found_candidates])
    close = np.abs(stack[:, None] - stack[None, :]).max(axis=(2, 3)) <= separation
    right = np.abs(stack - E).max(axis=(1, 2)) <= separation
    found = {}
    for i, (code, message, _matrix) in enumerate(found_candidates):
        if right[i]:
            found[(i, -1)] = f"{code} ({message[:40]}…) gives the right rotation"
        for j in np.flatnonzero(close[i, :i]):
            code2, message2, _matrix2 = found_candidates[j]
            if message2 != message:
                found[(i, int(j))] = (
                    f"{code} ({message[:40]}…) looks like {code2} ({message2[:40]}…)"
                )
                break
    return found


def _structure(factors):
    """The axes and the pattern of equal and opposite angles: what identities depend on."""
    axes = tuple(a if isinstance(a, str) else tuple(np.round(a, 12)) for a, _ in factors)
    angles = [float(t) for _, t in factors]
    pattern = tuple(
        next(
            (
                (j, 1 if t * angles[j] > 0 else -1)
                for j in range(k)
                if abs(abs(t) - abs(angles[j])) < 1e-12
            ),
            (k, 1 if t >= 0 else -1),
        )
        for k, t in enumerate(angles)
    )
    return axes, pattern


@functools.lru_cache(maxsize=256)
def _identities(axes, pattern, frame, rep, separation) -> frozenset:
    """The collisions that hold for generic angles of this structure."""
    rng = np.random.default_rng(12345)
    generic = set()
    for _probe in range(2):
        angles = []
        for k, (j, sign) in enumerate(pattern):
            angles.append(sign * angles[j] if j < k else sign * float(rng.uniform(0.3, 2.5)))
        probe = [
            (a if isinstance(a, str) else np.array(a), t) for a, t in zip(axes, angles, strict=True)
        ]
        generic |= set(_collisions(probe, frame, rep, separation))
    return frozenset(generic)


def _identity_free(factors, frame: str, rep: str, separation: float):
    """The collisions of these factors, less those that hold for every angle on the same
    axes with the same ties between angles (e.g. the other order with every sign reversed
    *is* the inverse; for a conjugation R_z(φ) R_x(θ) R_z(−φ), the middle turn's sign
    reversed is too): those do not depend on the draw, and the first (simplest) name, the
    one the student is told, is right."""
    actual = _collisions(factors, frame, rep, separation)
    if not actual:
        return []
    generic = _identities(*_structure(normalize_factors(factors)), frame, rep, separation)
    return [text for key, text in actual.items() if key not in generic]


def ambiguous_mistakes(factors, frame: str, rep: str, separation: float) -> list[str]:
    """Why these factors make a poor exercise: the diagnosable mistakes (of
    :func:`factor_candidates`) that give the right rotation, or the same rotation as another
    mistake with another message (the first would hide the second), at these angles but not
    at every angle. Empty when every mistake stays distinct by more than ``separation``
    (entry-wise). For a quaternion exercise, also a rotation whose quaternion reads the same
    scalar-first and scalar-last, or equals its own conjugate."""
    found = _identity_free(factors, frame, rep, separation)
    if rep == "quaternion":
        q = rk.quat_from_matrix(compose_factors(normalize_factors(factors), frame))
        if np.max(np.abs(np.abs(np.roll(q, -1)) - np.abs(q))) < separation:
            found.append("scalar_last: the quaternion reads the same scalar first and last")
        conj = rk.quat_conjugate(q)
        if min(np.max(np.abs(conj - q)), np.max(np.abs(conj + q))) < separation:
            found.append("inverse: the conjugate is the same rotation")
    return found
