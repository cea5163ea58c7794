"""The fit of a stored profile through the API (``POST /api/v1/devices/{id}/fit``), on SQLite and PostgreSQL.

docs/design/contract.md, Devices and their fit: the device from the stored profile (its
current version or ``?version=n``), the verdict and per joint checks, the limits, the
settings and the estimate at them, which equals ``POST /api/v1/estimate`` of the same
patient wearing the same device; the setpoints as CSV; refusals naming their fields.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterator
from typing import Any

import pytest
from fastapi.testclient import TestClient

from estimator.device import Device, DevicePart
from estimator.estimate.inputs import EstimateInput
from estimator.fit import DeviceProfile, JointActuators, fit
from estimator.sizing.duty import DutyCycle, Motor
from tests.app.api.device_profiles import DEVICES, client_on, refused
from tests.app.fit_profile import DRIVE, KNEE_HIP, MAN, weak
from tests.databases import BACKENDS, fresh_database

UNKNOWN = "0b7e4c2a-1d3f-4a5b-8c6d-7e8f9a0b1c2d"
FIT = {"patient": MAN}


@pytest.fixture
def client(database_url: str) -> Iterator[TestClient]:
    with client_on(database_url) as c:
        yield c


@pytest.fixture(scope="module", params=BACKENDS)
def shared(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    """One app per backend for the tests that change no profile after making theirs."""
    with client_on(fresh_database(request, request.param, tmp_path_factory.mktemp("db"))) as c:
        yield c


@pytest.fixture(scope="module")
def shared_id(shared: TestClient) -> str:
    """A profile of :data:`KNEE_HIP` in the shared app, for the refusals."""
    return _stored(shared)


def _stored(client: TestClient, body: dict[str, Any] | None = None) -> str:
    """Return the id of a new profile of ``body`` (default :data:`KNEE_HIP`, under a fresh name)."""
    given = dict(body or KNEE_HIP)
    given["name"] = f"{given['name']} {len(client.get(DEVICES, params={'retired': True}).json()['profiles'])}"
    r = client.post(DEVICES, json=given)
    assert r.status_code == 201, r.text
    return str(r.json()["id"])


def _fit(client: TestClient, profile_id: str, body: dict[str, Any] = FIT, **params: Any) -> dict[str, Any]:
    r = client.post(f"{DEVICES}/{profile_id}/fit", json=body, params=params)
    assert r.status_code == 200, r.text
    answer: dict[str, Any] = r.json()
    return answer


def _domain_fit() -> Any:
    """The same fit made in the domain by hand, as bench/run.py's bench_fit makes it."""
    device = Device(
        kind="exoskeleton",
        legs="both",
        name="Indego split, 12 kg",
        parts=(DevicePart("hat", 3.0, 0.05), DevicePart("thigh", 3.3, 0.15), DevicePart("shank", 1.2, 0.15)),
    )
    drive = Motor(**DRIVE)
    profile = DeviceProfile(device, {"knee": JointActuators(drive), "hip": JointActuators(drive)})
    return fit(profile, EstimateInput(75.0, 1.75, "male"), DutyCycle(rises_per_hour=20.0))


def test_a_stored_profile_fits_the_default_man(client: TestClient) -> None:
    profile_id = _stored(client)
    answer = _fit(client, profile_id)
    expected = _domain_fit()
    assert answer["device"] == {"id": profile_id, "version": 1, "name": answer["device"]["name"]}
    assert answer["device"]["name"].startswith(KNEE_HIP["name"])
    assert answer["verdict"] == "fits"
    assert list(answer["joints"]) == ["knee", "hip"]  # powered joints only, in joint order
    for name, joint in answer["joints"].items():
        own = expected.joints[name]
        assert joint["passes"] is True
        assert joint["limiting"] == own.limiting
        assert joint["margin"] == pytest.approx(own.margin, rel=1e-12)
        assert set(joint["checks"]) == {"peak_torque_nm", "cycle_rms_torque_nm", "speed_rpm", "torque_speed"}
        assert joint["checks"]["peak_torque_nm"]["capacity"] == DRIVE["peak_torque_nm"]
        assert joint["capacity_nm"] == pytest.approx(2.5 * 120 * 0.85, rel=1e-12)
        assert joint["rated_peak_torque_nm"] < joint["capacity_nm"]
    fastest = answer["fastest_phase2_duration_s"]
    assert set(fastest) == {"torque", "speed", "power", "torque_speed", "balance", "device"}
    assert fastest["device"] == max(v for k, v in fastest.items() if k != "device")
    assert fastest["power"] == 0  # the drive has no power limit: it bounds no pace
    assert fastest["torque_speed"] == pytest.approx(expected.fastest_phase2_duration_s.torque_speed, rel=1e-9)
    assert answer["max_assist_fraction"] == 1.0
    assert answer["heaviest_patient_kg"] == pytest.approx(expected.heaviest_patient_kg, abs=1e-9)
    assert answer["heaviest_patient_covered"] == "up_to"
    settings = answer["settings"]
    assert (settings["phase1_duration_s"], settings["phase2_duration_s"]) == (0.7, 1.3)  # as asked: it fits
    assert settings["assist_fraction"] == 1.0
    assert settings["passes"] is True
    for name, limit in settings["joint_torque_limit_nm"].items():
        assert limit == pytest.approx(answer["joints"][name]["rated_peak_torque_nm"], rel=1e-12)
    assert answer["estimate"]["model"]["device"]["total_mass_kg"] == pytest.approx(12.0)
    assert answer["closed_loop"] is None


def _estimate_request(answer: dict[str, Any], device: dict[str, Any]) -> dict[str, Any]:
    """The estimate request of the patient wearing the stored device at the fit's settings."""
    settings = answer["settings"]
    return {
        "patient": MAN,
        "motion": {
            "phase1_duration_s": settings["phase1_duration_s"],
            "phase2_duration_s": settings["phase2_duration_s"],
        },
        "device": device,
        "rating": {"safety_factor": 1.5, "leg_share": 0.5, "assist_fraction": settings["assist_fraction"]},
    }


def _numbers(value: Any, path: str = "") -> dict[str, Any]:
    """Return every leaf of a JSON value by its path."""
    if isinstance(value, dict):
        return {k: v for key, item in value.items() for k, v in _numbers(item, f"{path}.{key}").items()}
    if isinstance(value, list):
        return {k: v for i, item in enumerate(value) for k, v in _numbers(item, f"{path}[{i}]").items()}
    return {path: value}


@pytest.mark.parametrize("profile", [KNEE_HIP, weak()], ids=["fits", "slowed"])
def test_the_fits_estimate_is_the_estimate_of_the_patient_wearing_the_device(
    shared: TestClient, profile: dict[str, Any]
) -> None:
    answer = _fit(shared, _stored(shared, profile))
    alone = shared.post("/api/v1/estimate", json=_estimate_request(answer, profile["device"]))
    assert alone.status_code == 200, alone.text
    ours, theirs = _numbers(answer["estimate"]), _numbers(alone.json())
    assert set(ours) == set(theirs)
    different = {
        k: (v, theirs[k])
        for k, v in ours.items()
        if not (v == theirs[k] or (isinstance(v, float) and math.isclose(v, theirs[k], rel_tol=1e-9)))
    }
    assert different == {}


def test_a_too_weak_motor_does_not_fit_and_says_by_how_much(shared: TestClient) -> None:
    answer = _fit(shared, _stored(shared, weak()))
    assert answer["verdict"] == "does_not_fit"
    knee = answer["joints"]["knee"]
    assert knee["passes"] is False
    assert knee["margin"] < 0
    assert knee["checks"][knee["limiting"]]["passes"] is False
    assert knee["rated_peak_torque_nm"] > knee["capacity_nm"]
    assert answer["joints"]["hip"]["passes"] is True
    # The settings slow the rise or lower the assist to what the weak knee delivers, or say it cannot.
    settings = answer["settings"]
    slowed = settings["phase2_duration_s"] > 1.3 or settings["assist_fraction"] < 1.0
    assert slowed or settings["passes"] is False
    assert settings["joint_torque_limit_nm"]["knee"] <= knee["capacity_nm"] + 1e-9


def test_an_earlier_version_is_fitted_when_asked_for(client: TestClient) -> None:
    profile_id = _stored(client)
    first = _fit(client, profile_id)
    where = f"{DEVICES}/{profile_id}"
    tag = client.get(where).headers["etag"]
    changed = client.put(where, json=weak(name=first["device"]["name"]), headers={"If-Match": tag})
    assert changed.status_code == 200, changed.text
    now = _fit(client, profile_id)
    assert now["device"]["version"] == 2
    assert now["verdict"] == "does_not_fit"
    pinned = _fit(client, profile_id, version=1)
    assert pinned["device"] == first["device"]
    assert pinned == first  # the version as it was, the same answer
    assert _fit(client, profile_id, version=2) == now


def test_unknown_profiles_and_versions_are_404_naming_them(shared: TestClient) -> None:
    refused(shared.post(f"{DEVICES}/{UNKNOWN}/fit", json=FIT), 404, "id")
    refused(shared.post(f"{DEVICES}/not-an-id/fit", json=FIT), 404, "id")
    profile_id = _stored(shared)
    refused(shared.post(f"{DEVICES}/{profile_id}/fit", json=FIT, params={"version": 9}), 404, "version")
    refused(shared.post(f"{DEVICES}/{profile_id}/fit", json=FIT, params={"version": 0}), 422, "version")


def test_a_retired_profile_is_not_fitted(shared: TestClient) -> None:
    profile_id = _stored(shared)
    assert shared.delete(f"{DEVICES}/{profile_id}").status_code == 200
    problem = refused(shared.post(f"{DEVICES}/{profile_id}/fit", json=FIT), 409, "id")
    assert "retired" in problem["errors"][0]["message"]
    refused(shared.post(f"{DEVICES}/{profile_id}/fit", json=FIT, params={"version": 1}), 409, "id")


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"patient": {**MAN, "body_mass_kg": 5}}, "patient.body_mass_kg"),
        ({"patient": {**MAN, "height_m": "tall"}}, "patient.height_m"),
        ({"patient": MAN, "assist_fraction": 1.5}, "assist_fraction"),
        ({"patient": MAN, "control_rate_hz": 20}, "control_rate_hz"),
        ({"patient": MAN, "device": KNEE_HIP["device"]}, "device"),  # never from the request
        (
            {"patient": MAN, "duty_cycle": {"rises_per_hour": 600, "standing_dwell_s": 10}},
            "duty_cycle.rises_per_hour",
        ),
        ({"patient": MAN, "motion": {"seat_height_m": 1.2}}, "motion.seat_height_m"),
    ],
)
def test_bad_input_is_refused_naming_the_field(
    shared: TestClient, shared_id: str, body: dict[str, Any], field: str
) -> None:
    refused(shared.post(f"{DEVICES}/{shared_id}/fit", json=body), 422, field)


@pytest.mark.parametrize("rate", [100.0, 500.0, 1000.0])
def test_the_setpoints_csv_has_a_row_every_controller_period(shared: TestClient, rate: float) -> None:
    profile_id = _stored(shared)
    body = {**FIT, "motion": {"phase1_duration_s": 0.7, "phase2_duration_s": 1.3}, "control_rate_hz": rate}
    r = shared.post(f"{DEVICES}/{profile_id}/fit", json=body, headers={"Accept": "text/csv"})
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("text/csv")
    assert r.headers["content-disposition"] == 'attachment; filename="sts-torque-setpoints.csv"'
    rows = list(csv.reader(io.StringIO(r.text)))
    header, samples = rows[0], rows[1:]
    joints = [f"{j}_{q}" for j in ("knee", "hip") for q in ("angle_deg", "speed_deg_s", "feedforward_nm")]
    assert header == ["time_s", "phase", *joints]
    assert len(samples) == round((0.7 + 1.3) * rate) + 1
    times = [float(s[0]) for s in samples]
    assert times[0] == 0.0
    assert times[-1] == pytest.approx(2.0, abs=1e-9)
    assert {s[1] for s in samples} == {"1", "2"}
    assert all(len(cell.partition(".")[2]) <= 6 for s in samples for cell in s)  # 6 decimals at most
    knee_feedforward = [float(s[4]) for s in samples if s[1] == "1"]
    assert set(knee_feedforward) == {0.0}  # the seat carries the knee in phase 1


def test_the_csv_is_refused_as_json_would_be(shared: TestClient) -> None:
    r = shared.post(f"{DEVICES}/{UNKNOWN}/fit", json=FIT, headers={"Accept": "text/csv"})
    refused(r, 404, "id")
    r = shared.post(f"{DEVICES}/{UNKNOWN}/fit", json=FIT, headers={"Accept": "image/png"})
    assert r.status_code == 406


def test_the_openapi_document_has_the_fit() -> None:
    from app.main import create_app
    from app.settings import Settings

    spec = create_app(Settings(access_log=False)).openapi()
    operation = spec["paths"]["/api/v1/devices/{profile_id}/fit"]["post"]
    assert operation["requestBody"]["content"]["application/json"]["schema"] == {
        "$ref": "#/components/schemas/FitRequest"
    }
    answers = operation["responses"]["200"]["content"]
    assert answers["application/json"]["schema"] == {"$ref": "#/components/schemas/FitResponse"}
    assert "text/csv" in answers
    assert {"404", "409", "422", "503"} <= set(operation["responses"])
    assert [p["name"] for p in operation["parameters"]] == ["profile_id", "version"]
    fields = spec["components"]["schemas"]["FitResponse"]["properties"]
    assert list(fields) == [
        "device",
        "verdict",
        "joints",
        "fastest_phase2_duration_s",
        "max_assist_fraction",
        "heaviest_patient_kg",
        "heaviest_patient_covered",
        "settings",
        "estimate",
        "closed_loop",
    ]


@pytest.mark.pinocchio
def test_the_closed_loop_gives_the_simulations_verdict(shared: TestClient) -> None:
    answer = _fit(shared, _stored(shared), {**FIT, "closed_loop": True})
    assert answer["closed_loop"]["outcome"] in ("stands", "fails")
    assert isinstance(answer["closed_loop"]["reasons"], list)
    assert answer["verdict"] == "fits"
    long = {**FIT, "closed_loop": True, "control_rate_hz": 5000, "motion": {"phase2_duration_s": 20}}
    refused(shared.post(f"{DEVICES}/{_stored(shared)}/fit", json=long), 422, "control_rate_hz")


@pytest.mark.pinocchio
@pytest.mark.parametrize("closed_loop", [False, True])
def test_a_closed_loop_fit_leaves_the_fits_thread_to_the_others(
    shared: TestClient, monkeypatch: pytest.MonkeyPatch, closed_loop: bool
) -> None:
    """A closed-loop fit (half a second) runs in a heavy turn, not in the fits' one thread."""
    from app.service import fit as service

    threads = shared.app.state.heavy.threads  # type: ignore[attr-defined]
    held: list[float] = []
    fitted = service.fitted

    def watched(*args: Any) -> Any:
        held.append(threads.borrowed_tokens)
        return fitted(*args)

    monkeypatch.setattr(service, "fitted", watched)
    _fit(shared, _stored(shared), {**FIT, "closed_loop": closed_loop})
    assert held == [0 if closed_loop else 1]
