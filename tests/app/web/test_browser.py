"""The page in a real browser: Playwright driving Debian's Chromium against a live server.

Fill and submit, read the results, switch units, trigger an error, check that no request
leaves 127.0.0.1, take a screenshot and a print PDF (at most two A4 pages), and run
axe-core (WCAG 2.2 A/AA rules) with no serious or critical violations.
"""

from __future__ import annotations

import urllib.parse
from pathlib import Path
from typing import Any

import pytest

from tests.app.web import chromium

pytestmark = pytest.mark.browser


def test_fill_submit_and_read_results(page: Any, server: str, tmp_path: Path) -> None:
    page.goto(f"{server}/")
    page.fill("#mass", "82")
    page.fill("#height", "181")
    page.check("input[name=sex][value=female]")
    page.check("input[name=pace][value=slow]")
    page.fill("#gear", "80")
    page.click("button[type=submit]")
    page.wait_for_selector("#results")
    api = chromium.api(
        server,
        {
            "patient": {"body_mass_kg": 82.0, "height_m": 1.81, "sex": "female"},
            "motion": {"phase1_duration_s": 0.35 * 3.0, "phase2_duration_s": 0.65 * 3.0},
            "rating": {"gear_ratio": 80.0},
        },
    )
    for joint in ("ankle", "knee", "hip"):
        assert chromium.rated(page, joint) == round(api["joints"][joint]["rated_peak_torque_nm"], 1)
    assert "mass=82" in page.url  # a plain GET form: the result can be bookmarked
    assert chromium.serious(page) == []
    page.screenshot(path=str(tmp_path / "result.png"), full_page=True)
    assert (tmp_path / "result.png").stat().st_size > 10_000
    pages = chromium.printed(page, tmp_path)
    assert 1 <= len(pages) <= 2
    text = " ".join(p.extract_text() for p in pages)
    assert "Inputs and assumptions" in text
    assert "STS Torque" in text


def test_unit_switch_keeps_what_was_typed_and_shows_the_other_unit(page: Any, server: str) -> None:
    page.goto(f"{server}/")
    assert page.is_hidden("#height_ft")  # script shows only the chosen unit's inputs
    page.fill("#mass", "120")
    page.check("input[name=mass_unit][value=lb]")
    assert page.input_value("#mass") == "120"  # the digits as typed: 120 lb now
    page.fill("#seat", "18")
    page.check("input[name=seat_unit][value=in]")
    assert page.input_value("#seat") == "18"
    page.check("input[name=mass_unit][value=kg]")
    assert page.inner_text("#mass-conversion") == "120 kg = 264.6 lb"
    page.check("input[name=mass_unit][value=lb]")
    assert page.inner_text("#mass-conversion") == "120 lb = 54.4 kg"  # 120 x 0.45359237
    assert page.inner_text("#seat-conversion") == "18 in = 45.7 cm"
    page.fill("#height", "185")
    assert page.inner_text("#height-conversion") == "185 cm = 6 ft 0.8 in"  # 72.83 in
    page.check("input[name=height_unit][value=ftin]")
    assert page.is_visible("#height_ft")
    assert page.input_value("#height_ft") == ""  # nothing typed there, nothing made up
    page.fill("#height_ft", "6")
    page.fill("#height_in", "1")
    assert page.inner_text("#height-conversion") == "6 ft 1 in = 185.4 cm"
    page.check("input[name=sex][value=male]")
    page.click("button[type=submit]")
    page.wait_for_selector("#results")
    assert page.input_value("#mass") == "120"
    metric = chromium.api(
        server,
        {
            "patient": {"body_mass_kg": 120 * 0.45359237, "height_m": 73 * 0.0254, "sex": "male"},
            "motion": {"seat_height_m": 18 * 0.0254},
        },
    )
    assert chromium.rated(page, "knee") == round(metric["joints"]["knee"]["rated_peak_torque_nm"], 1)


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
    assert chromium.serious(page) == []


def test_the_empty_form_is_accessible_by_keyboard(page: Any, server: str) -> None:
    page.goto(f"{server}/")
    assert chromium.serious(page) == []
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


def _fill_default_patient(page: Any) -> None:
    page.fill("#mass", "82")
    page.fill("#height", "181")
    page.check("input[name=sex][value=female]")


def _top_in_view(page: Any, selector: str) -> bool:
    return bool(
        page.evaluate(
            "s => { const r = document.querySelector(s).getBoundingClientRect();"
            " return r.top >= -1 && r.top < innerHeight; }",
            selector,
        )
    )


@pytest.mark.parametrize("script", [True, False], ids=["script", "no-script"])
def test_after_calculate_the_answer_is_in_view_and_has_focus(browser: Any, server: str, script: bool) -> None:
    with chromium.opened(browser, 1280, 900, java_script_enabled=script) as page:
        page.goto(f"{server}/")
        _fill_default_patient(page)
        page.click("button[type=submit]")
        page.wait_for_selector("#results")
        assert _top_in_view(page, "#results")
        assert page.evaluate("scrollY") > 0  # the results lie below the form: the page moved
        assert page.evaluate("document.activeElement.id") == "answer"
        assert page.evaluate("document.activeElement.contains(document.getElementById('results'))")
        # A refused value: the error summary is what comes into view, and takes the focus.
        page.fill("#mass", "heavy")
        page.fill("#sf", "lots")
        page.click("button[type=submit]")
        page.wait_for_selector(".error-summary")
        assert _top_in_view(page, ".error-summary")
        assert page.evaluate("document.activeElement.id") == "answer"
        assert page.evaluate("document.activeElement.querySelector('.error-summary') !== null")


def test_at_390_px_nothing_is_wider_than_the_screen(browser: Any, server: str) -> None:
    with chromium.opened(browser) as page:
        page.goto(f"{server}/")
        page.click("details.advanced summary")
        page.check("input[name=pace][value=custom]")
        assert chromium.overflow(page) == []
        page.goto(f"{server}/?mass=82&height=181&sex=female&gear=100&seat=45&thigh_mass=12")
        page.wait_for_selector("#results")
        assert chromium.overflow(page) == []
        assert chromium.serious(page) == []
        page.goto(f"{server}/?mass=heavy&height=181&sex=female&thigh_mass=x")
        assert chromium.overflow(page) == []


#: Every caution the estimator gives at once (floor_pulls excepted: it replaces the balance
#: one): Winter's male table for a woman, BMI 43, a height outside the equation's range,
#: overrides the equation misses, segments heavier than the body, a backward phase 1 and a
#: centre of pressure off the feet; with a gearbox, a seat height and Advanced values.
WORST = {
    "mass": "200",
    "height": "215",
    "sex": "female",
    "table": "winter_2009",
    "gear": "100",
    "seat": "50",
    "pace": "very_slow",
    "trajectory": "joint_minimum_jerk",
    "shank_mass": "9",
    "thigh_mass": "29",
    "hat_mass": "120",
    "hat_length": "1.0",
    "foot_toe": "0.25",
    "standing_hip": "5",
    "seat_off_hip": "75",
}


@pytest.mark.parametrize(
    ("query", "warnings"),
    [
        ({"mass": "200", "height": "175", "sex": "male", "gear": "100", "seat": "45"}, 1),
        (WORST, 7),
    ],
    ids=["issue-18", "every-warning"],
)
def test_the_printed_report_keeps_to_two_pages(
    page: Any, server: str, tmp_path: Path, query: dict[str, str], warnings: int
) -> None:
    page.goto(f"{server}/?{urllib.parse.urlencode(query)}")
    page.wait_for_selector("#results")
    assert page.locator(".warnings li").count() == warnings
    pages = chromium.printed(page, tmp_path)
    assert len(pages) <= 2
    text = " ".join(p.extract_text() for p in pages)
    assert "Before you use these numbers" in text
    assert "Inputs and assumptions" in text
    # Every value entered under Advanced is in the record, marked as entered.
    entered = [k for k in query if k in ("shank_mass", "thigh_mass", "hat_mass", "hat_length", "foot_toe")]
    assert text.count("(entered; table") == len(entered)
    assert text.count("(entered)") == len([k for k in query if k in ("standing_hip", "seat_off_hip")])


def test_the_report_carries_patient_and_clinician_typed_on_screen_only(
    page: Any, server: str, tmp_path: Path
) -> None:
    page.goto(f"{server}/?mass=82&height=181&sex=female")
    page.fill("#report-patient", "Ref 4711")
    page.fill("#report-clinician", "Dr Ada Example")
    page.fill("#mass", "83")
    page.click("button[type=submit]")  # a new calculation: the lines were never in the form
    page.wait_for_selector("#results")
    assert "4711" not in page.url
    assert "Ada" not in page.url
    page.fill("#report-patient", "Ref 4711")
    page.fill("#report-clinician", "Dr Ada Example")
    text = " ".join(p.extract_text() for p in chromium.printed(page, tmp_path))
    assert "Ref 4711" in text
    assert "Dr Ada Example" in text
    assert not [u for u in page.requests if "4711" in u or "Ada" in u]  # never sent


SIZING_PAGES = (
    "/motors",
    "/recorded",
    "/simulate",
    "/motors?mass=75&height=175&sex=male",
    "/recorded?mass=75&height=175&sex=male",
    "/simulate?mass=75&height=175&sex=male",
    "/population?mass_min=40&mass_max=140&height_min=150&height_max=200&pace=typical",
    "/population?mass_min=40&mass_max=140&height_min=150&height_max=200&sex=male&pace=typical&cap_knee=60",
    "/sweep?mass=75&height=175&sex=male",
    "/sweep",
    "/sweep?mass=2000&mass_unit=lb&height_unit=ftin&height_ft=5&height_in=9",
)


@pytest.mark.parametrize("path", SIZING_PAGES)
def test_the_sizing_pages_are_accessible_and_fit_390_px(browser: Any, server: str, path: str) -> None:
    # Opened directly or from a result, refused or answered: axe finds nothing serious, and
    # nothing is wider than a phone's screen.
    with chromium.opened(browser) as page:
        page.goto(f"{server}{path}")
        assert chromium.serious(page) == []
        assert chromium.overflow(page) == []


def test_a_motor_checked_on_the_page_is_accessible(page: Any, server: str) -> None:
    page.goto(f"{server}/motors")
    page.fill("#mass", "75")
    page.fill("#height", "175")
    page.check("input[name=sex][value=male]")
    for field, value in (("#m_name", "EC45"), ("#m_cont", "0.3"), ("#m_peak", "2.5"), ("#m_speed", "6000")):
        page.fill(field, value)
    page.fill("#m_ratio", "100")
    page.click("button[type=submit]")
    page.wait_for_selector("#motor-results")
    assert page.locator("#motor-results td").count() == 3
    assert chromium.serious(page) == []
