"""The versioned JSON API for clinic systems (``/api/v1``): estimates, sizing, the model.

Routes validate, call :mod:`app.service` once and return its result; errors of every kind
are raised and turned into RFC 9457 problem documents by the handlers in :mod:`app.main`.
"""

from __future__ import annotations

from fastapi import APIRouter

from app.api.responses import COMMON_PROBLEMS
from app.api.routes import estimate, model, simulate, sizing

router = APIRouter(prefix="/api/v1", responses=COMMON_PROBLEMS)
router.include_router(estimate.router)
router.include_router(model.router)
router.include_router(sizing.router)
router.include_router(simulate.router)
