"""The feedback exporter makes the page nbconvert's HTMLExporter makes, faster."""

from __future__ import annotations

from pathlib import Path

import nbformat
import pytest
from bs4 import BeautifulSoup
from nbconvert.exporters import HTMLExporter
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

from rotkit.classroom.feedback_html import TEMPLATES, FeedbackExporter, feedback_exporter
from rotkit.grading import i18n

ROOT = Path(__file__).resolve().parents[1]
RESOURCES = {"nbgrader": {"score": 3.5, "max_score": 5, "late_penalty": 0}}
PNG = "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAQAAAC1HAwCAAAAC0lEQVR42mNkYAAAAAYAAjCB0C8AAAAASUVORK5CYII="


def _pair():
    """Ours and nbconvert's own, configured alike for nbgrader's feedback template."""
    ours = feedback_exporter({}, [])
    theirs = HTMLExporter(config=ours.config)
    theirs.environment.globals["_"] = i18n._
    return ours, theirs


def _render(exporter, nb):
    return exporter.from_notebook_node(nb, resources={k: dict(v) for k, v in RESOURCES.items()})[0]


def _notebook(*extra):
    return new_notebook(
        metadata={"language_info": {"name": "python", "pygments_lexer": "ipython3"}},
        cells=[
            new_markdown_cell(
                "## Exercise 3.2\nCompose $R_z(\\alpha)\\,R_x(\\beta)$ & <b>check</b>."
            ),
            new_code_cell(
                "import numpy as np\nR = np.eye(3)  # 'x' < \"y\"\nprint(R)",
                outputs=[new_output("stream", name="stdout", text="[[1. 0. 0.]]\n")],
            ),
            new_code_cell("%%bash\necho hi", outputs=[]),
            new_code_cell(
                "grade('ex_3_2', R)",
                outputs=[
                    new_output(
                        "stream", name="stdout", text="✗ ex_3_2: composed in the wrong order\n"
                    ),
                    new_output(
                        "error",
                        ename="AssertionError",
                        evalue="wrong order",
                        traceback=["\x1b[31mAssertionError\x1b[0m: wrong order"],
                    ),
                ],
            ),  # fmt: skip
            new_code_cell(
                "1/2", outputs=[new_output("execute_result", data={"text/html": "<i>0.5</i>"})]
            ),
            *extra,
        ],
    )


def test_a_page_without_images_is_htmlexporters_page():
    ours, theirs = _pair()
    nb = _notebook()
    mine = _render(ours, nb)
    assert "<img" not in mine
    # HTMLExporter's page is its template's output re-serialized by BeautifulSoup
    assert str(BeautifulSoup(mine, features="html.parser")) == _render(theirs, nb)
    assert "composed in the wrong order" in mine and "Exercise 3.2" in mine


@pytest.mark.parametrize(
    "image",
    [
        new_code_cell("plot()", outputs=[new_output("display_data", data={"image/png": PNG})]),
        new_markdown_cell(f'<img src="data:image/png;base64,{PNG}">'),
    ],
    ids=["figure output", "image in markdown"],
)
def test_a_page_with_images_gets_their_alt_text_as_from_htmlexporter(image):
    ours, theirs = _pair()
    nb = _notebook(image)
    mine = _render(ours, nb)
    assert mine == _render(theirs, nb)
    assert "No description has been provided for this image" in mine


def test_a_course_notebook_renders_as_htmlexporter_renders_it():
    ours, theirs = _pair()
    nb = nbformat.read(ROOT / "solutions" / "rotations" / "02-successive-rotations.ipynb", 4)
    for cell in nb.cells:  # as nbgrader's GetGrades leaves them
        grading = cell.metadata.get("nbgrader", {})
        if grading.get("grade"):
            grading["score"] = grading["points"]
    mine = _render(ours, nb)
    assert str(BeautifulSoup(mine, features="html.parser")) == _render(theirs, nb)


def test_each_cell_is_highlighted_once_per_text():
    ours, _ = _pair()
    nb = _notebook()
    first = _render(ours, nb)
    highlight = ours._highlighter("ipython3")
    misses = highlight._cached.cache_info().misses
    assert _render(ours, nb) == first
    info = highlight._cached.cache_info()
    assert info.misses == misses and info.hits >= 3
    assert isinstance(ours, FeedbackExporter)


def test_the_template_is_nbgraders_with_its_words_translated():
    """Our copy differs from the installed nbgrader's feedback template only by its words
    written {{ _("…") }} (and the comment that says so): an nbgrader upgrade that changes its
    template fails here, and the copy is made again."""
    import re

    from nbgrader import utils

    theirs = Path(utils.__file__).parent / "server_extensions/formgrader/templates/feedback"
    ours = (TEMPLATES / "feedback" / "index.html.j2").read_text()
    ours = re.sub(r"\A\{#-.*?-#\}\n", "", ours, flags=re.S)
    untranslated = re.sub(r"""\{\{ _\("((?:[^"\\]|\\.)*)"\) \}\}""", r"\1", ours)
    assert untranslated == (theirs / "index.html.j2").read_text()
    assert (TEMPLATES / "feedback" / "conf.json").read_text() == (theirs / "conf.json").read_text()


def test_a_french_course_gets_the_pages_words_in_french(monkeypatch):
    from traitlets.config import Config

    monkeypatch.delenv(i18n.ENV, raising=False)  # tests/conftest.py's English, for the grader
    nb = _notebook()
    nb.cells[3].metadata["nbgrader"] = {
        "grade": True, "solution": False, "grade_id": "ex_3_2", "points": 2, "score": 0
    }  # fmt: skip
    french = Config()
    french.RotkitCourse.language = "fr"
    page = BeautifulSoup(_render(feedback_exporter(french, []), nb), "html.parser").get_text(" ")
    english = ("Test cell", "Score:", "(Top)", "Grade cell:")
    assert [w for w in english if w in page] == []
    assert "Cellule de test" in page and "(Haut)" in page, page[:400]
    assert "Test cell" in _render(feedback_exporter(Config(), []), nb)


class _Breaks:
    """A preprocessor whose notebook is no longer one (a cell without its source)."""

    def __call__(self, nb, resources):
        del nb.cells[0]["source"]
        return nb, resources


class _Keeps:
    def __call__(self, nb, resources):
        return nb, resources


def test_the_notebook_is_validated_once_per_page_and_a_broken_one_still_stops(monkeypatch):
    """Validated after the last preprocessor, not after each (optimistic_validation): the
    same page; a preprocessor that breaks the notebook still gets no page."""
    import nbconvert.exporters.exporter as exporter_module

    calls = []
    validate = exporter_module.nbformat.validate

    def counted(*args, **kwargs):
        calls.append(1)
        return validate(*args, **kwargs)

    monkeypatch.setattr(exporter_module.nbformat, "validate", counted)
    ours, nb = feedback_exporter({}, [_Keeps(), _Keeps(), _Keeps()]), _notebook()
    assert _render(ours, nb) == _render(feedback_exporter({}, []), nb)
    calls.clear()
    _render(ours, nb)
    assert len(calls) == 1
    with pytest.raises(nbformat.ValidationError):
        _render(feedback_exporter({}, [_Keeps(), _Breaks(), _Keeps()]), _notebook())
