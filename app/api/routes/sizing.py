"""Sizing one device for many patients: sweeps, populations and motor checks."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, File, Form, UploadFile

from app.api.responses import heavy, json_text
from app.api.uploads import json_part, text_file
from app.contract.problems import ProblemError, invalid
from app.contract.sizing import (
    MotorCheckRequest,
    MotorCheckResponse,
    MotorCsvRequest,
    PopulationRequest,
    PopulationResponse,
    SweepRequest,
    SweepResponse,
)
from app.service.sizing import MOTOR_CSV_FORMAT, motor_check, motors_from_csv, population, sweep
from app.settings import Settings, app_settings

router = APIRouter(tags=["sizing"])


@router.post("/sweep", summary="Peaks against body mass or height")
def sweep_route(body: SweepRequest) -> SweepResponse:
    """Return each joint's peak with body mass or height swept, everything else fixed."""
    return sweep(body)


@router.post("/population", summary="The rating that covers every patient in a range", **heavy())
def population_route(body: PopulationRequest) -> PopulationResponse:
    """Return per joint the rating covering everyone in the ranges, who sets it and how it was found."""
    return population(body)


@router.post("/motor-check", summary="Candidate motors against a patient's rise and duty cycle")
def motor_check_route(body: MotorCheckRequest) -> MotorCheckResponse:
    """Return each candidate's pass or fail per joint with margins, and the smallest that passes."""
    return motor_check(body)


@router.post("/motor-check/csv", summary="Candidate motors from an uploaded CSV")
def motor_check_csv(
    request: Annotated[
        str, Form(description="MotorCsvRequest as JSON text.", json_schema_extra=json_text(MotorCsvRequest))
    ],
    file: Annotated[UploadFile, File(description=MOTOR_CSV_FORMAT)],
    limits: Annotated[Settings, Depends(app_settings)],
) -> MotorCheckResponse:
    """Return the motor check for the motors of a CSV file; bad rows are refused line by line."""
    body = json_part(MotorCsvRequest, request, "request")
    motors, problems = motors_from_csv(text_file(file, limits.max_csv_bytes))
    if problems:
        raise ProblemError(invalid(problems))
    return motor_check(MotorCheckRequest(request=body.request, duty_cycle=body.duty_cycle, motors=motors))
