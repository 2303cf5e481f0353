"""Exercises of part 2, the quaternion assignment ``quaternions`` (solutions/quaternions/),
registered in the order of its notebooks: 01-quaternions (Hamilton's rules (11e), quaternion
of an axis/angle (11b'), axis and angle of a quaternion (11b)); 02-combined-rotations (the
Hamilton product (11g), Exercice 3.5, rotating a vector with Q {0, v} Q*, quaternion ↔
matrix, slerp); 03-cost-and-transforms (the computational effort, rotation about an axis off
the origin (13), T⁻¹, a chain of frames, screws, polar and axial vectors). Ids and total are
computed (:data:`IDS`, :data:`TOTAL_POINTS`).

Every exercise with numbers draws them per student (``draw``: whole degrees, not multiples of
45°, axes off the coordinate planes), keeps the lecture's numbers as ``params`` (the worked
example), reads as ``statement`` with the student's numbers, and says what it does not allow
(``tools``). A draw whose diagnosable mistakes would give the same answer is drawn again: the
generic check (:meth:`Exercise.ambiguities`) and, here, :func:`separated` over each
exercise's own list of mistakes (:func:`diagnosable`, also used by the tests). Messages never
contain the expected answer. Exercice 3.5 has its own parameters and axis here (it does not
follow Exercice 3.4 of the ``rotations`` catalog).
"""

from __future__ import annotations

import functools
import math
import random
import re
from math import pi

import numpy as np

import rotkit as rk
from rotkit.grading import registry, variants
from rotkit.grading.catalog._legacy import legacy_exercise as Exercise
from rotkit.grading.checks import ATOL
from rotkit.grading.coerce import Invalid, as_array
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.functions import FunctionSpec, unit
from rotkit.grading.i18n import N_, _
from rotkit.grading.tools import Tools, numpy_only

register = registry.registrar("quaternions")

#: Two diagnosable answers closer than this (entry-wise) are "the same" for a draw.
SEPARATION = 1e-3


# === shared helpers ============================================================================


def _deg(angle: float) -> str:
    return f"{round(math.degrees(angle))}°"


def _num(x: float, digits: int = 4) -> str:
    text = f"{float(x):.{digits}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _vec(v, digits: int = 4) -> str:
    return "(" + ",\\ ".join(_num(x, digits) for x in v) + ")"


def _bmatrix(M, digits: int = 4) -> str:
    rows = [" & ".join(_num(x, digits) for x in row) for row in np.asarray(M, dtype=float)]
    return r"\begin{bmatrix}" + r" \\ ".join(rows) + r"\end{bmatrix}"


def _tuple(a) -> tuple:
    """An array as nested tuples of floats (parameters stay plain data)."""
    a = np.asarray(a, dtype=float)
    if a.ndim == 0:
        return float(a)
    return tuple(_tuple(x) for x in a)


def _angle(rng: random.Random, low: int = 20, high: int = 160, *, signed: bool = True) -> float:
    return variants.radians(variants.angle_deg(rng, low, high, signed=signed))


def _offset(rng: random.Random, low: float = 0.3, high: float = 2.5) -> float:
    """A coordinate of a point or translation, one decimal, |x| in [low, high]."""
    return round(rng.choice((-1, 1)) * rng.uniform(low, high), 1)


def separated(answers, *, quaternion: bool = False, separation: float = SEPARATION) -> bool:
    """Whether these answers (the expected one first, then the diagnosable mistakes) are all
    different from each other (±q for quaternions): no two mistakes look alike."""
    arrays = [np.asarray(a, dtype=float) for a in answers]
    for a in range(len(arrays)):
        for b in range(a):
            x, y = arrays[a], arrays[b]
            if x.shape != y.shape:
                continue
            gaps = [np.max(np.abs(x - y))]
            if quaternion:
                gaps.append(np.max(np.abs(x + y)))
            if min(gaps) < separation:
                return False
    return True


def _drawn(exercise_id: str, make, *, quaternion: bool = False, key=None, tries: int = 200):
    """A draw function: ``make(rng)`` again until the exercise's diagnosable answers
    (:func:`diagnosable`, through ``key`` if they are not arrays) are :func:`separated`."""

    _SEPARATION[exercise_id] = (key, quaternion)

    def draw(rng: random.Random) -> dict:
        for _attempt in range(tries):
            params = make(rng)
            if distinguishable(exercise_id, params):
                return params
        raise RuntimeError(f"{exercise_id}: no separated variant in {tries} draws")

    return draw


#: exercise id → (key, quaternion): how its diagnosable answers are compared.
_SEPARATION: dict = {}


def distinguishable(exercise_id: str, params: dict) -> bool:
    """Whether the diagnosable mistakes of the exercise, for these parameters, all give
    different answers (and none the right one): :func:`separated` over :func:`diagnosable`."""
    key, quaternion = _SEPARATION.get(exercise_id, (None, False))
    answers = [a if key is None else key(a) for a, _ in diagnosable(exercise_id, params)]
    return separated(answers, quaternion=quaternion)


#: exercise id → params → [(answer, code)], the expected answer first (code "ok"), then the
#: diagnosable mistakes with the code each must get (tests check every one of them).
_DIAGNOSABLE: dict = {}


def diagnosable(exercise_id: str, params: dict) -> list:
    """[(answer, code)]: the expected answer (code "ok") and each diagnosable mistake of the
    exercise for these parameters, with the code the check gives it."""
    return _DIAGNOSABLE[exercise_id](params)


def _registered(exercise: Exercise, answers=None) -> Exercise:
    """Register ``exercise``; ``answers(params)`` lists its diagnosable answers."""
    if answers is not None:
        _DIAGNOSABLE[exercise.id] = lambda params: answers(**{**exercise.params, **params})
    register(exercise)
    return exercise


# --- what an exercise allows (tools rules) -------------------------------------------------------

#: Libraries that rotate for you, whatever the exercise (rotkit's own are named per exercise:
#: the notebooks' ``params``, ``check`` come from ``rotkit.grading`` and stay allowed).
_LIBRARIES = (
    "scipy.spatial.transform",
    "transforms3d",
    "pytransform3d",
    "sympy.algebras",
    "sympy.Quaternion",
    "quaternion",
    "pyquaternion",
    "spatialmath",
    "rotkit.sym",
    "rotkit.textbook",
    "rotkit.plot",
)


def _rk(*names: str) -> tuple[str, ...]:
    return tuple(f"rotkit.{name}" for name in names)


#: rotkit functions that turn a rotation from one form into another.
_CONVERTERS = _rk(
    "quat_from_axis_angle",
    "quat_to_axis_angle",
    "quat_to_matrix",
    "quat_from_matrix",
    "quat_rotate",
    "rodrigues",
    "axis_angle",
    "so3_exp",
    "so3_log",
    "euler_to_matrix",
    "matrix_to_euler",
    "rotation_from_factors",
    "compose",
    "rot_x",
    "rot_y",
    "rot_z",
)


def _not(*forbid: str, why: str, what: str = "") -> Tools:
    """The rule: ``why`` marked with ``N_`` (translated when it is shown)."""
    return Tools(tuple(dict.fromkeys(forbid + _LIBRARIES)), why, what=what)


def _not_converter(name: str, *forbid: str) -> Tools:
    return _not(
        *forbid,
        why=N_(
            "This conversion is the exercise: do it with the formula, not with {what} (or "
            "another converter, SciPy's Rotation, transforms3d, pytransform3d, SymPy's "
            "Quaternion)."
        ),
        what=name,
    )


def _q(axis, angle) -> np.ndarray:
    return rk.quat_from_axis_angle(axis, angle)


# === 01-quaternions ==========================================================================


def _unit(name: str) -> np.ndarray:
    return np.eye(4)["1ijk".index(name)]


#: "Parties imaginaires" (11e): the lecture's products (the worked example), scalar first.
UNIT_PRODUCTS = ("j·i", "i·k", "k·j·i", "(i + j)·(i − j)")
#: How the rows of a products answer are named in a diagnosis (the products are drawn).
PRODUCT_ROWS = (
    N_("the 1st product"),
    N_("the 2nd product"),
    N_("the 3rd product"),
    N_("the 4th product"),
)

_TERM = re.compile(r"([+−-]?)\s*([1ijk])")


def unit_product_factors(label: str) -> list[np.ndarray]:
    """The factors of a product such as ``"(i + j)·(i − j)"``, each a quaternion (4,),
    scalar first: ``[array([0, 1, 1, 0]), array([0, 1, -1, 0])]``."""
    factors = []
    for text in label.split("·"):
        q = np.zeros(4)
        for sign, name in _TERM.findall(text.strip().strip("()")):
            q += (-1.0 if sign in ("−", "-") else 1.0) * _unit(name)
        factors.append(q)
    return factors


def _fold(multiply, factors) -> np.ndarray:
    out = factors[0]
    for f in factors[1:]:
        out = multiply(out, f)
    return out


def _commuting_multiply(a, b) -> np.ndarray:
    """The product of a student who lets the units commute: ij = ji = k, jk = kj = i,
    ki = ik = j, squares −1."""
    out = np.zeros(4)
    for p in range(4):
        for q in range(4):
            c = a[p] * b[q]
            if not c:
                continue
            if p == 0 or q == 0:
                out[p + q] += c
            elif p == q:
                out[0] -= c
            else:
                out[6 - p - q] += c
    return out


def _products(products, multiply=rk.quat_multiply) -> np.ndarray:
    return np.array([_fold(multiply, unit_product_factors(label)) for label in products])


_COMMUTE = N_(
    "These are the products as if the units commuted: they do not, ij = k but ji = −k "
    "(11e, non-commutativity). Keep every factor in its place."
)


def _unit_product_mistakes(products):
    return [
        (_products(products, _commuting_multiply), "wrong", _COMMUTE),
        (_products(products, lambda a, b: rk.quat_multiply(b, a)), "wrong_order", _COMMUTE),
        (-_products(products), "wrong", N_("Every sign is wrong.")),
    ]


def _draw_unit_products(rng: random.Random) -> dict:
    units = "ijk"
    triples = [f"{a}·{b}·{c}" for a in units for b in units for c in units]
    triples.remove("i·j·k")  # printed in the notebook
    triples.remove("k·j·i")  # the lecture's worked example
    sums = []
    for a in units:
        for b in units:
            for c in units:
                for d in units:
                    if a != b and c != d:
                        for s in "+−":
                            for t in "+−":
                                sums.append(f"({a} {s} {b})·({c} {t} {d})")
    sums.remove("(i + j)·(i − j)")  # the lecture's worked example
    while True:
        chosen = rng.sample(triples, 2) + rng.sample(sums, 2)
        rows = _products(chosen)
        if len({tuple(r) for r in np.round(rows, 9)}) == 4:
            return {"products": tuple(chosen)}


def _unit_products_statement(products) -> str:
    latex = [p.replace("·", r" \cdot ").replace("−", "-") for p in products]
    items = "; ".join(f"{n + 1}. ${p}$" for n, p in enumerate(latex))
    return _("the products {items}, in this order, one row (λ0, λ1, λ2, λ3) each.").format(
        items=items
    )


_registered(
    Exercise(
        id="ex_unit_products",
        kind="vector",
        title=N_("Products of imaginary units (11e)"),
        params={"products": UNIT_PRODUCTS},
        expected=lambda products: _products(products),
        mistakes=_unit_product_mistakes,
        options={"rows": PRODUCT_ROWS},
        draw=_drawn("ex_unit_products", _draw_unit_products),
        statement=_unit_products_statement,
        tools=_not(
            *_rk("quat_multiply", "quat_conjugate", "quat_rotate"),
            why=N_(
                "These products are to be worked out from Hamilton's rules (11e), "
                "associativity and distributivity, by hand or with your own NumPy code: not "
                "with rk.quat_multiply, rotkit.sym's unit table or SymPy's Quaternion."
            ),
        ),
        points=1,
    ),
    lambda products: (
        [(_products(products), "ok")]
        + [(wrong, code) for wrong, code, _ in _unit_product_mistakes(products)]
    ),
)


# Quaternion of the rotation by θ about w (not unit): lecture 120° about (1, 1, 1).
def _draw_axis_angle(rng: random.Random) -> dict:
    while True:
        u = variants.unit_axis(rng)
        scale = rng.uniform(1.5, 3.0)
        w = tuple(round(scale * c, 1) for c in u)
        if min(abs(c) for c in w) >= 0.3 and abs(np.linalg.norm(w) - 1) > 0.3:
            return {"w": w, "theta": _angle(rng)}


def _axis_angle_answers(w, theta):
    n = np.asarray(w, dtype=float) / np.linalg.norm(w)
    right = _q(n, theta)
    return [
        (right, "ok"),
        (rk.quat_conjugate(right), "inverse"),
        (np.concatenate([[np.cos(theta)], np.sin(theta) * n]), "half_angle"),  # full angle
        (np.roll(right, -1), "scalar_last"),
        (np.concatenate([[np.cos(theta / 2)], np.sin(theta / 2) * np.asarray(w)]), "not_unit"),
        (_q(n, np.degrees(theta)), "degrees"),
    ]


_registered(
    Exercise(
        id="ex_quat_axis_angle",
        kind="quaternion",
        title=N_("Quaternion of the rotation by θ about w (11b')"),
        params={"w": (1.0, 1.0, 1.0), "theta": 2 * pi / 3},
        factors=lambda w, theta: [(np.array(w, dtype=float), theta)],
        expected=lambda w, theta: _q(w, theta),
        draw=_drawn("ex_quat_axis_angle", _draw_axis_angle, quaternion=True),
        statement=lambda w, theta: _(
            "the rotation by $\\vartheta = {theta}$ about the axis along $w = {w}$ (not of unit "
            "length). Give its quaternion, scalar first."
        ).format(theta=_deg(theta), w=_vec(w, 1)),
        tools=_not_converter("rk.quat_from_axis_angle", *_CONVERTERS),
        points=1,
    ),
    _axis_angle_answers,
)


# "Angle et quaternions" (11b): the axis and angle of a given quaternion with λ0 < 0.
def _draw_to_axis_angle(rng: random.Random) -> dict:
    n = variants.unit_axis(rng)
    theta = _angle(rng, 200, 340, signed=False)
    return {"q": _tuple(_q(n, theta))}


def _to_axis_angle_expected(q):
    q = np.asarray(q, dtype=float)
    return (q[1:] / np.linalg.norm(q[1:]), 2 * math.acos(q[0]))


def _to_axis_angle_answers(q):
    n, theta = _to_axis_angle_expected(q)

    return [
        ((n, theta), "ok"),
        ((n, theta / 2), "half_angle"),  # θ = arccos(λ0), the factor 2 forgotten
        ((n, np.degrees(theta)), "degrees"),
        ((n, 2 * pi - theta), "inverse"),  # the sign of λ0 ignored: 2 arccos |λ0|
    ]


def _axis_angle_key(answer):
    """An (axis, angle) answer as the rotation its numbers make (degrees read as radians)."""
    return rk.rodrigues(answer[0], answer[1])


_registered(
    Exercise(
        id="ex_quat_to_axis_angle",
        kind="axis_angle",
        title=N_("Axis and angle of the quaternion Q (11b)"),
        params={"q": (-(3**0.5) / 2, 0.0, 0.3, 0.4)},
        expected=_to_axis_angle_expected,
        draw=_drawn("ex_quat_to_axis_angle", _draw_to_axis_angle, key=_axis_angle_key),
        statement=lambda q: _(
            "the quaternion $Q = {q}$ (scalar first; to 4 decimals here, all its digits in "
            "`params`). Give its unit axis and its angle in radians."
        ).format(q=_vec(q)),
        tools=_not_converter("rk.quat_to_axis_angle", *_CONVERTERS),
        points=1,
    ),
    _to_axis_angle_answers,
)


# === 02-combined-rotations ===================================================================


# --- inputs of the write-your-own Hamilton product (11g) ---


@functools.cache
def _quat_cases() -> tuple:
    rng = np.random.default_rng(5)
    one, i, j, k = np.eye(4)
    out = [
        ("1·q", [one, rk.quat_from_axis_angle([1, 2, 3], 0.7)]),
        ("i·j", [i, j]),
        ("j·i", [j, i]),
        ("k·k", [k, k]),
        ("j·k", [j, k]),
    ]
    for n in range(5):
        q_m, q_l = rng.normal(size=(2, 4))
        out.append(
            (
                f"random unit quaternions {n + 1}",  # shown translated: shown_product_case
                [q_m / np.linalg.norm(q_m), q_l / np.linalg.norm(q_l)],
            )
        )
    q = rk.quat_from_axis_angle([0, 1, 1], 2.0)
    out.append(("q·q*", [q, rk.quat_conjugate(q)]))
    out.append(
        (
            N_("non-unit quaternions"),
            [np.array([1.0, 2.0, -1.0, 0.5]), np.array([0.3, 0.0, 4.0, -2.0])],
        )
    )
    return tuple((label, tuple(tuple(float(x) for x in a) for a in args)) for label, args in out)


def shown_product_case(label: str) -> str | None:
    """A case's label of the Hamilton product in the current language (None: the label is
    shown as it is or as the catalog translates it, ``1·q``, ``i·j``, "non-unit quaternions")."""
    head = "random unit quaternions "
    if label.startswith(head) and label[len(head) :].isdigit():
        return _("random unit quaternions {k}").format(k=label[len(head) :])
    return None


def quat_multiply_cases() -> list:
    """Inputs (q_m, q_l) for a student's Hamilton product (11g)."""
    return [(label, [list(a) for a in args]) for label, args in _quat_cases()]


def quat_multiply_fresh(rng: random.Random) -> list:
    """Two random unit quaternions."""
    return [unit([rng.gauss(0.0, 1.0) for _ in range(4)]) for _ in range(2)]


def _product_category(label, args) -> str:
    """Partial credit of the Hamilton product: the units' table (11e), quaternions of norm
    1, and quaternions of any norm (the product is bilinear: no normalising)."""
    if all(np.count_nonzero(np.asarray(a)) == 1 for a in args):
        return "units"
    if all(abs(np.linalg.norm(a) - 1.0) <= 1e-9 for a in args):
        return "unit quaternions"
    return "any norm"


#: Half for unit quaternions, a quarter for the units' table, a quarter for any norm.
PRODUCT_WEIGHTS = {
    "unit quaternions": (0.5, N_("unit quaternions")),
    "units": (0.25, N_("the products of 1, i, j, k (11e)")),
    "any norm": (0.25, N_("quaternions that are not of norm 1 (do not normalise)")),
}


def compare_quat_multiply(output, args, diagnose: bool = True) -> Feedback:
    q_m, q_l = args
    try:
        q = as_array(output, (4,), _("the product"))
    except Invalid as invalid:
        return fail(invalid.code, invalid.message[0].upper() + invalid.message[1:] + ".")
    e = rk.quat_multiply(q_m, q_l)
    if np.all(np.abs(q - e) <= ATOL):
        return ok(_("Correct."))
    if np.all(np.abs(q - rk.quat_multiply(q_l, q_m)) <= ATOL):
        return fail(
            "wrong_order",
            _("This is Q_L Q_M, not Q_M Q_L: the cross product μ × λ has the wrong sign (11g)."),
        )
    if np.all(np.abs(q - rk.quat_conjugate(e)) <= ATOL):
        return fail("inverse", _("This is the conjugate of the product."))
    if np.all(np.abs(q + e) <= ATOL):
        return fail("wrong", _("This is −(Q_M Q_L): as a rotation the same, as a product wrong."))
    return fail("wrong", _("This is not the Hamilton product Q_M Q_L (11g)."))


# The student's own Hamilton product.
register(
    Exercise(
        id="ex_quat_multiply",
        kind="function",
        title=N_("Your Hamilton product (11g): quat_multiply(q_m, q_l) → Q_M Q_L"),
        function=FunctionSpec(
            reference="quat_multiply",
            cases=quat_multiply_cases,
            compare=compare_quat_multiply,
            fresh=quat_multiply_fresh,
            signature="def quat_multiply(q_m, q_l)",
            category=_product_category,
            weights=PRODUCT_WEIGHTS,
            shown=shown_product_case,
        ),
        tools=numpy_only(N_("the Hamilton product (11g)")),
        points=2,
    )
)


# Exercice 3.5: Exercice 3.4 with quaternions, about w = (cos φ, sin φ, 0):
# Q = Q_z(φ) Q_x(θ) Q_z(−φ) (its own parameters and axis, see the module docstring).
EX3_5_PARAMS = {"phi": pi / 4, "theta": pi / 3}


def ex3_5_axis(phi) -> np.ndarray:
    """The axis of Exercice 3.5 in this course: w = (cos φ, sin φ, 0) = R_z(φ) x̂."""
    return np.array([math.cos(phi), math.sin(phi), 0.0])


def _ex3_5_answers(phi, theta):
    qz, qx, qz_back = _q([0, 0, 1], phi), _q([1, 0, 0], theta), _q([0, 0, 1], -phi)
    m = rk.quat_multiply
    right = m(qz, m(qx, qz_back))
    full = [
        np.array([math.cos(a), *(math.sin(a) * np.asarray(e))])
        for e, a in (([0, 0, 1], phi), ([1, 0, 0], theta), ([0, 0, 1], -phi))
    ]
    return [
        (right, "ok"),
        (m(qz_back, m(qx, qz)), "wrong_order"),
        (rk.quat_conjugate(right), "inverse"),
        (m(full[0], m(full[1], full[2])), "half_angle"),  # full angles in (11b')
        (np.roll(right, -1), "scalar_last"),
    ]


_EX3_5_MISTAKES = {
    "wrong_order": N_(
        "This is Q_z(−φ) Q_x(θ) Q_z(φ), the factors in the other order: it turns about "
        "(cos φ, −sin φ, 0), not about w (erratum 3). The rightmost factor acts first."
    ),
    "half_angle": N_(
        "Each elementary quaternion has the full angle: (11b') takes the half angle, "
        "{cos(θ/2), sin(θ/2) n}."
    ),
}


# No ``factors``: in A R_x(θ) Aᵀ the generic mistakes coincide for every angle (the sign of
# the middle factor is the conjugate; the other order is both signs of φ flipped), so this
# exercise names its own (``mistakes``) and the generic check names the conjugate.
_registered(
    Exercise(
        id="ex3_5",
        kind="quaternion",
        title=N_("Exercice 3.5: Exercice 3.4 with quaternions"),
        params=EX3_5_PARAMS,
        expected=lambda phi, theta: _q(ex3_5_axis(phi), theta),
        mistakes=lambda phi, theta: [
            (a, code, _EX3_5_MISTAKES[code])
            for a, code in _ex3_5_answers(phi, theta)
            if code in _EX3_5_MISTAKES
        ],
        draw=_drawn(
            "ex3_5",
            lambda rng: {"phi": _angle(rng, 20, 160), "theta": _angle(rng, 20, 160)},
            quaternion=True,
        ),
        statement=lambda phi, theta: _(
            "$\\varphi = {phi}$, $\\vartheta = {theta}$: the rotation by "
            "$\\vartheta$ about $w = (\\cos\\varphi, \\sin\\varphi, 0)$, as the product "
            "$Q_z(\\varphi)\\,Q_x(\\vartheta)\\,Q_z(-\\varphi)$ of three elementary quaternions."
        ).format(phi=_deg(phi), theta=_deg(theta)),
        tools=_not(
            *_rk(
                "quat_from_axis_angle",
                "quat_from_matrix",
                "rodrigues",
                "axis_angle",
                "so3_exp",
                "rotation_from_factors",
                "compose",
                "rot_x",
                "rot_y",
                "rot_z",
                "quat_to_matrix",
            ),
            why=N_(
                "Exercice 3.5 asks for a product of elementary quaternions, each written from "
                "(11b') by you: not rk.quat_from_axis_angle or a matrix converted "
                "(rk.quat_multiply or your own product may multiply them)."
            ),
        ),
        points=2,
    ),
    _ex3_5_answers,
)


# Rotating a vector with a quaternion: {0, v'} = Q {0, v} Q* (two products (11g)).
def _draw_rotate(rng: random.Random) -> dict:
    q = _q(variants.unit_axis(rng), _angle(rng, 20, 160, signed=False))
    v = tuple(float(rng.choice((-1, 1)) * rng.randint(1, 4)) for _ in range(3))
    return {"q": _tuple(q), "v": v}


def _sandwich(a, v, b) -> np.ndarray:
    return rk.quat_multiply(rk.quat_multiply(a, np.concatenate([[0.0], v])), b)[1:]


def _rotate_answers(q, v):
    q, v = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
    qc = rk.quat_conjugate(q)
    last = np.roll(q, 1)  # the given numbers read scalar last
    return [
        (_sandwich(q, v, qc), "ok"),
        (_sandwich(qc, v, q), "inverse"),
        (_sandwich(q, v, q), "wrong"),
        (_sandwich(last, v, rk.quat_conjugate(last)), "scalar_last"),
    ]


_ROTATE_MISTAKES = {
    "inverse": N_(
        "This is Q* {0, v} Q, the rotation by −θ: the conjugate goes on the right, "
        "v' = Q {0, v} Q*."
    ),
    "wrong": N_("The second factor is Q again: it must be the conjugate Q* = {λ0, −λ}."),
    "scalar_last": N_("This reads the given Q scalar last: its first number is λ0 (scalar first)."),
}

_registered(
    Exercise(
        id="ex_quat_rotate_vector",
        kind="vector",
        title=N_("The vector Q {0, v} Q* (two products (11g))"),
        params={"q": _tuple(_q([1, 1, 1], 2 * pi / 3)), "v": (1.0, 2.0, 3.0)},
        expected=lambda q, v: _rotate_answers(q, v)[0][0],
        mistakes=lambda q, v: [
            (a, code, _ROTATE_MISTAKES[code]) for a, code in _rotate_answers(q, v)[1:]
        ],
        draw=_drawn("ex_quat_rotate_vector", _draw_rotate),
        statement=lambda q, v: _(
            "$Q = {q}$ (scalar first; all digits in `params`) and $v = {v}$. Give the rotated "
            "vector $v'$ of $\\{{0, v'\\}} = Q\\,\\{{0, v\\}}\\,Q^*$ (3 numbers)."
        ).format(q=_vec(q), v=_vec(v, 1)),
        tools=_not(
            *_rk(
                "quat_rotate",
                "quat_to_matrix",
                "quat_to_axis_angle",
                "rodrigues",
                "axis_angle",
                "so3_exp",
            ),
            why=N_(
                "This exercise is the two products Q {0, v} Q* (11g): rk.quat_multiply, "
                "rk.quat_conjugate or your own product, not rk.quat_rotate or a matrix."
            ),
        ),
        points=1,
    ),
    _rotate_answers,
)


# "Passage entre quaternions et matrice des cosinus directeurs", on Exercice 3.2's rotations.
EX3_2_PARAMS = {"alpha": pi / 2, "beta": pi / 2}


def _q2m_quaternion(alpha, beta) -> tuple:
    return _tuple(rk.quat_from_matrix(rk.rot_y(beta) @ rk.rot_z(alpha)))


_DIAGONAL = N_("The diagonal is off by one: it is 2(λ0² + λ1²) − 1, not 2(λ0² + λ1²).")
_Q_SCALAR_LAST = N_(
    "This is the matrix of the given numbers read scalar last (λ1, λ2, λ3, λ0): the course "
    "writes Q scalar first, λ0 = cos(θ/2) is the first number."
)


_OTHER_ORDER = N_(
    "This is the matrix of the two rotations in the other order (the rightmost factor acts "
    "first): convert the given numbers instead."
)

# No ``factors`` for the exercises on Exercice 3.2's rotations: with two factors the generic
# "other order and every angle negated" is the transpose for every angle, and at 180° the
# conjugate is the same rotation; each exercise names its mistakes itself.


def _q2m_mistakes(alpha, beta, q):
    R = rk.quat_to_matrix(q)
    return [
        (rk.rot_z(alpha) @ rk.rot_y(beta), "wrong_order", _OTHER_ORDER),
        (R + np.eye(3), "wrong", _DIAGONAL),
        (rk.quat_to_matrix(np.roll(np.asarray(q, dtype=float), 1)), "scalar_last", _Q_SCALAR_LAST),
    ]


def _q2m_answers(alpha, beta, q):
    R = rk.quat_to_matrix(q)
    return [(R, "ok"), (R.T, "inverse")] + [(w, c) for w, c, _ in _q2m_mistakes(alpha, beta, q)]


def _draw_q2m(rng: random.Random) -> dict:
    alpha, beta = _angle(rng), _angle(rng)
    return {"alpha": alpha, "beta": beta, "q": _q2m_quaternion(alpha, beta)}


# The quaternion of Exercice 3.2 a) (α about z, then β about y, fixed axes) → R.
_registered(
    Exercise(
        id="ex_quat_to_matrix_3_2a",
        kind="matrix",
        title=N_("Quaternion → matrix on Exercice 3.2 a)"),
        params={**EX3_2_PARAMS, "q": _q2m_quaternion(pi / 2, pi / 2)},
        expected=lambda alpha, beta, q: rk.quat_to_matrix(q),
        mistakes=_q2m_mistakes,
        draw=_drawn("ex_quat_to_matrix_3_2a", _draw_q2m),
        statement=lambda alpha, beta, q: _(
            "$Q_a = {q}$ (scalar first; all digits in `params`), the quaternion of "
            "Exercice 3.2 a) with your angles ({alpha} about $z$, then {beta} "
            "about $y$, fixed axes). Give its rotation matrix from the slide's formula."
        ).format(q=_vec(q), alpha=_deg(alpha), beta=_deg(beta)),
        tools=_not_converter("rk.quat_to_matrix", *_CONVERTERS),
        points=1,
    ),
    _q2m_answers,
)


def _m2q_matrix(alpha, beta) -> tuple:
    return _tuple(rk.rot_z(beta) @ rk.rot_y(alpha))


def _m2q_answers(alpha, beta, R):
    q = rk.quat_from_matrix(np.asarray(R))
    q_a = rk.quat_from_matrix(rk.rot_y(alpha) @ rk.rot_z(beta))
    return [
        (q, "ok"),
        (np.roll(q, -1), "scalar_last"),
        (rk.quat_conjugate(q), "inverse"),
        (q_a, "wrong_order"),
    ]


def _draw_m2q(rng: random.Random) -> dict:
    alpha, beta = _angle(rng), _angle(rng)
    return {"alpha": alpha, "beta": beta, "R": _m2q_matrix(alpha, beta)}


# The matrix of Exercice 3.2 b) (α about y, then β about z, fixed axes) → quaternion.
_registered(
    Exercise(
        id="ex_matrix_to_quat_3_2b",
        kind="quaternion",
        title=N_("Matrix → quaternion on Exercice 3.2 b)"),
        params={**EX3_2_PARAMS, "R": _m2q_matrix(pi / 2, pi / 2)},
        expected=lambda alpha, beta, R: rk.quat_from_matrix(np.asarray(R)),
        mistakes=lambda alpha, beta, R: [
            (rk.quat_from_matrix(rk.rot_y(alpha) @ rk.rot_z(beta)), "wrong_order", _OTHER_ORDER)
        ],
        draw=_drawn("ex_matrix_to_quat_3_2b", _draw_m2q, quaternion=True),
        statement=lambda alpha, beta, R: _(
            "the matrix of Exercice 3.2 b) with your angles ({alpha} about $y$, then "
            "{beta} about $z$, fixed axes), $R_b = {R}$ (all digits in "
            "`params`). Give its quaternion, scalar first."
        ).format(alpha=_deg(alpha), beta=_deg(beta), R=_bmatrix(R)),
        tools=_not_converter("rk.quat_from_matrix", *_CONVERTERS),
        points=1,
    ),
    _m2q_answers,
)


def half_turn_matrix(axis) -> np.ndarray:
    """The half turn about ``axis``, R = 2 n nᵀ − I: exactly symmetric, so that the slide's
    differences r32 − r23, … are exactly 0, as on paper."""
    n = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return 2.0 * np.outer(n, n) - np.eye(3)


#: The lecture's half turn: 180° about x, then −90° about z (fixed axes), R_z(−90°) R_x(180°),
#: the half turn about (1, −1, 0)/√2.
HALF_TURN_AXIS = (2**-0.5, -(2**-0.5), 0.0)


_SGN = N_(
    "This is what the slide's sgn formula gives at θ = 180°: λ0 = 0 and the differences "
    "r32 − r23, r13 − r31, r21 − r12 are all 0, so their signs carry no information (erratum "
    "6). Take the largest of λ0², λ1², λ2², λ3² from the diagonal first, then the others "
    "from the off-diagonal sums."
)


def _sgn_candidates(axis, R):
    R = np.asarray(R, dtype=float)
    magnitudes = np.abs(rk.quat_from_matrix(R))
    return [
        (rk.textbook.quat_from_matrix_sgn(R), "not_unit", _SGN),
        (magnitudes, "wrong_axis", _SGN),  # sgn(0) read as +1
    ]


def _half_turn_answers(axis, R):
    q = rk.quat_from_matrix(np.asarray(R, dtype=float))
    return [(q, "ok"), (np.roll(q, -1), "scalar_last")] + [
        (w, c) for w, c, _ in _sgn_candidates(axis, R)
    ]


def _draw_half_turn(rng: random.Random) -> dict:
    axis = variants.unit_axis(rng)
    return {"axis": axis, "R": _tuple(half_turn_matrix(axis))}


# A half turn (θ = 180°) given by its matrix: the slide's sgn formula has nothing to go on.
_registered(
    Exercise(
        id="ex_matrix_to_quat_half_turn",
        kind="quaternion",
        generic=False,
        title=N_("Matrix → quaternion of a half turn (θ = 180°)"),
        params={"axis": HALF_TURN_AXIS, "R": _tuple(half_turn_matrix(HALF_TURN_AXIS))},
        expected=lambda axis, R: rk.quat_from_matrix(np.asarray(R, dtype=float)),
        mistakes=_sgn_candidates,
        draw=_drawn("ex_matrix_to_quat_half_turn", _draw_half_turn, quaternion=True),
        statement=lambda axis, R: _(
            "$R_h = {R}$ (all digits in `params`), a half turn ($\\vartheta = 180°$). "
            "Give its quaternion, scalar first."
        ).format(R=_bmatrix(R)),
        tools=_not_converter("rk.quat_from_matrix", *_CONVERTERS),
        points=1,
    ),
    _half_turn_answers,
)


# Beyond the slides: slerp from Q0 to Q1 at t, along the shorter arc (Q0·Q1 < 0 on purpose).
def _slerp(q0, q1, t, shorter=True) -> np.ndarray:
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    if shorter and q0 @ q1 < 0:
        q1 = -q1
    omega = math.acos(max(-1.0, min(1.0, float(q0 @ q1))))
    return (math.sin((1 - t) * omega) * q0 + math.sin(t * omega) * q1) / math.sin(omega)


def _slerp_answers(q0, q1, t):
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    near = -q1 if q0 @ q1 < 0 else q1
    lerp = (1 - t) * q0 + t * near
    return [
        (_slerp(q0, q1, t), "ok"),
        (_slerp(q0, q1, t, shorter=False), "wrong"),
        (_slerp(q0, q1, 1 - t), "wrong_order"),
        (lerp / np.linalg.norm(lerp), "wrong"),
        (lerp, "not_unit"),
    ]


_SLERP_MISTAKES = [
    N_("This is the longer arc: Q0·Q1 < 0, so go to −Q1 (the same rotation as Q1) instead."),
    N_("This is t and 1 − t swapped: at t = 0 the path starts at Q0."),
    N_(
        "This is the normalised linear interpolation (nlerp): it follows the same arc but not "
        "at constant speed; slerp weighs with sin((1 − t)Ω)/sin Ω and sin(tΩ)/sin Ω."
    ),
    N_("This is the linear interpolation (1 − t)Q0 + tQ1, not normalised and not slerp."),
]


def _draw_slerp(rng: random.Random) -> dict:
    while True:
        q0 = _q(variants.unit_axis(rng), _angle(rng, 20, 160, signed=False))
        q1 = _q(variants.unit_axis(rng), _angle(rng, 20, 160, signed=False))
        if q0 @ q1 > 0:
            q1 = -q1
        between = 2 * math.degrees(math.acos(min(1.0, abs(float(q0 @ q1)))))
        if 40 <= between <= 150:
            k = rng.choice([k for k in range(3, 18) if k != 10])
            return {"q0": _tuple(q0), "q1": _tuple(q1), "t": k / 20}


_registered(
    Exercise(
        id="ex_slerp",
        kind="quaternion",
        title=N_("slerp(Q0, Q1, t) along the shorter arc"),
        params={
            "q0": (1.0, 0.0, 0.0, 0.0),
            "q1": _tuple(-_q([1, 1, 1], 2 * pi / 3)),
            "t": 0.25,
        },
        expected=lambda q0, q1, t: _slerp(q0, q1, t),
        mistakes=lambda q0, q1, t: [
            (a, code, message)
            for (a, code), message in zip(
                _slerp_answers(q0, q1, t)[1:], _SLERP_MISTAKES, strict=True
            )
        ],
        draw=_drawn("ex_slerp", _draw_slerp, quaternion=True),
        statement=lambda q0, q1, t: _(
            "$Q_0 = {q0}$, $Q_1 = {q1}$ (scalar first; all digits in `params`), "
            "$t = {t}$. Give the orientation slerp$(Q_0, Q_1, t)$ on the **shorter** "
            "arc, as a unit quaternion."
        ).format(q0=_vec(q0), q1=_vec(q1), t=_num(t, 2)),
        tools=_not(
            *_rk("slerp"),
            why=N_(
                "This exercise is the slerp formula, written by you with NumPy: not rk.slerp, "
                "SciPy's Slerp or another library's interpolation."
            ),
        ),
        points=1,
    ),
    _slerp_answers,
)


# === 03-cost-and-transforms ==================================================================


def _counted(name: str) -> tuple[int, int]:
    """(multiplications, additions) counted by rotkit.sym.counts from the expressions themselves
    (imported on first use: a self-check stays fast to import)."""
    from rotkit import sym

    count = getattr(sym, name)()
    return (count.mul, count.add)


_COUNT_RULE = _not(
    why=N_(
        "Count the operations yourself: rotkit.sym's counts (rs.count_ops, rs.cost_…) do it "
        "for you."
    ),
)


def _chain_counts(name: str, k: int):
    mul, add = _counted(name)
    return ((k - 1) * mul, (k - 1) * add)


#: The messages of the counts of a chain of k products, by what is composed.
_CHAIN_MESSAGES = {
    "matrices": (
        N_("That is k products; composing k matrices takes k − 1."),
        N_("That is one product of two matrices; there are k − 1."),
    ),
    "quaternions": (
        N_("That is k products; composing k quaternions takes k − 1."),
        N_("That is one product of two quaternions; there are k − 1."),
    ),
}


def _chain_mistakes(name: str, what: str):
    k_products, one_product = _CHAIN_MESSAGES[what]

    def mistakes(k):
        mul, add = _counted(name)
        out = [
            ((k * mul, k * add), "wrong", k_products),
            (
                ((k - 1) * add, (k - 1) * mul),
                "wrong",
                N_("Multiplications and additions are swapped."),
            ),
        ]
        if k > 2:
            out.append(((mul, add), "wrong", one_product))
        return out

    return mistakes


def _chain_answers(name: str, what: str):
    mistakes = _chain_mistakes(name, what)
    one_product = _CHAIN_MESSAGES[what][1]
    # one product of two is the slide's table, the lecture's answer: told ``other_variant``
    return lambda k: (
        [(_chain_counts(name, k), "ok")]
        + [(w, "other_variant" if m == one_product else c) for w, c, m in mistakes(k)]
    )


def _chain_statement(written: str):
    """The statement; ``written`` (how the rotations are given) marked with ``N_``."""
    return lambda k: _(
        "composing $k = {k}$ rotations given as {written}, multiplied two at a time "
        "with general entries (no zeros, no symmetry used): (multiplications, additions); a "
        "subtraction counts as an addition."
    ).format(k=k, written=_(written))


# "Effort de calcul": composing k rotations, as matrices and as quaternions (k drawn).
for _id, _name, _what, _written, _title in (
    (
        "ex_ops_matrix",
        "cost_matrix_composition",
        "matrices",
        N_("3×3 matrices, $R_k \\cdots R_2 R_1$"),
        N_("Composing k rotations as matrices: (multiplications, additions)"),
    ),
    (
        "ex_ops_quaternion",
        "cost_quaternion_composition",
        "quaternions",
        N_("quaternions, $Q_k \\cdots Q_2 Q_1$ written out from (11g)"),
        N_("Composing k rotations as quaternions: (multiplications, additions)"),
    ),
):
    _registered(
        Exercise(
            id=_id,
            kind="vector",
            title=_title,
            params={"k": 2},
            expected=functools.partial(lambda name, k: _chain_counts(name, k), _name),
            mistakes=_chain_mistakes(_name, _what),
            draw=_drawn(_id, lambda rng: {"k": rng.randint(3, 9)}),
            statement=_chain_statement(_written),
            tools=_COUNT_RULE,
            points=1,
        ),
        _chain_answers(_name, _what),
    )


def _rotate_counts(m):
    mul, add = _counted("cost_matrix_rotate_vector")
    return (m * mul, m * add)


def _rotate_count_mistakes(m):
    out = [
        (
            (9 * m, 9 * m),
            "wrong",
            N_("Each entry of R v sums 3 products: that is 2 additions, not 3."),
        ),
        ((6 * m, 9 * m), "wrong", N_("Multiplications and additions are swapped.")),
        (
            (27 * m, 18 * m),
            "wrong",
            N_("That is a matrix times a matrix, not a matrix times a vector."),
        ),
        ((3 * m, 2 * m), "wrong", N_("That is one entry of R v per vector; there are three.")),
    ]
    if m > 1:
        out.append(((9, 6), "wrong", N_("That is one vector; there are m.")))
    return out


# "Effort de calcul": rotating m vectors with a matrix, v' = R v (m drawn).
_registered(
    Exercise(
        id="ex_ops_rotate_vector",
        kind="vector",
        title=N_("Rotating m vectors with a matrix, R v: (multiplications, additions)"),
        params={"m": 1},
        expected=_rotate_counts,
        mistakes=_rotate_count_mistakes,
        draw=_drawn("ex_ops_rotate_vector", lambda rng: {"m": rng.randint(2, 12)}),
        statement=lambda m: _(
            "rotating $m = {m}$ vectors with one 3×3 matrix, $v' = R\\,v$ for each (general "
            "entries): (multiplications, additions) in all."
        ).format(m=m),
        tools=_COUNT_RULE,
        points=1,
    ),
    lambda m: (
        [(_rotate_counts(m), "ok")]
        + [(w, "other_variant" if w == (9, 6) else c) for w, c, _ in _rotate_count_mistakes(m)]
    ),
)


def _translation(p) -> np.ndarray:
    return rk.homogeneous(np.eye(3), p)


def _random_transform(rng: random.Random) -> np.ndarray:
    R = rk.rodrigues(variants.unit_axis(rng), _angle(rng, 20, 160, signed=False))
    return rk.homogeneous(R, [_offset(rng) for _ in range(3)])


_DEFAULT_T = _tuple(rk.homogeneous(rk.rodrigues([1, 1, 1], 2 * pi / 3), [1.0, 0.0, 0.5]))

_INVERSE_MISTAKES = {
    "t": N_("The translation of T⁻¹ is −Rᵀt, not −t: undo the rotation of t as well."),
    "plus": N_("The translation of T⁻¹ is −Rᵀt: the sign is wrong."),
    "R": N_("The rotation part of T⁻¹ is Rᵀ (R⁻¹ = Rᵀ), not R."),
}


def _inverse_parts(T):
    T = np.asarray(T, dtype=float)
    R, t = T[:3, :3], T[:3, 3]
    H = rk.homogeneous
    return {"ok": H(R.T, -R.T @ t), "t": H(R.T, -t), "plus": H(R.T, R.T @ t), "R": H(R, -R.T @ t)}


# T⁻¹ of a homogeneous transform (12), by blocks: [Rᵀ, −Rᵀt; 0, 1].
_registered(
    Exercise(
        id="ex_transform_inverse",
        kind="transform",
        title=N_("The inverse T⁻¹ of a homogeneous transform (12)"),
        params={"T": _DEFAULT_T},
        expected=lambda T: _inverse_parts(T)["ok"],
        mistakes=lambda T: [
            (_inverse_parts(T)[key], "wrong", message) for key, message in _INVERSE_MISTAKES.items()
        ],
        draw=_drawn("ex_transform_inverse", lambda rng: {"T": _tuple(_random_transform(rng))}),
        statement=lambda T: _(
            "$T = {T}$ (all digits in `params`). Give $T^{{-1}}$ by blocks, from $R$ and $t$."
        ).format(T=_bmatrix(T)),
        tools=_not(
            "numpy.linalg.inv",
            "numpy.linalg.pinv",
            "numpy.linalg.solve",
            "numpy.linalg.lstsq",
            "numpy.linalg.tensorinv",
            "scipy.linalg",
            why=N_(
                "T⁻¹ is to be written by blocks from R and t (R⁻¹ = Rᵀ): not with "
                "np.linalg.inv or another solver."
            ),
        ),
        points=1,
    ),
    lambda T: (
        [(_inverse_parts(T)["ok"], "ok"), (np.asarray(T, dtype=float), "inverse")]
        + [(_inverse_parts(T)[key], "wrong") for key in _INVERSE_MISTAKES]
    ),
)


_CHAIN_COMPOSED = N_(
    "This is ⁰T₁ ⁰T₂, the two poses composed; ¹T₂ relates them: ⁰T₂ = ⁰T₁ ¹T₂, so "
    "¹T₂ = (⁰T₁)⁻¹ ⁰T₂."
)


def _chain_parts(T01, T02):
    A, B = np.asarray(T01, dtype=float), np.asarray(T02, dtype=float)
    inv = np.linalg.inv
    return {
        "ok": inv(A) @ B,
        "order": B @ inv(A),
        "inverse": inv(B) @ A,
        "composed": A @ B,
        "no_inverse": B,
    }


# A chain of three frames {0}, {1}, {2}: ¹T₂ from the poses ⁰T₁ and ⁰T₂.
_registered(
    Exercise(
        id="ex_transform_chain",
        kind="transform",
        title=N_("A chain of three frames: ¹T₂ from ⁰T₁ and ⁰T₂"),
        params={
            "T01": _tuple(rk.homogeneous(rk.rot_z(pi / 2), [1.0, 0.0, 0.0])),
            "T02": _tuple(rk.homogeneous(rk.rot_x(pi / 2), [1.0, 2.0, 0.0])),
        },
        expected=lambda T01, T02: _chain_parts(T01, T02)["ok"],
        # in the order performed, so that the reversed product is ⁰T₂ (⁰T₁)⁻¹
        factors=lambda T01, T02: [np.asarray(T02, dtype=float), np.linalg.inv(T01)],
        mistakes=lambda T01, T02: [
            (_chain_parts(T01, T02)["composed"], "wrong", _CHAIN_COMPOSED),
            (
                _chain_parts(T01, T02)["no_inverse"],
                "wrong",
                N_(
                    "This is ⁰T₂ itself, the pose of {2} in {0}; ¹T₂ = (⁰T₁)⁻¹ ⁰T₂ is its pose "
                    "in {1}."
                ),
            ),
        ],
        draw=_drawn(
            "ex_transform_chain",
            lambda rng: {
                "T01": _tuple(_random_transform(rng)),
                "T02": _tuple(_random_transform(rng)),
            },
        ),
        statement=lambda T01, T02: _(
            "the pose of frame {{1}} in {{0}}, ${{}}^0T_1 = {T01}$, and of frame {{2}} "
            "in {{0}}, ${{}}^0T_2 = {T02}$ (all digits in `params`). Give "
            "${{}}^1T_2$, the pose of {{2}} in {{1}}."
        ).format(T01=_bmatrix(T01), T02=_bmatrix(T02)),
        tools=_not(
            *_rk("screw_from_transform", "screw_to_transform"),
            why=N_(
                "Chain the transforms yourself (NumPy, np.linalg.inv allowed): not a transform "
                "manager of pytransform3d or transforms3d."
            ),
        ),
        points=1,
    ),
    lambda T01, T02: [
        (_chain_parts(T01, T02)[key], code)
        for key, code in (
            ("ok", "ok"),
            ("order", "wrong_order"),
            ("inverse", "inverse"),
            ("composed", "wrong"),
            ("no_inverse", "wrong"),
        )
    ],
)


def _about_point(axis, theta, p) -> np.ndarray:
    R = rk.rodrigues(axis, theta)
    return rk.homogeneous(R, np.asarray(p) - R @ np.asarray(p))


def _about_point_answers(axis, theta, p):
    R = rk.rodrigues(axis, theta)
    p = np.asarray(p, dtype=float)
    E = _about_point(axis, theta, p)
    return [
        (E, "ok"),
        (rk.homogeneous(R, R @ p - p), "wrong_order"),
        (np.linalg.inv(E), "inverse"),
        (rk.homogeneous(R, p), "wrong"),
        (rk.homogeneous(R, np.zeros(3)), "wrong"),
    ]


# Eq. (13): rotation by θ about the axis along n through the point p.
_registered(
    Exercise(
        id="ex_rotation_about_point",
        kind="transform",
        title=N_("Rotation by θ about the axis along n through p (eq. 13)"),
        params={"axis": (0.0, 0.0, 1.0), "theta": pi / 2, "p": (1.0, 2.0, 0.0)},
        expected=_about_point,
        # performed in order: move p to the origin, rotate, move back
        factors=lambda axis, theta, p: [
            _translation(-np.asarray(p)),
            rk.homogeneous(rk.rodrigues(axis, theta), [0.0, 0.0, 0.0]),
            _translation(p),
        ],
        draw=_drawn(
            "ex_rotation_about_point",
            lambda rng: {
                "axis": variants.unit_axis(rng),
                "theta": _angle(rng),
                "p": tuple(_offset(rng) for _ in range(3)),
            },
        ),
        statement=lambda axis, theta, p: _(
            "the rotation by $\\vartheta = {theta}$ about the axis along "
            "$n = {axis}$ (all digits in `params`) through the point "
            "$p = {p}$. Give its 4×4 homogeneous matrix."
        ).format(theta=_deg(theta), axis=_vec(axis, 3), p=_vec(p, 1)),
        tools=_not(
            *_rk("rotation_about_point", "screw_to_transform"),
            why=N_(
                "(13) is the exercise: build T from R and p yourself (rk.rodrigues and "
                "rk.homogeneous are fine), not with rk.rotation_about_point or "
                "rk.screw_to_transform."
            ),
        ),
        points=1,
    ),
    _about_point_answers,
)


def _screw_transform(axis, point, theta, d) -> tuple:
    return _tuple(rk.screw_to_transform(axis, point, theta, d))


def _screw_answers(axis, point, theta, d, T):
    n, c = np.asarray(axis, dtype=float), np.asarray(point, dtype=float)
    t = np.asarray(T, dtype=float)[:3, 3]
    return [
        ((n, c, theta, d), "ok"),
        ((n, c, math.degrees(theta), d), "degrees"),
        ((n, c, -theta, d), "inverse"),
        ((n, c, theta, -d), "wrong"),
        ((n, t - d * n, theta, d), "wrong_axis"),  # u = t − d n taken for the point
    ]


def _screw_key(answer):
    """A screw answer as the motion its numbers make (an angle in degrees read as radians)."""
    return rk.screw_to_transform(*answer)


def _draw_screw(rng: random.Random) -> dict:
    axis = variants.unit_axis(rng)
    theta = _angle(rng, 20, 160, signed=False)
    offset = np.array([_offset(rng) for _ in range(3)])
    n = np.asarray(axis)
    point = offset - (offset @ n) * n  # the point of the axis closest to the origin
    d = _offset(rng, 0.3, 2.0)
    return {
        "axis": axis,
        "point": _tuple(point),
        "theta": theta,
        "d": d,
        "T": _screw_transform(axis, point, theta, d),
    }


_SCREW_LECTURE = {"axis": (0.0, 0.0, 1.0), "point": (1.0, 0.0, 0.0), "theta": pi / 2, "d": 0.5}

# Screw parameters (axis, point, angle, translation) of a given motion T.
_registered(
    Exercise(
        id="ex_screw",
        kind="screw",
        title=N_("Screw parameters of T: (axis, point on the axis, angle, translation)"),
        params={**_SCREW_LECTURE, "T": _screw_transform(**_SCREW_LECTURE)},
        expected=lambda axis, point, theta, d, T: (axis, point, theta, d),
        draw=_drawn("ex_screw", _draw_screw, key=_screw_key),
        statement=lambda axis, point, theta, d, T: _(
            "the rigid motion $T_s = {T}$ (all digits in `params`), a screw. Give "
            "(axis, point on the axis, angle in radians, translation along the axis)."
        ).format(T=_bmatrix(T)),
        tools=_not(
            *_rk("screw_from_transform"),
            why=N_(
                "The screw's parameters are the exercise: find them from R and t "
                "(rk.axis_angle for R is fine), not with rk.screw_from_transform."
            ),
        ),
        points=1,
    ),
    _screw_answers,
)


#: "Polar and Axial Vectors": the slide's examples, then a few more of each kind.
AXIAL = (
    "moment",
    "angular velocity",
    "angular momentum",
    "magnetic flux density",
    "spin",
    "torque",
    "angular acceleration",
    "vorticity",
)
POLAR = (
    "force",
    "velocity",
    "acceleration",
    "momentum",
    "electric field",
    "poynting vector",
    "displacement",
    "electric current density",
)
#: The slide's own list, in its order (the lecture's numbers of this exercise).
AXIAL_CHOICES = (
    "force",
    "velocity",
    "acceleration",
    "momentum",
    "electric field",
    "poynting vector",
    "moment",
    "angular velocity",
    "angular momentum",
    "magnetic flux density",
    "spin",
)


def _draw_quantities(rng: random.Random) -> dict:
    axial = rng.sample(AXIAL, rng.randint(2, 4))
    polar = rng.sample(POLAR, 7 - len(axial))
    chosen = axial + polar
    rng.shuffle(chosen)
    return {"quantities": tuple(chosen)}


register(
    Exercise(
        id="ex_axial_vectors",
        kind="choice",
        title=N_("Which of these quantities are axial vectors?"),
        params={"quantities": AXIAL_CHOICES},
        expected=lambda quantities: {q for q in quantities if q in AXIAL},
        options={"choices": AXIAL + POLAR},
        draw=_draw_quantities,
        # the quantities' names are the answer's data (the student types them): not translated
        statement=lambda quantities: _(
            "which of these quantities are **axial** vectors: {quantities}? Give the set of "
            "their names (spelling as listed; case does not matter)."
        ).format(quantities=", ".join(quantities)),
        points=1,
    )
)


#: The ids of this assignment's exercises, in the order of the notebooks (computed).
IDS = registry.assignment_ids("quaternions")
#: The assignment's total: the points of its graded cells (computed).
TOTAL_POINTS = sum(registry.lookup(i).points for i in IDS)
