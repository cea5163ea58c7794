"""The answer a technician acts on: one line per actuator, read from the ratings.

Every number comes from the rating the service already made (:mod:`estimator.estimate.rating`
through the contract's response); this module only puts them in the one shape every result
page shows first. "Continuous" is one quantity everywhere: the RMS over the duty cycle when
one is given, the RMS over the rise otherwise, and each line says which (:data:`CONTINUOUS`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace
from typing import Final, Literal

from app.contract.estimate import EstimateResponse
from app.contract.sizing import MotorCheckResponse, PopulationResponse
from app.i18n import N_, _
from estimator.estimate.compute import Estimate
from estimator.estimate.rating import Rating, motor_power_w, motor_speed_rpm, reduction
from estimator.joints import JOINTS

#: What "continuous" is the RMS of, in words, by where it came from.
CONTINUOUS: Final = {
    "rise": N_(
        "RMS over the rise, seat-off to standing, as no duty cycle is given (the motor check gives it "
        "over one)"
    ),
    "cycle": N_("RMS over the duty cycle: rises, standing, sitting down and sitting"),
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
    #: The gearbox's ratio, motor turns per joint turn; None without one. [-]
    gear_ratio: float | None = None


@dataclass(frozen=True)
class Answer:
    """The lines of one result, with what "continuous" means on it and its safety factor."""

    lines: list[ActuatorLine]
    continuous: Literal["rise", "cycle"]
    #: The safety factor every line includes. [-]
    safety_factor: float

    @property
    def continuous_words(self) -> str:
        """What the continuous torque is the RMS of, in words (the request's language)."""
        return _(CONTINUOUS[self.continuous])


def _line(
    joint: str, peak_nm: float, continuous_nm: float, speed_deg_s: float, power_w: float, rating: Rating
) -> ActuatorLine:
    """Return one actuator's line from its joint-side rating, through ``rating``'s gearbox if it has one."""
    n = rating.gear_ratio
    joint_side = ActuatorLine(joint, peak_nm, continuous_nm, motor_speed_rpm(speed_deg_s, 1.0), power_w)
    if n is None:
        return joint_side
    through = reduction(n, rating.gear_efficiency)
    return replace(
        joint_side,
        motor_peak_nm=peak_nm / through,
        motor_continuous_nm=continuous_nm / through,
        motor_speed_rpm=motor_speed_rpm(speed_deg_s, n),
        motor_power_w=motor_power_w(power_w, rating.gear_efficiency),
        gear_ratio=n,
    )


#: One joint's figures for its line: joint, peak and continuous torque [N*m], peak speed [deg/s],
#: peak power [W], all joint side with the safety factor.
Figures = tuple[str, float, float, float, float]


def _answer(rows: Iterable[Figures], continuous: Literal["rise", "cycle"], rating: Rating) -> Answer:
    """Return the answer of each joint's figures, ``continuous`` naming what the RMS is over."""
    return Answer([_line(*row, rating) for row in rows], continuous, rating.safety_factor)


def of_estimate(response: EstimateResponse, rating: Rating) -> Answer:
    """Return the answer of an estimate: continuous is the rise's RMS, as no duty cycle is given."""
    joints = [(name, getattr(response.joints, name)) for name in JOINTS]
    rows = [
        (n, j.rated_peak_torque_nm, j.rated_rms_torque_nm, j.peak_speed_deg_s, j.rated_peak_power_w)
        for n, j in joints
    ]
    return _answer(rows, "rise", rating)


def of_rise(result: Estimate) -> Answer:
    """Return the answer of a domain estimate (the simulated patient's): continuous is the rise's RMS."""
    rows = [
        (
            n,
            r.rated_peak_torque_nm,
            r.rated_rms_torque_nm,
            result.joints[n].peak_speed_deg_s,
            r.rated_peak_power_w,
        )
        for n, r in ((n, result.ratings[n]) for n in JOINTS)
    ]
    return _answer(rows, "rise", result.request.rating)


def of_population(response: PopulationResponse, rating: Rating) -> Answer:
    """Return the answer of a population: peak covering everyone; RMS, speed, power of who sets it."""
    rows = [
        (n, p.rated_peak_torque_nm, p.rated_rms_torque_nm, p.peak_speed_deg_s, p.rated_peak_power_w)
        for n, p in ((n, response.joints[n]) for n in JOINTS)
    ]
    return _answer(rows, "rise", rating)


def of_motor_check(response: MotorCheckResponse, rating: Rating) -> Answer:
    """Return the answer of a motor check: continuous is the duty cycle's RMS."""
    rows = [
        (n, c.rated_peak_torque_nm, c.rated_cycle_rms_torque_nm, c.peak_speed_deg_s, c.rated_peak_power_w)
        for n, c in ((n, response.cycle.joints[n]) for n in JOINTS)
    ]
    return _answer(rows, "cycle", rating)


def of_fit(rows: Iterable[tuple[Figures, Rating]], safety_factor: float) -> Answer:
    """Return the answer of a device's fit: each powered joint through its own actuator's rating.

    ``rows`` are :func:`app.service.fit.actuator_figures`: a fit is checked over a duty cycle,
    so continuous is the cycle's RMS, as on the motor check.
    """
    return Answer([_line(*figures, rating) for figures, rating in rows], "cycle", safety_factor)
