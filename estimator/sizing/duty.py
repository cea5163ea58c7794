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

import functools
import math
from collections.abc import Sequence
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


def rise_integral(values: Sequence[FloatArray], times: Sequence[FloatArray], axis: int = 0) -> FloatArray:
    """Return the integral over the rise, phase by phase: Simpson's rule on each phase's grid.

    ``values`` and ``times`` per phase, sampled along ``axis`` (``times`` as ``values`` or
    1-D along it). Phases of one shape (after broadcasting) go through one call of the rule,
    which costs more than its sums on a phase's grid.
    """
    if axis < 0:
        together = np.broadcast_arrays(*values)
        if len({v.shape for v in together}) == 1:
            spans = [np.broadcast_to(t, v.shape) for t, v in zip(times, together, strict=True)]
            per_phase = simpson(np.stack(together), x=np.stack(spans), axis=axis)
            return np.asarray(sum(per_phase))
    return np.asarray(sum(simpson(v, x=t, axis=axis) for v, t in zip(values, times, strict=True)))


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
    period, sitting = cycle_times(duration_s, duty)
    if sitting < 0.0:
        moving = duration_s * _repeats(duty)
        raise InputError(
            "duty_cycle.rises_per_hour",
            f"{duty.rises_per_hour:g} rises per hour leave no time to sit: each cycle needs "
            f"{moving + duty.standing_dwell_s:.1f} s for rising, standing and sitting down",
        )
    return period, float(sitting)


def cycle_times(duration_s: Value, duty: DutyCycle) -> tuple[float, Value]:
    """Return the cycle's period [s] and the sitting dwell [s] a rise of ``duration_s`` leaves.

    For one rise or an array of them; the dwell is negative where no time is left to sit.
    """
    period = 3600.0 / duty.rises_per_hour
    return period, period - duration_s * _repeats(duty) - duty.standing_dwell_s


def _repeats(duty: DutyCycle) -> float:
    """Return how many times a cycle moves through the rise: 2 with the sit-down. [-]"""
    return 2.0 if duty.include_sit_down else 1.0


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
    rise_sq = rise_integral([m**2 for _, m, _, _ in phases], times) * _repeats(duty)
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
class SpeedPoint:
    """The instant of the rise closest to the motor's torque-speed line (motor shaft)."""

    #: Motor speed there. [rpm]
    speed_rpm: float
    #: Torque needed there, magnitude. [N*m]
    torque_nm: float
    #: Torque the motor gives at that speed (:func:`speed_limited_torque`). [N*m]
    available_nm: float


@dataclass(frozen=True)
class MotorCheck:
    """A motor against one joint."""

    #: "peak_torque_nm", "cycle_rms_torque_nm", "speed_rpm", "torque_speed" (the largest share
    #: of the available torque used at any speed, as a fraction of 1) and, with a power limit,
    #: "power_w".
    checks: dict[str, Check]
    #: Every check passes.
    passes: bool
    #: Where "torque_speed" is found: the instant that takes the largest share.
    at_speed: SpeedPoint | None = None


def closest_to_line(samples: ShaftSamples, motor: Motor) -> SpeedPoint:
    """Return the instant of one rise's ``samples`` (or a batch of one) nearest the torque-speed line."""
    torque = np.abs(np.concatenate(samples.torque, axis=-1)).ravel()
    omega = np.concatenate(samples.omega, axis=-1).ravel()
    k = int(np.argmax(speed_share(torque, omega, motor)))
    available = speed_limited_torque(motor.peak_torque_nm, motor.max_speed_rpm, float(omega[k]))
    return SpeedPoint(float(omega[k] * RPM_PER_RAD_S), float(torque[k]), float(available))


def check_motor(result: Estimate, duty: DutyCycle, motor: Motor, joint: str) -> MotorCheck:
    """Return how ``motor`` fares driving ``joint`` of one actuator through ``duty``.

    ``result`` may be a recorded rise: its samples are read phase by phase, on their own times.

    Raises
    ------
    InputError
        When the cycle is shorter than its rise, sit-down and standing dwell (:func:`dwells`).
    """
    j = JOINTS.index(joint)
    phases = _phase_samples(result)
    stand, seat = _still_moments(result)
    load = result.request.rating.factor / reduction(motor.gear_ratio, motor.gear_efficiency)
    # Motor-shaft torque [N*m] and speed [rad/s] at every grid instant, phase by phase.
    # The rotor accelerates with the joint: extra torque in the joint angle's own direction,
    # which is minus the extensor (plantarflexor) sense of the reported moments.
    inertia = motor.rotor_inertia_kg_m2 * motor.gear_ratio
    dwells(result.scenario.duration_s, duty)  # refuses a cycle with no time to sit
    samples = ShaftSamples(
        torque=[m[:, j] * load - inertia * qdd[:, j] for _, m, _, qdd in phases],
        omega=[np.abs(qd[:, j]) * motor.gear_ratio for _, _, qd, _ in phases],
        time=[t for t, *_ in phases],
        still=(np.asarray(stand[j] * load), np.asarray(seat[j] * load)),
        duration_s=np.asarray(result.scenario.duration_s),
    )
    checks = judged(shaft_needs(samples, motor, duty), motor)
    passes = all(c.passes for c in checks.values())
    return MotorCheck(checks=checks, passes=passes, at_speed=closest_to_line(samples, motor))


@dataclass(frozen=True)
class ShaftSamples:
    """One actuator's motor shaft through a rise, per phase, for one rise or a batch of them.

    Every array's leading axes (none for one rise) are the batch's, broadcast together;
    its last the phase's grid instants.
    """

    #: Per phase, the motor-shaft torque at each instant; ndarray (..., n_p). [N*m]
    torque: Sequence[FloatArray]
    #: Per phase, the motor speed at each instant; ndarray (..., n_p). [rad/s]
    omega: Sequence[FloatArray]
    #: Per phase, each instant's time; ndarray (..., n_p) or (n_p,). [s]
    time: Sequence[FloatArray]
    #: The shaft torques holding the standing and the seated postures still; ndarray (...). [N*m]
    still: tuple[FloatArray, FloatArray]
    #: The whole rise; ndarray (...). [s]
    duration_s: FloatArray


def shaft_needs(samples: ShaftSamples, motor: Motor, duty: DutyCycle) -> dict[str, FloatArray]:
    """Return each check's need of :func:`check_motor`, per rise of the batch. ndarray (...) each

    "peak_torque_nm" max |torque|; "cycle_rms_torque_nm" the RMS over the cycle (the rise
    and its sit-down by Simpson's rule on each phase's times, the dwells held still), NaN
    where the cycle leaves no time to sit; "speed_rpm" the top motor speed; "torque_speed"
    the largest share of the available torque used (:func:`speed_share`); and with a power
    limit "power_w" max |torque| omega. The motor shaft's units.
    """
    torque, omega = samples.torque, samples.omega
    magnitude = [np.abs(tq) for tq in torque]
    period, sitting = cycle_times(samples.duration_s, duty)
    moving_sq = rise_integral([tq**2 for tq in torque], samples.time, axis=-1) * _repeats(duty)
    stand, seat = samples.still
    still_sq = stand**2 * duty.standing_dwell_s + seat**2 * sitting
    rms = np.sqrt(np.maximum(moving_sq + still_sq, 0.0) / period)

    def largest(values: Sequence[FloatArray]) -> FloatArray:
        return np.asarray(functools.reduce(np.maximum, [v.max(axis=-1) for v in values]))  # broadcast

    needs = {
        "peak_torque_nm": largest(magnitude),
        "cycle_rms_torque_nm": np.asarray(np.where(np.asarray(sitting) >= 0.0, rms, np.nan)),
        "speed_rpm": largest(omega) * RPM_PER_RAD_S,
        "torque_speed": largest([speed_share(m, w, motor) for m, w in zip(magnitude, omega, strict=True)]),
    }
    if motor.max_power_w is not None:
        needs["power_w"] = largest([m * w for m, w in zip(magnitude, omega, strict=True)])
    return needs


def speed_share(torque: FloatArray, omega: FloatArray, motor: Motor) -> FloatArray:
    """Return the share of the torque available at each speed that |torque| takes (torque-speed line). [-]

    Where the speed reaches the top speed none is available, and the share is capped at
    :data:`TORQUE_SPEED_CAP` (the speed check fails there too), 0 where no torque is needed.
    """
    available = speed_limited_torque(motor.peak_torque_nm, motor.max_speed_rpm, omega)
    magnitude = np.abs(torque)
    some = available > 0.0
    share = np.divide(magnitude, available, out=np.full_like(magnitude, TORQUE_SPEED_CAP), where=some)
    share[~some & (magnitude == 0.0)] = 0.0
    return np.asarray(np.minimum(share, TORQUE_SPEED_CAP))


def judged(needs: dict[str, FloatArray], motor: Motor) -> dict[str, Check]:
    """Return each check of one rise's ``needs`` (:func:`shaft_needs`, a batch of one) against ``motor``."""
    return {name: _check(float(np.ravel(needs[name])[0]), cap) for name, cap in capacities(motor).items()}


def capacities(motor: Motor) -> dict[str, float]:
    """Return each check's capacity: what ``motor`` has (motor shaft; "torque_speed" 1)."""
    out = {
        "peak_torque_nm": motor.peak_torque_nm,
        "cycle_rms_torque_nm": motor.continuous_torque_nm,
        "speed_rpm": motor.max_speed_rpm,
        "torque_speed": 1.0,
    }
    if motor.max_power_w is not None:
        out["power_w"] = motor.max_power_w
    return out


def smallest_passing(result: Estimate, duty: DutyCycle, motors: list[Motor]) -> dict[str, str | None]:
    """Return per joint the name of the smallest motor that passes (continuous torque, then peak)."""
    out: dict[str, str | None] = {}
    for joint in JOINTS:
        passing = [mo for mo in motors if check_motor(result, duty, mo, joint).passes]
        passing.sort(key=lambda mo: (mo.continuous_torque_nm, mo.peak_torque_nm, mo.name))
        out[joint] = passing[0].name if passing else None
    return out
