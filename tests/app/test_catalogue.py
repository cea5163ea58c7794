"""The Malay catalogue: current with the code, every entry translated, none fuzzy, placeholders kept."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from babel.messages.catalog import Catalog, Message
from babel.messages.extract import DEFAULT_KEYWORDS, extract_from_dir
from babel.messages.pofile import read_po

from app.i18n import LANGUAGES, LOCALE_DIR, current, gettext, speaking, translations

ROOT = Path(__file__).resolve().parents[2]
CATALOGUE = LOCALE_DIR / "ms" / "LC_MESSAGES" / "messages.po"
#: A placeholder of str.format ("{name}") or of newstyle gettext in the templates ("%(name)s").
PLACEHOLDER = re.compile(r"\{[a-z_]*\}|%\([a-z_]+\)[sd]")


def _catalogue() -> Catalog:
    with CATALOGUE.open("rb") as f:
        return read_po(f)


def _entries() -> list[Message]:
    return [m for m in _catalogue() if m.id]


def _extracted() -> set[str]:
    """Return every msgid babel.cfg's extraction finds today (what ``make messages`` would add)."""
    method_map = [("app/**.py", "python"), ("templates/**.html", "jinja2")]
    options = {"templates/**.html": {"extensions": "jinja2.ext.i18n"}}
    found = set()
    keywords = {**DEFAULT_KEYWORDS, "_t": None}  # as `make messages` extracts (-k _t)
    for _, _, message, _, _ in extract_from_dir(str(ROOT), method_map, options, keywords=keywords):
        found.add(message if isinstance(message, str) else message[0])
    return found


def test_the_catalogue_holds_every_sentence_the_code_marks() -> None:
    held = {m.id if isinstance(m.id, str) else m.id[0] for m in _entries()}
    assert sorted(_extracted() - held) == []  # run `make messages` and translate the new ones


def test_no_entry_is_fuzzy_or_empty() -> None:
    entries = _entries()
    assert entries
    assert [m.id for m in entries if m.fuzzy] == []
    empty = [m.id for m in entries if not (m.string if isinstance(m.string, str) else all(m.string or ()))]
    assert empty == []


def test_every_translation_keeps_the_placeholders_of_its_english() -> None:
    for m in _entries():
        ids = [m.id] if isinstance(m.id, str) else list(m.id)
        strings = [m.string] if isinstance(m.string, str) else list(m.string or ())
        for text in strings:
            assert sorted(PLACEHOLDER.findall(text)) == sorted(PLACEHOLDER.findall(ids[-1])), m.id


def test_the_catalogue_compiles_and_is_read_by_the_pages() -> None:
    run = subprocess.run(
        [sys.executable, "-m", "babel.messages.frontend", "compile", "-d", str(LOCALE_DIR), "-D", "messages"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    assert "error" not in run.stdout + run.stderr  # a translation whose placeholders differ
    assert LANGUAGES == ("en", "ms")
    with speaking("ms"):
        assert translations("ms").gettext("Not Found") == "Tidak dijumpai"


def test_english_is_the_source_and_outside_a_request_the_language_is_english() -> None:
    assert gettext("Not Found") == "Not Found"
    with speaking("ms"):
        assert gettext("Not Found") == "Tidak dijumpai"
        with speaking("en"):
            assert gettext("Not Found") == "Not Found"
        assert current() == "ms"
    assert current() == "en"


def test_every_label_the_form_composes_is_in_the_catalogue() -> None:
    """The calculator's composed labels and nouns are translated whole (form_fields.COMPOSED)."""
    from app.web import form_fields

    held = {m.id for m in _entries()}
    labels = {f.label for f in (*form_fields.NUMBERS, *form_fields.DEVICE_FIELDS)}
    assert sorted(labels - held) == []
    assert sorted(set(form_fields.NOUNS.values()) - held) == []


def test_every_registry_label_a_page_shows_is_in_the_catalogue() -> None:
    """The tables' and trajectories' labels, held by the domain in English (form_fields.REGISTRY_WORDS)."""
    from estimator.body.anthropometry import ANTHROPOMETRIC_TABLES
    from estimator.motion.trajectory import TRAJECTORY_KINDS

    held = {m.id for m in _entries()}
    shown = {t.label for t in ANTHROPOMETRIC_TABLES.values()} | {
        t.population for t in ANTHROPOMETRIC_TABLES.values()
    }
    shown |= {k.label for k in TRAJECTORY_KINDS.values()}
    assert sorted(shown - held) == []
