"""The API's problems in the client's language (Accept-Language): words translated, names and codes not."""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.main import app

client = TestClient(app)
PATIENT = {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}


def _problem(body: Any, language: str, path: str = "/api/v1/estimate", status: int = 422) -> dict[str, Any]:
    r = client.post(path, json=body, headers={"Accept-Language": language})
    assert r.status_code == status, r.text
    assert r.headers["content-type"] == "application/problem+json"
    problem: dict[str, Any] = r.json()
    return problem


def test_a_refused_field_is_worded_in_malay_with_its_field_type_and_title_unchanged() -> None:
    body = {"patient": {**PATIENT, "body_mass_kg": 500}}
    english, malay = _problem(body, "en"), _problem(body, "ms-MY,ms;q=0.9")
    assert english["detail"] == "Fix these fields and send it again: patient.body_mass_kg."
    assert malay["detail"] == "Betulkan medan ini dan hantar semula: patient.body_mass_kg."
    assert english["errors"][0]["message"] == "body_mass_kg must be from 10 to 350 kg"
    assert malay["errors"][0]["message"] == "body_mass_kg mestilah dari 10 hingga 350 kg"
    for key in ("type", "title", "status"):
        assert malay[key] == english[key]
    assert [e["field"] for e in malay["errors"]] == [e["field"] for e in english["errors"]]
    assert set(malay) == set(english)


@pytest.mark.parametrize(
    ("body", "malay"),
    [
        ({"patient": {**PATIENT, "weight": 1}}, "weight bukan medan patient; semak ejaannya"),
        ({"patient": {**PATIENT, "sex": 3}}, "sex mestilah salah satu daripada"),
        ({"patient": {"height_m": 1.75, "sex": "male"}}, "body_mass_kg diperlukan"),
        ({"patient": PATIENT, "rating": {"assist_fraction": 30}}, "assist_fraction ialah pecahan"),
        ({"patient": {**PATIENT, "height_m": 175}}, "adakah anda menghantar sentimeter?"),
    ],
)
def test_each_kind_of_refusal_is_worded_in_malay(body: Any, malay: str) -> None:
    problem = _problem(body, "ms")
    assert malay in problem["errors"][0]["message"]


def test_a_body_that_is_not_json_is_refused_in_malay() -> None:
    r = client.post(
        "/api/v1/estimate",
        content=b'{"patient": ',
        headers={"Content-Type": "application/json", "Accept-Language": "ms"},
    )
    assert r.status_code == 422
    assert r.json()["errors"][0]["message"].startswith("Badan permintaan bukan JSON yang sah: baris 1")


def test_an_unknown_path_and_a_wrong_media_type_are_refused_in_malay() -> None:
    r = client.get("/api/v1/nothing", headers={"Accept-Language": "ms"})
    assert r.status_code == 404
    assert r.json()["detail"] == "Tidak dijumpai"
    assert r.json()["type"] == "urn:sts-torque:problem:http-404"
    r = client.post(
        "/api/v1/estimate", content=b"x", headers={"Content-Type": "text/plain", "Accept-Language": "ms"}
    )
    assert r.status_code == 415
    assert r.json()["detail"].startswith("Hantar badan permintaan sebagai application/json")


def test_without_accept_language_or_with_another_the_api_speaks_english() -> None:
    body = {"patient": {**PATIENT, "body_mass_kg": 500}}
    for language in ("", "fr", "en-GB"):
        headers = {"Accept-Language": language} if language else {}
        r = client.post("/api/v1/estimate", json=body, headers=headers)
        assert r.json()["detail"].startswith("Fix these fields")
    # A page's ?lang and its cookie do not change what a script reads.
    browser = TestClient(app, cookies={"lang": "ms"})
    r = browser.post("/api/v1/estimate?lang=ms", json=body)
    assert r.json()["detail"].startswith("Fix these fields")


def test_a_physically_impossible_request_is_refused_in_malay_naming_the_same_field() -> None:
    body = {"patient": PATIENT, "segments": {"foot": {"heel_m": 0.3, "toe_m": 0.2}}}
    english, malay = _problem(body, "en"), _problem(body, "ms")
    assert english["errors"][0]["message"] == (
        "the heel (0.300 m from the ankle, x forward) must lie behind the toe (0.200 m)"
    )
    assert malay["errors"][0]["message"] == (
        "tumit (0.300 m dari buku lali, x ke hadapan) mesti terletak di belakang jari kaki (0.200 m)"
    )
    assert [e["field"] for e in malay["errors"]] == [e["field"] for e in english["errors"]]
