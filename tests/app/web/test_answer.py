"""The answer a technician acts on: one line per actuator first, its assumptions, then the detail."""

from __future__ import annotations

import re

from bs4 import BeautifulSoup, Tag
from fastapi.testclient import TestClient

from app.main import app

client = TestClient(app)
QUERY = {"mass": "75", "mass_unit": "kg", "height": "175", "height_unit": "cm", "sex": "male"}
#: A population on the page, and the same through the API.
POPULATION_QUERY = "mass_min=40&mass_max=140&height_min=150&height_max=200&sex=male&pace=typical"
POPULATION = {
    "body_mass_kg": {"min": 40, "max": 140},
    "height_m": {"min": 1.5, "max": 2.0},
    "sexes": ["male"],
}


def _soup(query: dict[str, str]) -> BeautifulSoup:
    r = client.get("/", params=query)
    assert r.status_code == 200, r.text[:500]
    return BeautifulSoup(r.text, "html.parser")


def _number(tag: Tag | None) -> float:
    assert isinstance(tag, Tag)
    return float(re.sub(r"[^0-9.\-]", "", tag.get_text().split()[0]))


def _api(gear: float | None = None) -> dict[str, dict[str, float]]:
    rating = {} if gear is None else {"rating": {"gear_ratio": gear}}
    body = {"patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}, **rating}
    r = client.post("/api/v1/estimate", json=body)
    assert r.status_code == 200
    joints: dict[str, dict[str, float]] = r.json()["joints"]
    return joints


def test_the_answer_leads_the_result_with_the_ratings_of_the_api() -> None:
    soup = _soup({**QUERY, "gear": "50"})
    results = soup.select_one("#results")
    assert isinstance(results, Tag)
    first = results.find("section")
    assert isinstance(first, Tag)
    assert first.get("id") == "actuator-answer"
    joints = _api(50.0)
    for name, j in joints.items():
        line = soup.select_one(f"#actuator-answer li[data-joint={name}]")
        assert isinstance(line, Tag)
        assert _number(line.select_one("[data-field=peak_nm]")) == round(j["rated_peak_torque_nm"], 1)
        assert _number(line.select_one("[data-field=continuous_nm]")) == round(j["rated_rms_torque_nm"], 1)
        assert _number(line.select_one("[data-field=speed_rpm]")) == round(j["peak_speed_deg_s"] / 6, 1)
        assert _number(line.select_one("[data-field=power_w]")) == round(j["rated_peak_power_w"])
        motor = _number(line.select_one("[data-field=motor_continuous_nm]"))
        assert motor == round(j["motor_rms_torque_nm"], 3)
        assert _number(line.select_one("[data-field=motor_speed_rpm]")) == round(j["motor_peak_speed_rpm"])
        # the shaft gives the joint's power and the gearbox's loss (90 % efficient by default)
        assert _number(line.select_one("[data-field=motor_power_w]")) == round(j["rated_peak_power_w"] / 0.9)
    basis = soup.select_one("#actuator-answer [data-continuous]")
    assert isinstance(basis, Tag)
    assert basis["data-continuous"] == "rise"
    assert "safety factor 1.5 included" in soup.select_one("#actuator-answer-basis").get_text()  # type: ignore[union-attr]


def test_without_a_gearbox_the_answer_is_joint_side_only() -> None:
    soup = _soup(QUERY)
    assert soup.select("#actuator-answer li")
    assert not soup.select("#actuator-answer [data-field=motor_peak_nm]")


def test_the_assumptions_are_said_in_plain_words_beside_the_answer() -> None:
    soup = _soup(QUERY)
    items = {
        li["data-assumes"]: li.get_text(" ", strip=True)
        for li in soup.select("#plain-assumptions [data-assumes]")
    }
    assert set(items) == {"device", "arms", "legs", "table"}
    assert "No device weight is included" in items["device"]
    assert "young adult athletes" in items["table"]
    assert "together" in items["legs"]
    assert "push" in items["arms"]


def test_the_balance_line_cannot_be_read_as_needing_no_device() -> None:
    text = _soup(QUERY).select_one("#balance-verdict").get_text(" ", strip=True)  # type: ignore[union-attr]
    assert "without support" not in text.split(":")[0]
    assert text.startswith("Balance: with these motions the feet stay flat")
    assert "says nothing about the strength" in text


def test_the_engineering_detail_comes_after_the_answer_and_assumptions() -> None:
    soup = _soup(QUERY)
    blocks = (
        "#actuator-answer, #plain-assumptions, section.assumptions, section.equations, section.sensitivity, "
    )
    blocks += "section.simpler"
    found = [str(t.get("id") or t.get_attribute_list("class")[0]) for t in soup.select(blocks)]
    assert found == [
        "actuator-answer",
        "plain-assumptions",
        "assumptions",
        "equations",
        "sensitivity",
        "simpler",
    ]


def test_motors_leads_with_the_answer_and_names_continuous_as_the_calculator_does() -> None:
    from tests.app.web.motor_form import MOTOR_FORM

    r = client.post("/motors?mass=75&height=175&sex=male&gear=50", data=MOTOR_FORM)
    assert r.status_code == 200, r.text[:500]
    soup = BeautifulSoup(r.text, "html.parser")
    check = client.post(
        "/api/v1/motor-check",
        json={
            "request": {"patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}},
            "duty_cycle": {"rises_per_hour": 20, "standing_dwell_s": 30},
            "motors": [
                {
                    "name": "m",
                    "continuous_torque_nm": 1,
                    "peak_torque_nm": 3,
                    "max_speed_rpm": 3000,
                    "gear_ratio": 50,
                }
            ],
        },
    ).json()
    rise = _api()
    for name, c in check["cycle"]["joints"].items():
        line = soup.select_one(f"#actuator-answer li[data-joint={name}]")
        assert isinstance(line, Tag)
        assert _number(line.select_one("[data-field=peak_nm]")) == round(
            rise[name]["rated_peak_torque_nm"], 1
        )
        assert _number(line.select_one("[data-field=continuous_nm]")) == round(
            c["rated_cycle_rms_torque_nm"], 1
        )
        # the rise's RMS, the calculator's, is given beside the cycle's under its own name
        assert c["rated_rms_torque_nm"] == rise[name]["rated_rms_torque_nm"]
        cell = soup.select_one(f"#cycle tr[data-joint={name}] td[data-field=rated_rms_torque_nm]")
        assert _number(cell) == round(rise[name]["rated_rms_torque_nm"], 2)
        assert line.select_one("[data-field=motor_peak_nm]") is not None
    basis = soup.select_one("#actuator-answer [data-continuous]")
    assert isinstance(basis, Tag)
    assert basis["data-continuous"] == "cycle"
    assert soup.select_one("#continuous-basis") is not None


def test_population_gives_each_joints_coverage_and_names_the_one_that_limits() -> None:
    r = client.get(f"/population?{POPULATION_QUERY}&cap_ankle=400&cap_knee=150&cap_hip=400")
    assert r.status_code == 200, r.text[:500]
    soup = BeautifulSoup(r.text, "html.parser")
    lines = {str(li["data-joint"]): li for li in soup.select("#coverage-joints li")}
    assert set(lines) == {"ankle", "knee", "hip"}
    assert [j for j, li in lines.items() if li.get("data-limits")] == ["knee"]
    assert "the joint that limits" in lines["knee"].get_text()
    api = client.post(
        "/api/v1/population",
        json={**POPULATION, "coverage": {"ankle": 400, "knee": 150, "hip": 400}},
    ).json()["coverage"]
    assert api["limiting_joint"] == "knee"
    # the knee alone limits here, so the whole motor covers what the knee's rating covers
    assert api["covered_fraction"] == api["covered_fraction_by_joint"]["knee"]
    knee = _number(lines["knee"].select_one("[data-field=covered_fraction]"))
    assert knee == round(100 * api["covered_fraction_by_joint"]["knee"])


def test_population_leads_with_peak_rms_speed_and_power_like_the_calculator() -> None:
    soup = BeautifulSoup(client.get(f"/population?{POPULATION_QUERY}").text, "html.parser")
    api = client.post("/api/v1/population", json=POPULATION).json()["joints"]
    knee = api["knee"]
    g = knee["governing_patient"]
    # the governing patient's own estimate gives the same RMS, speed and power
    alone = client.post(
        "/api/v1/estimate",
        json={
            "patient": {"body_mass_kg": g["body_mass_kg"], "height_m": g["height_m"], "sex": g["sex"]},
            "motion": {
                "phase1_duration_s": g["phase1_duration_s"],
                "phase2_duration_s": g["phase2_duration_s"],
            },
        },
    ).json()["joints"]["knee"]
    assert knee["rated_rms_torque_nm"] == alone["rated_rms_torque_nm"]
    assert knee["peak_speed_deg_s"] == alone["peak_speed_deg_s"]
    line = soup.select_one("#actuator-answer li[data-joint=knee]")
    assert isinstance(line, Tag)
    assert _number(line.select_one("[data-field=peak_nm]")) == round(knee["rated_peak_torque_nm"], 1)
    assert _number(line.select_one("[data-field=continuous_nm]")) == round(knee["rated_rms_torque_nm"], 1)
    assert _number(line.select_one("[data-field=speed_rpm]")) == round(knee["peak_speed_deg_s"] / 6, 1)


def test_population_says_what_continuous_is_as_the_calculator_and_motors_do() -> None:
    # "Continuous" is the rise's RMS here, as no duty cycle is given: the page says so beside
    # the ratings, names whose RMS it is, and points to the duty cycle's, as /motors does.
    soup = BeautifulSoup(client.get(f"/population?{POPULATION_QUERY}").text, "html.parser")
    basis = soup.select_one("#actuator-answer [data-continuous]")
    assert isinstance(basis, Tag)
    assert basis["data-continuous"] == "rise"
    note = soup.select_one("#results #continuous-basis")
    assert isinstance(note, Tag)
    words = " ".join(note.get_text().split())
    assert "RMS over the rise" in words
    assert "governing patient" in words
    assert "duty cycle" in words
    assert note.select_one("a[href^='/motors']") is not None
    header = [" ".join(th.get_text().split()) for th in soup.select("#population-ratings thead th")]
    assert "Rated RMS torque, over the rise" in header
    api = client.post("/api/v1/population", json=POPULATION).json()["joints"]
    for joint, j in api.items():
        cell = soup.select_one(f"#population-ratings tr[data-joint={joint}] [data-field=rated_rms_torque_nm]")
        assert _number(cell) == round(j["rated_rms_torque_nm"], 1)
