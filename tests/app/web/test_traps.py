"""Issue 29: values that gave a wrong answer silently are questioned or warned of on the pages."""

from __future__ import annotations

import pytest
from bs4 import BeautifulSoup
from fastapi.testclient import TestClient

from app.main import app

client = TestClient(app)
PATIENT = {"mass": "75", "mass_unit": "kg", "height": "175", "height_unit": "cm", "sex": "male"}


def _soup(path: str, query: dict[str, str], status: int = 200) -> BeautifulSoup:
    r = client.get(path, params=query or None)  # None: an answer's link keeps its own query
    assert r.status_code == status, r.text[:500]
    return BeautifulSoup(r.text, "html.parser")


def test_an_impossible_pace_shows_its_warning_in_place_of_the_ratings() -> None:
    soup = _soup("/", {**PATIENT, "pace": "custom", "t1": "0.1", "t2": "0.2"})
    warning = soup.select_one("#no-ratings")
    assert warning is not None
    assert "no patient can follow" in warning.get_text()
    assert "No patient can follow it" in soup.select_one("section.warnings").get_text()  # type: ignore[union-attr]
    # The ratings are there on request only: inside a closed disclosure.
    ratings = soup.select_one("#ratings")
    assert ratings is not None
    disclosure = ratings.find_parent("details")
    assert disclosure is not None
    assert disclosure.get("id") == "ratings-anyway"
    assert not disclosure.has_attr("open")
    assert soup.select_one("#ratings-anyway #needs") is not None


def test_a_pace_a_patient_can_follow_shows_the_ratings_plainly() -> None:
    soup = _soup("/", PATIENT)
    assert soup.select_one("#no-ratings") is None
    assert soup.select_one("#ratings").find_parent("details") is None  # type: ignore[union-attr]


def test_a_child_is_warned_at_the_top_of_the_result() -> None:
    soup = _soup("/", {**PATIENT, "mass": "25", "height": "120"})
    first = soup.select_one("section.warnings li")
    assert first is not None
    assert first.get_text().startswith("Uncertain for this patient")
    assert "a child" in first.get_text()


ASKED = {**PATIENT, "assist": "0.3"}


def _answers(soup: BeautifulSoup, field: str) -> dict[str, str]:
    """Return the question beside ``field``'s input: its answers' words to their links."""
    error = soup.select_one(f"#{field}-error")
    assert error is not None
    assert error.get_text().startswith("Did you mean")
    return {a.get_text(): str(a["href"]) for a in error.select(".answers a")}


def _knee(soup: BeautifulSoup) -> float:
    cell = soup.select_one("#ratings tr[data-joint=knee] td[data-field=rated_peak_torque_nm]")
    assert cell is not None
    return float(cell.get_text().split()[0])


def test_an_assist_typed_as_a_fraction_is_asked_about_and_nothing_computed() -> None:
    soup = _soup("/", ASKED, status=422)
    assert soup.select_one("#results") is None
    answers = _answers(soup, "assist")
    assert list(answers) == ["Yes, 30 %", "No, 0.3 % is right"]
    assert "Did you mean 30 %?" in soup.select_one(".error-summary").get_text()  # type: ignore[union-attr]
    meant = _soup(answers["Yes, 30 %"], {})
    full = _soup("/", PATIENT)
    assert _knee(meant) == pytest.approx(0.3 * _knee(full), abs=0.06)
    kept = _soup(answers["No, 0.3 % is right"], {})
    assert _knee(kept) == pytest.approx(0.003 * _knee(full), abs=0.06)
    assert "0.3 % assist" in kept.select_one("#results .lede").get_text()  # type: ignore[union-attr]
    # The value confirmed stays confirmed when the form is sent again, and only that value.
    assert kept.select_one("input[type=hidden][name=sure_assist]")["value"] == "0.3"  # type: ignore[index]
    _soup("/", {**ASKED, "assist": "0.4", "sure_assist": "0.3"}, status=422)


def test_a_gear_efficiency_typed_as_a_fraction_is_asked_about() -> None:
    soup = _soup("/", {**PATIENT, "gear": "100", "eff": "0.9"}, status=422)
    # 0.9 % is no gearbox the contract takes: only the suggestion is offered.
    assert list(_answers(soup, "eff")) == ["Yes, 90 %"]


@pytest.mark.parametrize(
    ("height", "unit", "answer", "meant"),
    [
        ("17", "m", "Yes, 1.70 m", "1.70 m (170 cm)"),
        ("175", "m", "Yes, 1.75 m", "1.75 m (175 cm)"),
        ("1.75", "cm", "Yes, 175 cm", "1.75 m (175 cm)"),
    ],
)
def test_a_height_in_the_other_unit_is_asked_about(height: str, unit: str, answer: str, meant: str) -> None:
    soup = _soup("/", {**PATIENT, "height": height, "height_unit": unit}, status=422)
    answers = _answers(soup, "height")
    assert list(answers) == [answer]  # the height as typed is no height: nothing to keep
    assert f"Did you mean {meant}?" in soup.select_one("#height-error").get_text()  # type: ignore[union-attr]
    centimetres = meant.split("(")[1].split()[0]
    same = _knee(_soup("/", {**PATIENT, "height": centimetres, "height_unit": "cm"}))
    assert _knee(_soup(answers[answer], {})) == pytest.approx(same, rel=1e-9)


@pytest.mark.parametrize(
    ("path", "status"),
    # The motor check answers 200 until its own form is sent, a patient to fix or not.
    [("/motors", 200), ("/simulate", 422), ("/sweep", 422), ("/recorded", 422)],
)
def test_every_page_with_the_patient_asks_the_same(path: str, status: int) -> None:
    soup = _soup(path, ASKED, status=status)
    text = soup.get_text()
    assert "Did you mean 30 %?" in text
    links = [a for a in soup.select(".answers a") if a.get_text() == "Yes, 30 %"]
    assert links
    assert all(str(a["href"]).startswith(f"{path}?") and "assist=30" in str(a["href"]) for a in links)


def test_the_population_asks_of_its_assist_and_heights() -> None:
    query = {"mass_min": "40", "mass_max": "140", "height_min": "1.5", "height_max": "200", "assist": "0.5"}
    soup = _soup("/population", {**query, "sex": "male", "pace": "typical"}, status=422)
    assert list(_answers(soup, "assist")) == ["Yes, 50 %", "No, 0.5 % is right"]
    assert list(_answers(soup, "height_min")) == ["Yes, 150 cm"]
