"""The closed-loop simulation, from contract to estimator and back (the API's and the page's one path)."""

from __future__ import annotations

from dataclasses import asdict, replace
from typing import Any

import numpy as np

from app.contract.estimate import EstimateRequest
from app.contract.simulate import GainsIn, MotorsIn, SimulateRequest, SimulateResponse
from app.contract.sizing import MotorIn
from app.service.estimate import to_domain
from app.service.sizing import to_motor
from estimator.estimate.compute import Estimate, estimate
from estimator.joints import JOINTS
from estimator.mechanics import engine
from estimator.simulate import Controller, Simulation, rated_motor, simulate
from estimator.sizing.duty import Motor


def _motor_in(m: Motor) -> MotorIn:
    """Return the contract's motor for ``m``, brought inside the contract's ranges.

    A rise that does not load or move a joint rates it at zero, which no motor of the
    contract has: its motor is then the smallest the contract describes (and a gear far
    beyond the need may put the rated top speed past the largest allowed).
    """
    peak = max(m.peak_torque_nm, 1e-4)
    inside = replace(
        m,
        continuous_torque_nm=min(max(m.continuous_torque_nm, 1e-4), peak),
        peak_torque_nm=peak,
        max_speed_rpm=min(max(m.max_speed_rpm, 1.0), 100_000.0),
    )
    return MotorIn(**asdict(inside))


def rated_at(req: EstimateRequest) -> tuple[MotorsIn, Estimate]:
    """Return a motor exactly at each joint's rating, and the estimate whose rating it is.

    Raises
    ------
    estimator.errors.InputError
        For an impossible patient.
    """
    result = estimate(to_domain(req))
    return _rated(result), result


def _rated(result: Estimate) -> MotorsIn:
    return MotorsIn(**{j: _motor_in(rated_motor(result, j)) for j in JOINTS})


def _controller(req: SimulateRequest) -> Controller:
    c = req.controller
    return Controller(
        kind=c.kind,
        bandwidth_hz=c.bandwidth_hz,
        damping_ratio=c.damping_ratio,
        kp_nm_per_rad=_per_joint(c.kp_nm_per_rad),
        kd_nm_s_per_rad=_per_joint(c.kd_nm_s_per_rad),
    )


def _per_joint(gains: GainsIn | None) -> tuple[float | None, float | None, float | None]:
    """Return the gains in the order of JOINTS, None for each one not given."""
    ankle, knee, hip = (None if gains is None else getattr(gains, j) for j in JOINTS)
    return ankle, knee, hip


def run_simulation(req: SimulateRequest) -> tuple[SimulateResponse, Simulation]:
    """Return the contract response for ``req`` and the simulation behind it (for the page's pictures).

    Raises
    ------
    estimator.errors.InputError
        For an impossible patient, or a joint left without a motor while the device assists.
    estimator.mechanics.engine.EngineUnavailableError
        When Pinocchio is not installed.
    """
    result = estimate(to_domain(req.request))
    motors = req.motors or _rated(result)
    chosen = {j: None if getattr(motors, j) is None else to_motor(getattr(motors, j)) for j in JOINTS}
    sim = simulate(result, chosen, _controller(req), req.sample_rate_hz)
    return SimulateResponse.model_validate(_document(req, sim, motors)), sim


def _document(req: SimulateRequest, sim: Simulation, motors: MotorsIn) -> dict[str, Any]:
    info = engine.engine_info()
    joints = {
        name: {**vars(j), "reflected_inertia_kg_m2": float(sim.armature_kg_m2[k])}
        for k, (name, j) in enumerate(sim.joints.items())
    }
    b = sim.balance
    return {
        "verdict": {
            "outcome": "stands" if sim.stands else "fails",
            "reasons": [vars(r) for r in sim.reasons],
        },
        "joints": joints,
        "final_posture_error_deg": max(j.final_error_deg for j in sim.joints.values()),
        "balance": {
            "cop_min_m": None if np.isnan(b.cop_min_m) else b.cop_min_m,
            "cop_max_m": None if np.isnan(b.cop_max_m) else b.cop_max_m,
            "heel_m": b.heel_m,
            "toe_m": b.toe_m,
            "within_support": b.within_support,
        },
        "motors": motors.model_dump(),
        "controller_kind": req.controller.kind,
        "sample_rate_hz": req.sample_rate_hz,
        "hold_start_s": sim.hold_start_s,
        "engine": "none" if info is None else f"{info.name} {info.version}",
        "profile": _profile(sim) if req.include_profile else None,
    }


def _nullable(values: np.ndarray) -> list[float | None]:
    """Return the values as a list, NaN (held, not defined) as None."""
    out = values.astype(object)
    out[np.isnan(values)] = None
    return list(out.tolist())


def _profile(sim: Simulation) -> dict[str, Any]:
    deg = np.degrees
    out: dict[str, Any] = {
        "time_s": sim.time_s.tolist(),
        "phase": [int(p) for p in sim.phase],
        "cop_m": _nullable(sim.cop_m),
    }
    for j, name in enumerate(JOINTS):
        out[f"{name}_planned_deg"] = deg(sim.planned_q[:, j]).tolist()
        out[f"{name}_simulated_deg"] = deg(sim.q[:, j]).tolist()
        out[f"{name}_simulated_speed_deg_s"] = deg(sim.qd[:, j]).tolist()
        out[f"{name}_simulated_acceleration_deg_s2"] = deg(sim.qdd[:, j]).tolist()
        out[f"{name}_actuator_torque_nm"] = _nullable(sim.actuator_nm[:, j])
        out[f"{name}_torque_limit_nm"] = _nullable(sim.limit_nm[:, j])
        out[f"{name}_patient_torque_nm"] = _nullable(sim.patient_nm[:, j])
        out[f"{name}_applied_moment_nm"] = _nullable(sim.applied_nm[:, j])
    return out
