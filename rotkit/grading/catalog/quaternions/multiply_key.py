"""The key of the student's Hamilton product (:mod:`.multiply`): the units' table, unit
quaternions and quaternions of any norm, judged against :func:`rotkit.quat_multiply`."""

from __future__ import annotations

import random
from pathlib import Path

import numpy as np

import rotkit as rk
from rotkit.grading.catalog.quaternions.multiply import ex_quat_multiply
from rotkit.grading.checks import ATOL
from rotkit.grading.exercises import answer_key
from rotkit.grading.feedback import Feedback, fail, ok
from rotkit.grading.function_answers import FunctionSpec, RecordedInputs, unit
from rotkit.grading.i18n import N_, _
from rotkit.grading.plain_arrays import Invalid, as_array

#: The fixed inputs as written once (``make inputs``, from :func:`derive_quat_multiply_cases`).
quat_multiply_cases = RecordedInputs(Path(__file__).with_name("multiply_inputs.json"))


def derive_quat_multiply_cases() -> list:
    """Inputs (q_m, q_l) for a student's Hamilton product (11g): the units' table, random unit
    quaternions, q q*, quaternions of other norms."""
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
    return [(label, [[float(x) for x in a] for a in args]) for label, args in out]


def shown_product_case(label: str) -> str | None:
    """A case's label of the Hamilton product in the current language (None: the label is
    shown as it is or as the catalog translates it, ``1·q``, ``i·j``, "non-unit quaternions")."""
    head = "random unit quaternions "
    if label.startswith(head) and label[len(head) :].isdigit():
        return _("random unit quaternions {k}").format(k=label[len(head) :])
    return None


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


answer_key(
    ex_quat_multiply,
    function=FunctionSpec(
        reference="quat_multiply",
        cases=quat_multiply_cases,
        derive=derive_quat_multiply_cases,
        compare=compare_quat_multiply,
        fresh=quat_multiply_fresh,
        signature="def quat_multiply(q_m, q_l)",
        category=_product_category,
        weights=PRODUCT_WEIGHTS,
        shown=shown_product_case,
    ),
)
