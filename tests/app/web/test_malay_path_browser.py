"""Issue 28 in one Chromium session: a technician's whole path in Malay, no English on the screen.

The technician picks Bahasa Melayu once, on the calculator; the cookie keeps it through the
result and its printed report, the motor check, the simulation, a recorded rise, the population,
a stored device's fit and its settings sheet. Each page is read as the screen shows it (and each
print as its PDF's text) by :func:`tests.app.web.test_malay.english_left`. The device is stored
through the API with Malay names (test_malay's profile), as a Malaysian clinic would type them.
"""

from __future__ import annotations

import html
import json
import unicodedata
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.app.web import chromium
from tests.app.web.motor_form import MOTOR_FORM
from tests.app.web.test_chart_labels_browser import _recording
from tests.app.web.test_malay import PROFILE, english_left
from tests.live import serve

pytestmark = [pytest.mark.browser, pytest.mark.pinocchio]


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """A live server whose device store is a new SQLite file, holding the one Malay profile."""
    with serve(env={"STS_DATA_DIR": str(tmp_path_factory.mktemp("data"))}) as live:
        yield live.base


@pytest.fixture(scope="module")
def device(server: str) -> str:
    """The id of the Malay-named knee-hip profile, stored through the API from this machine."""
    body, headers = json.dumps(PROFILE).encode(), {"Content-Type": "application/json"}
    request = urllib.request.Request(f"{server}/api/v1/devices", data=body, headers=headers)
    with urllib.request.urlopen(request, timeout=30) as r:
        assert r.status == 201
        return str(json.load(r)["id"])


def _no_english(page: Any) -> None:
    """Check the page is in Malay, with no English sentence left on it."""
    assert page.get_attribute("html", "lang") == "ms"
    assert english_left(page.content()) == []


def _print_has_no_english(page: Any, tmp_path: Path) -> int:
    """Check the page printed to A4 holds no English sentence; return its number of pages."""
    sheets = chromium.printed(page, tmp_path)
    lines = [
        " ".join(unicodedata.normalize("NFKC", line).split())  # no "fi" ligature
        for sheet in sheets
        for line in sheet.extract_text().splitlines()
    ]
    assert english_left("".join(f"<p>{html.escape(line)}</p>" for line in lines)) == []
    page.emulate_media(media="screen")
    return len(sheets)


def _default_man(page: Any, form: str, answer: str) -> None:
    """Send ``form`` for the default man (75 kg, 175 cm, male) and wait for ``answer``."""
    page.fill("#mass", "75")
    page.fill("#height", "175")
    page.check(f"form#{form} input[name=sex][value=male]")
    page.click(f"form#{form} button[type=submit]")
    page.wait_for_selector(answer)


def test_a_technicians_whole_path_in_malay(page: Any, server: str, device: str, tmp_path: Path) -> None:
    page.goto(f"{server}/")
    page.click("nav.language a[hreflang=ms]")
    page.wait_for_selector("html[lang=ms]")
    _default_man(page, "calculator", "#results")
    _no_english(page)
    assert chromium.serious(page) == []
    result = str(page.url)
    assert _print_has_no_english(page, tmp_path / "report") >= 1

    page.click("a[href^='/motors?']")
    for name, value in MOTOR_FORM.items():
        page.fill(f"#{name}", value)
    page.click("form#motors button[type=submit]")
    page.wait_for_selector("#results")
    _no_english(page)

    page.goto(result)
    page.click("#simulate-link")
    page.wait_for_selector("#knee_peak")
    page.click("form#simulate button[type=submit]")
    page.wait_for_selector("#verdict")
    _no_english(page)

    page.goto(result.replace("/?", "/recorded?", 1).split("#")[0])
    rise = {"name": "rise.csv", "mimeType": "text/csv", "buffer": _recording()}
    page.set_input_files("#file", files=[rise])
    page.fill("#cutoff", "0")
    with page.expect_navigation():
        page.click("form#recorded button[type=submit]")
    page.wait_for_selector("#results")
    _no_english(page)

    page.click("nav a[href='/population']")
    page.click("form#population button[type=submit]")
    page.wait_for_selector("#results")
    _no_english(page)

    page.goto(f"{server}/devices")
    _no_english(page)
    page.goto(f"{server}/devices/{device}/fit")
    _default_man(page, "fit", "#fit-results")
    _no_english(page)
    assert chromium.serious(page) == []
    page.click("#sheet-link")
    page.wait_for_selector("#sheet-fit")
    _no_english(page)
    assert _print_has_no_english(page, tmp_path / "sheet") == 1
