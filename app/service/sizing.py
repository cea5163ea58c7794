"""Sizing one device: sweeps, populations and motor checks, from contract to estimator and back.

Like :mod:`app.service.estimate`, the one path every front end (API and pages) takes.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import replace
from typing import Final

import numpy as np
from pydantic import ValidationError

from app.contract.problems import FieldProblem, field_problems
from app.contract.sizing import (
    CheckOut,
    CoverageOut,
    CycleJoint,
    CycleOut,
    DutyCycleIn,
    GoverningOut,
    MotorCheckRequest,
    MotorCheckResponse,
    MotorIn,
    MotorJoint,
    MotorOut,
    PopulationGrid,
    PopulationJoint,
    PopulationRequest,
    PopulationResponse,
    SweepJoint,
    SweepRequest,
    SweepResponse,
)
from app.contract.words import allowed_range, model_schema
from app.service.estimate import device_of, to_domain
from estimator.errors import InputError
from estimator.estimate.compute import Estimate, estimate, estimate_many
from estimator.estimate.inputs import EstimateInput
from estimator.estimate.rating import Rating
from estimator.joints import JOINTS
from estimator.sizing.duty import DutyCycle, Motor, check_motor, cycle, smallest_passing
from estimator.sizing.population import Population, coverage, size
from estimator.spreadsheet import delimiter_of, number, too_many_cells

#: Columns of an uploaded motor list; the first five are required.
MOTOR_COLUMNS: Final = (
    "name",
    "continuous_torque_nm",
    "peak_torque_nm",
    "max_speed_rpm",
    "gear_ratio",
    "gear_efficiency",
    "rotor_inertia_kg_m2",
    "max_power_w",
)
MAX_MOTORS: Final = 500
#: The motor CSV's format in words, for the page and the API's description.
MOTOR_CSV_FORMAT: Final = (
    "Header: name, continuous_torque_nm, peak_torque_nm, max_speed_rpm, gear_ratio; optional "
    "gear_efficiency in per cent (0-1 also accepted), rotor_inertia_kg_m2, max_power_w. Cells "
    "separated by commas, or by semicolons with decimal commas (as spreadsheets save them)."
)


def sweep(req: SweepRequest) -> SweepResponse:
    """Return each joint's peak along the swept body mass or height (one vectorised pass)."""
    base = to_domain(req.request)
    values = np.linspace(req.min, req.max, req.points)
    if req.parameter == "body_mass_kg":
        requests = [replace(base, body_mass_kg=float(v)) for v in values]
    else:
        requests = [replace(base, height_m=float(v)) for v in values]
    results = estimate_many(requests)
    joints = {
        j: SweepJoint(
            peak_moment_nm=[None if isinstance(r, InputError) else r.joints[j].peak_nm for r in results],
            rated_peak_torque_nm=[
                None if isinstance(r, InputError) else r.ratings[j].rated_peak_torque_nm for r in results
            ],
        )
        for j in JOINTS
    }
    problems = [f"{r.field}: {r.message}" if isinstance(r, InputError) else None for r in results]
    return SweepResponse(parameter=req.parameter, values=values.tolist(), joints=joints, problems=problems)


def population(req: PopulationRequest) -> PopulationResponse:
    """Return the rating that covers everyone in ``req``, and the chart and coverage data.

    Raises
    ------
    InputError
        For a device that cannot be (``device.*``), or one the patients cannot wear, and a
        grid over the cap with a device (``grid``).
    """
    r = req.rating
    paces = req.paces or [req.motion]
    answer = size(
        Population(
            mass_range_kg=(req.body_mass_kg.min, req.body_mass_kg.max),
            height_range_m=(req.height_m.min, req.height_m.max),
            sexes=tuple(dict.fromkeys(req.sexes)),
            anthropometry=req.anthropometry,
            paces=tuple((p.phase1_duration_s, p.phase2_duration_s) for p in paces),
            rating=Rating(r.safety_factor, r.leg_share, r.assist_fraction, r.gear_ratio, r.gear_efficiency),
            template=EstimateInput(
                body_mass_kg=1.0,
                height_m=1.0,
                sex="male",
                trajectory=req.trajectory,
                device=device_of(req.device),
            ),
        ),
        heights=req.grid.heights,
        masses=req.grid.masses,
    )
    covered = None
    if req.coverage:
        capacity = {str(joint): value for joint, value in req.coverage.items()}
        limit = coverage(answer, capacity)
        span = answer.masses_kg[-1] - answer.masses_kg[0]
        share = np.where(np.isnan(limit), 0.0, (limit - answer.masses_kg[0]) / span if span > 0 else 1.0)
        covered = CoverageOut(
            capacity_nm=capacity,
            max_body_mass_kg=[None if math.isnan(x) else float(x) for x in limit],
            covered_fraction=float(np.mean(share)),
        )
    return PopulationResponse(
        joints={
            j: PopulationJoint(
                peak_moment_nm=answer.peak_nm[j],
                rated_peak_torque_nm=answer.rated_peak_torque_nm[j],
                governing_patient=GoverningOut(**vars(answer.governing[j])),
            )
            for j in JOINTS
        },
        method=answer.method,
        exact=answer.exact,
        grid=PopulationGrid(
            masses_kg=answer.masses_kg.tolist(),
            heights_m=answer.heights_m.tolist(),
            rated_peak_torque_nm={j: answer.rated_nm[j].tolist() for j in JOINTS},
        ),
        coverage=covered,
    )


def to_motor(m: MotorIn) -> Motor:
    """Return the domain motor of a contract motor: the contract's fields are the domain's."""
    return Motor(**m.model_dump())


def _duty(d: DutyCycleIn) -> DutyCycle:
    return DutyCycle(d.rises_per_hour, d.standing_dwell_s, d.include_sit_down)


def motor_check(req: MotorCheckRequest) -> MotorCheckResponse:
    """Return every candidate against every joint of the patient's rise and duty cycle.

    Raises
    ------
    InputError
        For an impossible patient, or a duty cycle too dense for its rise.
    """
    result: Estimate = estimate(to_domain(req.request))
    duty = _duty(req.duty_cycle)
    loads = cycle(result, duty)
    motors = [to_motor(m) for m in req.motors]
    return MotorCheckResponse(
        cycle=CycleOut(
            period_s=loads.period_s,
            sitting_dwell_s=loads.sitting_dwell_s,
            joints={
                j: CycleJoint(
                    cycle_rms_moment_nm=loads.cycle_rms_nm[j],
                    rated_cycle_rms_torque_nm=loads.rated_cycle_rms_torque_nm[j],
                    positive_work_j=loads.positive_work_j[j],
                    negative_work_j=loads.negative_work_j[j],
                )
                for j in JOINTS
            },
        ),
        motors=[
            MotorOut(
                name=m.name,
                joints={
                    j: MotorJoint(
                        passes=(check := check_motor(result, duty, m, j)).passes,
                        checks={k: CheckOut(**vars(c)) for k, c in check.checks.items()},
                    )
                    for j in JOINTS
                },
            )
            for m in motors
        ],
        smallest_passing=smallest_passing(result, duty, motors),
    )


def gear_efficiency(value: float) -> float:
    """Return a gear efficiency typed in per cent (above 1) or as a fraction (0-1) as a fraction.

    The pages and the motor CSV take per cent, as datasheets print it, and accept a fraction
    too; 1 is read as the fraction 1 (100 %), since a 1 % gearbox is not one.
    """
    return value / 100.0 if value > 1.0 else value


def _header_problem(header: list[str]) -> FieldProblem | None:
    """Return the problem with a motor list's first line, None when it names the columns right."""
    missing = [c for c in MOTOR_COLUMNS[:5] if c not in header]
    unknown = [c for c in header if c not in MOTOR_COLUMNS]
    words = [
        *([f"missing {', '.join(missing)}"] if missing else []),
        *([f"unknown {', '.join(unknown)}"] if unknown else []),
    ]
    return FieldProblem(field="file.line_1", message=f"header: {'; '.join(words)}") if words else None


def _gear_efficiency_problem(problem: FieldProblem) -> FieldProblem:
    """Return a refused gear efficiency's problem in per cent, as the CSV takes it."""
    schema = model_schema(MotorIn)
    node = schema["properties"]["gear_efficiency"]
    span = allowed_range(schema, node, "gear_efficiency", 0.01, "%")
    return FieldProblem(field=problem.field, message=f"gear_efficiency must be {span} (or the fraction)")


def _motor_row(
    cells: dict[str, str], where: str, delimiter: str
) -> tuple[MotorIn | None, list[FieldProblem]]:
    """Return the motor of one row's cells, or None and the problems of the row at ``where``."""
    values: dict[str, object] = {"name": cells["name"]}
    problems = []
    for column in MOTOR_COLUMNS[1:]:
        text_value = cells.get(column, "")
        if not text_value:
            continue
        try:
            value = number(text_value, delimiter)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            problems.append(FieldProblem(field=f"{where}.{column}", message=f"{column} must be a number"))
        values[column] = gear_efficiency(value) if column == "gear_efficiency" else value
    if problems:
        return None, problems
    try:
        return MotorIn.model_validate(values), []
    except ValidationError as exc:
        errors = exc.errors(include_url=False, include_input=False)
        refused = field_problems(errors, model_schema(MotorIn), prefix=where, whole="the row")
        return None, [
            _gear_efficiency_problem(p) if p.field.endswith(".gear_efficiency") else p for p in refused
        ]


def motors_from_csv(text: str) -> tuple[list[MotorIn], list[FieldProblem]]:
    """Return the motors of an uploaded CSV and, line by line, the rows refused.

    The first line names the columns (:data:`MOTOR_COLUMNS`, any order; name,
    continuous_torque_nm, peak_torque_nm, max_speed_rpm and gear_ratio required). Empty
    optional cells take the default; gear_efficiency is in per cent (0-1 also accepted, see
    :func:`gear_efficiency`). Comma- or semicolon-separated, with decimal commas in the latter
    (:mod:`estimator.spreadsheet`). Problems name the line: ``file.line_4.peak_torque_nm``.
    """
    delimiter = delimiter_of(text)
    reader = csv.DictReader(io.StringIO(text), delimiter=delimiter)
    header = [h.strip() for h in (reader.fieldnames or [])]
    refused = _header_problem(header)
    if refused is not None:
        return [], [refused]
    motors: list[MotorIn] = []
    problems: list[FieldProblem] = []
    for row in reader:
        line = reader.line_num  # physical line, blank lines counted
        extra = [v for v in row.get(None) or [] if v.strip()]
        cells = {k.strip(): (v or "").strip() for k, v in row.items() if k is not None}
        if not any(cells.values()) and not extra:
            continue
        if extra:
            message = too_many_cells(len(header) + len(row.get(None) or []), len(header), delimiter)
            problems.append(FieldProblem(field=f"file.line_{line}", message=message))
            continue
        motor, row_problems = _motor_row(cells, f"file.line_{line}", delimiter)
        problems.extend(row_problems)
        if motor is not None:
            motors.append(motor)
    if not motors and not problems:
        problems.append(FieldProblem(field="file", message="no motor rows"))
    if len(motors) > MAX_MOTORS:
        problems.append(FieldProblem(field="file", message=f"at most {MAX_MOTORS} motors per file"))
    return motors, problems
