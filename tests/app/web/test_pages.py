"""The technician's page through its HTML structure: form, results, errors, downloads."""

from __future__ import annotations

import json
import re
from typing import Any

import pytest
from bs4 import BeautifulSoup, Tag
from fastapi.testclient import TestClient

from app.main import app
from app.web import form_fields
from estimator.body.anthropometry import ANTHROPOMETRIC_TABLES, TABLES
from estimator.motion.trajectory import TRAJECTORIES, TRAJECTORY_KINDS

client = TestClient(app)
DEFAULT_QUERY = {"mass": "75", "mass_unit": "kg", "height": "175", "height_unit": "cm", "sex": "male"}


def _soup(query: dict[str, str] | None = None, status: int = 200) -> BeautifulSoup:
    r = client.get("/", params=query)
    assert r.status_code == status, r.text[:500]
    return BeautifulSoup(r.text, "html.parser")


def _api(request: dict[str, Any]) -> dict[str, Any]:
    r = client.post("/api/v1/estimate", json=request)
    assert r.status_code == 200
    result: dict[str, Any] = r.json()
    return result


def _cell(soup: BeautifulSoup, table: str, joint: str, field: str) -> float:
    cell = soup.select_one(f"#{table} tr[data-joint={joint}] td[data-field={field}]")
    assert isinstance(cell, Tag)
    return float(re.sub(r"[^0-9.\-]", "", cell.get_text().split()[0]))


def test_empty_form_has_every_input_labelled_and_no_results() -> None:
    soup = _soup()
    assert soup.select_one("form#calculator[method=get]") is not None
    controls = soup.select("form#calculator input[type=text], form#calculator select")
    assert len(controls) > 20
    for control in controls:
        label = soup.select_one(f"label[for={control['id']}]")
        assert label is not None, control["id"]
        assert label.get_text(strip=True), control["id"]
    for radio in soup.select("form#calculator input[type=radio]"):
        assert radio.find_parent("label") is not None
        assert radio.find_parent("fieldset").find("legend") is not None  # type: ignore[union-attr]
    assert soup.select_one("#results") is None
    # The advanced fields show the table values of a default patient as placeholders.
    assert soup.select_one("#thigh_mass")["placeholder"] == "10.62"  # type: ignore[index]


def test_results_show_the_same_numbers_as_the_api() -> None:
    soup = _soup({**DEFAULT_QUERY, "gear": "100", "seat": "45"})
    api = _api(
        {
            "patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"},
            "motion": {"seat_height_m": 0.45},
            "rating": {"gear_ratio": 100.0},
        }
    )
    for joint in ("ankle", "knee", "hip"):
        j = api["joints"][joint]
        assert _cell(soup, "ratings", joint, "rated_peak_torque_nm") == round(j["rated_peak_torque_nm"], 1)
        assert _cell(soup, "ratings", joint, "motor_peak_speed_rpm") == round(j["motor_peak_speed_rpm"])
        assert _cell(soup, "needs", joint, "peak_moment_nm") == round(j["peak_moment_nm"], 1)
        assert _cell(soup, "needs", joint, "rms_moment_nm") == round(j["rms_moment_nm"], 1)
        substituted = soup.select_one(
            f".equations li[data-joint={joint}] [data-field=closed_form_peak_moment_nm]"
        )
        assert substituted is not None
        assert float(substituted.get_text().split()[0]) == round(j["closed_form_peak_moment_nm"], 1)
    assert soup.select_one("#results svg title") is not None
    assert len(soup.select("#results figure svg")) == 2


def test_every_number_cell_and_what_if_change_is_the_apis() -> None:
    soup = _soup({**DEFAULT_QUERY, "gear": "100", "legs": "one", "assist": "80"})
    api = _api(
        {
            "patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"},
            "rating": {"gear_ratio": 100.0, "leg_share": 1.0, "assist_fraction": 0.8},
        }
    )
    cells = soup.select("#ratings td[data-field], #needs td[data-field]")
    assert len(cells) == 3 * (5 + 5)  # three joints; five rated and motor values, five needs
    for cell in cells:
        joint, text = cell.find_parent("tr")["data-joint"], cell.get_text().split()[0]  # type: ignore[index]
        shown = len(text.partition(".")[2])  # decimals on the page
        assert float(text) == round(api["joints"][joint][cell["data-field"]], shown), (joint, cell)
    # One actuator per joint (leg share 1) at 80 % assist with safety factor 1.5: a change of
    # the need times 1.2. Steps as the table's labels say.
    steps = {"body_mass": 10.0, "height": 0.05, "shank.mass_kg": 1.0, "shank.length_m": 0.01}
    steps |= {"thigh.mass_kg": 1.0, "thigh.length_m": 0.01, "hat.mass_kg": 5.0, "hat.com_from_hip_m": 0.01}
    changes = soup.select("#sensitivity td[data-change]")
    assert len(changes) == 3 * len(steps)
    for cell in changes:
        s = api["sensitivity"][cell["data-joint"]]
        key = str(cell["data-change"])
        slope = {"body_mass": s["body_mass_nm_per_kg"], "height": s["height_nm_per_m"]}.get(key)
        expected = (s["segments"][key] if slope is None else slope) * steps[key] * (1.0 * 0.8 * 1.5)
        assert float(cell.get_text().split()[0]) == round(expected, 1), (key, cell)


def test_imperial_units_convert_exactly() -> None:
    # 75 kg is 165.3466966 lb; 1.75 m is 68.8976378 in, 5 ft 8.8976378 in.
    metric = _soup(DEFAULT_QUERY)
    imperial = _soup(
        {
            "mass": "165.34669663",
            "mass_unit": "lb",
            "height_unit": "ftin",
            "height_ft": "5",
            "height_in": "8.8976378",
            "sex": "male",
        }
    )
    for joint in ("ankle", "knee", "hip"):
        assert _cell(imperial, "ratings", joint, "rated_peak_torque_nm") == _cell(
            metric, "ratings", joint, "rated_peak_torque_nm"
        )
    text = imperial.select_one(".assumptions").get_text()  # type: ignore[union-attr]
    assert "165.34669663 lb (75.0 kg), 5 ft 8.8976378 in (175.0 cm)" in text  # as typed, then metric


@pytest.mark.parametrize(
    ("query", "field", "message"),
    [
        ({**DEFAULT_QUERY, "mass": "heavy"}, "mass", "Enter the body mass as a number"),
        ({**DEFAULT_QUERY, "mass": "5"}, "mass", "from 10 to 350 kg"),
        ({**DEFAULT_QUERY, "mass": "2000", "mass_unit": "lb"}, "mass", "from 22 to 772 lb"),
        ({**DEFAULT_QUERY, "height": "nan"}, "height", "finite"),
        ({**DEFAULT_QUERY, "sex": ""}, "sex", "Choose female or male"),
        ({**DEFAULT_QUERY, "seat": "110"}, "seat", "higher than this patient's legs reach"),
        ({**DEFAULT_QUERY, "sf": "0.5"}, "sf", "from 1 to 10"),
        ({**DEFAULT_QUERY, "pace": "custom", "t2": "0.05"}, "t2", "phase 2 (rise) duration from 0.1 to 60 s"),
        ({**DEFAULT_QUERY, "hat_mass": "70"}, "hat_mass", "weigh more than the patient"),
    ],
)
def test_errors_reshow_the_form_beside_the_field(query: dict[str, str], field: str, message: str) -> None:
    soup = _soup(query, status=422)
    assert soup.select_one("#results") is None
    error = soup.select_one(f"#{field}-error")
    assert error is not None
    assert message in error.get_text()
    control = soup.select_one(f"#{field}") or soup.select_one(f"fieldset[aria-describedby={field}-error]")
    assert control is not None
    assert control["aria-invalid"] == "true"
    assert control["aria-describedby"] == f"{field}-error"
    if soup.select_one(f"input#{field}") is not None and field in query:
        assert control["value"] == query[field]  # what was typed comes back
    assert soup.select_one(".error-summary a") is not None


def test_what_was_typed_comes_back_as_typed_and_the_choices_stay_chosen() -> None:
    typed = {
        **DEFAULT_QUERY,
        "mass": '"><script>alert(1)</script>',
        "mass_unit": "lb",
        "height": "1.8",
        "height_unit": "m",
        "pace": "slow",
        "legs": "one",
        "trajectory": "joint_minimum_jerk",
        "hat_mass": "40",
    }
    soup = _soup(typed, status=422)
    assert soup.select_one("#mass")["value"] == typed["mass"]  # type: ignore[index]
    assert soup.select_one("#height")["value"] == "1.8"  # type: ignore[index]
    assert soup.select_one("#hat_mass")["value"] == "40"  # type: ignore[index]
    assert [s for s in soup.find_all("script") if not s.get("src")] == []  # nothing typed became markup
    # Only the refused field is marked invalid, and its error is the one message on the form.
    assert [c["id"] for c in soup.select("#calculator [aria-invalid=true]")] == ["mass"]
    assert [e["id"] for e in soup.select("#calculator .field p.error, #calculator fieldset p.error")] == [
        "mass-error"
    ]
    chosen = {
        "mass_unit": "lb",
        "height_unit": "m",
        "sex": "male",
        "pace": "slow",
        "seat_unit": "cm",  # not sent: the first choice
        "legs": "one",
        "trajectory": "joint_minimum_jerk",
    }
    for name, value in chosen.items():
        checked = soup.select(f"#calculator input[type=radio][name={name}][checked]")
        assert [c["value"] for c in checked] == [value], name


def test_fields_carry_their_unit_hint_and_this_patients_table_values() -> None:
    soup = _soup({**DEFAULT_QUERY, "mass": "100"})
    assert soup.select_one("label[for=assist] .unit").get_text() == "[%]"  # type: ignore[union-attr]
    hint = soup.select_one("#mass + p.hint")
    assert hint is not None
    assert hint.get_text() == "Required."
    # de Leva 1996 Table 4, male thigh 14.16 % of body mass: per leg for 100 kg, the blank
    # form's 10.62 for the table's 75 kg man.
    assert soup.select_one("#thigh_mass")["placeholder"] == "14.16"  # type: ignore[index]
    assert soup.select_one("#thigh_mass")["value"] == ""  # type: ignore[index]
    assert not soup.select("#calculator [aria-invalid]")


def test_downloads_are_the_apis_answers() -> None:
    r = client.get("/result.json", params=DEFAULT_QUERY)
    assert r.status_code == 200
    assert "attachment" in r.headers["content-disposition"]
    assert r.headers["cache-control"] == "no-store"
    patient = {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}
    api = _api({"patient": patient, "include_profile": True, "include_simpler_models": True})
    assert json.loads(r.text) == api
    csv = client.get("/result.csv", params=DEFAULT_QUERY)
    assert csv.status_code == 200
    assert csv.text.splitlines()[0].startswith("time_s,phase,")
    bad = client.get("/result.csv", params={**DEFAULT_QUERY, "mass": "x"})
    assert bad.status_code == 422
    assert bad.json()["errors"][0]["field"] == "mass"


def test_results_are_not_cached_and_scripts_are_external() -> None:
    r = client.get("/", params=DEFAULT_QUERY)
    assert r.headers["cache-control"] == "no-store"
    soup = BeautifulSoup(r.text, "html.parser")
    scripts = soup.find_all("script")
    assert scripts
    assert all(s.get("src") and not s.get_text(strip=True) for s in scripts)
    assert not [t for t in soup.find_all(True) if any(a.startswith("on") for a in t.attrs)]
    assert "http://" not in r.text.replace('xmlns="http://www.w3.org/2000/svg"', "")


def test_report_carries_inputs_assumptions_version_and_date() -> None:
    soup = _soup({**DEFAULT_QUERY, "table": "winter_2009"})
    text = soup.get_text(" ", strip=True)
    assert "Winter 2009 (Dempster)" in text
    assert "g = 9.80665" in text
    assert re.search(r"STS Torque \S+ · \d{4}-\d{2}-\d{2}", text)
    assert "seat-off hip" in text
    warnings = soup.select(".warnings li")
    assert any("male cadavers" in w.get_text() for w in warnings)


def _errors(query: dict[str, str]) -> dict[str, str]:
    """Return each refused field's message, as shown beside it, of a form that was refused."""
    soup = _soup(query, status=422)
    return {str(p["id"]).removesuffix("-error"): p.get_text() for p in soup.select("#calculator p.error")}


def test_a_range_message_says_what_the_rule_allows() -> None:
    # The contract takes an assist fraction above 0 (0 would need no device): the message
    # must not offer 0, and what it offers must be taken.
    message = _errors({**DEFAULT_QUERY, "assist": "0"})["assist"]
    assert "from 0" not in message
    assert message == "Enter the assist level above 0 and at most 100 %."
    # 0.01 % is taken once confirmed: unconfirmed, it asks whether 1 % was meant (issue 29).
    assert client.get("/", params={**DEFAULT_QUERY, "assist": "0.01"}).status_code == 422
    assert (
        client.get("/", params={**DEFAULT_QUERY, "assist": "0.01", "sure_assist": "0.01"}).status_code == 200
    )


def test_a_range_limit_is_written_as_a_plain_number() -> None:
    # Gear ratios go up to 10000: written as a number, not 1e+04.
    message = _errors({**DEFAULT_QUERY, "gear": "20000"})["gear"]
    assert message == "Enter the gear ratio from 1 to 10000 :1."
    assert client.get("/", params={**DEFAULT_QUERY, "gear": "10000"}).status_code == 200


def test_each_message_names_its_field() -> None:
    errors = _errors({**DEFAULT_QUERY, "mass": "heavy", "sf": "lots", "thigh_mass": "?"})
    assert set(errors) == {"mass", "sf", "thigh_mass"}
    assert len(set(errors.values())) == 3  # no two lines alike
    assert errors["mass"] == "Enter the body mass as a number, for example 72.5."
    assert errors["sf"].startswith("Enter the safety factor as a number")
    assert errors["thigh_mass"].startswith("Enter the thigh mass as a number")
    summary = [
        a.get_text() for a in _soup({**DEFAULT_QUERY, "mass": "x", "sf": "y"}, 422).select(".error-summary a")
    ]
    assert len(set(summary)) == 2


def test_empty_durations_take_the_defaults_the_hints_name() -> None:
    soup = _soup({**DEFAULT_QUERY, "pace": "custom"})
    hints = [p.get_text() for p in soup.select("#t1 ~ p.hint, #t2 ~ p.hint")]
    assert any("Default 0.7" in h for h in hints)
    assert any("Default 1.3" in h for h in hints)
    timing = soup.select_one(".assumptions").get_text(" ", strip=True)  # type: ignore[union-attr]
    assert "trunk lean 0.70 s, rise 1.30 s" in timing
    one = _soup({**DEFAULT_QUERY, "pace": "custom", "t1": "1.0"})
    assert "trunk lean 1.00 s, rise 1.30 s" in one.select_one(".assumptions").get_text(" ", strip=True)  # type: ignore[union-attr]


def test_every_refused_field_is_named_in_one_submit() -> None:
    # A word where a number belongs, a shank longer than any leg (the contract's range), a
    # trunk heavier than the patient (the estimator's check) and a seat no leg reaches:
    # all four at once, not one round each.
    errors = _errors(
        {**DEFAULT_QUERY, "thigh_mass": "ten", "shank_length": "5", "hat_mass": "70", "seat": "110"}
    )
    assert set(errors) == {"thigh_mass", "shank_length", "hat_mass", "seat"}
    assert "weigh more than the patient" in errors["hat_mass"]
    assert "higher than this patient's legs reach" in errors["seat"]
    assert "from 0" not in errors["shank_length"]
    assert "1.5 m" in errors["shank_length"]


def test_rise_means_phase_two_and_sit_to_stand_the_whole_motion() -> None:
    # docs/design/contract.md: phase2_duration_s is the rise, seat-off to standing; the pace is the whole
    # sit-to-stand, trunk lean included (docs/design/physics.md: 0.7 s + 1.3 s of a 2 s sit-to-stand).
    soup = _soup({**DEFAULT_QUERY, "pace": "slow"})
    text = soup.get_text(" ", strip=True)
    assert "whole rise" not in text
    legend = soup.select_one("#calculator fieldset.choice:has(input[name=pace]) legend")
    assert legend is not None
    assert "sit-to-stand" in legend.get_text()
    rises = {float(t) for t in re.findall(r"\brise (?:of |takes |, )?(\d+\.\d+) s", text)}
    assert rises == {round(0.65 * 3.0, 2)}  # every "rise ... s" is phase 2 of the slow pace
    totals = {float(t) for t in re.findall(r"sit-to-stand (?:of )?(\d+(?:\.\d+)?) s", text)}
    assert 3.0 in totals
    assert totals <= {1.5, 2.0, 3.0, 4.5}


IMPERIAL_QUERY = {
    "mass": "264",
    "mass_unit": "lb",
    "height_unit": "ftin",
    "height_ft": "6",
    "height_in": "1",
    "sex": "male",
    "seat": "18",
    "seat_unit": "in",
}


def test_the_result_page_shows_each_value_in_the_other_unit_without_script() -> None:
    # 264 lb x 0.45359237 = 119.748 kg; 73 in x 2.54 = 185.42 cm; 18 in = 45.72 cm.
    soup = _soup(IMPERIAL_QUERY)
    beside = {str(p["id"]): p.get_text(" ", strip=True) for p in soup.select("#calculator .conversion")}
    assert beside == {
        "mass-conversion": "264 lb = 119.7 kg",
        "height-conversion": "6 ft 1 in = 185.4 cm",
        "seat-conversion": "18 in = 45.7 cm",
    }
    assert soup.select_one("#mass")["value"] == "264"  # type: ignore[index]
    metric = _soup({**DEFAULT_QUERY, "seat": "45"})
    beside = {str(p["id"]): p.get_text(" ", strip=True) for p in metric.select("#calculator .conversion")}
    assert beside == {
        "mass-conversion": "75 kg = 165.3 lb",
        "height-conversion": "175 cm = 5 ft 8.9 in",
        "seat-conversion": "45 cm = 17.7 in",
    }


def test_the_report_echoes_the_inputs_in_the_units_entered() -> None:
    soup = _soup(IMPERIAL_QUERY)
    text = soup.select_one(".assumptions").get_text(" ", strip=True)  # type: ignore[union-attr]
    assert "264 lb (119.7 kg), 6 ft 1 in (185.4 cm), male" in text
    assert "seat 18 in (45.7 cm)" in text


ADVANCED = {
    "thigh_mass": "11.5",
    "hat_length": "0,9",
    "shank_inertia": "0.05",
    "foot_toe": "0.2",
    "seated_knee": "100",
    "standing_hip": "5",
    "seat_off_hip": "115",
}


def test_the_report_lists_every_value_entered_under_advanced() -> None:
    soup = _soup({**DEFAULT_QUERY, **ADVANCED})
    entered = soup.select(".assumptions .entered li")
    texts = [li.get_text(" ", strip=True) for li in entered]
    assert len(texts) == len(ADVANCED)
    # The table values of the blank form's placeholders (de Leva 1996 Table 4 for the 75 kg,
    # 1.75 m man): thigh 14.16 % of 75 kg = 10.62 kg per leg.
    assert "Thigh mass 11.5 kg (entered; table 10.62 kg)" in texts
    assert "Trunk (HAT) length 0.9 m (entered; table 0.8506 m)" in texts
    assert "Toe tip from the ankle 0.2 m (entered; table 0.2075 m)" in texts
    assert "Seated knee flexion 100° (entered)" in texts
    assert "Standing hip flexion 5° (entered)" in texts
    assert "Seat-off hip flexion 115° (entered)" in texts
    plain = _soup(DEFAULT_QUERY).select_one(".assumptions")
    assert plain is not None
    assert "entered" not in plain.get_text()


def test_the_report_has_lines_for_patient_and_clinician_that_are_never_sent() -> None:
    soup = _soup(DEFAULT_QUERY)
    lines = soup.select("#results .report-ids input")
    assert [str(i["id"]) for i in lines] == ["report-patient", "report-clinician"]
    for line in lines:
        assert not line.has_attr("name")
        assert not line.has_attr("form")
        assert line.find_parent("form") is None
        assert line["autocomplete"] == "off"
        label = soup.select_one(f"label[for={line['id']}]")
        assert label is not None
        assert label.get_text(strip=True)


def test_the_pages_offer_exactly_the_registries_tables_and_trajectories() -> None:
    # One registry each: the form's choices, the calculator's select and radios and the
    # population page's select name the same keys in the same order, with the entries' labels.
    assert form_fields.CHOICES["table"] == TABLES
    assert form_fields.CHOICES["trajectory"] == TRAJECTORIES
    soup = _soup()
    options = soup.select("form#calculator select#table option")
    assert [o["value"] for o in options] == list(TABLES)
    assert [o.get_text() for o in options] == [t.label for t in ANTHROPOMETRIC_TABLES.values()]
    radios = soup.select("form#calculator input[type=radio][name=trajectory]")
    assert [r["value"] for r in radios] == list(TRAJECTORIES)
    r = client.get("/population")
    assert r.status_code == 200
    population = BeautifulSoup(r.text, "html.parser").select("select#table option")
    assert [o["value"] for o in population] == list(TABLES)
    assert [o.get_text() for o in population] == [t.short_label for t in ANTHROPOMETRIC_TABLES.values()]
    assert [o["value"] for o in population if o.has_attr("selected")] == [TABLES[0]]


@pytest.mark.parametrize("trajectory", TRAJECTORIES)
def test_the_report_names_the_table_and_the_motion_from_their_entries(trajectory: str) -> None:
    for table in TABLES:
        soup = _soup({**DEFAULT_QUERY, "table": table, "trajectory": trajectory, "submitted": "1"})
        words = {
            dt.get_text(): dd.get_text()
            for dt, dd in zip(soup.select("dt"), soup.select("dt + dd"), strict=True)
        }
        assert words["Segment table"].startswith(ANTHROPOMETRIC_TABLES[table].label + ";")
        assert f"({TRAJECTORY_KINDS[trajectory].timing})" in words["Timing"]
