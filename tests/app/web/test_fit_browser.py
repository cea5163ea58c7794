"""The technician's path through a device's fit in a real browser: Chromium through Playwright.

A device profile is stored through the API (its pages are another's work), then its fit page
is opened, three patients are fitted in the form's own units, and the settings sheet of the
last is printed to A4: one page holding the device, the verdict and the settings. The
fixtures and helpers are the browser tests' own (tests/app/web/conftest.py,
tests/app/web/chromium.py); the server here keeps its profiles in a folder of its own.
"""

from __future__ import annotations

import json
import unicodedata
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.app.fit_profile import KNEE_HIP
from tests.app.web import chromium
from tests.live import serve

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """A live server whose device store is a new SQLite file (not the checkout's data folder)."""
    with serve(env={"STS_DATA_DIR": str(tmp_path_factory.mktemp("data"))}) as live:
        yield live.base


def _post(server: str, path: str, body: dict[str, Any]) -> tuple[int, dict[str, Any]]:
    request = urllib.request.Request(
        f"{server}{path}", data=json.dumps(body).encode(), headers={"Content-Type": "application/json"}
    )
    with urllib.request.urlopen(request, timeout=30) as r:
        answer: dict[str, Any] = json.load(r)
        return r.status, answer


@pytest.fixture(scope="module")
def device(server: str) -> str:
    """The id of the 12 kg knee-hip exoskeleton, stored through the API from this machine."""
    status, made = _post(server, "/api/v1/devices", KNEE_HIP)
    assert status == 201
    return str(made["id"])


#: Three patients as the technician types them (each choice set: the form keeps the last
#: patient's), and the same patients as the API takes them.
PATIENTS = (
    (
        {"#mass": "75", "#height": "175"},
        {"sex": "male", "mass_unit": "kg", "height_unit": "cm", "pace": "typical"},
        {"patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}},
    ),
    (
        {"#mass": "150", "#height_ft": "5", "#height_in": "4"},
        {"sex": "female", "mass_unit": "lb", "height_unit": "ftin", "pace": "slow"},
        {
            "patient": {"body_mass_kg": 150 * 0.45359237, "height_m": 64 * 0.0254, "sex": "female"},
            "motion": {"phase1_duration_s": 0.35 * 3.0, "phase2_duration_s": 0.65 * 3.0},
        },
    ),
    (
        {"#mass": "118", "#height": "1.92", "#assist": "90"},
        {"sex": "male", "mass_unit": "kg", "height_unit": "m", "pace": "brisk"},
        {
            "patient": {"body_mass_kg": 118.0, "height_m": 1.92, "sex": "male"},
            "motion": {"phase1_duration_s": 0.35 * 1.5, "phase2_duration_s": 0.65 * 1.5},
            "assist_fraction": 0.9,
        },
    ),
)


def _fill(page: Any, typed: dict[str, str], chosen: dict[str, str]) -> None:
    for name, value in chosen.items():
        page.check(f"form#fit input[name={name}][value={value}]")
    for selector, value in typed.items():
        page.fill(selector, value)
    page.click("form#fit button[type=submit]")
    page.wait_for_selector("#fit-results")


def test_three_patients_fitted_then_the_sheet_printed_on_one_a4_page(
    page: Any, server: str, device: str, tmp_path: Path
) -> None:
    page.goto(f"{server}/devices/{device}/fit")
    assert page.inner_text("#profile [data-field=name]") == KNEE_HIP["name"]
    assert chromium.serious(page) == []
    verdicts = []
    for typed, chosen, body in PATIENTS:
        _fill(page, typed, chosen)
        _, api = _post(server, f"/api/v1/devices/{device}/fit", body)
        verdict = page.get_attribute("#verdict", "data-verdict")
        assert verdict == api["verdict"]
        for joint, limit in api["settings"]["joint_torque_limit_nm"].items():
            shown = page.inner_text(f"#fit-settings tr[data-joint={joint}] td")
            assert shown == f"{limit:.1f} N·m"
        phase2 = page.inner_text("#fit-settings [data-field=phase2_duration_s]")
        assert phase2.startswith(f"{api['settings']['phase2_duration_s']:.2f} s")
        verdicts.append(verdict)
    assert verdicts[0] == "fits"
    assert chromium.serious(page) == []

    page.click("#sheet-link")
    page.wait_for_selector("#sheet-fit")
    pages = chromium.printed(page, tmp_path)
    assert len(pages) == 1
    text = " ".join(unicodedata.normalize("NFKC", pages[0].extract_text()).split())  # no "ﬁ" ligature
    assert KNEE_HIP["name"] in text
    assert "version 1" in text
    assert ("It fits." if verdicts[-1] == "fits" else "It does not fit as asked.") in text
    assert "Settings to program" in text
    assert "Knee torque limit" in text
    assert "118 kg" in text  # the patient's measurements as typed
    assert "Signature" in text
    assert "Back to the fit" not in text  # no navigation in print


def test_at_390_px_the_fit_and_its_sheet_fit_the_screen(browser: Any, server: str, device: str) -> None:
    with chromium.opened(browser) as page:
        page.goto(f"{server}/devices/{device}/fit?mass=75&height=175&sex=male#answer")
        assert page.is_hidden(".height-imperial")  # the calculator's script runs here too
        assert chromium.overflow(page) == []
        page.goto(f"{server}/devices/{device}/fit/sheet?mass=75&height=175&sex=male")
        assert page.is_visible(".print-button")
        assert chromium.overflow(page) == []
