"""rotkit.sym.show / latex: the notebooks' one line of LaTeX."""

import sympy as sp

import rotkit.sym as rs


def test_dot_products_print_as_on_the_slides():
    entry = rs.dcm_symbolic()[0, 1]  # y2·x1
    assert rs.latex(entry) == r"\underline{y}_{2} \cdot \underline{x}_{1}"


def test_show_joins_text_and_sympy_and_prints_outside_ipython(capsys):
    rs.show("R_z = ", rs.rot_z(sp.Symbol("theta")))
    out = capsys.readouterr().out
    assert out.startswith("R_z = \\left[") and r"\cos{\left(\theta \right)}" in out
