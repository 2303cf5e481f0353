"""How the notebooks show figures (``rp.lab_figures()``, their set-up cells' one call), in a
real kernel: headless Agg where ``MPLBACKEND`` says so (the tests, the grader), without
importing ipympl; the widget backend otherwise, where a 3D figure is a live canvas, a 2D
figure an image, and a slider redraws its one canvas in place, keeping the view."""

from __future__ import annotations

import json

import nbformat
import pytest

from tests.notebooks import execute

SETUP = "from rotkit import plot as rp\nrp.lab_figures()"
REPORT = (
    "import json, sys, matplotlib\n"
    "print(json.dumps({'backend': matplotlib.get_backend().lower(),"
    " 'ipympl': 'ipympl' in sys.modules}))"
)


def _run(tmp_path, *sources):
    path = tmp_path / "figures.ipynb"
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(s) for s in sources]
    nbformat.write(nb, path)
    nb, _ = execute(path)
    for cell in nb.cells:
        assert not [o for o in cell.outputs if o.output_type == "error"], cell.outputs
    return nb.cells


def _printed(cell) -> dict:
    return json.loads("".join(o["text"] for o in cell.outputs if o.output_type == "stream"))


def _mimes(cell) -> list[set[str]]:
    return [set(o.get("data", {})) for o in cell.outputs if "data" in o]


WIDGET = "application/vnd.jupyter.widget-view+json"


def test_under_mplbackend_agg_figures_stay_headless_and_ipympl_is_not_imported(
    tmp_path, monkeypatch
):
    monkeypatch.setenv("MPLBACKEND", "Agg")  # what tests/conftest.py and the sandbox set
    setup, report, shown = _run(
        tmp_path,
        SETUP,
        REPORT,
        "import numpy as np\nimport rotkit as rk\n"
        "rp.show_figure(rp.steps_figure([('z', np.pi / 2)]))\nrp.rotation_slider(rk.rot_z)",
    )
    assert _printed(report) == {"backend": "agg", "ipympl": False}
    assert not any("image/png" in m for m in _mimes(shown)), "Agg shows no image"


def test_in_a_kernel_3d_figures_are_live_and_a_slider_keeps_the_view(tmp_path, monkeypatch):
    # As in JupyterLab: no MPLBACKEND, so ipykernel writes its inline default, which
    # rp.lab_figures() replaces by the widget backend.
    monkeypatch.delenv("MPLBACKEND", raising=False)
    cells = _run(
        tmp_path,
        SETUP,
        REPORT,
        "import numpy as np\nimport rotkit as rk\n"
        "rp.show_figure(rp.steps_figure([('z', np.pi / 2)]))",
        "rp.show_figure(rp.axis_angles_figure())",
        "box = rp.rotation_slider(rk.rot_z, 'R_z:')\nbox",
        # the student turns the view, then moves the slider
        "fig = box.figure\nax = fig.axes[0]\nax.view_init(elev=12.0, azim=34.0, roll=5.0)\n"
        "before = ax.get_title()\nbox.children[0].value = 60.0\n"
        "print(json.dumps({'same': box.figure is fig and fig.axes == [ax],"
        " 'live': rp.is_live(fig), 'view': [ax.elev, ax.azim, ax.roll],"
        " 'titles': [before, ax.get_title()], 'canvas': box.children[1] is fig.canvas,"
        " 'live_figures': len(rp.live_figures()), 'pyplot': __import__('matplotlib.pyplot')"
        ".pyplot.get_fignums()}))",
    )
    _, report, live, flat, slider, moved = cells
    backend = _printed(report)
    assert backend["ipympl"] and backend["backend"] in ("widget", "module://ipympl.backend_nbagg")
    assert any(WIDGET in m for m in _mimes(live)), "a 3D figure is a live canvas"
    assert _mimes(flat) == [{"image/png", "text/plain"}], "a 2D figure is an image"
    assert any(WIDGET in m for m in _mimes(slider))
    state = _printed(moved)
    assert state["same"] and state["live"] and state["canvas"]
    assert state["view"] == pytest.approx([12.0, 34.0, 5.0]), "the slider reset the view"
    assert state["titles"] == ["R_z: θ = 30°", "R_z: θ = 60°"], "the slider did not redraw"
    assert state["live_figures"] == 2, "the 3D figure and the slider's, once"
    assert state["pyplot"] == [], "shown figures are left to their canvases, not to pyplot"
