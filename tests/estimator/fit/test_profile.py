"""A device profile: the share each actuator carries, its capacity, and what it refuses."""

from __future__ import annotations

from dataclasses import replace

import pytest

from estimator.errors import InputError
from estimator.fit import DeviceProfile, JointActuators
from estimator.sizing.duty import Motor
from tests.estimator.fit.conftest import DRIVE, EXOSKELETON, MAN, PROSTHESIS, knee_hip


def test_each_actuator_carries_the_moment_over_the_legs_and_actuators() -> None:
    # The contract's rule, by hand: both legs' moment / legs worn / actuators on each leg.
    two_at_the_hip = DeviceProfile(
        EXOSKELETON, {"knee": JointActuators(DRIVE), "hip": JointActuators(DRIVE, 2)}
    )
    assert two_at_the_hip.leg_share("knee") == 0.5
    assert two_at_the_hip.leg_share("hip") == 0.25
    prosthesis = DeviceProfile(PROSTHESIS, {"knee": JointActuators(DRIVE)})
    assert prosthesis.leg_share("knee") == 1.0


def test_capacity_is_the_peak_through_the_gear() -> None:
    # 2.5 N*m x 120 x 0.85 = 255 N*m at the joint.
    assert knee_hip(DRIVE).capacity_nm("knee") == pytest.approx(255.0, rel=1e-15)


def test_the_rating_is_the_actuators_own() -> None:
    rating = DeviceProfile(EXOSKELETON, {"hip": JointActuators(DRIVE, 2)}, safety_factor=1.2).rating(
        "hip", 0.8
    )
    assert (rating.leg_share, rating.assist_fraction, rating.safety_factor) == (0.25, 0.8, 1.2)
    assert (rating.gear_ratio, rating.gear_efficiency) == (120.0, 0.85)
    assert rating.factor == pytest.approx(0.25 * 0.8 * 1.2, rel=1e-15)


def test_the_powered_joints_follow_the_joint_order() -> None:
    profile = DeviceProfile(EXOSKELETON, {"hip": JointActuators(DRIVE), "ankle": JointActuators(DRIVE)})
    assert profile.powered == ("ankle", "hip")


@pytest.mark.parametrize(
    ("actuators", "safety_factor", "field"),
    [
        ({}, 1.5, "actuators"),
        ({"elbow": JointActuators(DRIVE)}, 1.5, "actuators.elbow"),
        ({"knee": JointActuators(DRIVE, 0)}, 1.5, "actuators.knee.actuators"),
        ({"knee": JointActuators(Motor("dead", 0.1, 0.0, 3000.0, 100.0))}, 1.5, "actuators.knee.motor"),
        ({"knee": JointActuators(DRIVE)}, 0.9, "safety_factor"),
    ],
)
def test_a_profile_that_cannot_carry_anyone_is_refused(
    actuators: dict[str, JointActuators], safety_factor: float, field: str
) -> None:
    with pytest.raises(InputError) as refused:
        DeviceProfile(EXOSKELETON, actuators, safety_factor=safety_factor)
    assert refused.value.fields == (field,)


def test_the_fit_puts_its_own_device_on() -> None:
    worn = knee_hip(DRIVE).worn_by(MAN, 0.7, phase2_duration_s=1.6)
    assert worn.device == EXOSKELETON
    assert (worn.rating.leg_share, worn.rating.assist_fraction, worn.rating.gear_ratio) == (0.5, 0.7, None)
    assert worn.phase2_duration_s == 1.6
    with pytest.raises(InputError) as refused:
        knee_hip(DRIVE).worn_by(replace(MAN, device=PROSTHESIS), 1.0)
    assert refused.value.fields == ("device",)
