"""What the device profile tests share: a profile to send, a client of an app on a database, a refusal."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from fastapi.testclient import TestClient
from httpx2 import Response

from app.main import create_app
from app.settings import Settings
from tests.app.api.test_api_words import assert_own_words
from tests.app.api.test_device_api import EXOSKELETON

#: A harmonic-drive knee actuator as data sheets give it (motor-shaft values).
MOTOR: dict[str, Any] = {
    "name": "EC 45 + HD 100:1",
    "continuous_torque_nm": 0.5,
    "peak_torque_nm": 1.5,
    "max_speed_rpm": 6000,
    "gear_ratio": 100,
}
PROFILE: dict[str, Any] = {
    "name": "Clinic exoskeleton 1",
    "device": EXOSKELETON,
    "actuators": {"knee": {"motor": MOTOR, "actuators": 1}, "hip": {"motor": MOTOR}},
    "safety_factor": 1.5,
    "notes": "Left thigh strap replaced 2026-11.",
}
#: The loopback address a client on the server's own machine writes from.
LOOPBACK = ("127.0.0.1", 50000)
DEVICES = "/api/v1/devices"


def profile(**changes: Any) -> dict[str, Any]:
    """Return :data:`PROFILE` with ``changes``."""
    return {**PROFILE, **changes}


@contextmanager
def client_on(
    database_url: str, address: tuple[str, int] = LOOPBACK, **settings: Any
) -> Iterator[TestClient]:
    """Yield a client of a new app storing profiles at ``database_url``, lifespan run, from ``address``."""
    app = create_app(Settings(access_log=False, database_url=database_url, **settings))
    with TestClient(app, client=address, raise_server_exceptions=False) as client:
        yield client


def refused(r: Response, status: int, field: str) -> dict[str, Any]:
    """Return the problem of ``r``, refused with ``status`` naming ``field`` alone, in our own words."""
    assert r.status_code == status, r.text
    assert r.headers["content-type"] == "application/problem+json"
    problem: dict[str, Any] = r.json()
    assert [e["field"] for e in problem["errors"]] == [field], problem
    assert_own_words(problem)
    return problem
