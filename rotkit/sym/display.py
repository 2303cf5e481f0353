"""Showing derivations in a notebook: one line of LaTeX made of text and SymPy objects.

The dot products of :func:`rotkit.sym.frames.dcm_symbolic` (symbols named ``x2·x1``) are
printed as on the slides, :math:`\\underline{x}_2 \\cdot \\underline{x}_1`.
"""

from __future__ import annotations

import sympy as sp


def latex(expr) -> str:
    """LaTeX of a SymPy object, with the dot-product symbols written as on the slides."""
    names = {}
    for symbol in getattr(expr, "free_symbols", ()):
        if "·" in symbol.name:
            factors = symbol.name.split("·")
            names[symbol] = r" \cdot ".join(rf"\underline{{{v[0]}}}_{{{v[1:]}}}" for v in factors)
    return sp.latex(expr, symbol_names=names)


def show(*parts) -> None:
    """Display one line of LaTeX: strings are LaTeX as they are, other parts go through
    :func:`latex` (outside IPython, the LaTeX is printed)."""
    text = "".join(p if isinstance(p, str) else latex(p) for p in parts)
    try:
        from IPython import get_ipython
        from IPython.display import Math, display
    except ImportError:  # pragma: no cover - IPython comes with the course
        print(text)
        return
    if get_ipython() is None:
        print(text)
    else:
        display(Math(text))
