"""What the API's routes declare in the OpenAPI document beyond their bodies, and how they answer CSV."""

from __future__ import annotations

from functools import lru_cache
from typing import Any, Final

from fastapi import HTTPException, Request, Response
from pydantic import BaseModel

from app.contract.problems import MEDIA_TYPE, Problem
from app.contract.sizing import MotorCsvRequest
from app.heavy import HeavyTurn
from app.i18n import N_
from app.service.files import attachment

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


@lru_cache(maxsize=64)
def preferred(accept: str) -> str | None:
    """Return "application/json" or "text/csv", whichever ``accept`` prefers; None if neither.

    Cached: a client sends the same Accept header with every request, so each is parsed once.
    """
    best, best_q = None, 0.0
    for part in (accept or "*/*").split(","):
        media, *params = (p.strip() for p in part.split(";"))
        q = 1.0
        for param in params:
            name, _, value = param.partition("=")
            if name.strip() == "q":
                try:
                    q = float(value)
                except ValueError:
                    q = 0.0
        for offer in ("application/json", "text/csv"):
            if media in (offer, offer.split("/")[0] + "/*", "*/*") and q > best_q:
                best, best_q = offer, q
    return best


def answer_type(request: Request) -> str:
    """Return the media type to answer ``request`` in; 406 when its Accept allows neither."""
    kind = preferred(request.headers.get("accept", ""))
    if kind is None:
        raise HTTPException(status_code=406, detail=N_("This route answers application/json or text/csv."))
    return kind


def json_or_csv(csv_description: str, without_pinocchio: str) -> dict[int | str, dict[str, Any]]:
    """Return the OpenAPI responses of a route answering JSON, or CSV when the Accept header prefers it."""
    return {
        200: {"description": csv_description, "content": {"text/csv": {"schema": {"type": "string"}}}},
        406: problem("Accept allows neither application/json nor text/csv."),
        501: problem(without_pinocchio),
    }


def csv_download(text: str, filename: str) -> Response:
    """Return CSV ``text`` as a download named ``filename``."""
    return Response(text, media_type="text/csv", headers=attachment(filename))
