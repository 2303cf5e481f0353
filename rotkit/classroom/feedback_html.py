"""The feedback page of one notebook: nbgrader's feedback template, rendered by nbconvert.

The template is nbgrader's own with its English words (``Test cell``, ``Score:``, ``(Top)``…)
written ``{{ _("…") }}`` (``rotkit/classroom/templates/feedback/``, a copy that a test compares
with the installed nbgrader's), so a French course's page is French; :data:`TEMPLATE_WORDS`
lists them for gettext.

:func:`feedback_exporter` makes the exporter once per worker (loading and compiling the
templates costs more than rendering one notebook). :class:`FeedbackExporter` is nbconvert's
``HTMLExporter`` with savings that leave the page as ``HTMLExporter`` makes it (a test
compares the two):

- each code cell is highlighted once per text: every submission of an assignment repeats the
  course's cells, and Pygments is a fifth of a page's rendering;
- a page without an ``<img`` is not parsed again. ``HTMLExporter`` re-reads every page with
  BeautifulSoup to give images a default alt text and to make the cells of its ``lab``
  template focusable; the feedback template extends nbconvert's ``classic`` one, which has no
  such cells, so a page without images comes out of that pass unchanged but for the
  serializer's spelling, after half of the page's rendering time. A page with images goes
  through ``HTMLExporter`` whole;
- the notebook is validated once, after the last of the feedback's preprocessors, rather
  than after each one (nbconvert's ``optimistic_validation``).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from nbconvert.exporters import HTMLExporter, TemplateExporter
from nbconvert.filters.highlight import Highlight2HTML
from nbconvert.filters.widgetsdatatypefilter import WidgetsDataTypeFilter
from nbgrader import utils
from traitlets.config import Config

from rotkit.grading import i18n
from rotkit.grading.i18n import N_, _

from .judge import feedback_language

#: The words of nbgrader's feedback template, as our copy of it translates them.
TEMPLATE_WORDS = (
    N_("Score:"), N_("Test cell"), N_("Coding free-response"), N_("Written response"),
    N_("Task"), N_("Comment"), N_("Late submission penalty"), N_("(Top)"),
    N_("Student's answer"), N_("Student's task"), N_("Grade cell:"), N_("Task:"),
    N_("Comments:"),
)  # fmt: skip
#: Our copy of nbgrader's feedback template (``feedback/``), translated.
TEMPLATES = Path(__file__).parent / "templates"


class _Highlight:
    """nbconvert's ``highlight_code`` filter, remembering what it made (by text, language
    and the one metadata key it reads, ``magics_language``)."""

    def __init__(self, highlight: Highlight2HTML):
        self._cached = lru_cache(maxsize=4096)(self._highlight)
        self.highlight = highlight

    def _highlight(self, source, language, magics_language):
        metadata = {"magics_language": magics_language} if magics_language else None
        return self.highlight(source, language, metadata)

    def __call__(self, source, language=None, metadata=None):
        magics = (metadata or {}).get("magics_language")
        return self._cached(source, language, magics)


class FeedbackExporter(HTMLExporter):
    """``HTMLExporter`` for nbgrader's feedback template, with the savings of the module's
    docstring. ``from_notebook_node`` returns ``(html, resources)`` as ``HTMLExporter``, its
    words in ``language`` (the course's, set by :func:`feedback_exporter`; None: the current
    one)."""

    language: str | None = None

    def from_notebook_node(self, nb, resources=None, **kw):
        if self.language is None:
            return self._render(nb, resources, **kw)
        with i18n.using(self.language):
            return self._render(nb, resources, **kw)

    def _highlighter(self, lexer) -> _Highlight:
        made = self.__dict__.setdefault("_highlighters", {})
        if lexer not in made:
            made[lexer] = _Highlight(Highlight2HTML(pygments_lexer=lexer, parent=self))
        return made[lexer]

    def _render(self, nb, resources=None, **kw):
        # what HTMLExporter.from_notebook_node does before its BeautifulSoup pass (nbconvert
        # 7.18), with the remembering highlighter
        langinfo = nb.metadata.get("language_info", {})
        lexer = langinfo.get("pygments_lexer", langinfo.get("name", None))
        self.register_filter("highlight_code", self._highlighter(lexer))
        given = resources
        resources = self._init_resources(resources)
        data_type = WidgetsDataTypeFilter(
            notebook_metadata=self._nb_metadata, parent=self, resources=resources
        )
        self.register_filter("filter_data_type", data_type)
        html, resources = TemplateExporter.from_notebook_node(self, nb, resources, **kw)
        if "<img" in html:
            return super().from_notebook_node(nb, given, **kw)
        return html, resources


def feedback_exporter(cfg, preprocessors) -> FeedbackExporter:
    """The exporter of nbgrader's feedback template (our translated copy, with nbgrader's
    Bootstrap found as nbgrader's own ``generate_feedback`` finds it), with ``preprocessors``
    registered and enabled."""
    c = Config(cfg)
    nbgrader_dir = Path(utils.__file__).parent
    c.HTMLExporter.template_name = "feedback"
    c.HTMLExporter.extra_template_basedirs = [str(TEMPLATES)]
    static = nbgrader_dir / "server_extensions" / "formgrader" / "static"
    c.HTMLExporter.extra_template_paths = [str(static / "node_modules/bootstrap/dist/css")]
    # the notebook validated once, after the last preprocessor, not after each of them (a
    # dozen: nbformat's validation was a quarter of a page's rendering); a preprocessor
    # that breaks the notebook still stops the page
    c.HTMLExporter.optimistic_validation = True
    exporter = FeedbackExporter(config=c)
    exporter.language = feedback_language(cfg)
    exporter.environment.globals["_"] = _
    for pp in preprocessors:
        exporter.register_preprocessor(pp, enabled=True)
    return exporter
