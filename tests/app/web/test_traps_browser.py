"""Issue 29 in a real browser: an assist typed as a fraction is asked about, then rated."""

from __future__ import annotations

from typing import Any

import pytest

from tests.app.web import chromium

pytestmark = pytest.mark.browser


def test_an_assist_of_0_3_asks_and_30_percent_is_rated(page: Any, server: str) -> None:
    page.goto(f"{server}/")
    page.fill("#mass", "75")
    page.fill("#height", "175")
    page.check("input[name=sex][value=male]")
    question = chromium.asked_about_30_percent(page)
    assert chromium.serious(page) == []
    question.get_by_role("link", name="Yes, 30 %").click()
    page.wait_for_selector("#results")
    assert page.input_value("#assist") == "30"
    api = chromium.api(
        server,
        {
            "patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"},
            "rating": {"assist_fraction": 0.3},
        },
    )
    assert chromium.rated(page, "knee") == round(api["joints"]["knee"]["rated_peak_torque_nm"], 1)
