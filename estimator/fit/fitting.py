"""The fit of a device profile to one patient: does it carry them, how fast, how much, how heavy.

:func:`fit` puts the profile's device on the patient (:meth:`DeviceProfile.worn_by`) and
answers (docs/design/contract.md, "Devices and their fit"; docs/design/fit.md):

- per powered joint, the motor check of one actuator at the requested pace and assist
  (:func:`estimator.sizing.duty.check_motor`'s checks, with the actuator's own rating, from
  the rise's lines: :meth:`estimator.fit.loads.JointLoads.needs`), its limiting check and
  margin; an unpowered joint is not checked;
- the fastest phase 2 the device delivers (:func:`estimator.fit.limits.fastest_phase2`),
  the largest assist at the requested pace (:func:`estimator.fit.limits.max_assist`), and
  the heaviest patient of this height, sex and pace it covers
  (:func:`estimator.fit.heaviest.heaviest_patient`);
- the settings to program and the patient's estimate wearing the device at them.

The rules (docs/design/fit.md gives the reasons):

- **Pace.** The requested phase 2 when the device delivers it; when it is faster than the
  device's fastest, that fastest rounded up to the next :data:`SETTINGS_STEP_S`, so the
  setting passes with a margin instead of on its limit's last bit. Phase 1 stays as asked.
  When no phase 2 delivers (the device's fastest is None), the requested one.
- **Assist.** The requested assist, or the largest that passes every check at the chosen
  pace if that is less (a continuous torque short of the cycle, say); the requested one
  when none passes.
- **Torque limit.** Per powered joint, joint side, per actuator: the rated need at the
  settings (the peak moment x share x assist x safety factor) capped at the actuator's
  capacity. It lets the controller correct errors up to the safety factor over the planned
  peak and keeps a fault from driving the joint with the motor's whole torque.
- **The estimate** is rated per leg worn (``leg_share`` = 1 / legs, no gear): one
  actuator's figures when each powered joint has one per leg; the joints' own shares, gears
  and capacities are in :attr:`Fit.joints`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Final

import numpy as np

from estimator.errors import InputError
from estimator.estimate.compute import Estimate, estimate_many
from estimator.estimate.inputs import EstimateInput, scenario_of
from estimator.estimate.rating import Rating, rate
from estimator.fit.heaviest import heaviest_patient, least, patient_margin, worst_margin
from estimator.fit.limits import FastestPace, fastest_phase2, max_assist
from estimator.fit.loads import JointLoads
from estimator.fit.profile import DeviceProfile, JointActuators
from estimator.joints import JOINTS
from estimator.mechanics.dynamics import FloatArray
from estimator.motion.scenario import Scenario
from estimator.simulate import Controller, Simulation, simulate
from estimator.sizing.duty import Check, DutyCycle, Motor, SpeedPoint, closest_to_line, dwells, judged

#: Paces are set in steps of this: a device's fastest is rounded up to the next one. [s]
SETTINGS_STEP_S: Final = 0.01
#: In the closed loop, an unpowered joint is the patient's own: an actuator without limits
#: following the plan (the loop judges the device's motors, not the patient's strength).
PATIENTS_OWN: Final = Motor("the patient's own muscles", math.inf, math.inf, math.inf, 1.0, 1.0)


@dataclass(frozen=True)
class JointFit:
    """One powered joint: its actuator's motor check at the requested pace and assist."""

    #: Every check passes.
    passes: bool
    #: The check with the least margin, a key of ``checks``.
    limiting: str
    #: That check's margin, (capacity - need) / capacity; negative when it fails. [-]
    margin: float
    #: Every check of one actuator (:func:`estimator.sizing.duty.check_motor`, motor shaft).
    checks: dict[str, Check]
    #: Actuators at this joint on each leg worn. [-]
    actuators: int
    #: Share of the both-legs moment each actuator carries: 1 / (legs worn x actuators). [-]
    leg_share: float
    #: One actuator's rated peak at the joint: peak moment x share x assist x safety factor. [N*m]
    rated_peak_torque_nm: float
    #: What one actuator gives at the joint: motor peak x gear ratio x efficiency. [N*m]
    capacity_nm: float
    #: Where the torque-speed check is found: the instant closest to the motor's line.
    at_speed: SpeedPoint | None = None


@dataclass(frozen=True)
class Settings:
    """What to program into the device for this patient (module notes)."""

    #: The seated lean, as asked. [s]
    phase1_duration_s: float
    #: The rise: as asked, or the device's fastest rounded up. [s]
    phase2_duration_s: float
    #: As asked, or the largest the device delivers at this pace. [-]
    assist_fraction: float
    #: Per powered joint the controller's torque limit per actuator, joint side. [N*m]
    joint_torque_limit_nm: dict[str, float]
    #: Every powered joint passes every check at these settings.
    passes: bool


@dataclass(frozen=True)
class Fit:
    """A device profile fitted to one patient."""

    #: The profile fitted.
    profile: DeviceProfile
    #: Per powered joint its checks at the requested pace and assist; unpowered joints absent.
    joints: dict[str, JointFit]
    #: The fastest phase 2 under each limit, at the requested phase 1 and assist. [s]
    fastest_phase2_duration_s: FastestPace
    #: The largest assist at the requested pace within every limit, at most 1; None if none. [-]
    max_assist_fraction: float | None
    #: The heaviest patient of this height, sex and pace the device covers, to 0.1 kg; inf
    #: when the contract's heaviest (350 kg) is covered, None when not even its lightest
    #: (10 kg) is. [kg]
    heaviest_patient_kg: float | None
    #: What to program.
    settings: Settings
    #: The patient wearing the device at the settings.
    estimate: Estimate
    #: The patient wearing the device at the requested pace and assist: the joints' checks'.
    asked: Estimate
    #: The closed-loop rise at the settings, when asked for (needs Pinocchio).
    closed_loop: Simulation | None = None

    @property
    def fits(self) -> bool:
        """True when every powered joint passes every check at the requested pace and assist."""
        return all(j.passes for j in self.joints.values())

    @property
    def stands(self) -> bool | None:
        """True when the closed loop stands the patient up; None when it was not run."""
        return None if self.closed_loop is None else self.closed_loop.stands


def fit(
    profile: DeviceProfile,
    patient: EstimateInput,
    duty: DutyCycle,
    assist_fraction: float = 1.0,
    *,
    closed_loop: bool = False,
    controller: Controller | None = None,
    sample_rate_hz: float = 1000.0,
) -> Fit:
    """Return ``profile`` fitted to ``patient`` rising through ``duty`` at ``assist_fraction``.

    ``patient`` gives mass, height, sex, table, segments and motion (its pace the one
    asked for); the fit puts the device on and rates it. ``closed_loop`` also simulates the
    rise at the settings with these motors under ``controller`` at ``sample_rate_hz``
    (:func:`estimator.simulate.simulate`).

    Raises
    ------
    InputError
        For an assist outside (0, 1], a patient who already wears another device, a duty
        cycle that leaves no time to sit, and what :func:`estimator.estimate.compute.estimate`
        refuses.
    estimator.mechanics.engine.EngineUnavailableError
        For ``closed_loop`` without Pinocchio.
    """
    if not 0.0 < assist_fraction <= 1.0:
        raise InputError("assist_fraction", "the device's share of the moment: more than 0, at most 1")
    request = profile.worn_by(patient, assist_fraction)
    scenario = scenario_of(request)
    dwells(scenario.duration_s, duty)  # refuses a cycle with no time to sit
    loads = joint_loads(profile, scenario, duty)
    fastest = fastest_phase2(loads, assist_fraction)
    most = max_assist(loads)
    t2, assist, paced = _pace_and_assist(profile, scenario, duty, fastest.device, most, assist_fraction)
    asked, chosen = _estimates(profile, request, t2, assist)
    joints, worst = _checks(profile, asked, loads)
    as_asked = (t2, assist) == (request.phase2_duration_s, assist_fraction)
    return Fit(
        profile=profile,
        joints=joints,
        fastest_phase2_duration_s=fastest,
        max_assist_fraction=most,
        heaviest_patient_kg=_heaviest(profile, request, worst, duty),
        settings=Settings(
            phase1_duration_s=request.phase1_duration_s,
            phase2_duration_s=t2,
            assist_fraction=assist,
            joint_torque_limit_nm={j: torque_limit(profile, chosen, j, assist) for j in profile.powered},
            passes=all(j.passes for j in joints.values())
            if as_asked
            else all(worst_margin(one, assist) >= 0.0 for one in paced),
        ),
        estimate=chosen,
        asked=asked,
        closed_loop=_closed_loop(profile, chosen, controller, sample_rate_hz) if closed_loop else None,
    )


def _checks(
    profile: DeviceProfile, result: Estimate, loads: list[JointLoads]
) -> tuple[dict[str, JointFit], float]:
    """Return per powered joint its checks at ``result``'s pace and assist, and the worst margin. [-]

    From the powered joints' ``loads`` at that pace: one reduction of their shaft's samples
    (:meth:`JointLoads.samples`) gives both.
    """
    assist = result.request.rating.assist_fraction
    joints, worst = {}, math.inf
    for one in loads:
        samples = one.samples(np.array([result.scenario.phase2_duration_s]), assist)
        needs = one.needs_of(samples)
        joints[one.joint] = joint_fit(profile, result, one, needs, closest_to_line(samples, one.motor))
        worst = min(worst, least(one.margins_of(needs)))
    return joints, worst


def joint_fit(
    profile: DeviceProfile,
    result: Estimate,
    loads: JointLoads,
    needs: dict[str, FloatArray],
    at_speed: SpeedPoint | None = None,
) -> JointFit:
    """Return the motor check of one actuator at ``loads``' joint of ``result``'s patient.

    ``needs`` are ``loads``' at the request's pace and assist (:meth:`JointLoads.needs`):
    :func:`estimator.sizing.duty.check_motor`'s needs of that estimate, from the same
    reduction of the same moments, the rise's lines scaled (module notes of
    :mod:`estimator.fit.loads`); ``at_speed`` where the torque-speed check is found.
    """
    joint, assist = loads.joint, result.request.rating.assist_fraction
    rating = profile.rating(joint, assist)
    checks = judged(needs, loads.motor)
    margins = {name: c.margin_percent / 100.0 for name, c in checks.items()}
    limiting = min(margins, key=margins.__getitem__)
    return JointFit(
        passes=all(c.passes for c in checks.values()),
        limiting=limiting,
        margin=margins[limiting],
        checks=checks,
        actuators=profile.actuators[joint].actuators,
        leg_share=rating.leg_share,
        rated_peak_torque_nm=rate(result.joints[joint], rating).rated_peak_torque_nm,
        capacity_nm=profile.capacity_nm(joint),
        at_speed=at_speed,
    )


def rated_as(result: Estimate, rating: Rating) -> Estimate:
    """Return ``result`` rated by ``rating``: the same patient and moments, another actuator's share."""
    return replace(
        result,
        request=replace(result.request, rating=rating),
        ratings={name: rate(need, rating) for name, need in result.joints.items()},
    )


def joint_loads(profile: DeviceProfile, scenario: Scenario, duty: DutyCycle) -> list[JointLoads]:
    """Return the loads of one actuator at each powered joint of ``scenario``'s patient, per unit assist."""
    return [
        JointLoads(scenario, j, profile.actuators[j].motor, profile.rating(j, 1.0), duty)
        for j in profile.powered
    ]


def _heaviest(profile: DeviceProfile, request: EstimateInput, margin: float, duty: DutyCycle) -> float | None:
    """Return the heaviest patient of ``request``'s height, sex and pace the device covers. [kg]

    ``margin`` is the worst margin of ``request``'s patient.
    """
    assist = request.rating.assist_fraction
    return heaviest_patient(
        patient_margin(lambda mass: joint_loads(profile, _sized(request, mass), duty), assist),
        request.body_mass_kg,
        margin,
        profile.device.moving_mass_kg,
    )


def _sized(request: EstimateInput, mass: float) -> Scenario:
    """Return the scenario of ``request``'s patient at another body mass (device and pace the same)."""
    return scenario_of(replace(request, body_mass_kg=mass))


def _pace_and_assist(
    profile: DeviceProfile,
    scenario: Scenario,
    duty: DutyCycle,
    fastest_s: float | None,
    most: float | None,
    assist: float,
) -> tuple[float, float, list[JointLoads]]:
    """Return the settings' phase 2 [s] and assist [-] (module notes), and the loads at that pace."""
    t2, loads = scenario.phase2_duration_s, None
    if fastest_s is not None and t2 < fastest_s:
        t2 = round((math.floor(fastest_s / SETTINGS_STEP_S + 1e-9) + 1) * SETTINGS_STEP_S, 9)
        loads = joint_loads(profile, replace(scenario, phase2_duration_s=t2), duty)
        most = max_assist(loads)
    if loads is None:
        loads = joint_loads(profile, scenario, duty)
    return t2, assist if most is None else min(assist, most), loads


def _estimates(
    profile: DeviceProfile, request: EstimateInput, t2: float, assist: float
) -> tuple[Estimate, Estimate]:
    """Return the patient's estimates at the request and at the settings, computed together.

    Both at the request's rating, so that they share one batch; the settings' is then rated
    by its own assist (:func:`rated_as`: the rating changes no moment).
    """
    requests = (
        [request] if t2 == request.phase2_duration_s else [request, replace(request, phase2_duration_s=t2)]
    )
    results = []
    for result in estimate_many(requests):
        if isinstance(result, InputError):
            raise result
        results.append(result)
    asked, chosen = results[0], results[-1]
    if assist != request.rating.assist_fraction:
        chosen = rated_as(chosen, profile.estimate_rating(assist))
    return asked, chosen


def torque_limit(profile: DeviceProfile, result: Estimate, joint: str, assist: float) -> float:
    """Return the controller's torque limit of one actuator at ``joint``: rated need, capped. [N*m]

    The peak moment of ``result`` x share x ``assist`` x safety factor, joint side, at most
    the actuator's capacity (module notes).
    """
    rated = rate(result.joints[joint], profile.rating(joint, assist)).rated_peak_torque_nm
    return min(rated, profile.capacity_nm(joint))


def parallel_motor(actuators: JointActuators) -> Motor:
    """Return the one motor that does the work of a joint's actuators on one leg, side by side.

    Identical actuators on one joint share its torque equally: their torques, continuous
    and peak, their rotors' inertia and their power add up; the speed is the same.
    """
    m, k = actuators.motor, float(actuators.actuators)
    return replace(
        m,
        name=f"{actuators.actuators} x {m.name}",
        continuous_torque_nm=k * m.continuous_torque_nm,
        peak_torque_nm=k * m.peak_torque_nm,
        rotor_inertia_kg_m2=k * m.rotor_inertia_kg_m2,
        max_power_w=None if m.max_power_w is None else k * m.max_power_w,
    )


def _closed_loop(
    profile: DeviceProfile, result: Estimate, controller: Controller | None, sample_rate_hz: float
) -> Simulation:
    """Return the simulated rise of ``result`` (rated per leg) with the profile's motors, per leg."""
    motors: dict[str, Motor | None] = {
        j: parallel_motor(profile.actuators[j]) if j in profile.actuators else PATIENTS_OWN for j in JOINTS
    }
    return simulate(result, motors, controller, sample_rate_hz)


def powered_shares(source: Fit | Estimate) -> dict[str, float]:
    """Return per joint the share of the both-legs moment one actuator supplies: share x assist. [-]

    A fit's powered joints at its settings; an estimate's every joint, at its own rating.
    """
    if isinstance(source, Fit):
        assist = source.settings.assist_fraction
        return {j: source.profile.rating(j, assist).actuator_share for j in source.profile.powered}
    return {j: source.request.rating.actuator_share for j in JOINTS}
