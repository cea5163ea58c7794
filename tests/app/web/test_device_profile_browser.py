"""The device pages in a real browser: Chromium through Playwright, against a live server.

A new user opens /devices, sets up a knee-hip exoskeleton through the form, sees it listed,
edits it into version 2 and finds the way to fit a patient with it. axe-core finds nothing
serious on any of the pages (WCAG 2.2 A/AA). The server runs on loopback without editor keys,
so changes need no sign-in (app/editors.py).
"""

from __future__ import annotations

import uuid
from typing import Any

import pytest

from tests.app.web import chromium

pytestmark = pytest.mark.browser

PARTS = {"dev_shank_mass": "1,5", "dev_thigh_mass": "2", "dev_thigh_com": "0.2", "dev_hat_mass": "3"}
KNEE = {"motor": "EC 45 + HD", "cont": "0.5", "peak": "1.5", "speed": "6000", "ratio": "100"}
HIP = {"motor": "EC 60 + HD", "cont": "0.8", "peak": "2.4", "speed": "5000", "ratio": "120"}


def _row(page: Any, name: str) -> Any:
    return page.locator("#device-list tbody tr", has=page.locator("[data-field=name]", has_text=name))


def _set_up(page: Any, name: str) -> None:
    page.click("#new-device")
    page.wait_for_selector("form#device-profile")
    assert chromium.serious(page) == []
    assert page.is_checked("input[name=device][value=exoskeleton]")  # a device: nothing worn is no choice
    assert page.locator("input[name=device][value=none]").count() == 0
    page.fill("#name", name)
    for field, typed in PARTS.items():
        page.fill(f"#{field}", typed)
    assert page.is_hidden("#knee_peak")  # a joint's motor is asked once it is ticked powered
    for joint, motor in (("knee", KNEE), ("hip", HIP)):
        page.check(f"#{joint}_powered")
        assert page.is_visible(f"#{joint}_peak")
        for key, typed in motor.items():
            page.fill(f"#{joint}_{key}", typed)
    assert page.is_hidden("#ankle_peak")
    page.click("form#device-profile button[type=submit]")
    page.wait_for_selector("#note")


def test_a_new_user_sets_up_an_exoskeleton_edits_it_and_finds_the_fit(page: Any, server: str) -> None:
    name = f"Knee-hip exo {uuid.uuid4().hex[:6]}"  # the live server's store is the test run's
    page.goto(f"{server}/")
    page.click("nav a[href='/devices']")
    page.wait_for_selector("#device-list")
    assert chromium.serious(page) == []
    _set_up(page, name)
    assert f"Saved the new device “{name}” (version 1)." in page.inner_text("#note")
    row = _row(page, name)
    assert row.locator("[data-field=total_mass_kg]").inner_text() == "10.0 kg"
    assert row.locator("[data-field=version]").inner_text() == "1"
    assert chromium.serious(page) == []
    row.locator("a.edit-link").click()
    page.wait_for_selector("form#device-profile")
    assert page.input_value("#dev_shank_mass") == "1.5"
    assert page.is_visible("#hip_peak")  # powered joints open with their motors shown
    page.fill("#knee_ratio", "120")
    page.fill("#notes", "Knee gearbox changed to 120:1.")
    page.click("form#device-profile button[type=submit]")
    page.wait_for_selector("#note")
    assert f"Saved “{name}” as version 2." in page.inner_text("#note")
    row = _row(page, name)
    assert row.locator("[data-field=version]").inner_text() == "2"
    profile_id = row.get_attribute("data-id")
    assert row.locator("a.fit-link").get_attribute("href") == f"/devices/{profile_id}/fit"
    row.locator("a.history-link").click()
    page.wait_for_selector("#history")
    assert "Knee gear ratio" in page.inner_text("#history li[data-version='2']")
    assert chromium.serious(page) == []


def test_a_refused_form_and_the_retire_question_are_accessible(page: Any, server: str) -> None:
    page.goto(f"{server}/devices/new")
    page.check("#knee_powered")
    page.click("form#device-profile button[type=submit]")
    page.wait_for_selector(".error-summary")
    assert page.get_attribute("#name", "aria-invalid") == "true"
    assert page.input_value("#dev_thigh_mass") == ""
    assert chromium.serious(page) == []
    name = f"Ankle exo {uuid.uuid4().hex[:6]}"
    page.goto(f"{server}/devices")
    _set_up(page, name)
    _row(page, name).locator("a.retire-link").click()
    page.wait_for_selector("form#retire")
    assert chromium.serious(page) == []
    page.click("form#retire button[type=submit]")
    page.wait_for_selector("#note")
    assert _row(page, name).count() == 0
    page.click("#retired-toggle")
    page.wait_for_selector("#device-list")
    assert _row(page, name).get_attribute("data-retired") == "true"


def test_at_390_px_the_device_pages_fit_the_screen(browser: Any, server: str) -> None:
    with chromium.opened(browser) as page:
        for path in ("/devices", "/devices/new"):
            page.goto(f"{server}{path}")
            assert chromium.overflow(page) == [], path
            assert chromium.serious(page) == [], path
