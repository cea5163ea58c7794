"""A device profile: the device worn, its actuators per powered joint, its safety factor.

A profile is stored once by whoever sets the device up and fitted to many patients
(docs/design/contract.md, "Devices and their fit"); this is its domain form, with nothing
of storage (ids and versions are the service's).

Each actuator carries the both-legs moment divided by the legs worn and by the actuators at
its joint on each leg, times the fit's assist fraction and the profile's safety factor:
that is the rating rule of :mod:`estimator.estimate.rating` with

    leg_share = 1 / (legs worn x actuators),

so a bilateral exoskeleton with one motor per joint and leg carries half the both-legs
moment on each, and a prosthesis (one leg) the whole of it on its one actuator (the safe
side: the lumped model does not say how the two legs share a moment). Its capacity at the
joint is the motor's peak torque through the gear, peak x ratio x efficiency
(:func:`estimator.estimate.rating.reduction`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from estimator.device import Device
from estimator.errors import InputError
from estimator.estimate.inputs import EstimateInput
from estimator.estimate.rating import Rating, reduction
from estimator.joints import JOINTS
from estimator.sizing.duty import Motor


@dataclass(frozen=True)
class JointActuators:
    """The actuators that power one joint (contract ``actuators.<joint>``)."""

    #: Each actuator's motor and gearbox, motor-shaft values.
    motor: Motor
    #: How many actuators drive this joint on each leg worn, >= 1. [-]
    actuators: int = 1


@dataclass(frozen=True)
class DeviceProfile:
    """A device and the actuators it carries: what a fit puts on a patient.

    Raises
    ------
    InputError
        For no powered joint, an unknown joint, an actuator count below 1, a motor that
        gives no torque, or a safety factor below 1 (the contract's field names).
    """

    #: The device worn: kind, legs and parts (docs/design/device.md).
    device: Device
    #: Per powered joint (``ankle``, ``knee``, ``hip``) its actuators; a joint left out is unpowered.
    actuators: Mapping[str, JointActuators] = field(default_factory=dict)
    #: Multiplier on every actuator's need, >= 1. [-]
    safety_factor: float = 1.5

    def __post_init__(self) -> None:
        _check_profile(self)

    @property
    def powered(self) -> tuple[str, ...]:
        """The powered joints, in the order of :data:`estimator.joints.JOINTS`."""
        return tuple(j for j in JOINTS if j in self.actuators)

    def leg_share(self, joint: str) -> float:
        """Return the share of the both-legs moment one actuator at ``joint`` carries. [-]"""
        return 1.0 / (self.device.leg_count * self.actuators[joint].actuators)

    def rating(self, joint: str, assist_fraction: float) -> Rating:
        """Return one actuator's rating at ``joint``: its share, the assist, the safety factor, its gear."""
        motor = self.actuators[joint].motor
        return Rating(
            safety_factor=self.safety_factor,
            leg_share=self.leg_share(joint),
            assist_fraction=assist_fraction,
            gear_ratio=motor.gear_ratio,
            gear_efficiency=motor.gear_efficiency,
        )

    def capacity_nm(self, joint: str) -> float:
        """Return one actuator's peak torque at ``joint``, joint side: peak x ratio x efficiency. [N*m]"""
        motor = self.actuators[joint].motor
        return motor.peak_torque_nm * reduction(motor.gear_ratio, motor.gear_efficiency)

    def estimate_rating(self, assist_fraction: float) -> Rating:
        """Return the rating a fit's estimate carries: per leg worn, no gear (module notes of ``fitting``)."""
        return Rating(
            safety_factor=self.safety_factor,
            leg_share=1.0 / self.device.leg_count,
            assist_fraction=assist_fraction,
        )

    def worn_by(
        self, patient: EstimateInput, assist_fraction: float, phase2_duration_s: float | None = None
    ) -> EstimateInput:
        """Return ``patient`` wearing the device, rated per leg at ``assist_fraction``, at a pace.

        ``phase2_duration_s`` None keeps the patient's own. [s]

        Raises
        ------
        InputError
            When the patient already wears another device (field ``device``).
        """
        if patient.device is not None and patient.device != self.device:
            raise InputError(
                "device", "the fit puts the profile's device on the patient: leave the patient's own out"
            )
        t2 = patient.phase2_duration_s if phase2_duration_s is None else phase2_duration_s
        return replace(
            patient,
            device=self.device,
            rating=self.estimate_rating(assist_fraction),
            phase2_duration_s=t2,
        )


def _check_profile(profile: DeviceProfile) -> None:
    if not profile.actuators:
        raise InputError("actuators", "a device profile powers at least one joint: give its actuators")
    for joint, given in profile.actuators.items():
        if joint not in JOINTS:
            raise InputError(f"actuators.{joint}", f"unknown joint {joint!r}; valid: {', '.join(JOINTS)}")
        if given.actuators < 1:
            raise InputError(
                f"actuators.{joint}.actuators", "at least one actuator drives a powered joint on each leg"
            )
        motor = given.motor
        if not (motor.peak_torque_nm > 0.0 and motor.gear_ratio > 0.0 and motor.gear_efficiency > 0.0):
            raise InputError(
                f"actuators.{joint}.motor",
                "the motor must give torque: peak torque, gear ratio and efficiency above 0",
            )
    if not (math.isfinite(profile.safety_factor) and profile.safety_factor >= 1.0):
        raise InputError("safety_factor", "the safety factor multiplies the need: 1 or more")
