"""Every page that asks for the patient takes kg or lb and cm, m or ft + in (issue 29)."""

from __future__ import annotations

import re

import pytest
from bs4 import BeautifulSoup, Tag
from fastapi.testclient import TestClient

from app.main import app
from tests.app.web.motor_form import MOTOR_FORM

client = TestClient(app)
#: 160 lb and 5 ft 9 in: 72.57 kg and 1.7526 m (1 lb = 0.45359237 kg, 1 in = 0.0254 m).
IMPERIAL = {
    "mass": "160",
    "mass_unit": "lb",
    "height_unit": "ftin",
    "height_ft": "5",
    "height_in": "9",
    "sex": "male",
}


def _soup(html: str) -> BeautifulSoup:
    return BeautifulSoup(html, "html.parser")


def _one(soup: BeautifulSoup, selector: str) -> Tag:
    found = soup.select_one(selector)
    assert found is not None, selector
    return found


def _lede(html: str) -> tuple[float, float]:
    """Return the (body mass [kg], height [m]) a result page names its patient by."""
    text = " ".join(_soup(html).get_text(" ").split())
    found = re.search(r"([\d.]+) kg, ([\d.]+) m", text)
    assert found, text[:400]
    return float(found[1]), float(found[2])


@pytest.mark.parametrize("path", ["/motors", "/simulate", "/recorded", "/sweep"])
def test_a_page_opened_directly_offers_the_calculators_units(path: str) -> None:
    soup = _soup(client.get(path).text)
    for name, values in (("mass_unit", {"kg", "lb"}), ("height_unit", {"cm", "m", "ftin"})):
        assert {i["value"] for i in soup.select(f'input[type=radio][name="{name}"]')} == values, path
    for name in ("mass", "height", "height_ft", "height_in"):
        assert soup.select_one(f'input[name="{name}"]') is not None, (path, name)


def test_the_sweep_opened_directly_is_a_form_that_sweeps() -> None:
    form = _soup(client.get("/sweep").text).select_one("form#sweep")
    assert form is not None
    assert (form.get("method"), form.get("action")) == ("get", "/sweep")
    page = client.get("/sweep", params=IMPERIAL)
    assert page.status_code == 200
    assert _soup(page.text).select_one("#sweep-table") is not None
    assert _lede(page.text) == pytest.approx((72.6, 1.75), abs=0.06)


def test_the_sweep_refuses_a_patient_beside_the_fields() -> None:
    soup = _soup(client.get("/sweep", params={**IMPERIAL, "mass": "2000"}).text)
    assert soup.select_one("form#sweep .error-summary") is not None
    assert "lb" in _one(soup, "#mass-error").get_text()
    assert _one(soup, 'input[name="mass_unit"][value="lb"]').has_attr("checked")


def test_simulate_reads_pounds_and_feet() -> None:
    page = client.get("/simulate", params=IMPERIAL)
    assert _lede(page.text) == pytest.approx((72.6, 1.75), abs=0.06)


def test_motors_reads_pounds_and_feet_typed_on_the_page() -> None:
    page = client.post("/motors", data={**IMPERIAL, **MOTOR_FORM})
    assert page.status_code == 200, page.text[:300]
    assert _soup(page.text).select_one(".error-summary") is None
    metric = {"mass": "72.5747792", "height": "175.26", "sex": "male"}
    same = client.post("/motors", data={**MOTOR_FORM, **metric})
    assert (
        _one(_soup(page.text), "#results, table").get_text()
        == _one(_soup(same.text), "#results, table").get_text()
    )
