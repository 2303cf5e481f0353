"""A small course-like notebook (solution and release) for checking the browser machinery
by itself: LaTeX, a figure, a slider, an answer cell with its self-check and graded cell.

Used by the browser test only when the course has no notebooks yet (``solutions/`` empty).
"""

from __future__ import annotations

from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook


def _meta(**nbgrader):
    return {"nbgrader": {"schema_version": 3, **nbgrader}}


def notebook(solution: bool):
    answer = "R_a = None  # your answer: the 3×3 matrix of case a)\n"
    if solution:
        answer += (
            "### BEGIN SOLUTION\nR_a = compose(rot_z(np.pi / 2), rot_y(np.pi / 2))\n"
            "### END SOLUTION"
        )
    else:
        answer += "# YOUR CODE HERE"
    cells = [
        new_markdown_cell(
            "## Rotations successives — Successive rotations\n\n"
            "About fixed axes, $R = R_n \\cdots R_1$:\n\n"
            "$$R_y(\\varphi) = \\begin{pmatrix} \\cos\\varphi & 0 & \\sin\\varphi \\\\ "
            "0 & 1 & 0 \\\\ -\\sin\\varphi & 0 & \\cos\\varphi \\end{pmatrix}$$"
        ),
        new_code_cell(
            "import numpy as np\nimport sympy\nfrom IPython.display import Math, display\n\n"
            "import rotkit.sym\nfrom rotkit import compose, rot_y, rot_z\n"
            "from rotkit.grading import check, grade\nfrom rotkit.plot import frames_figure, "
            "lab_figures, rotation_slider, show_figure\n\nlab_figures()\n"
            "phi = sympy.Symbol('phi')\n"
            "display(Math(r'R_y(\\varphi) = ' + sympy.latex(rotkit.sym.rot_y(phi))))"
        ),
        new_code_cell(
            "fig = frames_figure([(rot_z(np.pi / 2), '1'), "
            "(compose(rot_z(np.pi / 2), rot_y(np.pi / 2)), '2')],\n"
            "                    titles=['after 90° about z', 'then 90° about y'])\n"
            "show_figure(fig)"
        ),
        new_code_cell("rotation_slider(rot_z, title='R_z(θ):')"),
        new_markdown_cell("**Exercice 3.2 a)** 90° about z, then 90° about y, fixed axes."),
        new_code_cell(
            answer,
            metadata=_meta(grade=False, solution=True, locked=False, grade_id="ans_ex3_2a"),
        ),
        new_code_cell('check("ex3_2a", R_a)'),
        new_code_cell(
            '# 1 points\ngrade("ex3_2a", R_a)\n### BEGIN HIDDEN TESTS\n'
            'grade("ex3_2a", R_a)\n### END HIDDEN TESTS',
            metadata=_meta(grade=True, solution=False, locked=True, points=1, grade_id="t_ex3_2a"),
        ),
        new_markdown_cell("That is all."),
        new_code_cell("print('end of the sample notebook')"),
    ]
    nb = new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    return nb


def write(root: Path) -> tuple[Path, Path]:
    """Write solutions/sample/01-sample.ipynb and notebooks/sample/01-sample.ipynb."""
    paths = []
    for folder, solution in (("solutions", True), ("notebooks", False)):
        path = root / folder / "sample" / "01-sample.ipynb"
        path.parent.mkdir(parents=True, exist_ok=True)
        nbformat.write(notebook(solution), path)
        paths.append(path)
    return tuple(paths)
