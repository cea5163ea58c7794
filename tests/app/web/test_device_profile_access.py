"""Who may change device profiles from the pages: CSRF tokens, editor keys signed in, loopback without keys.

The rule is the API's (app/editors.py): with editor keys set every change needs one, signed in
once per session; with none set changes come only from the server's own machine. Every POST
form carries the session's CSRF token: without it, or with another, nothing is done (403).
"""

from __future__ import annotations

import os
import stat
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from httpx2 import Response

from app.settings import Settings
from app.web.editing import SECRET_FILE, kept_secret, session_secret
from tests.app.api.device_profiles import client_on
from tests.app.web.device_profile_pages import (
    DEVICES,
    TYPED,
    created,
    csrf_of,
    one,
    session_token,
    soup,
    submit,
    text,
    value,
)

ANNA = "k-anna-0123456789"
KEYS = f"anna:{ANNA}, ben:k-ben-0123456789"


@pytest.fixture
def client(database_url: str) -> Iterator[TestClient]:
    with client_on(database_url) as c:
        yield c


@pytest.fixture
def keyed(database_url: str) -> Iterator[TestClient]:
    """A client of an app with editor keys set, on the server's own machine (keys are needed all the same)."""
    with client_on(database_url, editor_keys=KEYS) as c:
        yield c


def _refused(r: Response, status: int, reason: str) -> None:
    assert r.status_code == status, r.text[:500]
    assert one(soup(r), "#refused")["data-reason"] == reason


def test_a_post_without_the_forms_token_or_with_another_is_refused(client: TestClient) -> None:
    token = csrf_of(client)
    for sent in ({}, {"csrf_token": "not-the-token"}, {"csrf_token": token + "x"}):
        _refused(client.post("/devices/new", data={**TYPED, **sent}), 403, "csrf")
    profile_id = created(client)
    _refused(client.post(f"/devices/{profile_id}/retire", data={"version": "1"}), 403, "csrf")
    _refused(client.post(f"/devices/{profile_id}/edit", data={**TYPED, "version": "1"}), 403, "csrf")
    _refused(client.post("/devices/restore", files={"file": ("b.json", b"{}")}), 403, "csrf")
    _refused(client.post("/devices/sign-in", data={"key": ANNA}), 403, "csrf")
    listed = client.get(DEVICES).json()["profiles"]
    assert [(p["id"], p["version"], p["retired"]) for p in listed] == [(profile_id, 1, False)]


def test_another_sessions_token_is_refused(client: TestClient, database_url: str) -> None:
    with client_on(database_url) as other:
        theirs = csrf_of(other)
    csrf_of(client)  # this browser's own session, with a token of its own
    _refused(client.post("/devices/new", data={**TYPED, "csrf_token": theirs}), 403, "csrf")


def test_the_session_cookie_is_signed_httponly_and_samesite_strict(database_url: str) -> None:
    with client_on(database_url) as plain:
        cookie = plain.get("/devices").headers["set-cookie"].lower()
    assert "httponly" in cookie
    assert "samesite=strict" in cookie
    assert "secure" not in cookie
    with client_on(database_url, https_only=True) as served_over_https:
        assert "secure" in served_over_https.get("/devices").headers["set-cookie"].lower()


def test_with_editor_keys_a_page_asks_for_one_and_a_wrong_one_is_refused(keyed: TestClient) -> None:
    assert "Sign in as editor" in text(soup(keyed.get("/devices")), "#editor-bar")
    asked = keyed.get("/devices/new")
    _refused(asked, 401, "sign_in")
    assert value(soup(asked), "form#sign-in input[name=next]") == "/devices/new"
    wrong = submit(keyed, "/devices/sign-in?next=/devices/new", "sign-in", {"key": "k-nobody-012345678"})
    assert wrong.status_code == 403
    assert "That is not an editor key" in text(soup(wrong), "#key-error")
    _refused(keyed.get("/devices/new"), 401, "sign_in")
    token = csrf_of(keyed)
    _refused(keyed.post("/devices/new", data={**TYPED, "csrf_token": token}), 401, "sign_in")
    assert keyed.get(DEVICES).json()["profiles"] == []


def test_an_editor_signed_in_makes_versions_under_their_label(keyed: TestClient) -> None:
    signed = submit(keyed, "/devices/sign-in?next=/devices/new", "sign-in", {"key": ANNA})
    assert (signed.status_code, signed.headers["location"]) == (303, "/devices/new")
    assert ANNA not in signed.headers["set-cookie"]  # the cookie holds the key's fingerprint, not the key
    assert "Signed in as editor anna" in text(soup(keyed.get("/devices")), "#editor-bar")
    profile_id = created(keyed)
    headers = {"Authorization": f"Bearer {ANNA}"}
    assert keyed.get(f"{DEVICES}/{profile_id}", headers=headers).json()["made_by"] == "anna"
    assert submit(keyed, f"/devices/{profile_id}/retire", "retire").status_code == 303
    versions = keyed.get(f"{DEVICES}/{profile_id}/versions", headers=headers).json()["versions"]
    assert [v["made_by"] for v in versions] == ["anna", "anna"]
    assert keyed.get("/devices/sign-out", follow_redirects=False).status_code == 303
    _refused(keyed.get("/devices/new"), 401, "sign_in")


def test_a_sign_in_goes_back_only_to_the_devices_pages(keyed: TestClient) -> None:
    for elsewhere in ("https://example.org/", "//example.org/devices", "/docs"):
        r = submit(keyed, f"/devices/sign-in?next={elsewhere}", "sign-in", {"key": ANNA})
        assert r.headers["location"] == "/devices"


def test_a_key_taken_out_of_the_settings_signs_its_sessions_out(database_url: str) -> None:
    with client_on(database_url, editor_keys=KEYS) as before:
        assert submit(before, "/devices/sign-in", "sign-in", {"key": ANNA}).status_code == 303
        cookies = dict(before.cookies)
    with client_on(database_url, editor_keys="ben:k-ben-0123456789") as after:
        after.cookies.update(cookies)
        _refused(after.get("/devices/new"), 401, "sign_in")
    with client_on(database_url, editor_keys=KEYS) as restarted:  # the same keys: still signed in
        restarted.cookies.update(cookies)
        assert restarted.get("/devices/new").status_code == 200


@pytest.mark.parametrize("host", ["10.0.0.5", "testclient"])
def test_without_editor_keys_others_may_read_but_not_change(database_url: str, host: str) -> None:
    with client_on(database_url) as local:
        profile_id = created(local)
    with client_on(database_url, (host, 40000)) as remote:
        assert remote.get("/devices").status_code == 200
        assert remote.get(f"/devices/{profile_id}/history").status_code == 200
        bar = text(soup(remote.get("/devices")), "#editor-bar")
        assert "changed only on the server's own computer" in bar
        listed = soup(remote.get("/devices"))
        offered = [str(a["href"]) for a in listed.select("#device-list a")]
        assert offered == [f"/devices/{profile_id}/fit", f"/devices/{profile_id}/history"]  # reading only
        assert listed.select("#new-device, form#restore") == []
        for path in ("/devices/new", f"/devices/{profile_id}/edit", f"/devices/{profile_id}/retire"):
            _refused(remote.get(path), 403, "not_here")
        token = session_token(remote)  # as if a form had been kept from before
        _refused(remote.post("/devices/new", data={**TYPED, "csrf_token": token}), 403, "not_here")
        sent = {"csrf_token": token, "version": "1"}
        _refused(remote.post(f"/devices/{profile_id}/retire", data=sent), 403, "not_here")
        assert remote.get(f"{DEVICES}/{profile_id}").json()["retired"] is False


def test_the_kept_secret_is_made_once_for_the_owner_alone(tmp_path: Path) -> None:
    path = tmp_path / "data" / SECRET_FILE
    made = kept_secret(path)
    assert len(made) >= 32
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o600
    assert kept_secret(path) == made  # a restart, or another worker, reads the same
    assert [p.name for p in path.parent.iterdir()] == [SECRET_FILE]  # no half-written file left
    assert session_secret(Settings(data_dir=tmp_path / "data")) == made
    own = "s" * 40
    assert session_secret(Settings(data_dir=tmp_path / "other", secret_key=own)) == own
    assert not (tmp_path / "other").exists()  # a secret set makes no file


def test_a_secret_too_short_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="at least 32"):
        Settings(secret_key="short")
    (tmp_path / SECRET_FILE).write_text("short\n")
    with pytest.raises(ValueError, match="at least 32"):
        kept_secret(tmp_path / SECRET_FILE)
