"""What the API's routes declare in the OpenAPI document beyond their bodies and answers."""

from __future__ import annotations

from typing import Any, Final

from pydantic import BaseModel

from app.contract.problems import MEDIA_TYPE, Problem
from app.contract.sizing import MotorCsvRequest
from app.heavy import HeavyTurn

#: Models the document defines though no route takes them as its JSON body: the problem
#: shape, and the JSON text sent as a part of an upload.
EXTRA_COMPONENTS: Final[tuple[type[BaseModel], ...]] = (Problem, MotorCsvRequest)


def component(model: type[BaseModel]) -> dict[str, str]:
    """Return the reference to ``model``'s schema among the document's components."""
    return {"$ref": f"#/components/schemas/{model.__name__}"}


def json_text(model: type[BaseModel]) -> dict[str, Any]:
    """Return the JSON Schema keywords of a form part that is ``model`` as JSON text (OpenAPI 3.1)."""
    return {"contentMediaType": "application/json", "contentSchema": component(model)}


def problem(description: str) -> dict[str, Any]:
    """Return an OpenAPI response of the RFC 9457 problem document, described."""
    return {"description": description, "content": {MEDIA_TYPE: {"schema": component(Problem)}}}


#: The problem response of a route that waits for a heavy-work turn (:mod:`app.heavy`).
BUSY_RESPONSE: Final = problem(
    "Busy: as many heavy requests as the server takes are running and waiting; nothing was "
    "computed. Send it again after the seconds of the Retry-After header."
)


def heavy(responses: dict[int | str, dict[str, Any]] | None = None) -> dict[str, Any]:
    """Return the route arguments of a route that waits for a heavy-work turn.

    The turn (:data:`app.heavy.HeavyTurn`) and the 503 it may answer go together, after the
    route's own ``responses``.
    """
    return {"responses": {**(responses or {}), 503: BUSY_RESPONSE}, "dependencies": [HeavyTurn]}


#: Problem responses every API route can give.
COMMON_PROBLEMS: Final[dict[int | str, dict[str, Any]]] = {
    401: problem("Missing or wrong API key (only when STS_API_KEYS is set)."),
    413: problem("Body larger than STS_MAX_BODY_BYTES, or a batch over STS_MAX_BATCH."),
    415: problem("Body not sent as application/json."),
    422: problem("A field was refused; `errors` names each one by its dotted path."),
}
