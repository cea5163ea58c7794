"""The device profiles API on SQLite and PostgreSQL: versions, ETags, names and refusals by field.

docs/design/contract.md, Devices and their fit: ``POST /api/v1/devices`` (201, Location,
ETag), ``GET`` one and all, ``PUT`` with If-Match, ``DELETE`` retires, versions readable.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from fastapi.testclient import TestClient
from httpx2 import Response

from tests.app.api.device_profiles import DEVICES, MOTOR, PROFILE, client_on, profile, refused
from tests.databases import BACKENDS, fresh_database


@pytest.fixture
def client(database_url: str) -> Iterator[TestClient]:
    with client_on(database_url) as c:
        yield c


@pytest.fixture(scope="module", params=BACKENDS)
def refusing(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
) -> Iterator[TestClient]:
    """One app per backend for the refusals, which store nothing."""
    with client_on(fresh_database(request, request.param, tmp_path_factory.mktemp("db"))) as c:
        yield c


def _created(client: TestClient, body: dict[str, Any] = PROFILE) -> Response:
    r = client.post(DEVICES, json=body)
    assert r.status_code == 201, r.text
    return r


def test_a_new_profile_answers_where_it_is_and_its_etag(client: TestClient) -> None:
    r = _created(client, profile(name="  Clinic exoskeleton 1 "))
    made = r.json()
    assert r.headers["location"] == f"{DEVICES}/{made['id']}"
    assert r.headers["etag"] == f'"{made["id"]}.1"'
    assert made["version"] == 1
    assert made["name"] == "Clinic exoskeleton 1"  # trimmed
    assert made["created_at"] == made["updated_at"]
    assert made["retired"] is False
    assert made["made_by"] is None  # loopback, no editor keys
    assert made["actuators"]["hip"]["actuators"] == 1  # the default
    assert list(made["actuators"]) == ["knee", "hip"]  # joint order, whatever the order sent
    assert made["device"]["parts"] == PROFILE["device"]["parts"]
    again = client.get(r.headers["location"])
    assert again.status_code == 200
    assert again.json() == made
    assert again.headers["etag"] == r.headers["etag"]


def test_a_change_needs_the_current_etag(client: TestClient) -> None:
    made = _created(client)
    where, tag = made.headers["location"], made.headers["etag"]
    refused(client.put(where, json=profile(notes="new strap")), 428, "If-Match")
    refused(client.put(where, json=profile(notes="new strap"), headers={"If-Match": "*"}), 428, "If-Match")
    changed = client.put(where, json=profile(notes="new strap"), headers={"If-Match": tag})
    assert changed.status_code == 200, changed.text
    assert changed.json()["version"] == 2
    assert changed.headers["etag"] != tag
    assert changed.json()["created_at"] == made.json()["created_at"] < changed.json()["updated_at"]
    stale = client.put(where, json=profile(notes="lost?"), headers={"If-Match": tag})
    problem = refused(stale, 412, "If-Match")
    assert "version 2" in problem["detail"]
    assert "version 1" in problem["detail"]
    assert stale.headers["etag"] == changed.headers["etag"]  # what to read next
    refused(client.put(where, json=PROFILE, headers={"If-Match": f"W/{tag}"}), 412, "If-Match")
    assert client.get(where).json()["notes"] == "new strap"


def test_every_version_stays_readable(client: TestClient) -> None:
    made = _created(client)
    where = made.headers["location"]
    tag = client.put(where, json=profile(safety_factor=2.0), headers={"If-Match": made.headers["etag"]})
    retired = client.delete(where, headers={"If-Match": tag.headers["etag"]})
    assert retired.status_code == 200
    assert (retired.json()["version"], retired.json()["retired"]) == (3, True)
    versions = client.get(f"{where}/versions").json()["versions"]
    assert [(v["version"], v["safety_factor"], v["retires"]) for v in versions] == [
        (1, 1.5, False),
        (2, 2.0, False),
        (3, 2.0, True),
    ]
    first = client.get(f"{where}/versions/1")
    assert first.json() == versions[0]
    assert first.headers["etag"] == made.headers["etag"]
    refused(client.get(f"{where}/versions/4"), 404, "version")
    assert client.get(where).json()["retired_at"] == retired.json()["updated_at"]


def test_retired_profiles_are_listed_when_asked_and_free_their_name(client: TestClient) -> None:
    a = _created(client, profile(name="B exo")).json()
    b = _created(client, profile(name="a exo")).json()
    assert client.delete(f"{DEVICES}/{a['id']}").status_code == 200  # If-Match optional
    assert [p["id"] for p in client.get(DEVICES).json()["profiles"]] == [b["id"]]
    listed = client.get(DEVICES, params={"retired": "true"}).json()["profiles"]
    assert [(p["id"], p["retired"]) for p in listed] == [(b["id"], False), (a["id"], True)]
    assert _created(client, profile(name="B exo")).json()["id"] != a["id"]
    where = f"{DEVICES}/{a['id']}"
    tag = client.get(where).headers["etag"]
    refused(client.put(where, json=profile(name="C"), headers={"If-Match": tag}), 409, "id")
    assert client.delete(where).json()["version"] == 2  # retiring again adds no version


def test_a_live_name_is_taken_once(client: TestClient) -> None:
    first = _created(client).json()
    problem = refused(client.post(DEVICES, json=profile(name="clinic  EXOSKELETON 1")), 409, "name")
    assert first["id"] in problem["errors"][0]["message"]
    other = _created(client, profile(name="Other"))
    clash = client.put(
        other.headers["location"],
        json=profile(name=PROFILE["name"]),
        headers={"If-Match": other.headers["etag"]},
    )
    refused(clash, 409, "name")


def test_unknown_profiles_are_not_found(client: TestClient) -> None:
    for path in (
        "nope",
        "5b1a3c7e-0000-4000-8000-000000000000",
        "5b1a3c7e-0000-4000-8000-000000000000/versions",
    ):
        refused(client.get(f"{DEVICES}/{path}"), 404, "id")
    unknown = f"{DEVICES}/5b1a3c7e-0000-4000-8000-000000000000"
    tag = '"5b1a3c7e-0000-4000-8000-000000000000.1"'
    refused(client.put(unknown, json=PROFILE, headers={"If-Match": tag}), 404, "id")
    refused(client.delete(unknown), 404, "id")


TOO_SMALL: dict[str, Any] = {
    **MOTOR,
    "peak_torque_nm": 0.001,
    "continuous_torque_nm": 0.0005,
    "gear_ratio": 50,
}
TOO_SLOW: dict[str, Any] = {**MOTOR, "max_speed_rpm": 20, "gear_ratio": 100}

#: (body, the field refused).
REFUSED = [
    (profile(name="   "), "name"),
    (profile(name="x" * 101), "name"),
    (profile(name="Exo\u0000A"), "name"),
    (profile(name="Exo\nA"), "name"),
    ({k: v for k, v in PROFILE.items() if k != "name"}, "name"),
    (profile(actuators={}), "actuators"),
    (profile(actuators={"elbow": {"motor": MOTOR}}), "actuators.elbow"),
    (profile(actuators={"knee": {"motor": MOTOR, "actuators": 0}}), "actuators.knee.actuators"),
    (profile(actuators={"knee": {"motor": {**MOTOR, "peak_torque_nm": 0.1}}}), "actuators.knee.motor"),
    (profile(actuators={"knee": {"motor": TOO_SMALL}}), "actuators.knee.motor.peak_torque_nm"),
    (profile(actuators={"hip": {"motor": TOO_SLOW}}), "actuators.hip.motor.max_speed_rpm"),
    (profile(safety_factor=0.9), "safety_factor"),
    (profile(notes="x" * 2001), "notes"),
    (profile(device={"kind": "wheelchair"}), "device.kind"),
    (profile(colour="red"), "colour"),
]


@pytest.mark.parametrize(("body", "field"), REFUSED)
def test_bad_input_is_refused_naming_its_field(
    refusing: TestClient, body: dict[str, Any], field: str
) -> None:
    refused(refusing.post(DEVICES, json=body), 422, field)
    assert refusing.get(DEVICES).json()["profiles"] == []  # nothing stored


def test_a_motor_below_the_bounds_says_what_it_gives_at_the_joint(refusing: TestClient) -> None:
    body = profile(actuators={"knee": {"motor": TOO_SMALL}})
    problem = refused(refusing.post(DEVICES, json=body), 422, "actuators.knee.motor.peak_torque_nm")
    assert "0.045 N·m at the knee" in problem["errors"][0]["message"]  # 0.001 x 50 x 0.9
    assert "mN·m" in problem["errors"][0]["message"]


def test_a_change_is_refused_as_a_new_profile_is(client: TestClient) -> None:
    made = _created(client)
    body = profile(actuators={"knee": {"motor": TOO_SMALL}})
    changed = client.put(made.headers["location"], json=body, headers={"If-Match": made.headers["etag"]})
    refused(changed, 422, "actuators.knee.motor.peak_torque_nm")
    assert client.get(made.headers["location"]).json()["version"] == 1
