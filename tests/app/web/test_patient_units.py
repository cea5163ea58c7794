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


#: 100 to 300 lb and 5 ft 0 in to 6 ft 6 in: the same population as 45.359237 to 136.077711 kg
#: and 152.4 to 198.12 cm (1 lb = 0.45359237 kg, 1 in = 2.54 cm).
POPULATION = {"sex": "male", "pace": "typical"}
POPULATION_IMPERIAL = {
    **POPULATION,
    "mass_min": "100",
    "mass_max": "300",
    "mass_unit": "lb",
    "height_unit": "ftin",
    "height_min_ft": "5",
    "height_min_in": "0",
    "height_max_ft": "6",
    "height_max_in": "6",
}


def _ratings(html: str) -> list[str]:
    soup = _soup(html)
    assert soup.select_one(".error-summary") is None, soup.select_one(".error-summary")
    return [" ".join(td.get_text().split()) for td in soup.select("#population-ratings td")]


def test_the_population_offers_the_calculators_units() -> None:
    soup = _soup(client.get("/population").text)
    for name, values in (("mass_unit", {"kg", "lb"}), ("height_unit", {"cm", "m", "ftin"})):
        assert {i["value"] for i in soup.select(f'#population input[type=radio][name="{name}"]')} == values
    for end in ("min", "max"):
        for name in (f"mass_{end}", f"height_{end}", f"height_{end}_ft", f"height_{end}_in"):
            assert soup.select_one(f'#population input[name="{name}"]') is not None, name
    # kg and cm unless chosen otherwise, as the calculator
    assert _one(soup, '#population input[name="mass_unit"][value="kg"]').has_attr("checked")
    assert _one(soup, '#population input[name="height_unit"][value="cm"]').has_attr("checked")


def test_the_population_reads_pounds_and_feet_and_metres_as_the_calculator_does() -> None:
    metric = {**POPULATION, "mass_min": "45.359237", "mass_max": "136.077711"}
    expected = _ratings(
        client.get("/population", params={**metric, "height_min": "152.4", "height_max": "198.12"}).text
    )
    imperial = client.get("/population", params=POPULATION_IMPERIAL)
    assert imperial.status_code == 200
    assert _ratings(imperial.text) == expected
    metres = {**metric, "height_unit": "m", "height_min": "1.524", "height_max": "1.9812"}
    assert _ratings(client.get("/population", params=metres).text) == expected


def test_the_population_refuses_in_the_units_chosen() -> None:
    page = client.get("/population", params={**POPULATION_IMPERIAL, "mass_max": "2000", "height_max_ft": "9"})
    assert page.status_code == 422
    soup = _soup(page.text)
    assert (
        _one(soup, "#mass_max-error").get_text() == "Enter body masses from 22 to 772 lb, the lightest first."
    )
    assert _one(soup, "#height_max_ft-error").get_text() == (
        "Enter heights from 31.5 to 98.4 in in total, the shortest first."
    )
    assert _one(soup, 'input[name="mass_unit"][value="lb"]').has_attr("checked")
    assert _one(soup, 'input[name="height_unit"][value="ftin"]').has_attr("checked")
    missing = client.get(
        "/population", params={**POPULATION_IMPERIAL, "height_min_ft": "", "height_min_in": ""}
    )
    assert (
        _one(_soup(missing.text), "#height_min_ft-error").get_text()
        == "Enter the shortest height (feet and inches)."
    )
    # a height in metres typed as centimetres is asked about in metres
    asked = _soup(
        client.get(
            "/population",
            params={
                **POPULATION,
                "mass_min": "40",
                "mass_max": "140",
                "height_unit": "m",
                "height_min": "1.5",
                "height_max": "200",
            },
        ).text
    )
    assert [a.get_text() for a in asked.select("#height_max-error .answers a")] == ["Yes, 2.00 m"]
