"""Bad input is refused with a message that says what was expected and what came."""

import numpy as np
import pytest

import rotkit


@pytest.mark.parametrize(
    ("call", "error", "words"),
    [
        (lambda: rotkit.rot_x("ninety"), TypeError, "expected real numbers"),
        (lambda: rotkit.rot_x(None), TypeError, "expected real numbers"),
        (lambda: rotkit.rot_x(np.nan), ValueError, "finite"),
        (lambda: rotkit.rodrigues([0, 0, 0], 1.0), ValueError, "nonzero direction"),
        (
            lambda: rotkit.rodrigues([1, 0], 1.0),
            ValueError,
            r"shape \(\.\.\., 3\), got shape \(2,\)",
        ),
        (lambda: rotkit.axis_angle(np.eye(4)), ValueError, r"\(\.\.\., 3, 3\), got shape \(4, 4\)"),
        (lambda: rotkit.axis_angle(2 * np.eye(3)), ValueError, "orthogonal"),
        (lambda: rotkit.axis_angle(np.diag([1.0, 1, -1])), ValueError, "det = -1"),
        (lambda: rotkit.quat_to_matrix([1, 1, 0, 0]), ValueError, "unit quaternion"),
        (lambda: rotkit.quat_to_matrix([1, 0, 0]), ValueError, r"\(\.\.\., 4\)"),
        (lambda: rotkit.compose(np.ones((3, 3))), ValueError, "orthogonal"),
        (lambda: rotkit.homogeneous(np.eye(3), [1, 2]), ValueError, "shape"),
        (lambda: rotkit.screw_from_transform(np.ones((4, 4))), ValueError, "last row"),
        (lambda: rotkit.quat_multiply([1, 0, 0, "i"], [1, 0, 0, 0]), TypeError, "real numbers"),
    ],
)
def test_refusals(call, error, words):
    with pytest.raises(error, match=words):
        call()


def test_tolerance_admits_rounded_hand_values():
    """A matrix copied to 7 decimals is still a rotation; a quaternion too."""
    R = np.round(rotkit.rodrigues([1, 2, 3], 0.4), 7)
    rotkit.axis_angle(R)
    rotkit.quat_to_matrix(np.round(rotkit.quat_from_axis_angle([1, 2, 3], 0.4), 7))


def test_sympy_numbers_are_accepted():
    import sympy as sp

    assert np.allclose(rotkit.rot_z(sp.pi / 2), rotkit.rot_z(np.pi / 2))
    assert np.allclose(rotkit.rodrigues(sp.Matrix([0, 0, 1]).T, sp.pi), rotkit.rot_z(np.pi))
