"""The simulated actuators: a motor at the rating, and what one actuator gives at a speed.

Each actuator is limited at the joint side by what its motor can give at its speed: the
linear torque-speed line of the motor check (:func:`estimator.sizing.duty.speed_limited_torque`),
and max_power_w / omega if given, through the gear: times n eta while driving (power to the
joint) and n / eta while back-driven (efficiency a loss in both directions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

from estimator.estimate.compute import Estimate
from estimator.estimate.rating import motor_speed_rpm, reduction
from estimator.sizing.duty import Motor, speed_limited_torque

#: Gear ratio of a motor "at the rating" when the request names none (the README's example). [-]
DEFAULT_GEAR_RATIO: Final = 100.0
#: A joint without an actuator: no torque at any speed (allowed only while the device gives none).
NO_ACTUATOR: Final = Motor("none", 0.0, 0.0, 1.0, 1.0, 1.0)


def rated_motor(
    result: Estimate, joint: str, fraction: float = 1.0, gear_ratio: float | None = None
) -> Motor:
    """Return a motor exactly at ``joint``'s rating (times ``fraction``), for one actuator.

    Through the request's gearbox (or :data:`DEFAULT_GEAR_RATIO` and its efficiency): peak
    torque the rated peak, continuous torque the rated RMS, both at the motor shaft, and a
    no-load speed twice the rise's top speed times the safety factor, so that at the rated
    top speed the line still gives half its peak. No rotor inertia (add the datasheet's).
    """
    r = result.request.rating
    ratio = gear_ratio or r.gear_ratio or DEFAULT_GEAR_RATIO
    rating, need = result.ratings[joint], result.joints[joint]
    through = reduction(ratio, r.gear_efficiency)
    top_rpm = motor_speed_rpm(need.peak_speed_deg_s, ratio) * r.safety_factor
    return Motor(
        name=f"{joint} at {100 * fraction:.0f} % of the rating",
        continuous_torque_nm=fraction * rating.rated_rms_torque_nm / through,
        peak_torque_nm=fraction * rating.rated_peak_torque_nm / through,
        max_speed_rpm=2.0 * top_rpm,
        gear_ratio=ratio,
        gear_efficiency=r.gear_efficiency,
    )


@dataclass(frozen=True)
class Actuator:
    """One joint's actuators as the integrator sees them (plain floats: one joint at a time)."""

    #: The gear's ratio. [-]
    ratio: float
    #: The gear's efficiency. [-]
    efficiency: float
    #: Peak torque at the motor shaft. [N*m]
    peak_nm: float
    #: No-load top speed. [rpm]
    max_speed_rpm: float
    #: Power limit, inf without one. [W]
    max_power_w: float

    @classmethod
    def of(cls, motor: Motor) -> Actuator:
        """Return the actuator of ``motor``."""
        power = math.inf if motor.max_power_w is None else motor.max_power_w
        return cls(motor.gear_ratio, motor.gear_efficiency, motor.peak_torque_nm, motor.max_speed_rpm, power)

    @property
    def driving(self) -> float:
        """Joint torque per motor torque while the motor drives the joint: n eta. [-]"""
        return reduction(self.ratio, self.efficiency)

    @property
    def back_driven(self) -> float:
        """Joint torque per motor torque while the joint drives the motor: n / eta. [-]"""
        return self.ratio / self.efficiency

    def limits(self, speed: float) -> tuple[float, float]:
        """Return what one actuator can give at joint ``speed``, driving and back-driven, joint side. [N*m]"""
        omega = self.ratio * abs(speed)
        shaft = speed_limited_torque(self.peak_nm, self.max_speed_rpm, omega)
        if omega > 0.0:
            shaft = min(shaft, self.max_power_w / omega)
        return shaft * self.driving, shaft * self.back_driven
