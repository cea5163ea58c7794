"""The pages' languages: English and Bahasa Melayu, from gettext catalogues under the package.

Every sentence a person reads is written in English in the code and the templates, marked
for translation (``_("...")`` in Python and in templates, ``N_("...")`` where a sentence is
defined before it is shown), and looked up at the moment it is shown in the catalogue of the
request's language: ``app/locale/<language>/LC_MESSAGES/messages.po``, compiled to ``.mo``
at install (``make messages`` extracts and updates them, ``make catalogues`` compiles them).

The language is the request's own: a context variable, set for each request by
:class:`app.language.LanguageChoice` and read by :func:`gettext` each time, so two requests
served at once in two languages never see each other's (a process-wide ``install`` would).
Work handed to the thread pool runs in a copy of the request's context, so it reads the same.
English is the catalogues' source: its catalogue is empty, and a sentence missing from the
Malay one shows in English rather than not at all.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from functools import cache
from gettext import NullTranslations
from pathlib import Path
from typing import Final, Literal, get_args

from babel.support import Translations

Language = Literal["en", "ms"]
#: The languages the pages speak, English first: the default.
LANGUAGES: Final[tuple[Language, ...]] = get_args(Language)
DEFAULT: Final[Language] = "en"
#: Each language named in itself, for the switch.
NAMES: Final[dict[Language, str]] = {"en": "English", "ms": "Bahasa Melayu"}
#: Where the catalogues live: ``<language>/LC_MESSAGES/messages.po`` and its compiled ``.mo``.
LOCALE_DIR: Final = Path(__file__).resolve().parent / "locale"
DOMAIN: Final = "messages"

_language: ContextVar[Language] = ContextVar("sts_torque_language", default=DEFAULT)


def language_of(code: str) -> Language | None:
    """Return the language ``code`` names ("ms", "ms-MY", "EN"), None for one the pages do not speak."""
    primary = code.strip().lower().replace("_", "-").split("-")[0]
    for language in LANGUAGES:
        if primary == language:
            return language
    return None


def current() -> Language:
    """Return the language of the request being served (English outside one)."""
    return _language.get()


@contextmanager
def speaking(language: Language) -> Iterator[None]:
    """Run the block in ``language``, then restore the one before (tests, the command line)."""
    token = _language.set(language)
    try:
        yield
    finally:
        _language.reset(token)


@cache
def translations(language: Language) -> NullTranslations:
    """Return ``language``'s compiled catalogue, read once; English's is empty (the source text).

    A catalogue not compiled yet (a checkout before ``make catalogues``) reads as empty too:
    the pages then speak English, never fail.
    """
    if language == DEFAULT:
        return NullTranslations()
    return Translations.load(str(LOCALE_DIR), [language], DOMAIN)


def gettext(message: str) -> str:
    """Return ``message`` in the current language."""
    return translations(current()).gettext(message)


def ngettext(singular: str, plural: str, n: int) -> str:
    """Return the singular or the plural of a message for ``n``, in the current language."""
    return translations(current()).ngettext(singular, plural, n)


def pgettext(context: str, message: str) -> str:
    """Return ``message`` in the current language, as meant in ``context`` (a word of two senses)."""
    return translations(current()).pgettext(context, message)


def npgettext(context: str, singular: str, plural: str, n: int) -> str:
    """Return :func:`ngettext`'s answer, as meant in ``context``."""
    return translations(current()).npgettext(context, singular, plural, n)


@cache
def _pattern(template: str) -> re.Pattern[str]:
    """Return the regular expression that reads ``template``'s values back out of a sentence.

    A placeholder met again must read the same value as the first time (``{side}`` twice).
    """
    parts = re.split(r"\{(\w+)\}", template)
    seen: set[str] = set()
    regex = ""
    for i, part in enumerate(parts):
        if i % 2 == 0:
            regex += re.escape(part)
        else:
            regex += f"(?P={part})" if part in seen else f"(?P<{part}>.*?)"
            seen.add(part)
    return re.compile(regex, re.DOTALL)


def read_back(sentence: str, templates: Iterable[str]) -> str:
    """Return an English ``sentence`` the domain made, in the current language, as it is if unknown.

    The domain (``estimator/``) words its sentences in English and stays free of gettext. Each
    of ``templates`` is one of its sentences with the values as ``{placeholders}``: the first
    that matches is filled, translated, with the values read back out of ``sentence``; a value
    that is itself one of ``templates`` (a part of a sentence) is translated too.
    """
    templates = tuple(templates)
    for template in templates:
        found = _pattern(template).fullmatch(sentence)
        if found is not None:
            values = {name: read_back(value, templates) for name, value in found.groupdict().items()}
            return gettext(template).format(**values)
    return sentence


def N_(message: str) -> str:  # noqa: N802 (gettext's own name for the marker)
    """Return ``message`` unchanged: marks a sentence defined here and translated where shown."""
    return message


_ = gettext
