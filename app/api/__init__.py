"""The versioned JSON API for clinic systems (``/api/v1``): estimates, sizing, the model, devices.

Routes validate, call :mod:`app.service` once and return its result; errors of every kind
are raised and turned into RFC 9457 problem documents by the handlers in :mod:`app.main`.
"""

from __future__ import annotations

from typing import Final

from fastapi import APIRouter, FastAPI, Security
from fastapi.params import Depends
from fastapi.security import HTTPBearer

from app.api.responses import COMMON_PROBLEMS
from app.api.routes import devices, estimate, fit, model, simulate, sizing

#: Where the API's routes are.
PREFIX: Final = "/api/v1"
#: Its routers by topic, in the order the OpenAPI document lists their routes.
ROUTERS: Final[tuple[APIRouter, ...]] = (
    estimate.router,
    model.router,
    sizing.router,
    simulate.router,
    devices.router,
    fit.router,
)

#: The API key as the OpenAPI document declares it, so that the docs' Authorize button and
#: generated clients send it. Declared only: the Guard (:mod:`app.middleware`) checks the key
#: before any route runs, so this dependency refuses nothing (``auto_error=False``).
BEARER: Final = HTTPBearer(
    auto_error=False,
    scheme_name="bearer",
    description="An API key (STS_API_KEYS) or an editor key (STS_EDITOR_KEYS): "
    "`Authorization: Bearer <key>`.",
)


def include(app: FastAPI, keyed: bool = False) -> None:
    """Include each router of the API in ``app`` under :data:`PREFIX`, with the problems all answer.

    Each on the app itself rather than through one router of routers, so that a request
    is matched one router deep. ``keyed`` (API keys are set) declares :data:`BEARER` on
    every operation; without keys the document is as it was.
    """
    dependencies: list[Depends] = [Security(BEARER)] if keyed else []
    for router in ROUTERS:
        app.include_router(router, prefix=PREFIX, responses=COMMON_PROBLEMS, dependencies=dependencies)
