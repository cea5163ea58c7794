"""The simulated rise and its verdict: per-joint figures, the balance, and why the patient fails.

Verdict: the patient stands when every joint ends the hold within
:data:`FINAL_TOLERANCE_DEG` of standing, never trails the plan by more than
:data:`TRACKING_TOLERANCE_DEG` (the plan is what keeps the centre of mass over the feet),
no joint leaves its range of motion, and the centre of pressure of the simulated motion stays
between heel and toe with the floor pushing throughout phase 2 and the hold.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Final, Literal

import numpy as np

from estimator.estimate.compute import Estimate
from estimator.estimate.rating import RPM_PER_RAD_S
from estimator.joints import JOINTS
from estimator.mechanics.balance import Balance, check, foot_centre_of_pressure
from estimator.mechanics.dynamics import FloatArray, floor_force, joint_moments
from estimator.simulate.plant import HIP

#: A rise counts as standing when every joint ends the hold this close to standing. [deg]
FINAL_TOLERANCE_DEG: Final = 2.0
#: ... and never trailed the plan by more than this on the way. [deg]
TRACKING_TOLERANCE_DEG: Final = 5.0


@dataclass(frozen=True)
class Reason:
    """Why the patient does not stand: a joint (or None for the whole body) and the cause."""

    joint: str | None
    cause: Literal["torque_limit", "tracking", "not_standing", "range_of_motion", "balance"]
    message: str


@dataclass(frozen=True)
class JointOutcome:
    """One joint over the simulated rise (per actuator unless said)."""

    #: Largest |simulated - planned| over the samples where the joint moves. [deg]
    max_tracking_error_deg: float
    #: RMS of |simulated - planned| over the samples where the joint moves. [deg]
    rms_tracking_error_deg: float
    #: |simulated - standing| at the end. [deg]
    final_error_deg: float
    #: Time the actuator's command was cut to its limit. [s]
    time_at_torque_limit_s: float
    #: Largest |torque| one actuator gives, joint side. [N*m]
    peak_actuator_torque_nm: float
    #: At the motor shaft: largest |torque|. [N*m]
    peak_motor_torque_nm: float
    #: At the motor shaft: largest |speed|. [rpm]
    peak_motor_speed_rpm: float
    #: At the motor shaft: largest |torque x speed|. [W]
    peak_power_w: float
    #: The proportional gain used, both legs together. [N*m/rad]
    kp_nm_per_rad: float
    #: The derivative gain used, both legs together. [N*m*s/rad]
    kd_nm_s_per_rad: float


@dataclass(frozen=True)
class Simulation:
    """The simulated rise, sample by sample (NaN where a held joint has no torque)."""

    #: From the start of phase 1; ndarray (n,). [s]
    time_s: FloatArray
    #: 1 or 2 (the hold counts as 2); ndarray (n,).
    phase: FloatArray
    #: How long each sample's torque is held: the step after it, 0 for the last;
    #: ndarray (n,). [s]
    step_s: FloatArray
    #: Planned angles; ndarray (n, 3). [rad]
    planned_q: FloatArray
    #: Simulated angles; ndarray (n, 3). [rad]
    q: FloatArray
    #: Simulated speed; ndarray (n, 3). [rad/s]
    qd: FloatArray
    #: Simulated acceleration (the acceleration under the sample's torque);
    #: ndarray (n, 3). [rad/s^2]
    qdd: FloatArray
    #: One actuator's torque, joint side, moment convention (ankle plantarflexor, knee and hip
    #: extensor positive); ndarray (n, 3). [N*m]
    actuator_nm: FloatArray
    #: The limit that torque was held to in that direction, joint side, moment convention;
    #: ndarray (n, 3). [N*m]
    limit_nm: FloatArray
    #: The patient's moment, both legs; ndarray (n, 3). [N*m]
    patient_nm: FloatArray
    #: The total moment (actuators and patient), both legs; ndarray (n, 3). [N*m]
    applied_nm: FloatArray
    #: At one motor's shaft, the torque in the moment convention; ndarray (n, 3). [N*m]
    motor_torque_nm: FloatArray
    #: At one motor's shaft, the speed in the joint angle's convention; ndarray (n, 3). [rad/s]
    motor_speed_rad_s: FloatArray
    #: The command was cut; ndarray (n, 3) of bool.
    at_limit: np.ndarray
    #: Reflected rotor inertia per joint, all its actuators; ndarray (3,). [kg*m^2]
    armature_kg_m2: FloatArray
    #: Proportional gains used, both legs together; ndarray (3,). [N*m/rad]
    kp: FloatArray
    #: Derivative gains used, both legs together; ndarray (3,). [N*m*s/rad]
    kd: FloatArray
    #: When the hold begins (end of phase 2). [s]
    hold_start_s: float
    #: Which joint left its range of motion, if one did (the simulation stops there).
    stopped: str | None
    #: The estimate whose rise was simulated.
    result: Estimate = field(repr=False)

    @cached_property
    def moving(self) -> np.ndarray:
        """(n, 3) True where the joint moves: the hip throughout, ankle and knee from seat-off."""
        out = np.ones(self.q.shape, dtype=bool)
        out[self.phase == 1, :HIP] = False
        return out

    @cached_property
    def joints(self) -> dict[str, JointOutcome]:
        """Per joint, the figures of :class:`JointOutcome`."""
        error = np.degrees(np.abs(self.q - self.planned_q))
        final = np.degrees(np.abs(self.q[-1] - self.result.scenario.standing.q))
        power = np.abs(self.motor_torque_nm * self.motor_speed_rad_s)
        out = {}
        for j, name in enumerate(JOINTS):
            moving = self.moving[:, j]
            e = error[moving, j]
            out[name] = JointOutcome(
                max_tracking_error_deg=float(e.max()),
                rms_tracking_error_deg=float(np.sqrt(np.mean(e**2))),
                final_error_deg=float(final[j]),
                time_at_torque_limit_s=float(np.sum(self.step_s[self.at_limit[:, j]])),
                peak_actuator_torque_nm=float(np.max(np.abs(self.actuator_nm[moving, j]))),
                peak_motor_torque_nm=float(np.max(np.abs(self.motor_torque_nm[moving, j]))),
                peak_motor_speed_rpm=float(np.max(np.abs(self.motor_speed_rad_s[:, j]))) * RPM_PER_RAD_S,
                peak_power_w=float(np.max(power[moving, j])),
                kp_nm_per_rad=float(self.kp[j]),
                kd_nm_s_per_rad=float(self.kd[j]),
            )
        return out

    @cached_property
    def balance(self) -> Balance:
        """The centre of pressure of the simulated phase 2 and hold against the feet.

        From the links' own inverse dynamics of the simulated motion (the rotors' reaction
        on the feet is left out, as their inertia is).
        """
        standing = self.phase == 2
        chain = self.result.scenario.chain
        q, qd, qdd = self.q[standing], self.qd[standing], self.qdd[standing]
        ankle = joint_moments(chain, q, qd, qdd)[:, 0]
        foot, g = self.result.body.foot, self.result.scenario.gravity
        cop = foot_centre_of_pressure(ankle, floor_force(chain, q, qd, qdd), foot, g)
        pulls = bool(np.isnan(cop).any())
        low = float(np.nanmin(cop)) if not np.isnan(cop).all() else math.nan
        high = float(np.nanmax(cop)) if not np.isnan(cop).all() else math.nan
        return check(self.result.body.foot, low, high, pulls)

    @cached_property
    def cop_m(self) -> FloatArray:
        """Centre of pressure at every sample, NaN in phase 1 and where the floor pulls. [m]"""
        chain = self.result.scenario.chain
        ankle = joint_moments(chain, self.q, self.qd, self.qdd)[:, 0]
        cop = foot_centre_of_pressure(
            ankle,
            floor_force(chain, self.q, self.qd, self.qdd),
            self.result.body.foot,
            self.result.scenario.gravity,
        )
        return np.where(self.phase == 2, cop, np.nan)

    @cached_property
    def first_at_limit(self) -> tuple[str, float] | None:
        """Return the joint whose motor reached its torque limit first, and when [s]; None if none did."""
        hits = [
            (float(self.time_s[np.argmax(self.at_limit[:, j])]), name)
            for j, name in enumerate(JOINTS)
            if self.at_limit[:, j].any()
        ]
        if not hits:
            return None
        time, name = min(hits)
        return name, time

    @cached_property
    def reasons(self) -> list[Reason]:
        """Why the patient does not stand, the motor that fell short first leading; empty when they do.

        What follows a motor at its limit (another joint trailing, the body leaving its range or
        the feet) is a consequence, so the first motor to reach its limit is named first, with
        what to change.
        """
        out = self._failures()
        first = self.first_at_limit
        if not out or first is None:
            return out
        name, time = first
        own = next((r for r in out if r.joint == name and r.cause == "torque_limit"), None)
        if own is not None:
            out.remove(own)
        change = (
            f"the {name} motor reached its torque limit first, at {time:.2f} s: "
            f"use a larger {name} motor or gearbox, or a slower rise"
        )
        out.insert(0, Reason(name, "torque_limit", change if own is None else f"{change}; {own.message}"))
        return out

    def _failures(self) -> list[Reason]:
        """Return each way the rise fails, in the order they are checked."""
        out: list[Reason] = []
        if self.stopped is not None:
            out.append(
                Reason(
                    self.stopped,
                    "range_of_motion",
                    f"the {self.stopped} left its range of motion at {self.time_s[-1]:.2f} s: "
                    "the patient collapses; the simulation stopped there",
                )
            )
        for name, j in self.joints.items():
            limited = j.time_at_torque_limit_s > 0.0
            why = f", at its torque limit for {j.time_at_torque_limit_s:.2f} s" if limited else ""
            if self.stopped is None and j.final_error_deg > FINAL_TOLERANCE_DEG:
                out.append(
                    Reason(
                        name,
                        "torque_limit" if limited else "not_standing",
                        f"the {name} ends {j.final_error_deg:.1f} deg from standing "
                        f"(at most {FINAL_TOLERANCE_DEG:g}){why}",
                    )
                )
            elif j.max_tracking_error_deg > TRACKING_TOLERANCE_DEG:
                out.append(
                    Reason(
                        name,
                        "torque_limit" if limited else "tracking",
                        f"the {name} trails the plan by up to {j.max_tracking_error_deg:.1f} deg "
                        f"(at most {TRACKING_TOLERANCE_DEG:g}){why}",
                    )
                )
        b = self.balance
        if self.stopped is None and not b.within_support:
            where = (
                "the floor would have to pull the feet down"
                if b.floor_pulls
                else f"the centre of pressure runs from {100 * b.cop_min_m:.1f} to "
                f"{100 * b.cop_max_m:.1f} cm from the ankle, off the feet "
                f"({100 * b.heel_m:.1f} to {100 * b.toe_m:.1f} cm)"
            )
            out.append(Reason(None, "balance", f"the patient would fall without support: {where}"))
        return out

    @property
    def stands(self) -> bool:
        """True when the patient reaches standing (module notes)."""
        return not self.reasons
