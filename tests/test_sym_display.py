"""rotkit.sym.show / latex: the notebooks' one line of LaTeX."""

import IPython
import IPython.display
import sympy as sp

import rotkit.sym as rs


def test_dot_products_print_as_on_the_slides():
    entry = rs.dcm_symbolic()[0, 1]  # y2·x1
    assert rs.latex(entry) == r"\underline{y}_{2} \cdot \underline{x}_{1}"


def test_show_prints_the_latex_outside_ipython(capsys, monkeypatch):
    monkeypatch.setattr(IPython, "get_ipython", lambda: None)
    rs.show("R_z = ", rs.rot_z(sp.Symbol("theta")))
    out = capsys.readouterr().out
    assert out.startswith("R_z = \\left[") and r"\cos{\left(\theta \right)}" in out


def test_show_displays_math_in_ipython(monkeypatch):
    shown = []
    monkeypatch.setattr(IPython, "get_ipython", lambda: object())
    monkeypatch.setattr(IPython.display, "display", shown.append)
    rs.show("V_1 = R V_2,\\quad ", rs.dcm_symbolic()[0, 1])
    assert len(shown) == 1 and isinstance(shown[0], IPython.display.Math)
    assert shown[0].data == r"V_1 = R V_2,\quad \underline{y}_{2} \cdot \underline{x}_{1}"
