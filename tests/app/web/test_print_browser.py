"""The printed report in Chromium: page numbers and the patient on every page, no focus ring,
a refused form printed with its messages (issue 29, item 2); the patient's units on a sizing page
opened directly (item 1)."""

from __future__ import annotations

import unicodedata
import urllib.parse
from pathlib import Path
from typing import Any

import pytest

from tests.app.web import chromium, test_browser

pytestmark = pytest.mark.browser


def test_every_printed_page_says_its_number_and_whose_report_it_is(
    page: Any, server: str, tmp_path: Path
) -> None:
    page.goto(f"{server}/?{urllib.parse.urlencode(test_browser.WORST)}")
    page.wait_for_selector("#results")
    page.fill("#report-patient", "Ref 4711")
    page.fill("#report-clinician", "Dr Ada Example")
    pages = chromium.printed(page, tmp_path)
    assert len(pages) == 2  # the report with every warning runs on to a second page
    for number, sheet in enumerate(pages, start=1):
        text = " ".join(sheet.extract_text().split())
        assert f"Page {number} of {len(pages)}" in text, number
        assert "Patient reference: Ref 4711" in text, number
        assert "Clinician: Dr Ada Example" in text, number


def test_an_empty_reference_prints_as_a_line_on_every_page(page: Any, server: str, tmp_path: Path) -> None:
    page.goto(f"{server}/?{urllib.parse.urlencode(test_browser.WORST)}")
    page.wait_for_selector("#results")
    for sheet in chromium.printed(page, tmp_path):
        assert "Patient reference: ____" in sheet.extract_text()


def test_the_focused_field_prints_without_a_focus_ring(page: Any, server: str) -> None:
    page.goto(f"{server}/?mass=82&height=181&sex=female")
    page.wait_for_selector("#results")
    page.keyboard.press("Tab")  # keyboard focus: the ring :focus-visible draws on screen
    page.focus("#report-patient")
    on_screen = page.evaluate("() => getComputedStyle(document.activeElement).outlineStyle")
    assert on_screen != "none"
    page.emulate_media(media="print")
    style = page.evaluate(
        "() => { const s = getComputedStyle(document.activeElement);"
        " return [document.activeElement.id, s.outlineStyle, s.boxShadow]; }"
    )
    assert style == ["report-patient", "none", "none"]


def test_a_refused_page_prints_the_form_and_its_messages(page: Any, server: str, tmp_path: Path) -> None:
    for path, selector in (
        ("/?mass=2000&height=175&sex=male", "#mass-error"),
        ("/sweep?mass=2000&height=175", "#mass-error"),
    ):
        page.goto(f"{server}{path}")
        message = " ".join(page.inner_text(selector).split())
        text = " ".join(" ".join(p.extract_text() for p in chromium.printed(page, tmp_path)).split())
        assert message in text, path
        assert "Body mass" in text, path
        page.emulate_media(media="screen")


def test_a_sizing_page_switches_the_height_inputs_with_the_unit(page: Any, server: str) -> None:
    # The script that keeps the calculator's patient fields also serves a page opened directly.
    page.goto(f"{server}/sweep")
    assert page.is_hidden("#height_ft")
    page.check("input[name=height_unit][value=ftin]")
    assert page.is_visible("#height_ft")
    assert page.is_hidden("#height")
    page.fill("#mass", "160")
    page.check("input[name=mass_unit][value=lb]")
    assert page.inner_text("#mass-conversion") == "160 lb = 72.6 kg"


@pytest.mark.parametrize(
    "query",
    [{"mass": "200", "height": "175", "sex": "male", "gear": "100", "seat": "45"}, test_browser.WORST],
    ids=["issue-18", "every-warning"],
)
def test_the_report_prints_the_engineering_detail_after_the_answer(
    page: Any, server: str, tmp_path: Path, query: dict[str, str]
) -> None:
    # The equations, the sensitivity and the pendulum models are printed, not dropped: after the
    # answer and the assumptions, in type no smaller than 8 pt, and still on two A4 pages.
    page.goto(f"{server}/?{urllib.parse.urlencode(query)}")
    page.wait_for_selector("#results")
    tip = page.inner_text("#simpler-models [data-field=tip_ankle_peak_nm]")
    pages = chromium.printed(page, tmp_path)
    assert len(pages) <= 2
    # NFKC: the PDF's ligatures ("ﬀ") read as their letters
    text = unicodedata.normalize("NFKC", " ".join(" ".join(p.extract_text() for p in pages).split()))
    headings = (
        "The answer: what each actuator must give",
        "Inputs and assumptions",
        "The simple equation, with this patient's numbers",
        "If the patient were different",
        "Simpler models on the same motion",
    )
    found = [text.find(h) for h in headings]
    assert -1 not in found, list(zip(headings, found, strict=True))
    assert found == sorted(found)
    assert "Telescopic inverted pendulum (Papa & Cappozzo 1999)" in text
    assert tip in text
    smallest = page.evaluate(
        "() => Math.min(...[...document.querySelectorAll('section.simpler *')]"
        ".filter(e => e.getClientRects().length).map(e => parseFloat(getComputedStyle(e).fontSize)))"
    )
    assert smallest >= 8 * 4 / 3 - 0.01  # 8 pt in CSS px
