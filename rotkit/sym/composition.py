"""Successive rotations (slide "Rotations successives", "Rotation autour d'axes liés au
corps").

Rotations are given in the order they are performed, R_1 first.

- about the fixed axes (``frame="fixed"``): R = R_n ⋯ R_2 R_1, "en commençant toujours par
  celle associée à la dernière rotation": the last rotation is on the left;
- about the body axes (``frame="body"``, axes that move with the body): R = R_1 R_2 ⋯ R_n.
"""

import sympy as sp

FRAMES = ("fixed", "body")


def compose(*rotations, frame="fixed"):
    """Combined rotation matrix of ``rotations`` (square SymPy matrices, in the order performed).

    ``frame`` is "fixed" (R = R_n ⋯ R_1) or "body" (R = R_1 ⋯ R_n); any other value raises
    ValueError; no rotation at all raises TypeError (as the numeric ``rotkit.compose``).
    """
    if frame not in FRAMES:
        raise ValueError(f"frame must be 'fixed' or 'body', not {frame!r}")
    if not rotations:
        raise TypeError("compose: expected at least one rotation matrix, got none")
    matrices = [sp.Matrix(r) for r in rotations]
    if frame == "fixed":
        matrices.reverse()
    result = matrices[0]
    for matrix in matrices[1:]:
        result = result * matrix
    return result
