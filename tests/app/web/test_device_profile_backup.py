"""The devices page's backup: the export to download, restored from an upload; bad files told in words."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest
from bs4 import Tag
from fastapi.testclient import TestClient
from httpx2 import Response

from tests.app.api.device_profiles import client_on
from tests.app.web.device_profile_pages import DEVICES, TYPED, created, csrf_of, soup, submit, text
from tests.databases import fresh_database


@pytest.fixture
def client(database_url: str) -> Iterator[TestClient]:
    with client_on(database_url) as c:
        yield c


def _restore(client: TestClient, content: bytes, filename: str = "backup.json") -> Response:
    token = csrf_of(client)
    return client.post(
        "/devices/restore",
        data={"csrf_token": token},
        files={"file": (filename, content, "application/json")},
    )


def _outcomes(r: Response) -> dict[str, list[str]]:
    report = soup(r).select_one("#restored")
    assert isinstance(report, Tag), r.text[:500]
    return {str(ul["data-outcome"]): [li.get_text() for li in ul.select("li")] for ul in report.select("ul")}


def test_the_backup_is_the_apis_export_as_a_file(client: TestClient) -> None:
    created(client)
    link = soup(client.get("/devices")).select_one("a#download-backup")
    assert isinstance(link, Tag)
    r = client.get(str(link["href"]))
    assert r.status_code == 200
    assert r.headers["content-type"] == "application/json"
    assert r.headers["content-disposition"].startswith('attachment; filename="sts-torque-devices-')
    page, api = r.json(), client.get(f"{DEVICES}/export").json()
    assert {k: v for k, v in page.items() if k != "exported_at"} == {
        k: v for k, v in api.items() if k != "exported_at"
    }


def test_a_backup_restores_into_another_database_once(
    client: TestClient, request: pytest.FixtureRequest, tmp_path: Path, database_url: str
) -> None:
    profile_id = created(client)
    assert submit(client, f"/devices/{profile_id}/edit", "device-profile", {"notes": "v2"}).status_code == 303
    backup = client.get("/devices/backup.json").content
    backend = "postgresql" if database_url.startswith("postgresql") else "sqlite"
    with client_on(fresh_database(request, backend, tmp_path / "other")) as other:
        first = _restore(other, backup)
        assert first.status_code == 200
        assert _outcomes(first) == {"added": ["Knee-hip exo: added with its 2 versions"]}
        row = soup(first).select_one(f"#device-list tr[data-id='{profile_id}']")  # listed at once
        assert isinstance(row, Tag)
        assert text(row, "[data-field=version]") == "2"
        again = _restore(other, backup)
        assert list(_outcomes(again)) == ["unchanged"]  # nothing added twice
        versions = other.get(f"{DEVICES}/{profile_id}/versions").json()["versions"]
        assert [v["notes"] for v in versions] == [TYPED["notes"], "v2"]


def test_a_profile_here_with_another_history_is_left_alone(client: TestClient) -> None:
    profile_id = created(client)
    backup = client.get("/devices/backup.json").content
    assert submit(client, f"/devices/{profile_id}/edit", "device-profile", {"notes": "v2"}).status_code == 303
    outcomes = _outcomes(_restore(client, backup))
    assert list(outcomes) == ["conflicts"]
    assert "it was left as it is" in outcomes["conflicts"][0]
    assert client.get(f"{DEVICES}/{profile_id}").json()["notes"] == "v2"  # never overwritten


#: (file content, the words the page says).
BAD_FILES = [
    (b"name,mass\nexo,3\n", "This file is not a backup: a backup is JSON text"),
    (b'{"profiles": []}', "This file is not an STS Torque device backup"),
    (json.dumps({"format": "sts-torque-device-profiles"}).encode(), "This backup is damaged"),
]


@pytest.mark.parametrize(("content", "said"), BAD_FILES)
def test_a_file_that_is_no_backup_is_told_in_words_on_the_page(
    client: TestClient, content: bytes, said: str
) -> None:
    r = _restore(client, content)
    assert r.status_code == 422
    page = soup(r)  # the page, never the API's JSON problem
    summary = page.select_one("#backup .error-summary")
    assert isinstance(summary, Tag)
    assert said in summary.get_text(" ", strip=True)
    assert said in text(page, "#file-error")
    assert client.get(DEVICES).json()["profiles"] == []


def test_a_restore_without_a_file_asks_for_one(client: TestClient) -> None:
    token = csrf_of(client)
    r = client.post("/devices/restore", data={"csrf_token": token}, files={"file": ("", b"")})
    assert r.status_code == 422
    assert text(soup(r), "#file-error") == "Choose the backup file to restore."
