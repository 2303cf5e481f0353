"""check_symbolic: equivalence by probes and bounded simplification; the safe tree form."""

import numpy as np
import pytest
import sympy as sp

from rotkit.grading import check_symbolic
from rotkit.grading.exprtree import from_tree, to_tree
from rotkit.grading.plain_arrays import Invalid

phi, theta = sp.symbols("phi theta")
R_Y = sp.Matrix([[sp.cos(phi), 0, sp.sin(phi)], [0, 1, 0], [-sp.sin(phi), 0, sp.cos(phi)]])


@pytest.mark.parametrize(
    "answer, expected",
    [
        (sp.sin(phi + sp.pi / 2), sp.cos(phi)),
        (sp.sin(phi) ** 2 + sp.cos(phi) ** 2, 1),
        (2 * sp.sin(phi / 2) ** 2, 1 - sp.cos(phi)),
        (sp.cos(phi) ** 2 - sp.sin(phi) ** 2, sp.cos(2 * phi)),
        (sp.Symbol("phi", real=True) * 2, 2 * phi),  # matched by name
        (1.0 * sp.cos(phi), sp.cos(phi)),
        (sp.sqrt(2) / 2, sp.cos(sp.pi / 4)),
        (0.5, sp.Rational(1, 2)),
        (R_Y.T.T, R_Y),
        (R_Y.tolist(), R_Y),
        (np.array(R_Y.tolist(), dtype=object), R_Y),
        (sp.ImmutableMatrix(R_Y) * sp.eye(3), R_Y),
        ([sp.cos(theta), sp.sin(theta)], sp.Matrix([sp.cos(theta), sp.sin(theta)])),
    ],
)
def test_equivalent(answer, expected):
    feedback = check_symbolic(answer, expected)
    assert feedback.passed, feedback


@pytest.mark.parametrize(
    "answer, expected, code",
    [
        (sp.sin(phi), sp.cos(phi), "not_equivalent"),
        (sp.cos(2 * phi), sp.cos(phi), "not_equivalent"),
        (sp.cos(theta), sp.cos(phi), "not_equivalent"),
        (R_Y * 2, R_Y, "not_orthogonal"),
        (R_Y[:2, :2], R_Y, "wrong_shape"),
        ("cos(phi)", sp.cos(phi), "not_numeric"),
        (sp.Function("f")(phi), sp.cos(phi), "not_numeric"),
        (sp.Integral(phi, phi), phi**2 / 2, "not_numeric"),
        (1 / (phi - phi), 1, "not_finite"),  # zoo: the answer is undefined
    ],
)
def test_not_equivalent(answer, expected, code):
    feedback = check_symbolic(answer, expected)
    assert not feedback.passed
    assert feedback.code == code, feedback


def test_rotation_diagnosis_on_a_symbolic_matrix():
    factors = [("y", phi)]
    assert check_symbolic(R_Y.T, R_Y, factors=factors).code == "inverse"
    R_x = sp.Matrix([[1, 0, 0], [0, sp.cos(phi), -sp.sin(phi)], [0, sp.sin(phi), sp.cos(phi)]])
    assert check_symbolic(R_x, R_Y, factors=factors).code == "wrong_axis"
    assert check_symbolic(R_Y.subs(phi, phi / 2), R_Y, factors=factors).code == "half_angle"


def test_extra_symbol_is_named():
    feedback = check_symbolic(sp.cos(phi) + sp.Symbol("x"), sp.cos(phi))
    assert feedback.code == "not_equivalent" and "x" in feedback.message


def test_big_expressions_stay_bounded(monkeypatch):
    """What bounds a check's time on a big expression: simplify() is never called, and the
    exact steps (expand, expand_trig, cancel) only see expressions of at most MAX_EXACT_OPS
    operations (trigsimp: 40); the probes decide the rest."""
    from rotkit.grading import symbolic

    x = sp.Symbol("x")
    huge = sp.expand((x + phi + 1) ** 12)
    assert sp.count_ops(huge) > symbolic.MAX_EXACT_OPS
    seen = {}

    def recording(name, limit):
        original = getattr(sp, name)

        def step(expr, *args, **kwargs):
            seen.setdefault(name, []).append(sp.count_ops(expr))
            assert sp.count_ops(expr) <= limit, (name, sp.count_ops(expr))
            return original(expr, *args, **kwargs)

        monkeypatch.setattr(sp, name, step)

    def never(*args, **kwargs):
        raise AssertionError("simplify() was called")

    monkeypatch.setattr(sp, "simplify", never)
    for name in ("expand", "expand_trig", "cancel"):
        recording(name, symbolic.MAX_EXACT_OPS)
    recording("trigsimp", 40)
    assert check_symbolic(huge, (x + phi + 1) ** 12).passed
    assert not check_symbolic(huge + 1, (x + phi + 1) ** 12).passed
    # a difference the probes cannot decide (undefined at random points) reaches the steps
    assert check_symbolic(sp.sqrt(-(phi**2) - 1) * 0 + sp.cos(phi), sp.cos(phi)).passed


def test_tree_round_trip_is_exact():
    for expr in [
        R_Y,
        sp.sqrt(2) / 2 + sp.I * sp.pi,
        sp.Float("0.1", 30) * sp.atan2(phi, theta),
        sp.Rational(-7, 3) ** phi,
        sp.exp(-sp.oo),
    ]:
        assert from_tree(to_tree(expr)) == sp.sympify(expr)


def test_tree_rejects_malformed_or_hostile_data():
    for data in [
        ["__import__", ["S", "os"]],
        ["S", "x" * 1000],
        ["Z", "1" * 5000],
        ["M", 2, 2, [["Z", "1"]]],
        ["Add"],
        "sin(x)",
        {"not": "a tree"},
        ["F", "1", "0", 53],
    ]:
        with pytest.raises(Invalid):
            from_tree(data)


def test_tree_refuses_numbers_that_would_never_finish():
    with pytest.raises(Invalid):
        from_tree(["Pow", ["Z", "10"], ["Z", "9" * 999]])
    with pytest.raises(Invalid):
        from_tree(["Mul"] + [["Z", "9" * 999] for _ in range(100)])
    assert from_tree(["Pow", ["S", "x"], ["Z", "3"]]) == sp.Symbol("x") ** 3


def test_a_number_for_a_symbolic_answer_is_told_so():
    feedback = check_symbolic(np.cos(0.3), sp.cos(phi))
    assert feedback.code == "not_equivalent" and "does not depend on phi" in feedback.message
