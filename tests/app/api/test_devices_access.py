"""Who may change device profiles: editor keys, or the server's own machine when none are set.

Starlette's test client says it is "testclient", no address at all; these clients give one
(:func:`client_on`), loopback or not.
"""

from __future__ import annotations

import hmac
from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.editors import EditorKey, editor_for, is_loopback, parse
from app.settings import Settings
from tests.app.api.device_profiles import DEVICES, PROFILE, client_on, profile
from tests.app.api.test_api_words import assert_own_words

ANNA, BARE = "k-anna-0123456789", "k-bare-0123456789"
KEYS = f"anna:{ANNA}, {BARE}"


def _bearer(key: str) -> dict[str, str]:
    return {"Authorization": f"Bearer {key}"}


def _writes(client: TestClient, headers: dict[str, str] | None = None) -> list[int]:
    """Return the statuses of a create, a change, a retire and an import, each with ``headers``."""
    statuses = []
    made = client.post(DEVICES, json=profile(name="Written"), headers=headers)
    statuses.append(made.status_code)
    where = made.headers.get("location", f"{DEVICES}/5b1a3c7e-0000-4000-8000-000000000000")
    match = {"If-Match": made.headers.get("etag", '"x.1"')}
    statuses.append(
        client.put(where, json=profile(name="Written"), headers={**(headers or {}), **match}).status_code
    )
    statuses.append(client.delete(where, headers=headers).status_code)
    export = client.get(f"{DEVICES}/export", headers=headers).json()
    statuses.append(client.post(f"{DEVICES}/import", json=export, headers=headers).status_code)
    return statuses


def _refused(r: Any, status: int) -> None:
    assert r.status_code == status, r.text
    problem = r.json()
    assert [e["field"] for e in problem["errors"]] == ["Authorization"]
    assert_own_words(problem)


@pytest.mark.parametrize("host", ["127.8.9.10", "::1"])  # the rest: test_loopback_is_127_0_0_0_8_and_1
def test_without_editor_keys_the_servers_own_machine_may_write(database_url: str, host: str) -> None:
    with client_on(database_url, (host, 40000)) as client:
        assert _writes(client) == [201, 200, 200, 200]
        made = client.get(DEVICES, params={"retired": "true"}).json()["profiles"][0]
        assert made["made_by"] is None


@pytest.mark.parametrize("host", ["10.0.0.5", "testclient"])
def test_without_editor_keys_nobody_else_may_write_but_all_may_read(database_url: str, host: str) -> None:
    with client_on(database_url, ("127.0.0.1", 40000)) as local:
        made = local.post(DEVICES, json=PROFILE)
    with client_on(database_url, (host, 40000)) as client:
        _refused(client.post(DEVICES, json=profile(name="Other")), 403)
        where = made.headers["location"]
        _refused(client.put(where, json=PROFILE, headers={"If-Match": made.headers["etag"]}), 403)
        _refused(client.delete(where), 403)
        _refused(client.post(f"{DEVICES}/import", json={"format": "x"}), 403)
        assert client.get(where).status_code == 200
        assert client.get(DEVICES).json()["profiles"][0]["version"] == 1  # nothing changed
        assert client.get(f"{DEVICES}/export").status_code == 200


@pytest.mark.parametrize("host", ["127.0.0.1", "10.0.0.5"])
def test_with_editor_keys_every_write_needs_one(database_url: str, host: str) -> None:
    with client_on(database_url, (host, 40000), editor_keys=KEYS) as client:
        missing = client.post(DEVICES, json=PROFILE)
        _refused(missing, 401)
        assert missing.headers["www-authenticate"] == "Bearer"
        _refused(client.post(DEVICES, json=PROFILE, headers=_bearer("k-anna-012345678")), 403)
        _refused(client.post(DEVICES, json=PROFILE, headers={"Authorization": ANNA}), 401)  # not a bearer
        assert _writes(client, _bearer(ANNA)) == [201, 200, 200, 200]
        assert client.get(DEVICES).json()["profiles"] == []  # read without a key: no API keys set


def test_each_version_records_the_label_of_its_key(database_url: str) -> None:
    with client_on(database_url, ("10.0.0.5", 40000), editor_keys=KEYS) as client:
        made = client.post(DEVICES, json=PROFILE, headers=_bearer(ANNA))
        assert made.json()["made_by"] == "anna"
        match = {"If-Match": made.headers["etag"], **_bearer(BARE)}
        changed = client.put(made.headers["location"], json=profile(notes="x"), headers=match)
        assert changed.json()["made_by"] == "editor 2"  # a bare key, labelled by its place
        versions = client.get(f"{made.headers['location']}/versions").json()["versions"]
        assert [v["made_by"] for v in versions] == ["anna", "editor 2"]


def test_with_api_keys_reads_need_a_key_and_an_editor_key_is_one(database_url: str) -> None:
    with client_on(database_url, editor_keys=KEYS, api_keys="reader-key") as client:
        assert client.get(DEVICES).status_code == 401
        assert client.get(DEVICES, headers=_bearer("reader-key")).status_code == 200
        assert client.get(DEVICES, headers=_bearer(ANNA)).status_code == 200
        assert (
            client.post(
                "/api/v1/estimate",
                json={"patient": {"body_mass_kg": 75, "height_m": 1.75, "sex": "male"}},
                headers=_bearer(BARE),
            ).status_code
            == 200
        )
        _refused(client.post(DEVICES, json=PROFILE, headers=_bearer("reader-key")), 403)
        assert client.post(DEVICES, json=PROFILE, headers=_bearer(ANNA)).status_code == 201


def test_editor_keys_are_read_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STS_EDITOR_KEYS", KEYS)
    keys = parse(Settings().editor_keys)
    assert keys == (EditorKey("anna", ANNA), EditorKey("editor 2", BARE))
    assert ANNA not in repr(keys)
    assert ANNA not in repr(Settings())


@pytest.mark.parametrize(
    ("entries", "words"),
    [
        (["anna:short"], "at least 8"),
        (["anna:"], "at least 8"),
        ([f"anna:{ANNA}", f"ben:{ANNA}"], "key twice"),
        ([f"anna:{ANNA}", f"anna:{BARE}"], "label twice"),
        ([f"{'x' * 101}:{ANNA}"], "at most 100"),
    ],
)
def test_bad_editor_keys_stop_the_server_starting(entries: list[str], words: str) -> None:
    with pytest.raises(ValueError, match=words):
        parse(entries)


def test_a_label_may_hold_no_colon_but_a_key_may() -> None:
    assert parse(["anna:part:of:key"]) == (EditorKey("anna", "part:of:key"),)


def test_keys_are_all_compared_in_constant_time(monkeypatch: pytest.MonkeyPatch) -> None:
    compared: list[bytes] = []
    real = hmac.compare_digest

    def counting(a: bytes, b: bytes) -> bool:
        compared.append(b)
        return real(a, b)

    monkeypatch.setattr("hmac.compare_digest", counting)
    keys = parse([f"anna:{ANNA}", BARE, "c:k-third-0123456789"])
    assert editor_for(ANNA, keys) == keys[0]
    assert len(compared) == 3  # no early exit on the first match


@pytest.mark.parametrize(
    ("host", "loopback"),
    [
        ("127.0.0.1", True),
        ("127.255.0.1", True),
        ("::1", True),
        ("::ffff:127.0.0.1", True),
        ("128.0.0.1", False),
        ("0.0.0.0", False),
        ("::", False),
        ("localhost", False),  # a name, not an address: never trusted
        ("testclient", False),
        ("", False),
        (None, False),
    ],
)
def test_loopback_is_127_0_0_0_8_and_1(host: str | None, loopback: bool) -> None:
    assert is_loopback(host) is loopback
