"""The versioned JSON API for clinic systems (``/api/v1``): estimates, sizing, the model, devices.

Routes validate, call :mod:`app.service` once and return its result; errors of every kind
are raised and turned into RFC 9457 problem documents by the handlers in :mod:`app.main`.
"""

from __future__ import annotations

from typing import Final

from fastapi import APIRouter, FastAPI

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


def include(app: FastAPI) -> None:
    """Include each router of the API in ``app`` under :data:`PREFIX`, with the problems all answer.

    Each on the app itself rather than through one router of routers, so that a request
    is matched one router deep.
    """
    for router in ROUTERS:
        app.include_router(router, prefix=PREFIX, responses=COMMON_PROBLEMS)
