"""Duty cycle and motor check: the continuous rating, energy per rise, and a candidate motor.

A cycle is one rise, a standing dwell, a sit-down and a sitting dwell, repeated
``rises_per_hour`` times. The sit-down is the rise played backwards: under time reversal
joint accelerations and squared velocities are unchanged, so every moment is the same at
the mirrored instant (only power changes sign), and the sit-down adds the rise's squared
moment integral again. Dwells hold the standing and seated postures still (gravity moments
only; seated, the seat carries ankle and knee).

A candidate motor drives the joint through a gearbox of ratio n and efficiency eta. At
each instant it must give

    T_motor(t) = SF * tau_actuator(t) / (n * eta) - J_rotor * n * qdd_joint(t),

the load (with the safety factor) through the gearbox plus the torque to accelerate its
own rotor (minus, because moments are extensor positive while joint angles grow in
flexion; the rotor inertia reflected to the joint is J_rotor n^2; efficiency is taken
as a loss in both directions, which is the safe side). It passes when its peak torque
covers max |T_motor|, its continuous torque covers the cycle RMS of T_motor, its top speed
covers n max |omega|, and at every instant |T_motor| stays under the linear torque-speed
limit T_peak (1 - |omega_motor| / omega_max) (and under max_power_w if given).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import numpy as np
from scipy.integrate import simpson

from estimator.errors import InputError
from estimator.estimate.compute import Estimate
from estimator.estimate.rating import RPM_PER_RAD_S, Value, reduction
from estimator.joints import JOINTS, LOADED
from estimator.mechanics.dynamics import FloatArray, gravity_moments

#: Largest share of the available torque reported (x the motor can give at that speed).
TORQUE_SPEED_CAP: Final = 1e6


@dataclass(frozen=True)
class DutyCycle:
    """How often the patient rises."""

    #: Complete cycles (rise, stand, sit down, sit) per hour. [1/h]
    rises_per_hour: float
    #: Time standing still after each rise. [s]
    standing_dwell_s: float = 30.0
    #: Count the sit-down (the rise reversed) in the cycle.
    include_sit_down: bool = True


@dataclass(frozen=True)
class Cycle:
    """One joint's load over the duty cycle (both legs unless named per actuator)."""

    #: Cycle length. [s]
    period_s: float
    #: The seated remainder of the cycle. [s]
    sitting_dwell_s: float
    #: RMS net joint moment over the cycle. [N*m]
    cycle_rms_nm: dict[str, float]
    #: That times leg share, assist and safety factor: the continuous rating. [N*m]
    rated_cycle_rms_torque_nm: dict[str, float]
    #: Work the joint does on the body during one rise. [J]
    positive_work_j: dict[str, float]
    #: Work the joint absorbs from the body during one rise. [J]
    negative_work_j: dict[str, float]


def _phase_samples(result: Estimate) -> list[tuple[FloatArray, FloatArray, FloatArray, FloatArray]]:
    """Per phase (time, moment, velocity, acceleration) on the grid; unloaded joints zeroed."""
    out = []
    for phase in result.phases:
        mask = np.array(LOADED[phase.number], dtype=float)
        s = phase.samples
        out.append((phase.time_s, phase.moment * mask, s.qd * mask, s.qdd * mask))
    return out


def _integral(values: list[FloatArray], times: list[FloatArray]) -> FloatArray:
    """Integral over the rise, phase by phase (Simpson's rule on each phase's grid)."""
    return np.asarray(sum(simpson(v, x=t, axis=0) for v, t in zip(values, times, strict=True)))


def _still_moments(result: Estimate) -> tuple[FloatArray, FloatArray]:
    """Gravity moments holding the standing and the seated postures (seat carries the legs)."""
    sc = result.scenario
    q = np.stack([sc.standing.q, sc.seated.q])
    still = gravity_moments(sc.chain, q)
    return still[0], still[1] * np.array(LOADED[1], dtype=float)


def dwells(duration_s: float, duty: DutyCycle) -> tuple[float, float]:
    """Return the cycle's period and its sitting dwell for a rise of ``duration_s``. [s]

    Raises
    ------
    InputError
        When the cycle is shorter than its rise, sit-down and standing dwell.
    """
    period = 3600.0 / duty.rises_per_hour
    moving = duration_s * (2.0 if duty.include_sit_down else 1.0)
    sitting = period - moving - duty.standing_dwell_s
    if sitting < 0.0:
        raise InputError(
            "duty_cycle.rises_per_hour",
            f"{duty.rises_per_hour:g} rises per hour leave no time to sit: each cycle needs "
            f"{moving + duty.standing_dwell_s:.1f} s for rising, standing and sitting down",
        )
    return period, sitting


def cycle(result: Estimate, duty: DutyCycle) -> Cycle:
    """Return the duty-cycle loads of ``result``'s rise.

    Raises
    ------
    InputError
        When the cycle is shorter than its rise, sit-down and standing dwell (:func:`dwells`).
    """
    period, sitting = dwells(result.scenario.duration_s, duty)
    phases = _phase_samples(result)
    times = [t for t, *_ in phases]
    stand, seat = _still_moments(result)
    rise_sq = _integral([m**2 for _, m, _, _ in phases], times) * (2.0 if duty.include_sit_down else 1.0)
    rms = np.sqrt((rise_sq + stand**2 * duty.standing_dwell_s + seat**2 * sitting) / period)
    power = [-m * qd for _, m, qd, _ in phases]
    factor = result.request.rating.factor
    # Power changes sign inside a phase: the trapezoid rule suits the kinks of its parts.
    positive = np.sum(
        [np.trapezoid(np.maximum(p, 0.0), t, axis=0) for p, t in zip(power, times, strict=True)], axis=0
    )
    negative = np.sum(
        [np.trapezoid(np.minimum(p, 0.0), t, axis=0) for p, t in zip(power, times, strict=True)], axis=0
    )
    return Cycle(
        period_s=period,
        sitting_dwell_s=sitting,
        cycle_rms_nm={j: float(rms[k]) for k, j in enumerate(JOINTS)},
        rated_cycle_rms_torque_nm={j: float(rms[k] * factor) for k, j in enumerate(JOINTS)},
        positive_work_j={j: float(positive[k]) for k, j in enumerate(JOINTS)},
        negative_work_j={j: float(negative[k]) for k, j in enumerate(JOINTS)},
    )


@dataclass(frozen=True)
class Motor:
    """A candidate motor with its gearbox."""

    #: As the user calls it.
    name: str
    #: Motor-shaft continuous torque rating. [N*m]
    continuous_torque_nm: float
    #: Motor-shaft peak torque rating. [N*m]
    peak_torque_nm: float
    #: No-load top speed. [rpm]
    max_speed_rpm: float
    #: Motor turns per joint turn. [-]
    gear_ratio: float
    #: In (0, 1]. [-]
    gear_efficiency: float = 0.9
    #: Rotor inertia, 0 if unknown. [kg*m^2]
    rotor_inertia_kg_m2: float = 0.0
    #: Mechanical power limit, if the datasheet gives one. [W]
    max_power_w: float | None = None


def speed_limited_torque(peak_torque_nm: float, max_speed_rpm: float, omega_rad_s: Value) -> Value:
    """Return the torque a motor gives at shaft speed ``omega_rad_s``: its linear torque-speed line. [N*m]

    T_peak (1 - |omega| / omega_max), none beyond the no-load speed omega_max; for one speed
    or an array of them. Plain arithmetic, so that one speed costs no array call.
    """
    share = 1.0 - abs(omega_rad_s) / (max_speed_rpm / RPM_PER_RAD_S)
    return peak_torque_nm * share * (share > 0.0)


@dataclass(frozen=True)
class Check:
    """One criterion: what is needed, what the motor has, the margin."""

    need: float
    capacity: float
    margin_percent: float
    passes: bool


def _check(need: float, capacity: float) -> Check:
    margin = 100.0 * (capacity - need) / capacity if capacity > 0 else -math.inf
    return Check(need=need, capacity=capacity, margin_percent=margin, passes=need <= capacity)


@dataclass(frozen=True)
class MotorCheck:
    """A motor against one joint."""

    #: "peak_torque_nm", "cycle_rms_torque_nm", "speed_rpm", "torque_speed" (the largest share
    #: of the available torque used at any speed, as a fraction of 1) and, with a power limit,
    #: "power_w".
    checks: dict[str, Check]
    #: Every check passes.
    passes: bool


def check_motor(result: Estimate, duty: DutyCycle, motor: Motor, joint: str) -> MotorCheck:
    """Return how ``motor`` fares driving ``joint`` of one actuator through ``duty``."""
    j = JOINTS.index(joint)
    phases = _phase_samples(result)
    stand, seat = _still_moments(result)
    load = result.request.rating.factor / reduction(motor.gear_ratio, motor.gear_efficiency)
    # Motor-shaft torque [N*m] and speed [rad/s] at every grid instant, phase by phase.
    # The rotor accelerates with the joint: extra torque in the joint angle's own direction,
    # which is minus the extensor (plantarflexor) sense of the reported moments.
    inertia = motor.rotor_inertia_kg_m2 * motor.gear_ratio
    torques = [m[:, j] * load - inertia * qdd[:, j] for _, m, _, qdd in phases]
    torque = np.concatenate(torques)
    omega = np.concatenate([np.abs(qd[:, j]) * motor.gear_ratio for _, _, qd, _ in phases])
    period, sitting = dwells(result.scenario.duration_s, duty)
    repeats = 2.0 if duty.include_sit_down else 1.0
    moving_sq = float(_integral([tq**2 for tq in torques], [t for t, *_ in phases])) * repeats
    still_sq = (stand[j] * load) ** 2 * duty.standing_dwell_s + (seat[j] * load) ** 2 * sitting
    rms = math.sqrt((moving_sq + still_sq) / period)
    available = speed_limited_torque(motor.peak_torque_nm, motor.max_speed_rpm, omega)
    # Share of the torque available at each instant's speed; where the speed passes the top
    # speed none is available, and the share is capped at TORQUE_SPEED_CAP (the speed check
    # fails there too).
    safe = np.where(available > 0, available, 1.0)
    used = np.where(available > 0, np.abs(torque) / safe, np.where(np.abs(torque) > 0, TORQUE_SPEED_CAP, 0.0))
    used = np.minimum(used, TORQUE_SPEED_CAP)
    checks = {
        "peak_torque_nm": _check(float(np.max(np.abs(torque))), motor.peak_torque_nm),
        "cycle_rms_torque_nm": _check(rms, motor.continuous_torque_nm),
        "speed_rpm": _check(float(np.max(omega)) * RPM_PER_RAD_S, motor.max_speed_rpm),
        "torque_speed": _check(float(np.max(used)), 1.0),
    }
    if motor.max_power_w is not None:
        checks["power_w"] = _check(float(np.max(np.abs(torque) * omega)), motor.max_power_w)
    return MotorCheck(checks=checks, passes=all(c.passes for c in checks.values()))


def smallest_passing(result: Estimate, duty: DutyCycle, motors: list[Motor]) -> dict[str, str | None]:
    """Return per joint the name of the smallest motor that passes (continuous torque, then peak)."""
    out: dict[str, str | None] = {}
    for joint in JOINTS:
        passing = [mo for mo in motors if check_motor(result, duty, mo, joint).passes]
        passing.sort(key=lambda mo: (mo.continuous_torque_nm, mo.peak_torque_nm, mo.name))
        out[joint] = passing[0].name if passing else None
    return out
