"""Schemathesis against /openapi.json: no 5xx, every response valid against the schema.

Up to 80 generated examples per operation, over 1000 in all (counted and checked below), run
in `make test` and so in CI; an operation with few distinct inputs yields fewer.
Schema-valid requests may still be refused with 422 when they are physically impossible (a
seat height together with a knee angle, segments heavier than the patient): JSON Schema
cannot say so, so the check that every schema-valid request is accepted is the one check
left out.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.specs.openapi.checks import positive_data_acceptance

from app.main import create_app
from app.settings import Settings

app = create_app(Settings(access_log=False))
schema = schemathesis.openapi.from_asgi("/openapi.json", app)
#: Generated examples per operation in this session.
EXAMPLES: Counter[str] = Counter()


@schema.parametrize()
@settings(max_examples=80, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)
def test_api_conforms_to_its_schema(case: Any) -> None:
    EXAMPLES[case.operation.label] += 1
    case.call_and_validate(excluded_checks=[positive_data_acceptance])


def test_fuzzing_generated_at_least_1000_examples() -> None:
    operations = {f"{m.upper()} {path}" for path, item in app.openapi()["paths"].items() for m in item}
    if set(EXAMPLES) != operations:
        pytest.skip("only part of the schema was fuzzed in this run (a selection of tests)")
    assert sum(EXAMPLES.values()) >= 1000, EXAMPLES


def test_every_schema_field_is_described() -> None:
    spec = app.openapi()
    missing = [
        f"{name}.{prop}"
        for name, component in spec["components"]["schemas"].items()
        for prop, sub in component.get("properties", {}).items()
        if "description" not in sub
    ]
    assert missing == []
    assert spec["components"]["schemas"]["EstimateRequest"]["examples"]
