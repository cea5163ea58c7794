"""The OpenAPI document declares the bearer key when API keys are set, and only then (issue 29)."""

from __future__ import annotations

import json
from typing import Any

from fastapi.testclient import TestClient

from app.main import create_app
from app.settings import Settings


def _document(**settings: Any) -> dict[str, Any]:
    client = TestClient(create_app(Settings(access_log=False, **settings)))
    response = client.get("/openapi.json", headers={"Authorization": "Bearer k1"})
    assert response.status_code == 200
    document: dict[str, Any] = response.json()
    return document


def test_with_api_keys_every_api_operation_declares_the_bearer_scheme() -> None:
    keyed = _document(api_keys=("k1",))
    scheme = keyed["components"]["securitySchemes"]["bearer"]
    assert (scheme["type"], scheme["scheme"]) == ("http", "bearer")
    operations = [(path, op) for path, item in keyed["paths"].items() for op in item.values()]
    assert all(op.get("security") == [{"bearer": []}] for path, op in operations if path.startswith("/api/"))
    assert not [path for path, op in operations if "security" in op and not path.startswith("/api/")]


def test_without_api_keys_the_document_is_unchanged() -> None:
    plain = _document()
    assert "securitySchemes" not in plain["components"]
    assert '"security"' not in json.dumps(plain)
    keyed = _document(api_keys=("k1",))
    del keyed["components"]["securitySchemes"]
    for item in keyed["paths"].values():
        for op in item.values():
            op.pop("security", None)
    assert json.dumps(keyed, sort_keys=True) == json.dumps(plain, sort_keys=True)
