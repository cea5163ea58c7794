"""The fit pages through their HTML: the stored device, the patient's form, the fit, the sheet, the CSV.

The same patient goes through the form (in the form's units) and through the API, and the
numbers agree; bad input re-shows the form with messages naming the fields, never a 500;
the calculator offers the stored live profiles and sums up the chosen one's fit.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Iterator
from typing import Any, Final

import pytest
from bs4 import BeautifulSoup, Tag
from fastapi.testclient import TestClient

from app.main import create_app
from app.middleware import ACCESS_LOG
from app.settings import Settings
from tests.app.api.device_profiles import DEVICES, LOOPBACK, client_on
from tests.app.fit_profile import KNEE_HIP, MAN, weak

UNKNOWN = "0b7e4c2a-1d3f-4a5b-8c6d-7e8f9a0b1c2d"
PATIENT = {"mass": "75", "mass_unit": "kg", "height": "175", "height_unit": "cm", "sex": "male"}


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    url = f"sqlite:///{tmp_path_factory.mktemp('db') / 'profiles.sqlite3'}"
    with client_on(url) as c:
        yield c


@pytest.fixture(scope="module")
def knee_hip(client: TestClient) -> str:
    r = client.post(DEVICES, json=KNEE_HIP)
    assert r.status_code == 201, r.text
    return str(r.json()["id"])


@pytest.fixture(scope="module")
def weak_knee(client: TestClient) -> str:
    r = client.post(DEVICES, json=weak())
    assert r.status_code == 201, r.text
    return str(r.json()["id"])


def _soup(
    client: TestClient, path: str, query: dict[str, str] | None = None, status: int = 200
) -> BeautifulSoup:
    r = client.get(path, params=query)
    assert r.status_code == status, r.text[:800]
    assert r.headers["cache-control"] == "no-store"
    return BeautifulSoup(r.text, "html.parser")


def _text(soup: BeautifulSoup, selector: str) -> str:
    found = soup.select_one(selector)
    assert isinstance(found, Tag), selector
    return " ".join(found.get_text().split())


def _number(text: str, after: str = "") -> float:
    """Return the first number in ``text`` after ``after``."""
    found = re.search(r"-?\d+(?:\.\d+)?", text.split(after, 1)[1] if after else text)
    assert found is not None, text
    return float(found.group(0))


def _field(tag: Tag, name: str) -> float:
    """Return the number of the element of ``tag`` whose data-field is ``name``."""
    found = tag.select_one(f"[data-field={name}]")
    assert found is not None, name
    return _number(found.get_text())


def _at_speed(text: str) -> tuple[float, float, float]:
    """Return (torque given [N*m], speed [rpm], torque needed [N*m]) of a torque-at-speed verdict."""
    found = re.fullmatch(r"Torque at speed: gives ([\d.]+) N·m at ([\d.]+) rpm, needs ([\d.]+) N·m", text)
    assert found is not None, text
    return float(found[1]), float(found[2]), float(found[3])


def _api(client: TestClient, profile_id: str, body: dict[str, Any]) -> dict[str, Any]:
    r = client.post(f"{DEVICES}/{profile_id}/fit", json=body)
    assert r.status_code == 200, r.text
    answer: dict[str, Any] = r.json()
    return answer


def test_the_page_shows_the_stored_device_and_an_empty_form(client: TestClient, knee_hip: str) -> None:
    soup = _soup(client, f"/devices/{knee_hip}/fit")
    assert _text(soup, "#profile [data-field=name]") == KNEE_HIP["name"]
    assert _text(soup, "#profile [data-field=version]") == "1"
    assert _text(soup, "#profile-parts [data-field=total_mass_kg]") == "12.0"
    assert [tr["data-joint"] for tr in soup.select("#profile-actuators tr[data-joint]")] == ["knee", "hip"]
    assert "255.0 N·m" in _text(soup, "#profile-actuators tr[data-joint=knee]")
    assert "ankle" in _text(soup, "#profile")  # unpowered, said so
    form = soup.select_one("form#fit[method=get]")
    assert isinstance(form, Tag)
    for name in ("mass", "mass_unit", "height", "height_unit", "height_ft", "sex", "pace", "assist", "rises"):
        assert form.select_one(f"[name={name}]") is not None, name
    for control in form.select("input[type=text], select"):
        assert soup.select_one(f"label[for={control['id']}]") is not None, control["id"]
    assert soup.select_one("#fit-results") is None


def test_the_fit_through_the_form_is_the_apis(client: TestClient, knee_hip: str) -> None:
    soup = _soup(client, f"/devices/{knee_hip}/fit", PATIENT)
    api = _api(client, knee_hip, {"patient": MAN})
    assert soup.select_one("#verdict")["data-verdict"] == api["verdict"] == "fits"  # type: ignore[index]
    assert _text(soup, "#verdict").startswith("It fits.")
    for joint, answer in api["joints"].items():
        row = _text(soup, f"#fit-joints tr[data-joint={joint}]")
        assert "passes" in row
        at_joint = _text(soup, f"#fit-joints tr[data-joint={joint}] [data-field=joint_torque]")
        assert (
            at_joint
            == f"needs {answer['rated_peak_torque_nm']:.1f} N·m, gives {answer['capacity_nm']:.1f} N·m"
        )
        limit = _text(soup, f"#fit-settings tr[data-joint={joint}] td")
        assert _number(limit) == round(api["settings"]["joint_torque_limit_nm"][joint], 1)
    fastest = api["fastest_phase2_duration_s"]["device"]
    assert _number(_text(soup, "#fastest [data-field=device]")) == round(fastest, 2)
    assert "torque at speed" in _text(soup, "#fastest")
    heaviest = _text(soup, "#heaviest [data-field=heaviest_patient_kg]")
    assert _number(heaviest) == round(api["heaviest_patient_kg"], 1)
    assert _number(_text(soup, "#max-assist [data-field=max_assist_fraction]")) == 100
    assert _text(soup, "#fit-settings [data-field=phase2_duration_s]") == "1.30 s"
    links = {str(a["id"]): str(a["href"]) for a in soup.select("#fit-links a[id]")}
    assert links["sheet-link"].startswith(f"/devices/{knee_hip}/fit/sheet?")
    assert links["setpoints-link"].startswith(f"/devices/{knee_hip}/fit/setpoints.csv?")


def test_pounds_and_feet_are_the_same_patient_as_the_api_in_si(client: TestClient, knee_hip: str) -> None:
    typed = {"mass": "190", "mass_unit": "lb", "height_unit": "ftin", "height_ft": "5", "height_in": "11",
             "sex": "female", "pace": "slow", "assist": "80", "rises": "10"}  # fmt: skip
    soup = _soup(client, f"/devices/{knee_hip}/fit", typed)
    body = {
        "patient": {"body_mass_kg": 190 * 0.45359237, "height_m": 71 * 0.0254, "sex": "female"},
        "motion": {"phase1_duration_s": 0.35 * 3.0, "phase2_duration_s": 0.65 * 3.0},
        "assist_fraction": 0.8,
        "duty_cycle": {"rises_per_hour": 10},
    }
    api = _api(client, knee_hip, body)
    assert soup.select_one("#verdict")["data-verdict"] == api["verdict"]  # type: ignore[index]
    for joint, limit in api["settings"]["joint_torque_limit_nm"].items():
        assert _number(_text(soup, f"#fit-settings tr[data-joint={joint}] td")) == round(limit, 1)
    assert _text(soup, "#fit-settings [data-field=assist_fraction]").startswith("80 %")
    assert "190 lb = 86.2 kg" in _text(soup, "#mass-conversion")


def test_a_weak_knee_fails_with_its_numbers_and_the_settings_that_fit(
    client: TestClient, weak_knee: str
) -> None:
    soup = _soup(client, f"/devices/{weak_knee}/fit", PATIENT)
    api = _api(client, weak_knee, {"patient": MAN})
    assert soup.select_one("#verdict")["data-verdict"] == "does_not_fit"  # type: ignore[index]
    assert "The knee fails" in _text(soup, "#verdict")
    knee = soup.select_one("#fit-joints tr[data-joint=knee]")
    assert isinstance(knee, Tag)
    assert knee["data-pass"] == "false"
    assert "short" in _text(knee, "[data-field=margin]")  # type: ignore[arg-type]
    # the shortfall in numbers, where the motor is closest to its line (the torque at speed)
    assert api["joints"]["knee"]["limiting"] == "torque_speed"
    gives, rpm, needs = _at_speed(_text(knee, "[data-field=limiting]"))  # type: ignore[arg-type]
    assert needs > gives > 0
    assert rpm > 0
    assert _text(knee, "[data-field=joint_torque]").endswith("gives 25.5 N·m")  # type: ignore[arg-type]
    assigned = api["settings"]["assist_fraction"]
    assert _text(soup, "#fit-settings [data-field=assist_fraction]").startswith(f"{100 * assigned:.0f} %")


@pytest.mark.parametrize(
    ("typed", "fields"),
    [
        ({"mass": "heavy"}, ["mass"]),
        ({"mass": "5"}, ["mass"]),
        ({"height": ""}, ["height"]),
        ({"rises": "0", "stand": "-3", "rate": "20"}, ["rises", "stand", "rate"]),
        ({"rises": "500", "stand": "60"}, ["rises"]),  # no time left to sit: the domain's refusal
        ({"assist": "150"}, ["assist"]),
        ({"seat": "120"}, ["seat"]),
    ],
)
def test_bad_input_reshows_the_form_naming_the_fields(
    client: TestClient, knee_hip: str, typed: dict[str, str], fields: list[str]
) -> None:
    soup = _soup(client, f"/devices/{knee_hip}/fit", {**PATIENT, **typed}, status=422)
    summary = [a["href"] for a in soup.select(".error-summary a")]
    assert summary == [f"#{f}" for f in fields]
    for name in fields:
        assert soup.select_one(f"#{name}-error") is not None, name
    assert soup.select_one("#fit-results") is None
    assert soup.select_one("#mass")["value"] == {**PATIENT, **typed}["mass"]  # type: ignore[index]


def test_unknown_and_retired_devices_are_pages_not_errors(client: TestClient) -> None:
    soup = _soup(client, f"/devices/{UNKNOWN}/fit", PATIENT, status=404)
    assert "No such device" in _text(soup, "#problem")
    soup = _soup(client, "/devices/nonsense/fit", status=404)
    assert soup.select_one("#problem") is not None
    made = client.post(DEVICES, json={**KNEE_HIP, "name": "Soon retired"}).json()["id"]
    assert client.delete(f"{DEVICES}/{made}").status_code == 200
    soup = _soup(client, f"/devices/{made}/fit", PATIENT, status=409)
    assert "retired" in _text(soup, "#problem")


def test_an_earlier_version_is_fitted_when_the_query_asks(client: TestClient) -> None:
    made = client.post(DEVICES, json={**KNEE_HIP, "name": "Changed later"})
    where, tag = made.headers["location"], made.headers["etag"]
    changed = client.put(where, json=weak(name="Changed later"), headers={"If-Match": tag})
    assert changed.status_code == 200
    profile_id = made.json()["id"]
    now = _soup(client, f"/devices/{profile_id}/fit", PATIENT)
    assert now.select_one("#verdict")["data-verdict"] == "does_not_fit"  # type: ignore[index]
    pinned = _soup(client, f"/devices/{profile_id}/fit", {**PATIENT, "version": "1"})
    assert _text(pinned, "#profile [data-field=version]") == "1"
    assert pinned.select_one("#verdict")["data-verdict"] == "fits"  # type: ignore[index]
    assert pinned.select_one("form#fit input[name=version]")["value"] == "1"  # type: ignore[index]


def test_the_sheet_holds_the_device_the_patient_as_typed_and_the_settings(
    client: TestClient, knee_hip: str
) -> None:
    typed = {**PATIENT, "mass": "165,5", "mass_unit": "lb"}
    soup = _soup(client, f"/devices/{knee_hip}/fit/sheet", typed)
    assert KNEE_HIP["name"] in _text(soup, "#sheet-device")
    assert "version 1" in _text(soup, "#sheet-device")
    assert _text(soup, "[data-field=mass]") == "165.5 lb (75.1 kg)"
    assert _text(soup, "[data-field=height]") == "175 cm"
    assert soup.select_one("#verdict") is not None
    assert soup.select_one("#fit-settings tr[data-joint=knee]") is not None
    assert soup.select_one(".sheet-sign") is not None
    assert soup.select_one("nav") is None  # no navigation on the sheet
    blank = _soup(client, f"/devices/{knee_hip}/fit/sheet", status=422)
    assert blank.select_one("form#fit") is not None


def test_the_setpoints_download_is_the_apis_csv(client: TestClient, knee_hip: str) -> None:
    r = client.get(f"/devices/{knee_hip}/fit/setpoints.csv", params={**PATIENT, "rate": "250"})
    assert r.status_code == 200
    assert r.headers["content-disposition"] == 'attachment; filename="sts-torque-setpoints.csv"'
    api = client.post(
        f"{DEVICES}/{knee_hip}/fit",
        json={"patient": MAN, "control_rate_hz": 250},
        headers={"Accept": "text/csv"},
    )
    assert r.text == api.text
    assert len(r.text.splitlines()) == 1 + 2 * 250 + 1
    refused = client.get(f"/devices/{knee_hip}/fit/setpoints.csv", params={**PATIENT, "mass": "x"})
    assert refused.status_code == 422
    assert [e["field"] for e in refused.json()["errors"]] == ["mass"]
    assert client.get(f"/devices/{UNKNOWN}/fit/setpoints.csv", params=PATIENT).status_code == 404


def test_the_calculator_offers_the_live_profiles_and_sums_up_the_fit(
    client: TestClient, knee_hip: str
) -> None:
    soup = _soup(client, "/")
    offered = {o["value"]: o.get_text() for o in soup.select("select#profile option")}
    assert offered[""] == "None"
    assert offered[knee_hip] == KNEE_HIP["name"]
    assert "Soon retired" not in offered.values()
    soup = _soup(client, "/", {**PATIENT, "profile": knee_hip})
    assert soup.select_one(f"select#profile option[value='{knee_hip}'][selected]") is not None
    assert soup.select_one("#fit-summary #verdict")["data-verdict"] == "fits"  # type: ignore[index]
    link = soup.select_one("#fit-link")
    assert isinstance(link, Tag)
    assert str(link["href"]).startswith(f"/devices/{knee_hip}/fit?")
    assert soup.select_one("#results") is not None  # the calculator's own results stay
    followed = _soup(client, str(link["href"]).split("#")[0])
    assert followed.select_one("#verdict")["data-verdict"] == "fits"  # type: ignore[index]
    assert _soup(client, "/", PATIENT).select_one("#fit-summary") is None
    gone = _soup(client, "/", {**PATIENT, "profile": UNKNOWN})
    assert "cannot be fitted" in _text(gone, "#fit-summary")


def test_the_access_log_names_the_path_alone(
    tmp_path_factory: pytest.TempPathFactory, caplog: pytest.LogCaptureFixture
) -> None:
    url = f"sqlite:///{tmp_path_factory.mktemp('logged') / 'profiles.sqlite3'}"
    app = create_app(Settings(access_log=True, database_url=url))
    with (
        TestClient(app, client=LOOPBACK) as c,
        caplog.at_level(logging.INFO, logger=ACCESS_LOG.name),
    ):
        made = c.post(DEVICES, json=KNEE_HIP).json()["id"]
        for path in ("", "/sheet", "/setpoints.csv"):
            assert (
                c.get(f"/devices/{made}/fit{path}", params={**PATIENT, "mass": "73.4567"}).status_code == 200
            )
    lines = [r.getMessage() for r in caplog.records if r.name == ACCESS_LOG.name]
    assert len(lines) >= 4
    assert [line for line in lines if "73.4567" in line or "mass" in line] == []


def test_the_fit_leads_with_the_answer_line_per_actuator(client: TestClient, knee_hip: str) -> None:
    soup = _soup(client, f"/devices/{knee_hip}/fit", PATIENT)
    api = _api(client, knee_hip, {"patient": MAN})
    results = soup.select_one("#fit-results")
    assert isinstance(results, Tag)
    first = results.find("section")
    assert isinstance(first, Tag)
    assert first.get("id") == "actuator-answer"
    lines = {str(li["data-joint"]): li for li in first.select("li[data-joint]")}
    assert list(lines) == list(api["joints"]) == ["knee", "hip"]  # the powered joints, each actuator
    # It fits as asked, so the estimate at the settings is the patient as asked; one actuator per
    # joint on each leg carries the estimate's share (per leg worn).
    estimate = api["estimate"]["joints"]
    drive = KNEE_HIP["actuators"]["knee"]["motor"]
    through = drive["gear_ratio"] * drive["gear_efficiency"]
    for joint, line in lines.items():
        e = estimate[joint]
        assert _field(line, "peak_nm") == round(api["joints"][joint]["rated_peak_torque_nm"], 1)
        assert _field(line, "peak_nm") == round(e["rated_peak_torque_nm"], 1)
        assert _field(line, "speed_rpm") == round(e["peak_speed_deg_s"] / 6, 1)
        assert _field(line, "power_w") == round(e["rated_peak_power_w"])
        motor_peak = _field(line, "motor_peak_nm")
        assert motor_peak == round(e["rated_peak_torque_nm"] / through, 3)
        assert f"through the {drive['gear_ratio']:g}:1 gearbox" in " ".join(line.get_text().split())
    basis = first.select_one("[data-continuous]")
    assert isinstance(basis, Tag)
    assert basis["data-continuous"] == "cycle"  # a fit is checked over its duty cycle
    assert "safety factor 1.5 included" in " ".join(first.get_text().split())


#: A knee drive a fifth of a per cent short of the default man at its torque-speed line
#: (found through the API: 1.328 N·m peak at 100000 rpm, the torque-speed share 1.0019).
NEAR_DRIVE: Final = {
    **KNEE_HIP["actuators"]["knee"]["motor"],
    "name": "near drive",
    "peak_torque_nm": 1.328,
    "max_speed_rpm": 100000.0,
}


def test_a_near_miss_fails_in_numbers_never_as_0_percent_short(client: TestClient) -> None:
    near = weak(
        name="Near-miss knee", actuators={"knee": {"motor": NEAR_DRIVE}, "hip": KNEE_HIP["actuators"]["hip"]}
    )
    r = client.post(DEVICES, json=near)
    assert r.status_code == 201, r.text
    profile_id = str(r.json()["id"])
    api = _api(client, profile_id, {"patient": MAN})["joints"]["knee"]
    assert not api["passes"]
    assert -0.005 < api["margin"] < 0  # "0 % short" to a whole per cent
    knee = _soup(client, f"/devices/{profile_id}/fit", PATIENT).select_one("#fit-joints tr[data-joint=knee]")
    assert isinstance(knee, Tag)
    assert knee["data-pass"] == "false"
    assert re.search(r"\d\s*%", _text(knee, "[data-field=margin]")) is None  # type: ignore[arg-type]
    gives, _, needs = _at_speed(_text(knee, "[data-field=limiting]"))  # type: ignore[arg-type]
    assert needs > gives
