"""The device profile pages through their HTML, on SQLite and PostgreSQL: make, list, edit, history, retire.

Each form is sent as a browser sends it (tests/app/web/device_profile_pages.py); what it stored
is read back through the API, so the pages and the API are checked to agree.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from bs4 import Tag
from fastapi.testclient import TestClient

from estimator import __version__
from tests.app.api.device_profiles import client_on
from tests.app.web.device_profile_pages import (
    DEVICES,
    JSON,
    TYPED,
    answered,
    created,
    errors_of,
    fields_of,
    one,
    soup,
    submit,
    text,
    value,
)

NEW = "/devices/new"


@pytest.fixture
def client(database_url: str) -> Iterator[TestClient]:
    with client_on(database_url) as c:  # loopback, no editor keys: writes need no sign-in
        yield c


def _stored(client: TestClient, profile_id: str) -> dict[str, Any]:
    answer: dict[str, Any] = client.get(f"{DEVICES}/{profile_id}").json()
    return answer


def test_a_device_made_through_the_form_is_the_apis_profile_and_listed(client: TestClient) -> None:
    profile_id = created(client)
    stored = _stored(client, profile_id)
    assert {k: stored[k] for k in JSON} == answered(
        JSON
    )  # the form's profile is the API's, number for number
    assert (stored["version"], stored["made_by"]) == (1, None)
    page = soup(client.get("/devices"))
    assert "Saved the new device “Knee-hip exo” (version 1)." in text(page, "#note")
    row = page.select_one(f"#device-list tr[data-id='{profile_id}']")
    assert isinstance(row, Tag)
    assert text(row, "[data-field=name]") == "Knee-hip exo"
    assert text(row, "[data-field=total_mass_kg]") == "10.0 kg"  # 2 x 3.5 + 3
    powered = [li.get_text(strip=True) for li in row.select("[data-field=powered] li")]
    assert powered == ["Knee: EC 45 + HD 100:1, 100:1", "Hip: EC 60 + HD 120:1, 120:1, 2 per leg"]
    links = {a.get_text(" ", strip=True).split(" ")[0]: a["href"] for a in row.select("a")}
    assert links == {
        "Fit": f"/devices/{profile_id}/fit",
        "Edit": f"/devices/{profile_id}/edit",
        "History": f"/devices/{profile_id}/history",
        "Retire": f"/devices/{profile_id}/retire",
    }
    assert soup(client.get("/")).select_one("nav a[href='/devices']") is not None  # in the navigation


def test_refused_values_are_named_beside_their_fields_and_kept_as_typed(client: TestClient) -> None:
    typed = {
        **TYPED,
        "name": "  ",
        "safety_factor": "12",
        "knee_peak": "",
        "hip_eff": "lots",
        "hip_count": "9",
    }
    r = submit(client, NEW, "device-profile", {**typed, "dev_thigh_mass": "-1"})
    assert r.status_code == 422
    errors = errors_of(r)
    assert errors == {
        "name": "Enter a name for the device: it is chosen by it.",
        "safety_factor": "Enter the safety factor from 1 to 10.",
        "dev_thigh_mass": errors["dev_thigh_mass"],
        "knee_peak": "Enter the knee motor's peak torque.",
        "hip_eff": "Enter the hip motor's gear efficiency as a number.",
        "hip_count": "Enter the number of hip actuators on each leg from 1 to 8.",
    }
    assert "thigh part's mass" in errors["dev_thigh_mass"]
    page = soup(r)
    summary = [a["href"] for a in page.select(".error-summary a")]
    assert summary == [f"#{name}" for name in errors]  # in the form's order, each linked to its field
    assert value(page, "#hip_eff") == "lots"
    assert value(page, "#knee_motor") == TYPED["knee_motor"]
    assert one(page, "#hip_powered").has_attr("checked")
    assert client.get(DEVICES).json()["profiles"] == []  # nothing stored


def test_a_device_needs_a_powered_joint_and_motors_big_enough(client: TestClient) -> None:
    unpowered = submit(client, NEW, "device-profile", {**TYPED, "knee_powered": "", "hip_powered": ""})
    assert unpowered.status_code == 422
    assert list(errors_of(unpowered)) == ["powered"]
    weak = submit(client, NEW, "device-profile", {**TYPED, "knee_peak": "0.001", "knee_cont": "0.0005"})
    assert weak.status_code == 422
    message = errors_of(weak)["knee_peak"]
    assert "0.09 N·m at the knee" in message  # 0.001 x 100 x 0.9, under the contract's 0.1 N·m
    assert "mN·m" in message
    assert client.get(DEVICES).json()["profiles"] == []


def test_a_name_in_use_is_refused_beside_the_name(client: TestClient) -> None:
    created(client)
    r = submit(client, NEW, "device-profile", {**TYPED, "name": "knee-HIP  exo"})
    assert r.status_code == 422
    assert errors_of(r) == {
        "name": "Another device is already called 'knee-HIP  exo': choose another name "
        "(or retire that one first)."
    }


def test_an_edit_opens_at_the_current_version_and_saves_the_next(client: TestClient) -> None:
    profile_id = created(client)
    edit = f"/devices/{profile_id}/edit"
    page = soup(client.get(edit))
    assert text(page, "footer").startswith(f"STS Torque {__version__} ")  # the product's, not the profile's
    assert value(page, "input[name=version]") == "1"
    assert value(page, "#dev_shank_mass") == "1.5"
    assert value(page, "#hip_eff") == "90"
    r = submit(client, edit, "device-profile", {"knee_ratio": "120", "notes": "New gearbox."})
    assert r.status_code == 303
    stored = _stored(client, profile_id)
    assert stored["version"] == 2
    assert stored["actuators"]["knee"]["motor"]["gear_ratio"] == 120
    assert stored["device"] == answered(JSON)["device"]  # what was not touched is as it was
    history = soup(client.get(f"/devices/{profile_id}/history"))
    newest = history.select_one("#history li[data-version='2'] table.changes")
    assert isinstance(newest, Tag)
    rows = [[c.get_text(strip=True) for c in tr.select("th, td")] for tr in newest.select("tbody tr")]
    assert rows == [
        ["Knee gear ratio", "100:1", "120:1"],
        ["Notes", "Left thigh strap replaced.", "New gearbox."],
    ]
    first = soup(client.get(f"/devices/{profile_id}/versions/1"))
    assert text(first, "footer").startswith(f"STS Torque {__version__} ")
    assert text(first, "#version tr[data-key='knee.ratio'] td") == "100:1"


def test_an_edit_made_on_a_version_someone_changed_is_not_saved(client: TestClient) -> None:
    profile_id = created(client)
    edit = f"/devices/{profile_id}/edit"
    opened = soup(client.get(edit)).select_one("form#device-profile")
    assert isinstance(opened, Tag)
    theirs = submit(client, edit, "device-profile", {"hip_peak": "3"})  # someone else saves version 2
    assert theirs.status_code == 303
    mine = {**fields_of(opened), "knee_peak": "2"}  # made on version 1, sent after version 2
    r = client.post(edit, data=mine, follow_redirects=False)
    assert r.status_code == 409
    page = soup(r)
    stale = page.select_one("#stale")
    assert isinstance(stale, Tag)
    assert (
        "Someone changed this device since you opened it (now version 2); your changes were not saved."
        in stale.get_text(" ", strip=True)
    )
    both = [[c.get_text(strip=True) for c in tr.select("th, td")] for tr in stale.select("tbody tr")]
    assert both == [["Knee peak torque", "1.5 N·m", "2 N·m"], ["Hip peak torque", "3 N·m", "2.4 N·m"]]
    assert value(page, "#knee_peak") == "2"
    assert _stored(client, profile_id)["version"] == 2  # theirs stands
    assert _stored(client, profile_id)["actuators"]["hip"]["motor"]["peak_torque_nm"] == 3
    form = page.select_one("form#device-profile")
    assert isinstance(form, Tag)
    again = client.post(edit, data=fields_of(form), follow_redirects=False)  # chosen, over version 2
    assert again.status_code == 303
    assert _stored(client, profile_id)["version"] == 3


def test_retiring_asks_first_and_keeps_every_version(client: TestClient) -> None:
    profile_id = created(client)
    question = soup(client.get(f"/devices/{profile_id}/retire"))
    assert value(question, "form#retire input[name=version]") == "1"
    assert _stored(client, profile_id)["retired"] is False  # asking changed nothing
    r = submit(client, f"/devices/{profile_id}/retire", "retire")
    assert r.status_code == 303
    assert _stored(client, profile_id)["retired"] is True
    assert soup(client.get("/devices")).select(f"tr[data-id='{profile_id}']") == []
    shown = soup(client.get("/devices?retired=1")).select_one(f"tr[data-id='{profile_id}']")
    assert isinstance(shown, Tag)
    assert shown["data-retired"] == "true"
    assert [a["href"] for a in shown.select("a")] == [f"/devices/{profile_id}/history"]
    history = soup(client.get(f"/devices/{profile_id}/history"))
    assert [li["data-version"] for li in history.select("#history > li")] == ["2", "1"]
    assert "retired" in text(history, "#history li[data-version='2'] h3")
    assert client.get(f"/devices/{profile_id}/edit").status_code == 409  # kept, not changed


def test_a_retire_on_a_version_someone_changed_is_not_done(client: TestClient) -> None:
    profile_id = created(client)
    question = soup(client.get(f"/devices/{profile_id}/retire")).select_one("form#retire")
    assert isinstance(question, Tag)
    sent = fields_of(question)
    assert submit(client, f"/devices/{profile_id}/edit", "device-profile", {"notes": "x"}).status_code == 303
    r = client.post(f"/devices/{profile_id}/retire", data=sent, follow_redirects=False)
    assert r.status_code == 409
    assert "now version 2" in text(soup(r), "#stale")
    assert _stored(client, profile_id)["retired"] is False


@pytest.mark.parametrize(
    "path",
    [
        "/devices/5b1a3c7e-0000-4000-8000-000000000000/history",
        "/devices/5b1a3c7e-0000-4000-8000-000000000000/edit",
        "/devices/not-an-id/retire",
    ],
)
def test_an_unknown_device_is_a_page_saying_so(client: TestClient, path: str) -> None:
    r = client.get(path)
    assert r.status_code == 404
    assert one(soup(r), "#refused")["data-reason"] == "not_found"


@pytest.mark.parametrize("number", ["7", "0", "two", "99999999999999999999"])
def test_a_version_that_does_not_exist_is_a_page_saying_so(client: TestClient, number: str) -> None:
    profile_id = created(client)
    r = client.get(f"/devices/{profile_id}/versions/{number}")
    assert r.status_code == 404
    assert one(soup(r), "#refused")["data-reason"] == "not_found"


def _made_by_api(client: TestClient, parts: list[dict[str, object]]) -> str:
    body = {**JSON, "device": {"kind": "exoskeleton", "parts": parts}}
    r = client.post(DEVICES, json=body)
    assert r.status_code == 201, r.text
    return str(r.json()["id"])


def test_several_parts_on_a_segment_are_shown_combined_where_that_is_exact(client: TestClient) -> None:
    # 1 kg at 0.1 m and 3 kg at 0.3 m from the hip: 4 kg at 0.25 m, 0.01 + 0.02 + 1 x 0.15^2 + 3 x 0.05^2.
    profile_id = _made_by_api(
        client,
        [
            {"segment": "thigh", "mass_kg": 1.0, "com_from_joint_m": 0.1, "inertia_kg_m2": 0.01},
            {"segment": "thigh", "mass_kg": 3.0, "com_from_joint_m": 0.3, "inertia_kg_m2": 0.02},
            {"segment": "shank", "mass_kg": 1.0},
            {"segment": "shank", "mass_kg": 0.5},
        ],
    )
    page = soup(client.get(f"/devices/{profile_id}/edit"))
    assert "shank, thigh parts" in text(page, "#merged")
    shown = {name: value(page, f"#{name}") for name in ("dev_thigh_mass", "dev_thigh_com")}
    assert shown == {"dev_thigh_mass": "4", "dev_thigh_com": "0.25"}
    assert float(value(page, "#dev_thigh_inertia")) == pytest.approx(0.06)
    assert value(page, "#dev_shank_mass") == "1.5"
    assert value(page, "#dev_shank_com") == ""


def test_parts_that_cannot_be_combined_exactly_are_not_opened_for_editing(client: TestClient) -> None:
    profile_id = _made_by_api(
        client,
        [{"segment": "thigh", "mass_kg": 1.0, "com_from_joint_m": 0.1}, {"segment": "thigh", "mass_kg": 2.0}],
    )
    r = client.get(f"/devices/{profile_id}/edit")
    assert r.status_code == 200
    page = soup(r)
    assert page.select_one("form#device-profile") is None  # saving would change the device
    assert "several parts on the thigh" in text(page, "#not-editable")


def test_an_edit_sent_after_the_device_was_retired_says_so(client: TestClient) -> None:
    profile_id = created(client)
    opened = one(soup(client.get(f"/devices/{profile_id}/edit")), "form#device-profile")
    assert submit(client, f"/devices/{profile_id}/retire", "retire").status_code == 303
    r = client.post(f"/devices/{profile_id}/edit", data={**fields_of(opened), "notes": "late"})
    assert r.status_code == 409
    assert one(soup(r), "#refused")["data-reason"] == "retired"
    assert _stored(client, profile_id)["notes"] == TYPED["notes"]
