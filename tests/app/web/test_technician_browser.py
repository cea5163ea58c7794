"""Issue 29 in one Chromium session: a technician through the calculator, /motors, /simulate and
/population, each change of the issue seen where the technician meets it.

The calculator asks about an assist typed as a fraction and leads with the answer line, saying
what its continuous torque is; the motor check gives its verdicts in numbers and its continuous
torque over the duty cycle; the simulation names the motor that fell short first; the population
takes pounds and feet and inches and gives each joint's coverage, naming the one that limits.
"""

from __future__ import annotations

import re
from typing import Any

import pytest

from tests.app.web import chromium
from tests.app.web.motor_form import MOTOR_FORM

pytestmark = [pytest.mark.browser, pytest.mark.pinocchio]


def _units_offered(page: Any) -> None:
    """Check the page offers the calculator's units: kg or lb, and cm, m or ft + in."""
    for name, values in (("mass_unit", ["kg", "lb"]), ("height_unit", ["cm", "m", "ftin"])):
        radios = page.locator(f"input[type=radio][name={name}]")
        assert [radios.nth(i).get_attribute("value") for i in range(radios.count())] == values, name


def _answer_says_continuous(page: Any, over: str, words: str) -> None:
    """Check the answer line leads with a line per actuator and names what its continuous torque is."""
    lines = page.locator("#actuator-answer li[data-joint]")
    assert lines.count() == 3
    basis = page.locator("#actuator-answer [data-continuous]")
    assert basis.get_attribute("data-continuous") == over
    assert words in basis.inner_text()


def _calculator(page: Any, server: str) -> str:
    """Return the result's address, after asking 165 lb, 5 ft 9 in at an assist typed as 0.3."""
    page.goto(f"{server}/")
    _units_offered(page)
    page.check("input[name=mass_unit][value=lb]")
    page.fill("#mass", "165")
    page.check("input[name=height_unit][value=ftin]")
    assert page.is_hidden("#height")
    page.fill("#height_ft", "5")
    page.fill("#height_in", "9")
    assert page.inner_text("#height-conversion") == "5 ft 9 in = 175.3 cm"
    page.check("input[name=sex][value=male]")
    question = chromium.asked_about_30_percent(page)
    question.get_by_role("link", name="Yes, 30 %").click()
    page.wait_for_selector("#results")
    _answer_says_continuous(page, "rise", "RMS over the rise")
    # rated at 30 %, for the patient in the units typed and in the others
    assert "30 % assist" in page.inner_text("#results .lede")
    assert "165 lb (74.8 kg), 5 ft 9 in (175.3 cm), male" in page.inner_text("section.assumptions")
    return str(page.url)


def _motors(page: Any) -> None:
    page.click("a[href^='/motors?']")
    for name, value in MOTOR_FORM.items():
        page.fill(f"#{name}", value)
    page.click("form#motors button[type=submit]")
    page.wait_for_selector("#results")
    _answer_says_continuous(page, "cycle", "RMS over the duty cycle")
    assert page.is_visible("#continuous-basis")
    verdicts = page.locator("#motor-results td[data-joint]").all_inner_texts()
    assert len(verdicts) == 3
    for text in verdicts:
        assert re.fullmatch(
            r"(passes|fails): (gives|reaches) [\d.]+ (N·m|rpm|W)\b.*, needs [\d.]+ (N·m|rpm|W).*", text
        ), text
        assert "% short" not in text


def _simulate(page: Any, result: str) -> None:
    page.goto(result)
    page.click("#simulate-link")
    page.wait_for_selector("#knee_peak")
    for name in ("knee_peak", "knee_cont"):  # only the knee motor made smaller
        page.fill(f"#{name}", f"{0.4 * float(page.input_value(f'#{name}')):.6g}")
    page.click("form#simulate button[type=submit]")
    page.wait_for_selector("#verdict")
    assert page.get_attribute("#verdict", "data-outcome") == "fails"
    first = page.locator("#reasons li").first
    assert first.get_attribute("data-joint") == "knee"
    assert "reached its torque limit first" in first.inner_text()
    _answer_says_continuous(page, "rise", "RMS over the rise")


def _population(page: Any) -> None:
    page.click("nav a[href='/population']")
    _units_offered(page)
    page.check("input[name=mass_unit][value=lb]")
    page.fill("#mass_min", "100")
    page.fill("#mass_max", "300")
    assert page.is_hidden("#height_min_ft")
    page.check("input[name=height_unit][value=ftin]")
    assert page.is_hidden("#height_min")
    for name, value in (
        ("height_min_ft", "5"),
        ("height_min_in", "0"),
        ("height_max_ft", "6"),
        ("height_max_in", "6"),
    ):
        page.fill(f"#{name}", value)
    for joint, capacity in (("ankle", "400"), ("knee", "150"), ("hip", "400")):
        page.fill(f"#cap_{joint}", capacity)
    page.click("form#population button[type=submit]")
    page.wait_for_selector("#results")
    _answer_says_continuous(page, "rise", "RMS over the rise")
    assert "governing patient" in page.inner_text("#continuous-basis")
    lines = page.locator("#coverage-joints li[data-joint]")
    assert lines.count() == 3
    limiting = page.locator("#coverage-joints li[data-limits=true]")
    assert limiting.count() == 1
    assert limiting.get_attribute("data-joint") == "knee"
    assert "the joint that limits" in limiting.inner_text()
    # the lightest and the shortest, as typed in lb and ft + in, are kept on the form
    assert page.is_checked("input[name=mass_unit][value=lb]")
    assert page.input_value("#height_max_in") == "6"


def test_a_technician_sees_each_change_of_issue_29(page: Any, server: str) -> None:
    result = _calculator(page, server)
    assert chromium.serious(page) == []
    _motors(page)
    _simulate(page, result)
    _population(page)
    assert chromium.serious(page) == []
