"""The notebook API (check, grade, the published payload), the catalog, function exercises,
and the self-check latency."""

from math import pi

import numpy as np
import pytest
import sympy as sp

import rotkit as rk
from rotkit.grading import MIME, check, exercise, get, grade, ids, verdict
from rotkit.grading.payload import make_payload
from rotkit.grading.registry import register
from tests.defining import define

# These tests check the lecture's numbers, the worked example of the text (tests/conftest.py).
pytestmark = pytest.mark.usefixtures("lecture_numbers")


R_32A = rk.rot_y(pi / 2) @ rk.rot_z(pi / 2)


# --- the catalog -------------------------------------------------------------------------------

CATALOG = {
    "ex3_1",
    "ex3_2a",
    "ex3_2b",
    "ex3_3a",
    "ex3_3b",
    "ex3_4",
    "ex3_2a_axis_angle",
    "ex3_5",
    "ex_quat_axis_angle",
    "ex_rodrigues",
    "ex_axis_angle",
    "ex_quat_multiply",
    "ex_ops_matrix",
    "ex_ops_quaternion",
    "ex_rotation_about_point",
    "ex_screw",
    "ex_axial_vectors",
}


def test_catalog_ids():
    assert CATALOG <= set(ids())


@pytest.mark.parametrize(
    "exercise_id", sorted(CATALOG - {"ex_rodrigues", "ex_axis_angle", "ex_quat_multiply"})
)
def test_every_expected_answer_passes_its_own_check(exercise_id):
    ex = get(exercise_id)
    expected = ex.expected_for()
    feedback = check(exercise_id, expected)
    assert feedback.passed, feedback
    assert feedback.points == feedback.max_points == ex.points


def test_lecture_answers():
    assert check("ex3_2a", [[0, 0, 1], [1, 0, 0], [0, 1, 0]]).passed
    assert check("ex3_2b", [[0, -1, 0], [0, 0, 1], [-1, 0, 0]]).passed
    # body axes: the fixed-axes matrices swap
    assert check("ex3_3a", [[0, -1, 0], [0, 0, 1], [-1, 0, 0]]).passed
    assert check("ex3_3b", [[0, 0, 1], [1, 0, 0], [0, 1, 0]]).passed
    assert check("ex3_3a", [[0, 0, 1], [1, 0, 0], [0, 1, 0]]).code == "wrong_order"
    assert check("ex3_2a", rk.rot_z(pi / 2) @ rk.rot_y(pi / 2)).code == "wrong_order"
    s = sp.sqrt(3) / 3
    assert check("ex3_2a_axis_angle", ((s, s, s), 2 * sp.pi / 3)).passed
    assert check("ex3_2a_axis_angle", ((-s, -s, -s), -2 * pi / 3)).passed
    assert check("ex3_2a_axis_angle", ((1, 1, 1), 2 * pi / 3)).code == "not_unit"
    assert check("ex3_2a_axis_angle", ((s, s, s), 120)).code == "degrees"
    assert check("ex_quat_axis_angle", (0.5, 0.5, 0.5, 0.5)).passed
    assert check("ex_quat_axis_angle", (0.5, 0.5, 0.5, 0.5, 0)).code == "wrong_shape"
    assert check("ex_ops_quaternion", [16, 12]).passed
    assert check(
        "ex_axial_vectors",
        {"moment", "angular velocity", "angular momentum", "magnetic flux density", "spin"},
    ).passed
    assert check("ex_axial_vectors", {"force", "moment"}).code == "wrong"


def test_ex3_4_slide_order_is_wrong_order():
    phi, theta = pi / 4, pi / 3
    slide = rk.rot_z(-phi) @ rk.rot_x(theta) @ rk.rot_z(phi)  # the product read the other way
    assert check("ex3_4", rk.rot_z(phi) @ rk.rot_x(theta) @ rk.rot_z(-phi)).passed
    assert check("ex3_4", slide).code == "wrong_order"
    q_wrong = rk.quat_from_matrix(slide)
    assert check("ex3_5", q_wrong).code == "wrong_order"
    assert (
        check("ex3_5", np.roll(rk.quat_from_matrix(rk.rodrigues([1, 1, 0], theta)), -1)).code
        == "scalar_last"
    )


def test_ex3_1_symbolic():
    phi = sp.Symbol("phi")
    R_y = sp.Matrix([[sp.cos(phi), 0, sp.sin(phi)], [0, 1, 0], [-sp.sin(phi), 0, sp.cos(phi)]])
    assert check("ex3_1", R_y).passed
    assert check("ex3_1", R_y.T).code == "inverse"
    assert (
        check(
            "ex3_1",
            sp.Matrix([[sp.cos(phi), 0, sp.sin(phi)], [0, 1, 0], [sp.sin(phi), 0, sp.cos(phi)]]),
        ).code
        == "not_orthogonal"
    )
    assert check("ex3_1", sp.eye(3)).code in ("not_equivalent", "wrong_axis")


def test_parameters_recompute_the_expected_answer():
    ex = exercise("ex3_2a")
    assert ex.params == {"alpha": pi / 2, "beta": pi / 2}
    params = {"alpha": 0.3, "beta": 1.1}
    assert check("ex3_2a", rk.rot_y(1.1) @ rk.rot_z(0.3), params=params).passed
    assert not check("ex3_2a", R_32A, params=params).passed
    assert check("ex3_2a", rk.rot_z(0.3) @ rk.rot_y(1.1), params=params).code == "wrong_order"


def test_per_student_draw():
    ex = define(
        id="test_drawn",
        kind="matrix",
        params={"theta": 1.0},
        factors=lambda theta: [("x", theta)],
        draw=lambda rng: {"theta": rng.uniform(0.2, 3.0)},
    )
    a, b = ex.params_for("alice"), ex.params_for("bob")
    assert a == ex.params_for("alice") and a != b and ex.params_for() == {"theta": 1.0}
    assert ex.check(rk.rot_x(a["theta"]), a).passed
    assert not ex.check(rk.rot_x(a["theta"]), b).passed


def test_adding_an_exercise_is_a_few_lines():
    register(
        define(
            id="test_example",
            kind="matrix",
            points=1,
            params={"angle": pi / 3},
            factors=lambda angle: [("x", angle), ("z", angle)],
        ),
        replace=True,
    )
    assert check("test_example", rk.rot_z(pi / 3) @ rk.rot_x(pi / 3)).passed
    with pytest.raises(ValueError):
        register(define(id="test_example", kind="number", expected=lambda: 1))


# --- check and grade ---------------------------------------------------------------------------


def test_check_never_raises():
    assert check("no_such_exercise", 1).code == "error"
    assert check("ex3_2a", object()).code == "not_numeric"


def test_grade_passes_prints_and_returns_none(capsys):
    assert grade("ex3_2a", R_32A) is None
    assert capsys.readouterr().out.startswith("✓")


def test_grade_fails_with_the_check_message():
    message = check("ex3_2a", R_32A.T).message
    with pytest.raises(AssertionError) as info:
        grade("ex3_2a", R_32A.T)
    assert str(info.value) == message


def test_grade_publishes_the_payload_in_ipython():
    from IPython.core.interactiveshell import InteractiveShell

    shell = InteractiveShell.instance()
    published = []
    original = shell.display_pub.publish
    shell.display_pub.publish = lambda data, metadata=None, **kw: published.append(data)
    try:
        with pytest.raises(AssertionError):
            grade("ex3_2a", R_32A.T)
        grade("ex3_2a", R_32A)
    finally:
        shell.display_pub.publish = original
    assert len(published) == 2
    for bundle in published:
        assert set(bundle) == {"text/plain", "text/html", MIME}
        assert bundle[MIME]["exercise"] == "ex3_2a"
    assert not verdict("ex3_2a", published[0][MIME]).passed
    assert verdict("ex3_2a", published[1][MIME]).passed
    assert published[1]["text/plain"].startswith("✓")


# --- function exercises ------------------------------------------------------------------------


def my_rodrigues(axis, angle):
    n = np.asarray(axis, dtype=float)
    n = n / np.linalg.norm(n)
    K = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    return np.eye(3) + np.sin(angle) * K + 2 * np.sin(angle / 2) ** 2 * K @ K


def my_axis_angle(R):
    R = np.asarray(R)
    # robust: through the quaternion, largest-component branch
    t = np.trace(R)
    m = np.array([t, R[0, 0], R[1, 1], R[2, 2]])
    i = int(np.argmax(m))
    if i == 0:
        w = np.sqrt(1 + t) / 2
        q = [
            w,
            (R[2, 1] - R[1, 2]) / (4 * w),
            (R[0, 2] - R[2, 0]) / (4 * w),
            (R[1, 0] - R[0, 1]) / (4 * w),
        ]
    else:
        a = i - 1
        b, c = (a + 1) % 3, (a + 2) % 3
        v = np.zeros(3)
        v[a] = np.sqrt(1 + 2 * R[a, a] - t) / 2
        v[b] = (R[a, b] + R[b, a]) / (4 * v[a])
        v[c] = (R[a, c] + R[c, a]) / (4 * v[a])
        w = (R[c, b] - R[b, c]) / (4 * v[a])
        q = [w, *v]
    q = np.array(q)
    norm = np.linalg.norm(q[1:])
    angle = 2 * np.arctan2(norm, q[0])
    axis = q[1:] / norm if norm > 0 else np.array([1.0, 0, 0])
    return axis, angle


def my_quat_multiply(m, l):
    m0, mv = m[0], np.asarray(m[1:])
    l0, lv = l[0], np.asarray(l[1:])
    return np.concatenate([[m0 * l0 - mv @ lv], m0 * lv + l0 * mv + np.cross(mv, lv)])


def test_correct_functions_pass():
    assert check("ex_rodrigues", my_rodrigues).passed
    assert check("ex_axis_angle", my_axis_angle).passed
    assert check("ex_quat_multiply", my_quat_multiply).passed


def test_calling_rotkit_is_forbidden():
    def via_module(axis, angle):
        return rk.rodrigues(axis, angle)

    def hidden(axis, angle):
        try:
            return rk.quat_to_matrix(rk.quat_from_axis_angle(axis, angle))
        except Exception:
            return np.eye(3)

    from rotkit import rodrigues as renamed

    def via_alias(axis, angle):
        return renamed(axis, angle)

    def closure(f=rk.rodrigues):
        return lambda axis, angle: f(axis, angle)

    for fn in (via_module, hidden, via_alias, closure()):
        feedback = check("ex_rodrigues", fn)
        assert feedback.code == "forbidden", (fn, feedback)
    assert rk.rodrigues is renamed  # the tripwires are removed afterwards
    assert check("ex_quat_multiply", lambda m, l: rk.quat_multiply(m, l)).code == "forbidden"
    assert check("ex_axis_angle", lambda R: rk.axis_angle(R)).code == "forbidden"


def test_wrong_functions_are_diagnosed():
    def sign_error(axis, angle):
        return my_rodrigues(axis, -angle)

    assert check("ex_rodrigues", sign_error).code == "inverse"
    assert check("ex_rodrigues", lambda a, t: my_rodrigues(a, np.degrees(t))).code == "degrees"
    assert check("ex_quat_multiply", lambda m, l: my_quat_multiply(l, m)).code == "wrong_order"

    def raises(axis, angle):
        raise ValueError("not yet")

    feedback = check("ex_rodrigues", raises)
    assert feedback.code == "wrong" and "ValueError" in feedback.message
    assert check("ex_rodrigues", 42).code == "wrong_shape"
    assert check("ex_rodrigues", lambda a, t: "R").code == "not_numeric"


def test_the_slide_formula_fails_at_the_edge_cases():
    from rotkit.textbook import axis_angle_eq11

    feedback = check("ex_axis_angle", lambda R: axis_angle_eq11(R))
    assert not feedback.passed
    assert "rotation by 0" in feedback.message


def test_function_payload_round_trip_and_forgery():
    ex = get("ex_rodrigues")
    payload = make_payload(ex, ex.serialize(my_rodrigues))
    assert verdict("ex_rodrigues", payload).passed
    forged = {**payload, "answer": {**payload["answer"], "cases": payload["answer"]["cases"][:3]}}
    assert verdict("ex_rodrigues", forged).code == "error"
    wrong = ex.serialize(lambda a, t: my_rodrigues(a, -t))
    assert verdict("ex_rodrigues", make_payload(ex, wrong)).code == "inverse"


# --- latency -----------------------------------------------------------------------------------

ANSWERS = {
    "ex3_1": lambda: (
        sp.Matrix(
            [
                [sp.cos(sp.Symbol("phi")), 0, sp.sin(sp.Symbol("phi"))],
                [0, 1, 0],
                [-sp.sin(sp.Symbol("phi")), 0, sp.cos(sp.Symbol("phi"))],
            ]
        ).T
    ),
    "ex3_2a": lambda: (rk.rot_z(pi / 2) @ rk.rot_y(pi / 2)).tolist(),
    "ex3_4": lambda: rk.rot_z(-pi / 4) @ rk.rot_x(pi / 3) @ rk.rot_z(pi / 4),
    "ex3_5": lambda: [0.1, 0.2, 0.3, 0.4],
    "ex3_2a_axis_angle": lambda: ([1, 0, 0], 1.0),
    "ex_screw": lambda: ([0, 0, 1], [0, 1, 0], pi / 2, 0.5),
}


@pytest.mark.parametrize("exercise_id", sorted(ANSWERS))
def test_a_self_check_again_recomputes_nothing(exercise_id, recomputations):
    """What keeps a self-check within its 0.1 s (measured in benchmarks/bench_latency.py):
    checked again, right or wrong, an exercise draws nothing and computes no expected answer
    again (its own numbers' nor the other variants' it compares a wrong answer with)."""
    answer = ANSWERS[exercise_id]()
    first = check(exercise_id, answer)  # the first call may import and cache
    assert check(exercise_id, get(exercise_id).expected_for()).passed
    counts = recomputations
    counts.update(draws=0, expected=0)
    for _again in range(3):
        assert check(exercise_id, answer).code == first.code
    assert counts == {"draws": 0, "expected": 0}


def test_known_mistakes_of_one_exercise():
    ex = define(
        id="test_mistakes",
        kind="vector",
        expected=lambda: (9, 6),
        mistakes=lambda: [((27, 18), "wrong", "That is a matrix times a matrix.")],
    )
    assert ex.check((9, 6)).passed
    assert ex.check([27, 18]).message == "That is a matrix times a matrix."
    assert ex.check([1, 2]).message != "That is a matrix times a matrix."
    q = define(
        id="test_mistakes_q",
        kind="quaternion",
        expected=lambda: (1.0, 0.0, 0.0, 0.0),
        mistakes=lambda: [((0.0, 1.0, 0.0, 0.0), "wrong_axis", "Known.")],
    )
    assert q.check((0, -1, 0, 0)).message == "Known."  # up to the sign


def test_symbolic_checks_never_call_simplify(monkeypatch):
    calls = []

    def forbidden(*args, **kwargs):
        calls.append(args)
        raise AssertionError("simplify() called: a check must stay bounded in time")

    monkeypatch.setattr(sp, "simplify", forbidden)
    phi = sp.Symbol("phi")
    R_y = rk.sym.rot_y(phi)
    codes = [
        check("ex3_1", answer).code
        for answer in (R_y, R_y.T, R_y.subs(phi, phi + 2 * sp.pi), sp.eye(3), R_y * 2)
    ]
    # check() turns a checker's exception into the code "error": none may have happened
    assert calls == [] and "error" not in codes, codes


def test_in_a_real_kernel_the_payload_is_in_the_outputs():
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell(
            "import numpy as np, rotkit as rk\nfrom rotkit.grading import check, grade, preview\n"
            "preview()  # the lecture's numbers, as the rest of this module\n"
            "R = rk.rot_z(np.pi / 2) @ rk.rot_y(np.pi / 2)"
        ),
        nbformat.v4.new_code_cell("check('ex3_2a', R)"),
        nbformat.v4.new_code_cell("grade('ex3_2a', R)"),
        nbformat.v4.new_code_cell(
            "grade('ex3_2a', R.T @ R @ rk.rot_y(np.pi / 2) @ rk.rot_z(np.pi / 2))"
        ),
    ]
    # the cell's and the kernel's start's wall-clock limits only bound a hang
    nbclient.NotebookClient(nb, kernel_name="python3", allow_errors=True, timeout=600,
                            startup_timeout=600).execute()  # fmt: skip
    (self_check,) = nb.cells[1].outputs
    assert self_check["data"]["text/html"].count("#cf222e") == 1
    failed, passed = nb.cells[2].outputs, nb.cells[3].outputs
    assert failed[-1]["ename"] == "AssertionError" and "order" in failed[-1]["evalue"]
    assert not any(o["output_type"] == "error" for o in passed)
    for outputs, ok in ((failed, False), (passed, True)):
        payload = next(o["data"][MIME] for o in outputs if MIME in o.get("data", {}))
        assert verdict("ex3_2a", dict(payload)).passed is ok
