"""Issue 29: values that gave a wrong answer silently are questioned or warned of on the pages."""

from __future__ import annotations

from bs4 import BeautifulSoup
from fastapi.testclient import TestClient

from app.main import app

client = TestClient(app)
PATIENT = {"mass": "75", "mass_unit": "kg", "height": "175", "height_unit": "cm", "sex": "male"}


def _soup(path: str, query: dict[str, str], status: int = 200) -> BeautifulSoup:
    r = client.get(path, params=query)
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
