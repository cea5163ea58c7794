"""The one problem shape for every error, whatever raised it: the app's exception handlers.

Validation, an impossible patient, a missing engine, an unknown path, a wrong method, a
missing key, an oversized or too slow body: each leaves through :func:`problem_response` as
an RFC 9457 document (:mod:`app.contract.problems`). An internal error logs where it failed,
never its message, which may quote a value.
"""

from __future__ import annotations

import json
import logging
import re
import traceback
from collections.abc import Mapping
from typing import Any, Final

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from app.contract.problems import (
    MEDIA_TYPE,
    FieldProblem,
    Problem,
    ProblemError,
    field_problems,
    from_engine_unavailable,
    from_input_error,
    http_problem,
    invalid,
)
from app.contract.words import not_json
from app.i18n import N_, _
from app.middleware import BodyTooLargeError, BodyTooSlowError, too_large, too_slow
from app.settings import Settings
from estimator.errors import InputError
from estimator.mechanics.engine import EngineUnavailableError

ERROR_LOG: Final = logging.getLogger("sts_torque.error")
EMPTY_BODY: Final = N_("The body is empty: send a JSON object")


def problem_response(problem: Problem, headers: Mapping[str, str] | None = None) -> JSONResponse:
    """Return ``problem`` as its JSON response, with its status and media type."""
    return JSONResponse(
        problem.model_dump(), status_code=problem.status, media_type=MEDIA_TYPE, headers=headers
    )


def _body_problem(words: str) -> Problem:
    return invalid([FieldProblem(field="(body)", message=words)])


def _unreadable(cause: BaseException | None) -> Problem:
    """Return the problem for a JSON body the framework could not read (its 400)."""
    if isinstance(cause, UnicodeDecodeError):
        return _body_problem(_("{what} is not UTF-8 text").format(what=_("The body")))
    if isinstance(cause, RecursionError):
        return _body_problem(_("{what} nests too deep to be read").format(what=_("The body")))
    return _body_problem(_("The body could not be read as JSON"))


def _request_schema(request: Request, where: str) -> dict[str, Any]:
    """Return the JSON Schema the OpenAPI document gives this request's ``where`` ("body", "query").

    Its components ride along, so the schema's references resolve; {} for a route the
    document does not describe.
    """
    document = request.app.openapi()
    operation = document["paths"].get(request.url.path, {}).get(request.method.lower(), {})
    definitions = {"components": document.get("components", {})}
    if where == "body":
        content: dict[str, dict[str, Any]] = operation.get("requestBody", {}).get("content", {})
        media = next(iter(content.values()), {})
        return {**media.get("schema", {}), **definitions}
    parameters = operation.get("parameters", [])
    return {"properties": {p["name"]: p["schema"] for p in parameters if p["in"] == where}, **definitions}


def _allowed(request: Request, given: Mapping[str, str] | None) -> Mapping[str, str] | None:
    """Return the headers of a 405 with Allow naming every method the path's operations take.

    Starlette names only the first route that matches the path, though several may (GET and
    POST /api/v1/devices are two routes); the OpenAPI document knows them all (RFC 9110,
    15.5.6). A path it does not describe keeps Starlette's answer.
    """
    paths: dict[str, Any] = request.app.openapi()["paths"]
    path = request.url.path
    if path in paths:  # a path of its own (/devices/export), not one of a template's (/devices/{id})
        methods = {m.upper() for m in paths[path]}
    else:
        methods = {
            m.upper()
            for template, item in paths.items()
            if re.fullmatch(re.sub(r"\\{[^/]+?\\}", "[^/]+", re.escape(template)), path)
            for m in item
        }
    return {**(given or {}), "Allow": ", ".join(sorted(methods))} if methods else given


def _validation_problem(request: Request, exc: RequestValidationError) -> Problem:
    errors = exc.errors()
    for err in errors:
        if err["type"] == "json_invalid" and isinstance(exc.body, str):  # where the parser stopped
            return _body_problem(not_json(json.JSONDecodeError(err["ctx"]["error"], exc.body, err["loc"][1])))
        if err["type"] == "missing" and err["loc"] == ("body",):
            return _body_problem(_(EMPTY_BODY))
    return invalid(
        [p for err in errors for p in field_problems([err], _request_schema(request, err["loc"][0]), skip=1)]
    )


def handle_problems(app: FastAPI, settings: Settings) -> None:
    """Answer every error, whatever raised it, with its RFC 9457 problem document."""

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        return problem_response(_validation_problem(request, exc))

    @app.exception_handler(InputError)
    async def _input(_: Request, exc: InputError) -> JSONResponse:
        return problem_response(from_input_error(exc))

    @app.exception_handler(EngineUnavailableError)
    async def _engine(_: Request, exc: EngineUnavailableError) -> JSONResponse:
        return problem_response(from_engine_unavailable(exc))

    @app.exception_handler(ProblemError)
    async def _problem(_: Request, exc: ProblemError) -> JSONResponse:
        return problem_response(exc.problem, exc.headers)

    @app.exception_handler(BodyTooLargeError)
    async def _too_large(_: Request, exc: BodyTooLargeError) -> JSONResponse:
        return problem_response(too_large(settings.max_body_bytes))

    @app.exception_handler(BodyTooSlowError)
    async def _too_slow(_: Request, exc: BodyTooSlowError) -> JSONResponse:
        return problem_response(too_slow(settings.body_timeout_s), {"Connection": "close"})

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        if exc.status_code == 400:  # FastAPI's answer to a body it could not read
            if isinstance(exc.__cause__, BodyTooLargeError):  # raised while the framework read it
                return await _too_large(request, exc.__cause__)
            if isinstance(exc.__cause__, BodyTooSlowError):
                return await _too_slow(request, exc.__cause__)
            return problem_response(_unreadable(exc.__cause__))
        headers = _allowed(request, exc.headers) if exc.status_code == 405 else exc.headers
        return problem_response(http_problem(exc.status_code, str(exc.detail)), headers)

    @app.exception_handler(Exception)
    async def _internal(_: Request, exc: Exception) -> JSONResponse:
        # Where it failed, for the maintainers; not the message, which may quote a value.
        frame = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
        where = f"{frame.filename}:{frame.lineno}" if frame else "?"
        ERROR_LOG.error("internal error %s at %s", type(exc).__name__, where)
        return problem_response(
            http_problem(500, N_("The server failed on this request; nothing was stored."))
        )
