"""Sizing one device: sweeps, populations and motor checks, from contract to estimator and back.

Like :mod:`app.service.estimate`, the one path every front end (API and pages) takes. An
uploaded motor list is read by :mod:`app.service.motor_csv`, whose names this module passes on.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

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
    SpeedPointOut,
    SweepJoint,
    SweepRequest,
    SweepResponse,
)
from app.service.estimate import device_of, to_domain
from app.service.motor_csv import MAX_MOTORS as MAX_MOTORS
from app.service.motor_csv import MOTOR_COLUMNS as MOTOR_COLUMNS
from app.service.motor_csv import MOTOR_CSV_FORMAT as MOTOR_CSV_FORMAT
from app.service.motor_csv import gear_efficiency as gear_efficiency
from app.service.motor_csv import motors_from_csv as motors_from_csv
from estimator.errors import InputError
from estimator.estimate.compute import Estimate, estimate, estimate_many
from estimator.estimate.inputs import EstimateInput
from estimator.estimate.rating import Rating
from estimator.joints import JOINTS
from estimator.sizing.duty import DutyCycle, Motor, SpeedPoint, check_motor, cycle, smallest_passing
from estimator.sizing.population import Population, PopulationAnswer, coverage, size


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
    paces = req.paces or [req.motion]
    answer = size(
        Population(
            mass_range_kg=(req.body_mass_kg.min, req.body_mass_kg.max),
            height_range_m=(req.height_m.min, req.height_m.max),
            sexes=tuple(dict.fromkeys(req.sexes)),
            anthropometry=req.anthropometry,
            paces=tuple((p.phase1_duration_s, p.phase2_duration_s) for p in paces),
            rating=population_rating(req),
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
    governing = _governing_estimates(req, answer)
    covered = None if not req.coverage else _coverage(answer, {str(j): v for j, v in req.coverage.items()})
    return PopulationResponse(
        joints={
            j: PopulationJoint(
                peak_moment_nm=answer.peak_nm[j],
                rated_peak_torque_nm=answer.rated_peak_torque_nm[j],
                governing_patient=GoverningOut(**vars(answer.governing[j])),
                rated_rms_torque_nm=governing[j].ratings[j].rated_rms_torque_nm,
                rated_peak_power_w=governing[j].ratings[j].rated_peak_power_w,
                peak_speed_deg_s=governing[j].joints[j].peak_speed_deg_s,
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


def population_rating(req: PopulationRequest) -> Rating:
    """Return the domain rating of a population request."""
    r = req.rating
    return Rating(r.safety_factor, r.leg_share, r.assist_fraction, r.gear_ratio, r.gear_efficiency)


def _governing_estimates(req: PopulationRequest, answer: PopulationAnswer) -> dict[str, Estimate]:
    """Return, per joint, the estimate of the patient who sets its rating: its RMS, speed and power."""
    rating = population_rating(req)
    return {
        j: estimate(
            EstimateInput(
                **vars(answer.governing[j]),
                anthropometry=req.anthropometry,
                trajectory=req.trajectory,
                rating=rating,
                device=device_of(req.device),
            )
        )
        for j in JOINTS
    }


def _covered_fraction(answer: PopulationAnswer, limit: np.ndarray) -> float:
    """Return the share of the mass-height rectangle under ``limit`` [kg], (n_h,). [-]"""
    span = answer.masses_kg[-1] - answer.masses_kg[0]
    share = np.where(np.isnan(limit), 0.0, (limit - answer.masses_kg[0]) / span if span > 0 else 1.0)
    return float(np.mean(share))


def _coverage(answer: PopulationAnswer, capacity: dict[str, float]) -> CoverageOut:
    """Return whom ``capacity`` [N*m] covers, all joints together and each joint alone."""
    limit = coverage(answer, capacity)
    by_joint = {j: _covered_fraction(answer, coverage(answer, {j: cap})) for j, cap in capacity.items()}
    return CoverageOut(
        capacity_nm=capacity,
        max_body_mass_kg=[None if math.isnan(x) else float(x) for x in limit],
        covered_fraction=_covered_fraction(answer, limit),
        covered_fraction_by_joint=by_joint,
        limiting_joint=min(by_joint, key=lambda j: by_joint[j]),
    )


def to_motor(m: MotorIn) -> Motor:
    """Return the domain motor of a contract motor: the contract's fields are the domain's."""
    return Motor(**m.model_dump())


def _duty(d: DutyCycleIn) -> DutyCycle:
    return DutyCycle(d.rises_per_hour, d.standing_dwell_s, d.include_sit_down)


def speed_point(point: SpeedPoint | None) -> SpeedPointOut | None:
    """Return the contract's form of a torque-speed check's instant (None stays None)."""
    if point is None:
        return None
    return SpeedPointOut(
        speed_rpm=point.speed_rpm, torque_nm=point.torque_nm, available_torque_nm=point.available_nm
    )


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
                    rated_peak_torque_nm=result.ratings[j].rated_peak_torque_nm,
                    rated_rms_torque_nm=result.ratings[j].rated_rms_torque_nm,
                    rated_peak_power_w=result.ratings[j].rated_peak_power_w,
                    peak_speed_deg_s=result.joints[j].peak_speed_deg_s,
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
                        at_speed=speed_point(check.at_speed),
                    )
                    for j in JOINTS
                },
            )
            for m in motors
        ],
        smallest_passing=smallest_passing(result, duty, motors),
    )
