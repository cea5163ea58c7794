"""The Device worn section in a real browser: Chromium through Playwright, against a live server.

Choose an exoskeleton, enter its parts, Calculate: the answer is the API's for the patient
wearing it. The fixtures and helpers are the browser tests' own (tests/app/web/conftest.py,
tests/app/web/chromium.py).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.app.web import chromium, exoskeleton

pytestmark = pytest.mark.browser

PATIENT = {"body_mass_kg": 82.0, "height_m": 1.81, "sex": "female"}


def _choose_an_exoskeleton(page: Any, server: str) -> None:
    page.goto(f"{server}/")
    assert page.is_hidden(".device-details")  # nothing worn: no device inputs shown
    page.fill("#mass", "82")
    page.fill("#height", "181")
    page.check("input[name=sex][value=female]")
    page.check("input[name=device][value=exoskeleton]")
    assert page.is_visible("#dev_thigh_mass")
    assert page.is_hidden("#residual")  # a prosthesis' input
    assert page.is_hidden("input[name=side][value=left]")  # both legs: no side to say
    page.check("input[name=device_legs][value=one]")
    assert page.is_visible("input[name=side][value=left]")
    page.check("input[name=device_legs][value=both]")
    page.check("input[name=device_unit][value=lb]")
    assert page.inner_text("label[for=dev_thigh_mass] .unit") == "[lb]"
    page.check("input[name=device_unit][value=kg]")
    for name, value in exoskeleton.PART_INPUTS.items():
        page.fill(f"#{name}", value)
    page.click("button[type=submit]")
    page.wait_for_selector("#results")


def test_an_exoskeleton_chosen_and_entered_gives_the_apis_answer(page: Any, server: str) -> None:
    _choose_an_exoskeleton(page, server)
    api = chromium.api(server, {"patient": PATIENT, "device": exoskeleton.JSON})
    for joint in ("ankle", "knee", "hip"):
        assert chromium.rated(page, joint) == round(api["joints"][joint]["rated_peak_torque_nm"], 1)
    assert "device=exoskeleton" in page.url  # still a plain GET form: bookmarkable
    assert page.is_checked("input[name=device][value=exoskeleton]")
    assert page.input_value("#dev_hat_mass") == "6"
    assert chromium.serious(page) == []


def test_at_390_px_the_device_inputs_fit_the_screen(browser: Any, server: str) -> None:
    with chromium.opened(browser) as page:
        page.goto(f"{server}/")
        page.check("input[name=device][value=prosthesis]")
        assert page.is_visible("#residual")
        assert page.is_hidden("input[name=device_legs][value=one]")  # an exoskeleton's input
        assert chromium.overflow(page) == []


def test_the_exoskeleton_is_in_the_result_and_the_printed_report(
    page: Any, server: str, tmp_path: Path
) -> None:
    _choose_an_exoskeleton(page, server)
    summary = page.inner_text("#device-worn-summary")
    assert "the device's weight is included: 13.0 kg, of which 13.0 kg on the legs and trunk" in summary
    assert page.locator(".equations .device-term").count() == 3
    pages = chromium.printed(page, tmp_path)
    assert len(pages) <= 2
    assert "the device's weight is included" in " ".join(p.extract_text() for p in pages)


def test_the_population_page_shows_only_the_chosen_devices_inputs(page: Any, server: str) -> None:
    # The same section, the same script: nothing worn hides the device inputs; an exoskeleton
    # shows its legs and parts, and the population is computed wearing it.
    page.goto(f"{server}/population")
    assert page.is_hidden(".device-details")
    page.check("input[name=device][value=exoskeleton]")
    assert page.is_visible("#dev_thigh_mass")
    assert page.is_hidden("#residual")
    page.check("input[name=device_unit][value=lb]")
    assert page.inner_text("label[for=dev_thigh_mass] .unit") == "[lb]"
    page.fill("#dev_thigh_mass", "4.4")
    page.click("button[type=submit]")
    page.wait_for_selector("#device-worn-summary")
    assert "thigh 2.00 kg per leg" in page.inner_text("#device-worn-summary")
    assert page.is_visible("#dev_thigh_mass")  # the device stays shown as typed
    assert chromium.serious(page) == []
