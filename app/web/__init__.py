"""The technician's pages: the calculator, sizing for many patients, a recorded rise, devices and their fit.

Plain HTML forms rendered by Jinja2 templates (``templates/``), which work without
JavaScript; each route reads its form, makes one call into :mod:`app.service` and hands the
result to its template. Nothing of the API is imported here.
"""

from __future__ import annotations

from fastapi import APIRouter

from app.web.routes import calculator, device_edit, devices, fit, motors, recorded, simulate, sizing

router = APIRouter(include_in_schema=False)
router.include_router(calculator.router)
router.include_router(sizing.router)
router.include_router(motors.router)
router.include_router(recorded.router)
router.include_router(simulate.router)
router.include_router(devices.router)
router.include_router(device_edit.router)
router.include_router(fit.router)
