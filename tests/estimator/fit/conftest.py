"""Devices and motors the fit's tests share: a 12 kg knee-hip exoskeleton and a prosthesis."""

from __future__ import annotations

import pytest

from estimator.device import Device, DevicePart
from estimator.estimate.inputs import EstimateInput
from estimator.fit import DeviceProfile, JointActuators
from estimator.sizing.duty import DutyCycle, Motor

#: A 12 kg bilateral knee-hip exoskeleton, its mass split as docs/validation_device.py splits
#: the Indego's 11.8 kg (hip 3.0 kg; per leg thigh 3.3 kg, shank 1.2 kg; point masses).
EXOSKELETON = Device(
    kind="exoskeleton",
    legs="both",
    name="12 kg knee-hip exoskeleton",
    parts=(DevicePart("hat", 3.0, 0.05), DevicePart("thigh", 3.3, 0.15), DevicePart("shank", 1.2, 0.15)),
)
#: A 4 kg knee-ankle prosthesis on a transfemoral thigh of 60 %, as docs/validation_device.py's.
PROSTHESIS = Device(
    kind="prosthesis",
    legs="one",
    replaces=("shank", "foot"),
    residual_length_fraction=0.6,
    parts=(DevicePart("thigh", 1.5, 0.30), DevicePart("shank", 2.0, 0.15), DevicePart("foot", 0.5, 0.05)),
)
#: Our example of an exoskeleton drive, not a datasheet: a frameless motor behind a 120:1
#: strain-wave gear. Without a rotor, so that its torque is the estimate's moment alone.
DRIVE = Motor(
    "drive",
    continuous_torque_nm=0.6,
    peak_torque_nm=2.5,
    max_speed_rpm=10_000.0,
    gear_ratio=120.0,
    gear_efficiency=0.85,
)
#: The same drive with its rotor and a power limit, for the checks that read them.
DRIVE_WITH_ROTOR = Motor(
    "drive with rotor", 0.6, 2.5, 10_000.0, 120.0, 0.85, rotor_inertia_kg_m2=3.3e-5, max_power_w=400.0
)
DUTY = DutyCycle(rises_per_hour=20.0, standing_dwell_s=30.0)
#: The default man of docs/design/physics.md.
MAN = EstimateInput(75.0, 1.75, "male")


def knee_hip(motor: Motor, safety_factor: float = 1.5, device: Device = EXOSKELETON) -> DeviceProfile:
    """Return a profile with one ``motor`` per leg at knee and hip."""
    return DeviceProfile(
        device, {"knee": JointActuators(motor), "hip": JointActuators(motor)}, safety_factor=safety_factor
    )


@pytest.fixture(scope="package")
def exoskeleton() -> DeviceProfile:
    """The exoskeleton with the drive at knee and hip."""
    return knee_hip(DRIVE)
