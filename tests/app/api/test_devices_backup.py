"""Export and import: a backup of every profile and version that restores as it was, and never overwrites."""

from __future__ import annotations

import copy
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from tests.app.api.device_profiles import DEVICES, PROFILE, client_on, profile
from tests.app.api.test_api_words import assert_own_words

EXPORT, IMPORT = f"{DEVICES}/export", f"{DEVICES}/import"


@pytest.fixture
def client(database_url: str) -> Iterator[TestClient]:
    with client_on(database_url) as c:
        yield c


@pytest.fixture
def elsewhere(tmp_path: Path) -> Iterator[TestClient]:
    """Another server, on an SQLite file of its own: where a backup is restored."""
    with client_on(f"sqlite:///{tmp_path / 'elsewhere.sqlite3'}") as c:
        yield c


def _history(client: TestClient) -> dict[str, Any]:
    """Make three profiles: one changed twice, one retired, one untouched; return the export."""
    a = client.post(DEVICES, json=profile(name="A"))
    b = client.post(DEVICES, json=profile(name="B"))
    client.post(DEVICES, json=profile(name="C"))
    tag = client.put(
        a.headers["location"], json=profile(name="A", notes="1"), headers={"If-Match": a.headers["etag"]}
    )
    client.put(
        a.headers["location"], json=profile(name="A2", notes="2"), headers={"If-Match": tag.headers["etag"]}
    )
    client.delete(b.headers["location"])
    r = client.get(EXPORT)
    assert r.status_code == 200
    assert r.headers["content-disposition"].startswith('attachment; filename="sts-torque-devices-')
    body: dict[str, Any] = r.json()
    return body


def _without_time(export: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in export.items() if k != "exported_at"}


def test_an_export_holds_every_profile_with_every_version(client: TestClient) -> None:
    export = _history(client)
    assert (export["format"], export["format_version"]) == ("sts-torque-device-profiles", 1)
    by_name = {p["versions"][-1]["profile"]["name"]: p for p in export["profiles"]}
    assert sorted(by_name) == ["A2", "B", "C"]
    assert [v["profile"]["notes"] for v in by_name["A2"]["versions"]] == [PROFILE["notes"], "1", "2"]
    assert [v["retires"] for v in by_name["B"]["versions"]] == [False, True]
    assert [p["versions"][0]["profile"]["name"] for p in export["profiles"]] == [
        "A",
        "B",
        "C",
    ]  # oldest first


def test_a_backup_restores_as_it_was_and_again_changes_nothing(
    client: TestClient, elsewhere: TestClient
) -> None:
    export = _history(client)
    restored = elsewhere.post(IMPORT, json=export)
    assert restored.status_code == 200, restored.text
    answer = restored.json()
    assert sorted(p["name"] for p in answer["added"]) == ["A2", "B", "C"]
    assert answer["unchanged"] == answer["conflicts"] == []
    assert _without_time(elsewhere.get(EXPORT).json()) == _without_time(export)
    assert client.get(DEVICES).json() == elsewhere.get(DEVICES).json()  # ids, versions, times, editors
    again = elsewhere.post(IMPORT, json=export).json()
    assert (len(again["added"]), len(again["unchanged"]), len(again["conflicts"])) == (0, 3, 0)
    assert _without_time(elsewhere.get(EXPORT).json()) == _without_time(export)


def test_a_restored_profile_goes_on_from_its_last_version(client: TestClient, elsewhere: TestClient) -> None:
    export = _history(client)
    elsewhere.post(IMPORT, json=export)
    live = {p["name"]: p for p in elsewhere.get(DEVICES).json()["profiles"]}
    where = f"{DEVICES}/{live['A2']['id']}"
    assert elsewhere.get(where).headers["etag"] == f'"{live["A2"]["id"]}.3"'
    changed = elsewhere.put(where, json=profile(name="A2"), headers={"If-Match": f'"{live["A2"]["id"]}.3"'})
    assert changed.json()["version"] == 4
    assert elsewhere.post(DEVICES, json=profile(name="B")).status_code == 201  # B came back retired


def test_a_profile_here_with_another_history_is_reported_not_overwritten(client: TestClient) -> None:
    export = _history(client)
    changed = copy.deepcopy(export)
    changed["profiles"][2]["versions"][0]["profile"]["notes"] = "edited elsewhere"
    answer = client.post(IMPORT, json=changed).json()
    assert [p["name"] for p in answer["conflicts"]] == ["C"]
    assert "another history" in answer["conflicts"][0]["detail"]
    assert len(answer["unchanged"]) == 2
    assert client.get(EXPORT).json()["profiles"] == export["profiles"]


def test_a_profile_whose_live_name_is_taken_here_is_reported(
    client: TestClient, elsewhere: TestClient
) -> None:
    export = _history(client)
    elsewhere.post(DEVICES, json=profile(name="c"))
    answer = elsewhere.post(IMPORT, json=export).json()
    assert [p["name"] for p in answer["conflicts"]] == ["C"]
    assert "has this name" in answer["conflicts"][0]["detail"]
    assert sorted(p["name"] for p in answer["added"]) == ["A2", "B"]  # the others are restored


def _refused(client: TestClient, body: Any, field: str) -> dict[str, Any]:
    content = body if isinstance(body, bytes) else json.dumps(body).encode()
    r = client.post(IMPORT, content=content, headers={"Content-Type": "application/json"})
    assert r.status_code == 422, r.text
    problem: dict[str, Any] = r.json()
    assert [e["field"] for e in problem["errors"]] == [field], problem
    assert_own_words(problem)
    return problem


def test_a_file_that_is_not_an_export_is_told_so(client: TestClient) -> None:
    for body in (PROFILE, {"patient": {"body_mass_kg": 75}}, [1, 2], {"format": "something else"}):
        problem = _refused(client, body, "format")
        assert "not an STS Torque device export" in problem["errors"][0]["message"]
    _refused(client, b"{not json", "(body)")
    assert client.get(DEVICES).json()["profiles"] == []


def test_a_damaged_export_is_refused_naming_where(client: TestClient) -> None:
    export = _history(client)

    def damaged(change: Any) -> dict[str, Any]:
        copied = copy.deepcopy(export)
        change(copied)
        return copied

    _refused(client, damaged(lambda e: e.update(format_version=2)), "format_version")
    _refused(
        client,
        damaged(lambda e: e["profiles"][0]["versions"][1]["profile"]["device"].update(kind="wheelchair")),
        "profiles[0].versions[1].profile.device.kind",
    )
    gap = _refused(client, damaged(lambda e: e["profiles"][0]["versions"].pop(1)), "profiles[0]")
    assert "1 to 2" in gap["errors"][0]["message"]
    _refused(client, damaged(lambda e: e["profiles"].append(e["profiles"][0])), "profiles")
    _refused(client, damaged(lambda e: e["profiles"][0].update(id="not-a-uuid")), "profiles[0].id")
    tiny = {"peak_torque_nm": 0.0001, "continuous_torque_nm": 0.0001, "gear_ratio": 1}
    _refused(
        client,
        damaged(
            lambda e: e["profiles"][2]["versions"][0]["profile"]["actuators"]["knee"]["motor"].update(tiny)
        ),
        "profiles[2].versions[0].profile.actuators.knee.motor.peak_torque_nm",
    )
