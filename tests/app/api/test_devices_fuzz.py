"""Schemathesis on the device routes with an editor key, so that generated changes reach the store.

tests/app/api/test_openapi.py fuzzes every route as "testclient", which may not change
profiles (403); here each generated request carries an editor key, on SQLite and on
PostgreSQL (whose text refuses what SQLite keeps, NUL first of all): no 5xx, every answer
as documented.
"""

from __future__ import annotations

from typing import Any

import schemathesis
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from schemathesis.core.result import Ok
from schemathesis.specs.openapi.checks import positive_data_acceptance

from app.main import create_app
from app.settings import Settings
from tests.app.api.device_profiles import DEVICES, PROFILE

KEY = "fuzz-editor-0123456789"


EXAMPLES = 25
ALL_CHECKS = list(HealthCheck)


def test_device_routes_conform_to_their_schema(database_url: str) -> None:
    app = create_app(Settings(access_log=False, database_url=database_url, editor_keys=f"fuzz:{KEY}"))
    with TestClient(app) as client:  # one profile to find, change and retire
        client.post(DEVICES, json=PROFILE, headers={"Authorization": f"Bearer {KEY}"})
    schema = schemathesis.openapi.from_asgi("/openapi.json", app).include(path_regex="^/api/v1/devices")
    operations = [result.ok() for result in schema.get_all_operations() if isinstance(result, Ok)]
    documented = [
        method for path, item in app.openapi()["paths"].items() if path.startswith(DEVICES) for method in item
    ]
    assert len(operations) == len(documented)  # none that schemathesis could not read

    for operation in operations:

        @given(case=operation.as_strategy())
        @settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=ALL_CHECKS, derandomize=True)
        def conforms(case: Any) -> None:
            case.call_and_validate(
                headers={"Authorization": f"Bearer {KEY}"}, excluded_checks=[positive_data_acceptance]
            )

        conforms()
