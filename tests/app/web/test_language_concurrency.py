"""Requests in two languages served at once each get their own: the language is the request's context."""

from __future__ import annotations

import asyncio

import httpx2 as httpx
from bs4 import BeautifulSoup, Tag

from app.i18n import current
from app.main import create_app
from app.settings import Settings

QUERY = "mass=75&mass_unit=kg&height=175&height_unit=cm&sex=male"


async def _many() -> list[tuple[str, str, str]]:
    """Return, per request, the language asked for, the page's lang and its first heading's words."""
    transport = httpx.ASGITransport(app=create_app(Settings(access_log=False)))
    async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
        asked = ["ms" if k % 2 else "en" for k in range(24)]
        answers = await asyncio.gather(*(client.get(f"/?{QUERY}&lang={lang}") for lang in asked))
    out = []
    for lang, r in zip(asked, answers, strict=True):
        soup = BeautifulSoup(r.text, "html.parser")
        html, title = soup.find("html"), soup.select_one("#results-title")
        assert isinstance(html, Tag)
        assert title is not None
        out.append((lang, str(html["lang"]), title.get_text()))
    return out


def test_pages_served_at_once_in_two_languages_never_mix() -> None:
    words = {"en": "Motor ratings for this patient", "ms": "Kadaran motor bagi pesakit ini"}
    for asked, lang, title in asyncio.run(_many()):
        assert lang == asked
        assert title == words[asked]
    assert current() == "en"  # the test's own context is left as it was
