"""The page /simulate: motors at the rating, the verdict first, the same numbers as the API."""

from __future__ import annotations

import pytest
from bs4 import BeautifulSoup
from fastapi.testclient import TestClient

from app.main import app

pytestmark = pytest.mark.pinocchio

client = TestClient(app)
PATIENT = {"mass": "75", "height": "175", "sex": "male"}
API_PATIENT = {"patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}}


def _soup(query: dict[str, str], status: int = 200) -> BeautifulSoup:
    r = client.get("/simulate", params=query)
    assert r.status_code == status, r.text[:500]
    return BeautifulSoup(r.text, "html.parser")


def _value(soup: BeautifulSoup, name: str) -> str:
    field = soup.select_one(f"input#{name}")
    assert field is not None, name
    return str(field["value"])


def test_motors_start_at_the_rating_and_the_verdict_comes_first() -> None:
    soup = _soup(PATIENT)
    rated = client.post("/api/v1/simulate", json={"request": API_PATIENT}).json()
    for joint in ("ankle", "knee", "hip"):
        motor = rated["motors"][joint]
        assert float(_value(soup, f"{joint}_peak")) == pytest.approx(motor["peak_torque_nm"], rel=1e-5)
        assert float(_value(soup, f"{joint}_ratio")) == motor["gear_ratio"]
        assert float(_value(soup, f"{joint}_eff")) == pytest.approx(100 * motor["gear_efficiency"])
    verdict = soup.select_one("#verdict")
    assert verdict is not None
    assert verdict["data-outcome"] == "stands"
    results = soup.select_one("#results")
    assert results is not None
    assert results.find() == results.select_one("h2")
    assert results.select("svg.chart")  # the angle and torque-limit charts
    cell = soup.select_one("#joints tr[data-joint=knee] td[data-field=max_tracking_error_deg]")
    api = rated["joints"]["knee"]["max_tracking_error_deg"]
    assert cell is not None
    assert float(cell.text.rstrip("°")) == pytest.approx(api, abs=1e-3)


def _as_shown() -> dict[str, str]:
    """Return the query the page's form sends as it is first shown."""
    query = {**PATIENT, "run": "1"}
    for field in _soup(PATIENT).select("form#simulate input[type=text]"):
        query[str(field["name"])] = str(field["value"])
    return query


def test_an_edited_weak_knee_fails_naming_it() -> None:
    query = _as_shown()
    for key in ("knee_peak", "knee_cont"):
        query[key] = str(0.4 * float(query[key]))
    soup = _soup(query)
    assert soup.select_one("#verdict")["data-outcome"] == "fails"  # type: ignore[index]
    assert soup.select("#reasons li[data-joint=knee]")


def test_a_refused_motor_is_shown_beside_its_field() -> None:
    soup = _soup({**_as_shown(), "knee_peak": "0.1", "knee_cont": "0.5"}, status=422)
    assert soup.select_one("#results") is None
    assert soup.select_one("a[href='#knee_peak']") is not None


def test_without_a_patient_the_page_asks_for_one() -> None:
    soup = _soup({}, status=200)
    assert soup.select_one("form#simulate-patient [name=mass]") is not None
    assert soup.select_one("a[href='/']") is not None


def test_a_smaller_knee_motor_is_named_first_with_what_to_change() -> None:
    query = _as_shown()
    for key in ("knee_peak", "knee_cont"):
        query[key] = str(0.4 * float(query[key]))
    first = _soup(query).select_one("#reasons li")
    assert first is not None
    assert first["data-joint"] == "knee"
    assert first["data-cause"] == "torque_limit"
    text = " ".join(first.get_text().split())
    assert "reached its torque limit first" in text
    assert "a larger knee motor or gearbox, or a slower rise" in text


def test_the_answer_line_per_actuator_comes_with_the_verdict() -> None:
    soup = _soup(_as_shown())
    rated = client.post("/api/v1/estimate", json=API_PATIENT).json()["joints"]
    results = soup.select_one("#results")
    assert results is not None
    for joint in ("ankle", "knee", "hip"):
        peak = results.select_one(f"#actuator-answer li[data-joint={joint}] [data-field=peak_nm]")
        assert peak is not None
        assert float(peak.get_text().split()[0]) == round(rated[joint]["rated_peak_torque_nm"], 1)
    basis = results.select_one("#actuator-answer [data-continuous]")
    assert basis is not None
    assert basis["data-continuous"] == "rise"
