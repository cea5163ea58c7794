"""The page in a real browser: Playwright driving Debian's Chromium against a live server.

Fill and submit, read the results, switch units, trigger an error, check that no request
leaves 127.0.0.1, take a screenshot and a print PDF (at most two A4 pages), and run
axe-core (WCAG 2.2 A/AA rules) with no serious or critical violations.
"""

from __future__ import annotations

import json
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from pypdf import PdfReader

from tests.live import serve

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"]
AXE_RULES = {"runOnly": {"type": "tag", "values": ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "wcag22aa"]}}


@pytest.fixture(scope="module")
def server() -> Iterator[str]:
    with serve() as live:
        yield live.base


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser: Any, server: str) -> Iterator[Any]:
    context = browser.new_context(viewport={"width": 1100, "height": 900})
    requests: list[str] = []
    page = context.new_page()
    console: list[str] = []
    page.on("request", lambda r: requests.append(r.url))
    page.on("console", lambda m: console.append(m.text))
    page.requests = requests
    yield page
    context.close()
    outside = [u for u in requests if not u.startswith(f"{server}/")]
    assert outside == []  # nothing leaves 127.0.0.1
    # The Content-Security-Policy refused nothing the pages need.
    assert [m for m in console if "Content Security Policy" in m] == []


def _api(server: str, request: dict[str, Any]) -> dict[str, Any]:
    req = urllib.request.Request(
        f"{server}/api/v1/estimate",
        data=json.dumps(request).encode(),
        headers={"Content-Type": "application/json"},
    )
    with urllib.request.urlopen(req, timeout=10) as r:
        result: dict[str, Any] = json.load(r)
    return result


def _rated(page: Any, joint: str) -> float:
    text = page.locator(f"#ratings tr[data-joint={joint}] td[data-field=rated_peak_torque_nm]").inner_text()
    return float(text.split()[0])


def _serious(page: Any) -> list[str]:
    from axe_playwright_python.sync_playwright import Axe

    violations = Axe().run(page, options=AXE_RULES).response["violations"]
    return [f"{v['id']}: {v['help']}" for v in violations if v["impact"] in ("serious", "critical")]


def test_fill_submit_and_read_results(page: Any, server: str, tmp_path: Path) -> None:
    page.goto(f"{server}/")
    page.fill("#mass", "82")
    page.fill("#height", "181")
    page.check("input[name=sex][value=female]")
    page.check("input[name=pace][value=slow]")
    page.fill("#gear", "80")
    page.click("button[type=submit]")
    page.wait_for_selector("#results")
    api = _api(
        server,
        {
            "patient": {"body_mass_kg": 82.0, "height_m": 1.81, "sex": "female"},
            "motion": {"phase1_duration_s": 0.35 * 3.0, "phase2_duration_s": 0.65 * 3.0},
            "rating": {"gear_ratio": 80.0},
        },
    )
    for joint in ("ankle", "knee", "hip"):
        assert _rated(page, joint) == round(api["joints"][joint]["rated_peak_torque_nm"], 1)
    assert "mass=82" in page.url  # a plain GET form: the result can be bookmarked
    assert _serious(page) == []
    page.screenshot(path=str(tmp_path / "result.png"), full_page=True)
    assert (tmp_path / "result.png").stat().st_size > 10_000
    page.emulate_media(media="print")
    page.pdf(path=str(tmp_path / "report.pdf"), format="A4", print_background=True)
    pages = PdfReader(str(tmp_path / "report.pdf")).pages
    assert 1 <= len(pages) <= 2
    text = " ".join(p.extract_text() for p in pages)
    assert "Inputs and assumptions" in text
    assert "STS Torque" in text


def test_unit_switch_converts_what_was_typed(page: Any, server: str) -> None:
    page.goto(f"{server}/")
    assert page.is_hidden("#height_ft")  # script shows only the chosen unit's inputs
    page.fill("#mass", "75")
    page.check("input[name=mass_unit][value=lb]")
    assert page.input_value("#mass") == "165.347"
    page.fill("#height", "175")
    page.check("input[name=height_unit][value=ftin]")
    assert page.is_visible("#height_ft")
    assert page.input_value("#height_ft") == "5"
    assert page.input_value("#height_in") == "8.9"
    page.check("input[name=height_unit][value=m]")
    assert page.input_value("#height") == "1.7501"  # 5 ft 8.9 in, kept to 0.1 mm
    page.check("input[name=sex][value=male]")
    page.click("button[type=submit]")
    page.wait_for_selector("#results")
    metric = _api(server, {"patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}})
    # 165.347 lb and 1.7501 m are 75.0000 kg and 1.7501 m: within display rounding of 75 kg, 1.75 m.
    assert _rated(page, "knee") == pytest.approx(metric["joints"]["knee"]["rated_peak_torque_nm"], abs=0.1)


def test_an_error_is_shown_beside_its_field(page: Any, server: str) -> None:
    page.goto(f"{server}/")
    page.fill("#mass", "seventy")
    page.fill("#height", "175")
    page.check("input[name=sex][value=male]")
    page.click("button[type=submit]")
    page.wait_for_selector("#mass-error")
    assert "Enter the body mass as a number" in page.inner_text("#mass-error")
    assert page.get_attribute("#mass", "aria-invalid") == "true"
    assert page.get_attribute("#mass", "aria-describedby") == "mass-error"
    assert page.input_value("#mass") == "seventy"
    assert page.locator("#results").count() == 0
    assert _serious(page) == []


def test_the_empty_form_is_accessible_by_keyboard(page: Any, server: str) -> None:
    page.goto(f"{server}/")
    assert _serious(page) == []
    page.keyboard.press("Tab")  # skip link first
    assert page.evaluate("document.activeElement.className") == "skip"
    page.keyboard.press("Enter")  # jumps past the header and its links
    page.keyboard.press("Tab")
    assert page.evaluate("document.activeElement.id") == "mass"


def test_the_local_api_docs_render_under_the_content_security_policy(page: Any, server: str) -> None:
    page.goto(f"{server}/docs")
    page.wait_for_selector(".opblock-summary-path", timeout=15000)
    paths = page.locator(".opblock-summary-path").all_inner_texts()
    assert "/api/v1/estimate" in [p.strip() for p in paths]
