"""Actuator ratings from the joint needs: safety factor, leg share, assistance and gearbox.

The one place of the rating rule: every estimate, duty cycle, population, simulation,
page and chart reads it from here (:func:`rate` and the helpers on :class:`Rating`).

A joint's net moment (both legs) is split between actuators by ``leg_share`` (0.5 for a
symmetric bilateral device, 1.0 for a device that carries one side alone), of which the
device supplies ``assist_fraction``; the rating adds ``safety_factor`` (docs/design/contract.md):

    rated = moment * leg_share * assist_fraction * safety_factor.

Through a gearbox of ratio n and efficiency eta the motor must give ``rated / (n * eta)``
at n times the joint speed (1 rpm is 6 deg/s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final, Generic, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

#: A need: one joint's float, or an array over patients and joints.
Value = TypeVar("Value", float, NDArray[np.float64])
_Value_co = TypeVar("_Value_co", float, NDArray[np.float64], covariant=True)

#: 1 rpm is 6 deg/s.
DEG_S_PER_RPM: Final = 6.0
#: 1 rad/s is 60 / (2 pi) rpm.
RPM_PER_RAD_S: Final = 60.0 / (2.0 * math.pi)


def reduction(gear_ratio: float, gear_efficiency: float) -> float:
    """Return the joint torque a driving gearbox gives per motor torque: n eta. [-]"""
    return gear_ratio * gear_efficiency


def motor_speed_rpm(joint_speed_deg_s: Value, gear_ratio: float) -> Value:
    """Return the motor speed behind ``joint_speed_deg_s`` through a gear of ``gear_ratio``. [rpm]"""
    return joint_speed_deg_s * gear_ratio / DEG_S_PER_RPM


@dataclass(frozen=True)
class Rating:
    """How the device shares and multiplies the need."""

    #: Multiplier on the need, >= 1. [-]
    safety_factor: float = 1.5
    #: Share of the both-legs moment one actuator carries, in (0, 1]. [-]
    leg_share: float = 0.5
    #: Share of the net moment the device supplies, in (0, 1]. [-]
    assist_fraction: float = 1.0
    #: Motor turns per joint turn; None for no motor-side values. [-]
    gear_ratio: float | None = None
    #: Gearbox efficiency, in (0, 1]. [-]
    gear_efficiency: float = 0.9

    @property
    def actuator_share(self) -> float:
        """Share of the both-legs net moment one actuator supplies: leg share x assist. [-]"""
        return self.leg_share * self.assist_fraction

    @property
    def factor(self) -> float:
        """Rated torque per unit of both-legs net moment: the actuator's share x safety factor. [-]"""
        return self.actuator_share * self.safety_factor


class Need(Protocol[_Value_co]):
    """What a rating covers: one joint's needs, or many patients' at once.

    Floats for one joint (``JointSummary``), arrays (p, 3) for a cohort (``CohortSummary``).
    """

    @property
    def peak_nm(self) -> _Value_co:
        """Peak |net moment|, both legs. [N*m]"""

    @property
    def rms_nm(self) -> _Value_co:
        """RMS net moment, both legs. [N*m]"""

    @property
    def peak_speed_deg_s(self) -> _Value_co:
        """Peak |joint speed|. [deg/s]"""

    @property
    def peak_power_w(self) -> _Value_co:
        """Peak |power|, both legs. [W]"""


@dataclass(frozen=True)
class JointRating(Generic[Value]):
    """One actuator's rating at one joint (floats), or at every patient and joint (arrays (p, 3))."""

    #: Joint-side rating of the peak torque. [N*m]
    rated_peak_torque_nm: Value
    #: Joint-side rating of the RMS torque. [N*m]
    rated_rms_torque_nm: Value
    #: Peak power times the same factors. [W]
    rated_peak_power_w: Value
    #: Motor-side peak torque through the gearbox, None without one. [N*m]
    motor_peak_torque_nm: Value | None
    #: Motor-side RMS torque through the gearbox, None without one. [N*m]
    motor_rms_torque_nm: Value | None
    #: Motor-side peak speed through the gearbox, None without one. [rpm]
    motor_peak_speed_rpm: Value | None


def rate(need: Need[Value], rating: Rating) -> JointRating[Value]:
    """Return the actuator rating that covers ``need`` under ``rating``, as floats or arrays as ``need``."""
    factor = rating.factor
    rated_peak = need.peak_nm * factor
    rated_rms = need.rms_nm * factor
    rated_power = need.peak_power_w * factor
    if rating.gear_ratio is None:
        return JointRating(rated_peak, rated_rms, rated_power, None, None, None)
    n = reduction(rating.gear_ratio, rating.gear_efficiency)
    return JointRating(
        rated_peak,
        rated_rms,
        rated_power,
        rated_peak / n,
        rated_rms / n,
        motor_speed_rpm(need.peak_speed_deg_s, rating.gear_ratio),
    )


def motor_power_w(joint_power_w: Value, gear_efficiency: float) -> Value:
    """Return the motor-shaft power behind ``joint_power_w`` through a gear of ``gear_efficiency``. [W]

    The gearbox loses ``1 - gear_efficiency`` of what the motor gives, so the motor gives more.
    """
    return joint_power_w / gear_efficiency
