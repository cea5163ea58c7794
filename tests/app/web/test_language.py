"""The language a page is answered in: Accept-Language, the switch (?lang), its cookie, the links."""

from __future__ import annotations

from urllib.parse import parse_qs, urlsplit

import pytest
from bs4 import BeautifulSoup, Tag
from fastapi.testclient import TestClient

from app.language import accepted
from app.main import app

QUERY = {"mass": "75", "mass_unit": "kg", "height": "175", "height_unit": "cm", "sex": "male"}


def _page(client: TestClient, path: str = "/", **kwargs: object) -> BeautifulSoup:
    r = client.get(path, **kwargs)  # type: ignore[arg-type]
    assert r.status_code == 200, r.text[:300]
    return BeautifulSoup(r.text, "html.parser")


def _lang(soup: BeautifulSoup) -> str:
    html = soup.find("html")
    assert isinstance(html, Tag)
    return str(html["lang"])


@pytest.mark.parametrize(
    ("header", "language"),
    [
        ("", "en"),
        ("ms", "ms"),
        ("ms-MY,ms;q=0.9,en;q=0.8", "ms"),
        ("en-GB,en;q=0.9,ms;q=0.8", "en"),
        ("fr,ms;q=0.5", "ms"),
        ("en;q=0.4,ms;q=0.6", "ms"),
        ("ms;q=0,en", "en"),
        ("fr,de", "en"),
        ("*", "en"),
        ("ms;q=abc", "en"),
    ],
)
def test_accept_language_names_the_page_language(header: str, language: str) -> None:
    assert (accepted(header) or "en") == language
    client = TestClient(app)
    soup = _page(client, headers={"Accept-Language": header} if header else {})
    assert _lang(soup) == language


def test_the_switch_overrides_accept_language_and_is_kept_in_a_cookie() -> None:
    client = TestClient(app)
    r = client.get("/", params={"lang": "ms"}, headers={"Accept-Language": "en"})
    assert _lang(BeautifulSoup(r.text, "html.parser")) == "ms"
    cookie = r.headers["set-cookie"]
    assert cookie.startswith("lang=ms;")
    assert "SameSite=Lax" in cookie
    assert "Path=/" in cookie
    # The next page, asked for without ?lang and in English by the browser, stays in Malay.
    assert _lang(_page(client, "/motors", headers={"Accept-Language": "en"})) == "ms"
    # A form sent from it (a GET of the calculator's fields) too.
    assert _lang(_page(client, "/", params=QUERY, headers={"Accept-Language": "en"})) == "ms"
    # Switching back is kept the same way.
    r = client.get("/", params={"lang": "en"}, headers={"Accept-Language": "ms"})
    assert _lang(BeautifulSoup(r.text, "html.parser")) == "en"
    assert r.headers["set-cookie"].startswith("lang=en;")
    assert _lang(_page(client, "/", headers={"Accept-Language": "ms"})) == "en"


def test_a_page_without_the_switch_sets_no_cookie_and_an_unknown_lang_is_ignored() -> None:
    client = TestClient(app)
    assert "set-cookie" not in client.get("/").headers
    r = client.get("/", params={"lang": "fr"}, headers={"Accept-Language": "ms"})
    assert "set-cookie" not in r.headers
    assert _lang(BeautifulSoup(r.text, "html.parser")) == "ms"


@pytest.mark.parametrize("path", ["/", "/population", "/motors", "/recorded", "/simulate", "/devices"])
def test_every_page_has_the_switch_keeping_the_page_and_its_query(path: str) -> None:
    client = TestClient(app)
    soup = _page(client, path, params={**QUERY, "lang": "ms"})
    switch = soup.select_one("nav.language")
    assert switch is not None
    current = switch.select_one("[aria-current]")
    assert current is not None
    assert current.get_text() == "Bahasa Melayu"
    links = switch.select("a[hreflang]")
    assert [a["hreflang"] for a in links] == ["en"]
    target = urlsplit(str(links[0]["href"]))
    assert target.path == path
    query = parse_qs(target.query)
    assert query["lang"] == ["en"]
    assert {k: v[0] for k, v in query.items() if k != "lang"} == QUERY


def test_links_keep_the_language_asked_for_in_the_query() -> None:
    client = TestClient(app)
    soup = _page(client, "/", params={"lang": "ms"})
    tools = soup.select("header nav:not(.language) a[href^='/']")
    assert tools
    for link in tools:
        href = str(link["href"])
        if href != "/docs":
            assert parse_qs(urlsplit(href).query)["lang"] == ["ms"], href
    # Without ?lang the links are the paths alone: the cookie keeps the language.
    plain = _page(client, "/")
    assert "/population" in [a["href"] for a in plain.select("a")]


def test_the_api_keeps_its_english_names_whatever_the_cookie() -> None:
    client = TestClient(app)
    client.get("/", params={"lang": "ms"})
    r = client.post(
        "/api/v1/estimate", json={"patient": {"body_mass_kg": 75, "height_m": 1.75, "sex": "male"}}
    )
    assert r.status_code == 200
    assert "set-cookie" not in r.headers
    assert set(r.json()) >= {"joints", "model", "warnings"}


def test_two_languages_in_turn_each_get_their_own_words() -> None:
    """A template's words are looked up per request, never fixed by the first page rendered.

    ``"Residual limb's remaining length"|t`` in templates/_device.html is a constant Jinja
    could fold at compile time; the filter takes the context so that it does not.
    """
    client = TestClient(app)
    label = "label[for=residual]"
    for language, words in [("en", "Residual limb"), ("ms", "Panjang anggota baki"), ("en", "Residual limb")]:
        soup = _page(client, "/", params={"lang": language})
        found = soup.select_one(label)
        assert found is not None
        assert found.get_text().startswith(words), language
