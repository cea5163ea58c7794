"""The answer a technician acts on: one line per actuator, read from the ratings.

Every number comes from the rating the service already made (:mod:`estimator.estimate.rating`
through the contract's response); this module only puts them in the one shape every result
page shows first. "Continuous" is one quantity everywhere: the RMS over the duty cycle when
one is given, the RMS over the rise otherwise, and each line says which (:data:`CONTINUOUS`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Final, Literal

from app.contract.estimate import EstimateResponse
from estimator.estimate.rating import Rating, motor_power_w, motor_speed_rpm, reduction
from estimator.joints import JOINTS

#: What "continuous" is the RMS of, in words, by where it came from.
CONTINUOUS: Final = {
    "rise": "RMS over the rise, seat-off to standing, as no duty cycle is given (the motor check gives it "
    "over one)",
    "cycle": "RMS over the duty cycle: rises, standing, sitting down and sitting",
}


@dataclass(frozen=True)
class ActuatorLine:
    """One actuator's answer at one joint: joint side, and motor side with a gearbox."""

    joint: str
    #: Rated peak torque at the joint. [N*m]
    peak_nm: float
    #: Rated continuous (RMS) torque at the joint. [N*m]
    continuous_nm: float
    #: Top joint speed. [rpm]
    speed_rpm: float
    #: Rated peak power at the joint. [W]
    power_w: float
    #: Through the gearbox: motor peak torque, None without one. [N*m]
    motor_peak_nm: float | None = None
    #: Through the gearbox: motor continuous torque, None without one. [N*m]
    motor_continuous_nm: float | None = None
    #: Through the gearbox: motor top speed, None without one. [rpm]
    motor_speed_rpm: float | None = None
    #: Through the gearbox: motor peak power, None without one. [W]
    motor_power_w: float | None = None


@dataclass(frozen=True)
class Answer:
    """The lines of one result, with what "continuous" means on it and the rating behind them."""

    lines: list[ActuatorLine]
    continuous: Literal["rise", "cycle"]
    rating: Rating

    @property
    def continuous_words(self) -> str:
        """What the continuous torque is the RMS of, in words."""
        return CONTINUOUS[self.continuous]


def of_estimate(
    response: EstimateResponse, rating: Rating, cycle_rated_rms_nm: Mapping[str, float] | None = None
) -> Answer:
    """Return the answer of an estimate; with ``cycle_rated_rms_nm`` [N*m] continuous is the cycle's."""
    n = rating.gear_ratio
    lines = []
    for name in JOINTS:
        j = getattr(response.joints, name)
        continuous = j.rated_rms_torque_nm if cycle_rated_rms_nm is None else cycle_rated_rms_nm[name]
        lines.append(
            ActuatorLine(
                joint=name,
                peak_nm=j.rated_peak_torque_nm,
                continuous_nm=continuous,
                speed_rpm=motor_speed_rpm(j.peak_speed_deg_s, 1.0),
                power_w=j.rated_peak_power_w,
                motor_peak_nm=j.motor_peak_torque_nm,
                motor_continuous_nm=None if n is None else continuous / reduction(n, rating.gear_efficiency),
                motor_speed_rpm=j.motor_peak_speed_rpm,
                motor_power_w=None
                if n is None
                else motor_power_w(j.rated_peak_power_w, rating.gear_efficiency),
            )
        )
    return Answer(lines, "rise" if cycle_rated_rms_nm is None else "cycle", rating)
