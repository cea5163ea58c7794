"""A height in metres sent in centimetres is refused with a hint naming centimetres (issue 29)."""

from __future__ import annotations

from fastapi.testclient import TestClient

from app.main import create_app
from app.settings import Settings

client = TestClient(create_app(Settings(access_log=False)))


def _height_message(height_m: float) -> str:
    body = {"patient": {"body_mass_kg": 75.0, "height_m": height_m, "sex": "male"}}
    r = client.post("/api/v1/estimate", json=body)
    assert r.status_code == 422
    errors = r.json()["errors"]
    assert [e["field"] for e in errors] == ["patient.height_m"]
    message: str = errors[0]["message"]
    return message


def test_a_height_in_centimetres_is_named_as_one() -> None:
    message = _height_message(175)
    assert message.startswith("height_m must be from 0.8 to 2.5 m")
    assert "175 m is not a height; in metres 1.75 — did you send centimetres?" in message


def test_a_height_not_in_centimetres_gets_no_hint() -> None:
    assert "centimetres" not in _height_message(3.0)
    assert "centimetres" not in _height_message(0.5)


def test_the_batch_names_it_too() -> None:
    request = {"patient": {"body_mass_kg": 75.0, "height_m": 180, "sex": "female"}}
    r = client.post("/api/v1/estimate/batch", json={"requests": [request]})
    assert "did you send centimetres?" in r.text
