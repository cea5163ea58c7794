"""The language switch in Chromium: a technician's path in Malay, kept from page to page."""

from __future__ import annotations

from typing import Any

import pytest

from tests.app.web import chromium
from tests.app.web.test_malay import english_left

pytestmark = pytest.mark.browser


def test_the_switch_keeps_malay_through_the_calculator_and_the_tools(page: Any, server: str) -> None:
    page.goto(f"{server}/")
    assert page.get_attribute("html", "lang") == "en"
    page.click("nav.language a[hreflang=ms]")
    page.wait_for_selector("html[lang=ms]")
    page.fill("#mass", "82")
    page.fill("#height", "181")
    page.check("input[name=sex][value=female]")
    page.click("button[type=submit]")
    page.wait_for_selector("#results")
    assert page.get_attribute("html", "lang") == "ms"
    assert page.inner_text("#results-title") == "Kadaran motor bagi pesakit ini"
    # The stored devices other tests made are offered by their names, typed by whoever set them up.
    names = page.eval_on_selector_all("#profile option[value]:not([value=''])", "os => os.map(o => o.text)")
    assert [text for text in english_left(page.content()) if text not in names] == []
    assert chromium.serious(page) == []
    page.click("header nav a[href='/motors']")  # the cookie keeps the choice: the link is the path alone
    page.wait_for_selector("#motors")
    assert page.get_attribute("html", "lang") == "ms"
    assert english_left(page.content()) == []
    page.click("nav.language a[hreflang=en]")
    page.wait_for_selector("html[lang=en]")
    assert "Motor check" in page.title()
