"""The motor check, recorded-rise and population pages as a technician uses them (issue 18)."""

from __future__ import annotations

import re
from urllib.parse import urlencode

import numpy as np
from bs4 import BeautifulSoup
from fastapi.testclient import TestClient

from app.main import app, create_app
from app.service.sizing import motors_from_csv
from app.settings import Settings
from app.web.form_fields import DEVICE_PART_FIELDS
from estimator.device import KINDS
from estimator.estimate.compute import estimate
from estimator.estimate.inputs import EstimateInput
from estimator.recorded.analysis import estimate_recorded
from estimator.recorded.recording import read_csv
from tests.app.web import exoskeleton
from tests.app.web.motor_form import MOTOR_FORM

client = TestClient(app)
QUERY = "mass=75&height=175&sex=male"


def _soup(html: str) -> BeautifulSoup:
    return BeautifulSoup(html, "html.parser")


def _cells(html: str) -> list[str]:
    return [" ".join(td.get_text().split()) for td in _soup(html).select("#motor-results td")]


def test_motor_verdicts_are_words() -> None:
    # A motor short of power at the knee: the verdict says which criterion, what the motor
    # gives and what is needed, in words, not a field name with a negative margin.
    weak = client.post(f"/motors?{QUERY}", data={**MOTOR_FORM, "m_power": "20"})
    assert weak.status_code == 200
    cells = _cells(weak.text)
    assert len(cells) == 3
    for cell in cells:
        assert "_" not in cell
        assert "margin" not in cell
        assert re.search(r"^(passes|fails): [a-z]+ .*needs [\d.]+ ", cell), cell
    assert any(re.search(r"^fails: gives 20 W, needs [\d.]+ W$", cell) for cell in cells), cells


def test_gear_efficiency_in_per_cent_or_as_a_fraction_in_the_form_and_the_csv() -> None:
    as_percent = _cells(client.post(f"/motors?{QUERY}", data={**MOTOR_FORM, "m_eff": "80"}).text)
    as_fraction = _cells(client.post(f"/motors?{QUERY}", data={**MOTOR_FORM, "m_eff": "0.8"}).text)
    assert as_percent == as_fraction
    header = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio,gear_efficiency\n"
    percent, problems = motors_from_csv(header + "EC45,0.3,2.5,6000,100,80\n")
    fraction, _ = motors_from_csv(header + "EC45,0.3,2.5,6000,100,0.8\n")
    assert not problems
    assert percent[0].gear_efficiency == fraction[0].gear_efficiency == 0.8
    page = _soup(client.get(f"/motors?{QUERY}").text)
    hint = " ".join(page.get_text().split())
    assert "gear_efficiency in per cent (0-1 also accepted)" in hint


def test_a_spreadsheet_csv_with_semicolons_and_decimal_commas_is_read() -> None:
    comma = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio\nEC45,0.3,2.5,6000,100\n"
    semicolon = "name;continuous_torque_nm;peak_torque_nm;max_speed_rpm;gear_ratio\nEC45;0,3;2,5;6000;100\n"
    read, problems = motors_from_csv(semicolon)
    assert not problems
    assert read == motors_from_csv(comma)[0]


def _recording_csv(separator: str, decimal: str) -> str:
    sc = estimate(EstimateInput(75.0, 1.75, "male")).scenario
    t = np.arange(0.0, sc.duration_s + 1e-9, 0.01)
    q = np.degrees(sc.motion_at(t).q)
    rows = [separator.join(("time_s", "ankle_dorsiflexion_deg", "knee_flexion_deg", "hip_flexion_deg"))]
    for ti, row in zip(t, q, strict=True):
        rows.append(separator.join(f"{v:.6f}".replace(".", decimal) for v in (ti, *row)))
    return "\n".join(rows) + "\n"


def test_a_recording_saved_by_a_spreadsheet_is_read() -> None:
    plain = estimate_recorded(EstimateInput(75.0, 1.75, "male"), read_csv(_recording_csv(",", ".")), 0.7)
    european = estimate_recorded(EstimateInput(75.0, 1.75, "male"), read_csv(_recording_csv(";", ",")), 0.7)
    for joint in ("ankle", "knee", "hip"):
        assert european.joints[joint].peak_nm == plain.joints[joint].peak_nm


def test_decimal_commas_in_a_comma_separated_recording_are_refused_in_words() -> None:
    text = _recording_csv(",", ",")  # every number split in two: more cells than columns
    r = client.post(
        "/recorded?" + QUERY, files={"file": ("rise.csv", text, "text/csv")}, data={"cutoff": "4"}
    )
    assert r.status_code == 422
    message = " ".join(_soup(r.text).select_one("#file-error").get_text().split())  # type: ignore[union-attr]
    assert "decimal comma" in message
    assert "semicolon" in message


def test_the_pages_upload_limits_come_from_the_settings() -> None:
    """A deployment's smaller limits refuse a recording or a motor list over them, beside the file."""
    small = TestClient(create_app(Settings(max_upload_bytes=100, max_csv_bytes=50, access_log=False)))
    recording = {"file": ("rise.csv", _recording_csv(",", "."), "text/csv")}
    r = small.post("/recorded?" + QUERY, files=recording, data={"cutoff": "4"})
    assert r.status_code == 422
    message = " ".join(_soup(r.text).select_one("#file-error").get_text().split())  # type: ignore[union-attr]
    assert message == "The file is larger than 0.0001 MB."
    header = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio\n"
    motors = {"file": ("m.csv", header + "EC45,0.3,2.5,6000,100\n" * 5, "text/csv")}
    r = small.post(f"/motors?{QUERY}", data={"rises": "20", "stand": "30"}, files=motors)
    assert r.status_code == 422
    refused = "The file is larger than this server takes (0.00005 MB): choose a shorter file."
    assert [li.get_text() for li in _soup(r.text).select(".error-summary li")] == [refused]
    assert (
        client.post(f"/motors?{QUERY}", data={"rises": "20", "stand": "30"}, files=motors).status_code == 200
    )


def test_no_closed_form_warning_on_a_measured_motion() -> None:
    # Slower and deeper than the model: the law's error is large, but a recording is not the
    # modelled rise the law describes, so it says nothing of it.
    sc = estimate(EstimateInput(75.0, 1.75, "male", phase1_duration_s=1.4, phase2_duration_s=2.6)).scenario
    t = np.arange(0.0, sc.duration_s + 1e-9, 0.01)
    q = np.degrees(sc.motion_at(t).q) * np.array([1.0, 1.1, 1.1])
    text = "time_s,ankle_dorsiflexion_deg,knee_flexion_deg,hip_flexion_deg\n" + "\n".join(
        f"{a:.4f},{b:.6f},{c:.6f},{d:.6f}" for a, (b, c, d) in zip(t, q, strict=True)
    )
    result = estimate_recorded(EstimateInput(75.0, 1.75, "male"), read_csv(text), 1.4)
    assert not any("closed-form" in w for w in result.warnings)


def test_motors_recorded_and_simulate_without_a_patient_show_their_blank_form() -> None:
    for path, form_id in (
        ("/motors", "motors"),
        ("/recorded", "recorded"),
        ("/simulate", "simulate-patient"),
    ):
        r = client.get(path)
        assert r.status_code == 200, path
        soup = _soup(r.text)
        form = soup.select_one(f"form#{form_id}")
        assert form is not None, path
        for name in ("mass", "height", "sex"):
            assert form.select_one(f'[name="{name}"]') is not None, (path, name)
    # Filled in on the page itself, the patient is the one the check runs for.
    posted = client.post("/motors", data={**MOTOR_FORM, "mass": "75", "height": "175", "sex": "male"})
    assert posted.status_code == 200
    assert _cells(posted.text) == _cells(client.post(f"/motors?{QUERY}", data=MOTOR_FORM).text)
    missing = client.post("/motors", data=MOTOR_FORM)
    assert missing.status_code == 422
    assert _soup(missing.text).select_one("#mass[aria-invalid=true]") is not None
    # The simulation's patient form is a GET form: typed in, the patient travels in the query.
    blank = client.get("/simulate?mass=&height=175&sex=male")
    assert blank.status_code == 422
    assert _soup(blank.text).select_one("#mass[aria-invalid=true]") is not None
    assert _soup(client.get(f"/simulate?{QUERY}").text).select_one("#verdict") is not None


def test_the_motor_name_is_text() -> None:
    name = _soup(client.get(f"/motors?{QUERY}").text).select_one("#m_name")
    assert name is not None
    assert name.get("inputmode") in (None, "text")


def test_population_needs_a_sex() -> None:
    r = client.get("/population?mass_min=40&mass_max=140&height_min=150&height_max=200&pace=typical")
    assert r.status_code == 422
    assert _soup(r.text).select_one("fieldset.checks[aria-invalid=true] legend") is not None
    assert "Tick at least one sex" in r.text


def test_population_answers_heights_in_cm_and_names_the_rise_as_the_calculator_does() -> None:
    r = client.get("/population?mass_min=40&mass_max=140&height_min=150&height_max=200&sex=male&pace=typical")
    cell = _soup(r.text).select_one("#population-ratings tr[data-joint=knee] td:last-child")
    assert cell is not None
    words = " ".join(cell.get_text().split())
    assert "200 cm" in words
    # "Rise" is phase 2 (seat-off to standing) on every page; the whole is the sit-to-stand.
    assert "rise 1.30 s" in words
    assert "sit-to-stand 2.00 s" in words


def test_a_favicon() -> None:
    page = _soup(client.get("/").text)
    icon = page.select_one('link[rel="icon"]')
    assert icon is not None
    assert client.get(str(icon["href"])).status_code == 200
    assert client.get("/favicon.ico").status_code == 200


def test_every_sizing_page_names_the_field_a_non_number_was_typed_in() -> None:
    # Two non-numbers on one page never give two identical lines: each names its field.
    pages = (
        client.get("/population?mass_min=x&mass_max=y&height_min=150&height_max=200&sex=male&pace=typical"),
        client.post(f"/motors?{QUERY}", data={**MOTOR_FORM, "m_cont": "x", "m_speed": "y"}),
        client.get(f"/simulate?{QUERY}&run=1&knee_peak=x&hip_peak=y"),
    )
    for page in pages:
        assert page.status_code == 422
        lines = [" ".join(li.get_text().split()) for li in _soup(page.text).select(".error-summary li")]
        assert len(lines) >= 2, lines
        assert len(set(lines)) == len(lines), lines
        assert all(re.match(r"^Enter the [a-z' -]+ as a number\.$", line) for line in lines), lines


POPULATION = "/population?mass_min=40&mass_max=140&height_min=150&height_max=200&sex=male&pace=typical"
SIMULATE_MOTORS = "&".join(
    f"{j}_{k}={v}"
    for j in ("ankle", "knee", "hip")
    for k, v in (("cont", 0.5), ("peak", 1), ("speed", 1000), ("ratio", 100))
)


def _summary(page: object) -> list[str]:
    return [" ".join(li.get_text().split()) for li in _soup(page.text).select(".error-summary li")]  # type: ignore[attr-defined]


def test_sizing_pages_refuse_in_the_products_words_and_the_pages_units() -> None:
    # Each refused value is named as the page labels it, with its range in the unit typed
    # (cm, per cent), never in the library's words.
    cases = {
        "/population?mass_min=40&mass_max=140&height_min=50&height_max=200&sex=male&pace=typical&assist=0": [
            "Enter heights from 80 to 250 cm, the shortest first.",
            "Enter the assist level above 0 and at most 100 %.",
        ],
        "/population?mass_min=140&mass_max=40&height_min=150&height_max=200&sex=male&pace=typical&sf=0.5": [
            "Enter body masses from 10 to 350 kg, the lightest first.",
            "Enter the safety factor from 1 to 10.",
        ],
        f"{POPULATION}&cap_knee=-3": ["Enter the knee's rated peak torque above 0 and at most 10000 N·m."],
        f"/simulate?{QUERY}&run=1&{SIMULATE_MOTORS}&knee_peak=0.1&hip_eff=3&rate=50": [
            "Enter a peak torque no smaller than the continuous torque.",
            "Enter the hip motor's gear efficiency from 5 to 100 %.",
            "Enter the sample rate from 100 to 10000 Hz.",
        ],
    }
    for url, expected in cases.items():
        page = client.get(url)
        assert page.status_code == 422, url
        assert _summary(page) == expected, url
    motors = {
        "m_peak": ("0", "Enter the motor's peak torque from 0.0001 to 5000 N·m."),
        "m_eff": ("3", "Enter the motor's gear efficiency from 5 to 100 %."),
        "m_cont": ("3", "Enter a peak torque no smaller than the continuous torque."),
    }
    for field, (typed, message) in motors.items():
        page = client.post(f"/motors?{QUERY}", data={**MOTOR_FORM, field: typed})
        assert page.status_code == 422, field
        assert _summary(page) == [message], field
    header = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio,gear_efficiency\n"
    _, problems = motors_from_csv(header + "EC45,0.3,2.5,6000,100,3\n")
    refused = 'gear_efficiency must be from 5 to 100 % (or the fraction); the cell reads "3"'
    assert [p.message for p in problems] == [refused]


def _text(soup: BeautifulSoup, selector: str) -> str:
    """Return the words of the element ``selector`` picks, white space folded."""
    element = soup.select_one(selector)
    assert element is not None, selector
    return " ".join(element.get_text().split())


def test_the_population_page_offers_the_calculators_device_section() -> None:
    population, calculator = _soup(client.get("/population").text), _soup(client.get("/").text)
    section = population.select_one("#population fieldset#device-worn")
    assert section is not None
    kinds = [str(i["value"]) for i in section.select("input[name=device]")]
    assert kinds == ["none", *KINDS]
    assert section.select_one("input[name=device][checked]")["value"] == "none"  # type: ignore[index]
    for name in ("device_name", "residual", *(f.name for f in DEVICE_PART_FIELDS)):
        assert section.select_one(f"input#{name}[name={name}]") is not None, name
    for name in ("device_legs", "side", "replaces", "device_unit"):
        assert section.select(f"input[type=radio][name={name}]"), name
    # One section, the calculator's: the same markup on both blank forms.
    assert str(section) == str(calculator.select_one("#calculator fieldset#device-worn"))
    # Nothing worn: no device in the result.
    plain = _soup(client.get(POPULATION).text)
    assert plain.select_one("#population-ratings") is not None
    assert plain.select_one("#device-worn-summary") is None


def test_a_population_wearing_an_exoskeleton_on_the_page_is_the_apis() -> None:
    page = client.get(f"{POPULATION}&{urlencode(exoskeleton.FORM)}")
    assert page.status_code == 200, page.text[:500]
    soup = _soup(page.text)
    api = client.post(
        "/api/v1/population",
        json={
            "body_mass_kg": {"min": 40, "max": 140},
            "height_m": {"min": 1.5, "max": 2.0},
            "sexes": ["male"],
            "motion": {"phase1_duration_s": 0.7, "phase2_duration_s": 1.3},
            "device": exoskeleton.JSON,
        },
    )
    assert api.status_code == 200
    answer = api.json()
    assert answer["exact"] is False
    for joint, rated in answer["joints"].items():
        cell = soup.select_one(
            f"#population-ratings tr[data-joint={joint}] [data-field=rated_peak_torque_nm]"
        )
        assert cell is not None
        assert cell.get_text() == f"{rated['rated_peak_torque_nm']:.1f} N·m", joint
    without = _soup(client.get(POPULATION).text)
    knee = "#population-ratings tr[data-joint=knee] [data-field=rated_peak_torque_nm]"
    assert float(_text(soup, knee).split()[0]) > float(_text(without, knee).split()[0])
    # The device is named, and that every grid patient was computed wearing it.
    worn = _text(soup, "#device-worn-summary")
    assert worn.startswith("Worn by every patient: exoskeleton, on both legs.")
    assert "shank 1.50 kg per leg, thigh 2.00 kg per leg, trunk 6.00 kg" in worn
    assert "every grid patient was computed wearing it" in worn
    assert f"How it was found: {answer['method']}." in _text(soup, "#results")
    # The form keeps the device as typed.
    assert soup.select_one("#dev_shank_mass")["value"] == "1,5"  # type: ignore[index]
    assert soup.select_one("input[name=device][value=exoskeleton]").has_attr("checked")  # type: ignore[union-attr]


def test_a_refused_device_value_on_the_population_page_is_named_beside_its_field() -> None:
    typed = urlencode({**exoskeleton.FORM, "dev_thigh_mass": "-2"})
    page = client.get(f"{POPULATION.replace('mass_min=40', 'mass_min=x')}&{typed}")
    assert page.status_code == 422
    soup = _soup(page.text)
    assert soup.select_one("#results") is None
    field = soup.select_one("#device-worn .field.invalid:has(#dev_thigh_mass)")
    assert field is not None
    assert soup.select_one("#dev_thigh_mass")["aria-describedby"] == "dev_thigh_mass-error"  # type: ignore[index]
    message = "Enter the thigh part's mass from 0 to 100 kg."
    assert field.select_one("p.error#dev_thigh_mass-error").get_text() == message  # type: ignore[union-attr]
    # Every refusal at once, the page's and the device's, each linked to its field.
    links = {str(a["href"]): a.get_text() for a in soup.select(".error-summary li a")}
    assert links == {"#mass_min": "Enter the lightest body mass as a number.", "#dev_thigh_mass": message}
