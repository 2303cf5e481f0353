"""How a statement writes its numbers (Markdown with ``$…$`` LaTeX): one home for every
catalog, so that all statements print an angle, a number, a vector and a matrix alike.

Negative numbers take the minus sign "−" (U+2212), not the hyphen; decimals lose their
trailing zeros ("0.5", not "0.5000"); a vector is ``(a,\\ b,\\ c)``. Layer 0 of
:mod:`rotkit.grading`: imports nothing of rotkit.
"""

from __future__ import annotations

import math

import numpy as np

MINUS = "\N{MINUS SIGN}"


def deg(angle: float) -> str:
    """An angle in radians as whole degrees: "35°", "−70°"."""
    d = round(math.degrees(float(angle)))
    return f"{MINUS}{-d}°" if d < 0 else f"{d}°"


def num(x: float, digits: int = 3) -> str:
    """A number to ``digits`` decimals, trailing zeros dropped: "0.5", "−1.25", "2"."""
    text = f"{float(x):.{digits}f}".rstrip("0").rstrip(".")
    text = "0" if text in ("-0", "") else text
    return text.replace("-", MINUS)


def vec(v, digits: int = 3) -> str:
    """A vector as LaTeX: ``(0.5,\\ −1,\\ 2)``."""
    return "(" + ",\\ ".join(num(c, digits) for c in np.asarray(v, dtype=float).ravel()) + ")"


def bmatrix(M, digits: int = 4) -> str:
    """A matrix as a LaTeX ``bmatrix``."""
    rows = [" & ".join(num(c, digits) for c in row) for row in np.asarray(M, dtype=float)]
    return r"\begin{bmatrix}" + r" \\ ".join(rows) + r"\end{bmatrix}"


__all__ = ["MINUS", "bmatrix", "deg", "num", "vec"]
