"""Feedback in the course's language: gettext catalogs of the domain ``rotkit`` (layer 0).

Every message of :mod:`rotkit.grading` is written in English in the code, wrapped in
:func:`_` (or :func:`ngettext` where a count decides the form), and translated when it is
made, in the current language: ``_("… {name} …").format(name=…)``, so that the message id
is a constant that ``pybabel extract`` finds. The catalogs are
``rotkit/grading/locale/<lang>/LC_MESSAGES/rotkit.po`` and their compiled ``.mo`` (committed:
nothing is compiled at install time); ``make i18n`` extracts ``rotkit.pot``, updates the
``.po`` files and compiles them. English is the language of the code, so it has no catalog.

The current language, first match wins:

1. the student's own choice, :func:`language` ``("fr")`` (one call, in any cell);
2. ``ROTKIT_LANGUAGE``, set by the grader for the kernel it starts;
3. the course's: the ``language=`` that the release writes into the notebooks'
   ``me(...)`` call (:func:`set_course_language`), else ``c.RotkitCourse.language`` of the
   ``nbgrader_config.py`` at or above the working directory (the instructor's course folder,
   where the grader runs);
4. English.

An unknown language is refused (``ValueError``) when it is asked for by name; one that comes
from the environment or the course file gives a warning and English, since a check must
never fail because of a setting. This module imports nothing of rotkit.
"""

from __future__ import annotations

import contextlib
import gettext
import os
import time
import warnings
from collections.abc import Iterator

#: The gettext domain: the catalogs are ``locale/<lang>/LC_MESSAGES/rotkit.mo``.
DOMAIN = "rotkit"
LOCALE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "locale")
#: The language the messages are written in (no catalog).
SOURCE = "en"
#: Every language the feedback exists in.
LANGUAGES = ("en", "fr")
#: The environment variable the grader sets for the kernel.
ENV = "ROTKIT_LANGUAGE"
CONFIG_FILE = "nbgrader_config.py"

_override: str | None = None  # the student's language("fr")
_course: str | None = None  # the release's stamp, through me(..., language=...)
_catalogs: dict[str, gettext.NullTranslations] = {}
_config_cache: dict[tuple[str, int], str | None] = {}
#: working directory → (when it was looked up, the language its course file sets): a message
#: is made in microseconds, so the folders above are looked at again after FIND_TTL seconds
_found: dict[str, tuple[float, str | None]] = {}
FIND_TTL = 1.0
_warned: set[str] = set()


def normalize(code) -> str:
    """``"fr"``, ``"FR"``, ``"fr_CH"``, ``"fr-FR"`` → ``"fr"``; ValueError for a language
    the feedback does not exist in, TypeError for something that is not a name."""
    if not isinstance(code, str):
        raise TypeError(f"a language is a name such as 'fr' or 'en', got {type(code).__name__}")
    key = code.strip().replace("-", "_").partition("_")[0].lower()
    if key not in LANGUAGES:
        raise ValueError(
            f"unknown language {code!r}: rotkit's feedback exists in "
            f"{', '.join(LANGUAGES)} (e.g. language('fr'))"
        )
    return key


def _warn_once(text: str) -> None:
    if text not in _warned:
        _warned.add(text)
        warnings.warn(text, stacklevel=3)


def _lenient(code, where: str) -> str | None:
    """A language from a setting: normalised, or None (with a warning) if unknown."""
    if code is None or (isinstance(code, str) and not code.strip()):
        return None
    try:
        return normalize(code)
    except (TypeError, ValueError) as error:
        _warn_once(f"{where}: {error}; the feedback stays in English")
        return None


def nearest_config(start: str) -> str | None:
    """The nearest ``nbgrader_config.py`` at or above the folder ``start`` (absolute), or
    None: the one place the course's config file is looked for (also by
    :mod:`rotkit.grading.identity`)."""
    folder = start
    while True:
        path = os.path.join(folder, CONFIG_FILE)
        if os.path.isfile(path):
            return path
        parent = os.path.dirname(folder)
        if parent == folder:
            return None
        folder = parent


def _read_config_language(path: str) -> str | None:
    from traitlets.config.loader import PyFileConfigLoader

    directory, name = os.path.split(path)
    try:
        config = PyFileConfigLoader(name, path=directory).load_config()
    except Exception as error:  # noqa: BLE001 - a broken course file must not break a check
        _warn_once(f"{path} could not be read ({type(error).__name__}): feedback in English")
        return None
    section = config.get("RotkitCourse", {})
    return _lenient(section["language"] if "language" in section else None, path)


def course_file_language(start: str | os.PathLike | None = None) -> str | None:
    """``c.RotkitCourse.language`` of the nearest ``nbgrader_config.py`` at or above
    ``start`` (default: the working directory); None if there is none or it sets none."""
    try:
        folder = os.fspath(start) if start is not None else os.getcwd()
    except OSError:  # the working directory was removed
        return None
    now = time.monotonic()
    seen = _found.get(folder)
    if seen is not None and now - seen[0] < FIND_TTL:
        return seen[1]
    found = None
    path = nearest_config(os.path.abspath(folder))
    if path is not None:
        try:
            key = (path, os.stat(path).st_mtime_ns)
        except OSError:
            key = None
        if key is not None:
            if key not in _config_cache:
                if len(_config_cache) > 64:
                    _config_cache.clear()
                _config_cache[key] = _read_config_language(path)
            found = _config_cache[key]
    if len(_found) > 64:
        _found.clear()
    _found[folder] = (now, found)
    return found


def language(code: str | None = None) -> str:
    """The current language (``"en"`` or ``"fr"``); with ``code``, first make it the
    student's own choice, above the grader's and the course's: ``language("fr")``."""
    if code is not None:
        set_language(code)
    return current()


def current() -> str:
    """The language messages are made in now (see the module docstring for the order)."""
    if _override is not None:
        return _override
    found = _lenient(os.environ.get(ENV), ENV)
    if found is None:
        found = _course if _course is not None else course_file_language()
    return found or SOURCE


def set_language(code: str | None) -> str:
    """Make ``code`` the student's choice (None: back to the grader's or the course's)."""
    global _override
    _override = None if code is None else normalize(code)
    return current()


def set_course_language(code: str | None) -> None:
    """The course's language, as the release stamps it into ``me(..., language=...)``."""
    global _course
    _course = None if code is None else normalize(code)


@contextlib.contextmanager
def using(code: str) -> Iterator[str]:
    """``with using("fr"):`` messages in French inside the block (the previous choice after)."""
    global _override
    before = _override
    _override = normalize(code)
    try:
        yield _override
    finally:
        _override = before


def catalog(code: str | None = None) -> gettext.NullTranslations:
    """The translations of a language (the current one by default)."""
    key = current() if code is None else normalize(code)
    found = _catalogs.get(key)
    if found is None:
        if key == SOURCE:
            found = gettext.NullTranslations()
        else:
            try:
                found = gettext.translation(DOMAIN, LOCALE_DIR, languages=[key])
            except OSError:
                _warn_once(f"no compiled catalog for {key!r} in {LOCALE_DIR}: run make i18n")
                found = gettext.NullTranslations()
        _catalogs[key] = found
    return found


def _(message: str) -> str:
    """``message`` (an English message id) in the current language (the empty string, which
    gettext would read as the catalog's header, stays empty)."""
    return catalog().gettext(message) if message else message


def ngettext(singular: str, plural: str, n: int) -> str:
    """The form of the message for the count ``n``, in the current language."""
    return catalog().ngettext(singular, plural, n)


def N_(message: str) -> str:
    """Mark a message for extraction without translating it now (a constant made at import
    time); translate it where it is shown, with :func:`_`."""
    return message


def join_and(items) -> str:
    """ "a", "a and b", "a and b and c" in the current language."""
    items = list(items)
    text = items[0] if items else ""
    for item in items[1:]:
        text = _("{first} and {second}").format(first=text, second=item)
    return text


def translations(message: str) -> set[str]:
    """``message`` in every language: to recognise a message whatever language made it."""
    return {catalog(code).gettext(message) for code in LANGUAGES}


__all__ = [
    "DOMAIN",
    "LANGUAGES",
    "N_",
    "_",
    "catalog",
    "current",
    "join_and",
    "language",
    "ngettext",
    "set_course_language",
    "set_language",
    "translations",
    "using",
]
