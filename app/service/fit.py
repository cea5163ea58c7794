"""The fit of a stored device profile to one patient, from contract to domain and back, once.

The API (``POST /api/v1/devices/{id}/fit``, JSON or the setpoints CSV), the fit page, its
settings sheet and the calculator's summary all come through here:

- :func:`stored` reads the profile at its current version, or at the version asked for,
  refusing an unknown id (404 on ``id``), an unknown version (404 on ``version``) and a
  retired profile (409 on ``id``);
- :func:`run` puts the profile's device on the request's patient and fits it
  (:func:`estimator.fit.fit`), answering the contract's :class:`FitResponse` beside the
  domain's :class:`~estimator.fit.Fit` (which the setpoints and the pages read);
- :func:`estimate_request` is the estimate that fit contains, as a request of
  ``POST /api/v1/estimate``: the answer's ``estimate`` is built from it by the estimate's
  own service code (:func:`app.service.estimate.finish`), so the two agree.

Nothing about the patient is stored: the profile is read, never written.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

from sqlalchemy.exc import SQLAlchemyError

from app.contract.estimate import EstimateRequest, RatingIn
from app.contract.fit import Covered, FitRequest, FitResponse
from app.contract.problems import FieldProblem, Problem, ProblemError, http_problem
from app.contract.profiles import DeviceProfileOut, DeviceProfileVersionOut
from app.contract.sizing import DutyCycleIn, SpeedPointOut
from app.i18n import gettext
from app.service import fit_words, profiles
from app.service.estimate import device_of, finish, to_domain
from app.service.files import rows_csv
from app.service.sizing import speed_point, to_motor
from app.store import Store
from estimator.errors import InputError
from estimator.estimate.rating import Rating
from estimator.fit import DeviceProfile, Fit, JointActuators, fit, setpoints
from estimator.fit.fitting import rated_as
from estimator.sizing.duty import DutyCycle, cycle

#: A profile as one version has it: the current one, or one asked for.
Stands = DeviceProfileOut | DeviceProfileVersionOut
#: The limits of the fastest pace, in the contract's order (``device`` is the longest of them).
PACE_LIMITS: Final = ("torque", "speed", "power", "torque_speed", "balance")
#: What the setpoints CSV is saved as.
SETPOINTS_FILENAME: Final = "sts-torque-setpoints.csv"


@dataclass(frozen=True)
class FitAnswer:
    """A fit as every front end needs it: the contract's answer and the domain's fit behind it."""

    #: What the API answers.
    response: FitResponse
    #: The domain's fit: the setpoints are sampled from it.
    fit: Fit
    #: The profile at the version fitted.
    profile: Stands
    #: The fit asked for.
    request: FitRequest


def stored(store: Store, profile_id: str, version: int | None = None) -> Stands:
    """Return profile ``profile_id`` at ``version`` (None: its current one), if it may be fitted.

    Raises
    ------
    ProblemError
        404 naming ``id`` for no such profile, ``version`` for no such version of it; 409
        naming ``id`` for a retired profile.
    """
    current = profiles.read(store, profile_id)
    if current.retired:
        words = gettext(fit_words.RETIRED).format(id=profile_id)
        problem = http_problem(409, words)
        problem.errors = [FieldProblem(field="id", message=words)]
        raise ProblemError(problem)
    if version is None or version == current.version:
        return current
    return profiles.version(store, profile_id, version)


def domain_profile(profile: Stands) -> DeviceProfile:
    """Return the domain's profile of a stored one: its device, actuators and safety factor."""
    device = device_of(profile.device)
    if device is None:  # the contract requires a device; a profile without one is a bug
        raise RuntimeError(f"profile {profile.id} holds no device")
    actuators = {
        joint: JointActuators(to_motor(given.motor), given.actuators)
        for joint, given in profile.actuators.items()
    }
    return DeviceProfile(device, actuators, profile.safety_factor)


def duty_of(duty: DutyCycleIn) -> DutyCycle:
    """Return the domain's duty cycle of the contract's."""
    return DutyCycle(duty.rises_per_hour, duty.standing_dwell_s, duty.include_sit_down)


def patient_request(req: FitRequest) -> EstimateRequest:
    """Return the patient of ``req`` alone, as an estimate request (no device, default rating)."""
    return EstimateRequest(patient=req.patient, segments=req.segments, motion=req.motion)


def run(profile: Stands, req: FitRequest) -> FitAnswer:
    """Return ``profile`` fitted to ``req``'s patient.

    Raises
    ------
    estimator.errors.InputError
        For an impossible patient, a duty cycle with no time to sit, or a device this patient
        cannot wear; a closed loop too long for the rate names ``control_rate_hz``.
    estimator.mechanics.engine.EngineUnavailableError
        For ``closed_loop`` on a server without Pinocchio.
    """
    domain = domain_profile(profile)
    try:
        result = fit(
            domain,
            to_domain(patient_request(req)),
            duty_of(req.duty_cycle),
            req.assist_fraction,
            closed_loop=req.closed_loop,
            sample_rate_hz=req.control_rate_hz,
        )
    except InputError as exc:
        if exc.field == "sample_rate_hz":  # the simulation's name for the rate the request gives
            raise InputError(fit_words.CONTROL_RATE, exc.message) from None
        raise
    estimate = finish(estimate_request(profile, req, result), result.estimate)
    response = FitResponse.model_validate(_document(profile, result, estimate))
    return FitAnswer(response=response, fit=result, profile=profile, request=req)


#: One actuator's figures at a joint, joint side with the safety factor: the joint, its peak
#: torque and its continuous torque (RMS over the duty cycle) [N*m], its top speed [deg/s] and
#: its peak power [W]; with the actuator's own rating (share, gearbox).
ActuatorFigures = tuple[tuple[str, float, float, float, float], Rating]


def actuator_figures(answer: FitAnswer) -> list[ActuatorFigures]:
    """Return per powered joint one actuator's figures at the pace and assist asked for, and its rating.

    Rated through that joint's own actuator (:meth:`estimator.fit.DeviceProfile.rating`), as its
    checks are; the continuous torque is the RMS over the duty cycle asked for, as the motor
    check's is (:func:`estimator.sizing.duty.cycle`, the rotor's inertia left to the checks).
    """
    result, duty = answer.fit, duty_of(answer.request.duty_cycle)
    rows: list[ActuatorFigures] = []
    for joint in result.joints:
        rating = result.profile.rating(joint, answer.request.assist_fraction)
        rated = rated_as(result.asked, rating)
        rise, continuous = rated.ratings[joint], cycle(rated, duty).rated_cycle_rms_torque_nm[joint]
        speed = result.asked.joints[joint].peak_speed_deg_s
        rows.append(((joint, rise.rated_peak_torque_nm, continuous, speed, rise.rated_peak_power_w), rating))
    return rows


def speed_points(answer: FitAnswer) -> dict[str, SpeedPointOut | None]:
    """Return per powered joint where its torque-speed check is found, as the motor check names it."""
    return {joint: speed_point(j.at_speed) for joint, j in answer.fit.joints.items()}


def fitted(store: Store, profile_id: str, req: FitRequest, version: int | None = None) -> FitAnswer:
    """Return stored profile ``profile_id`` (at ``version``, None: current) fitted to ``req``'s patient.

    Raises
    ------
    ProblemError
        As :func:`stored`.
    estimator.errors.InputError
        As :func:`run`.
    """
    return run(stored(store, profile_id, version), req)


@dataclass(frozen=True)
class FitPage:
    """What a fit page shows: the profile, and the fit once asked for, or why there is none."""

    #: The profile at the version asked for; None when there is no such profile to fit.
    profile: Stands | None
    #: Why there is no profile to fit (404, 409); None when there is one.
    problem: Problem | None = None
    #: The fit, when the form asked for one and the patient could be fitted.
    answer: FitAnswer | None = None
    #: Why the patient could not be fitted, naming the request's field.
    refused: InputError | None = None


def page(store: Store, profile_id: str, version: int | None, req: FitRequest | None) -> FitPage:
    """Return what the fit page of ``profile_id`` shows: the profile, and ``req``'s fit if given.

    Nothing is raised for what a technician can put right: a profile that cannot be fitted
    is the page's ``problem``, a patient that cannot be fitted its ``refused``.
    """
    try:
        profile = stored(store, profile_id, version)
    except ProblemError as exc:
        return FitPage(profile=None, problem=exc.problem)
    if req is None:
        return FitPage(profile=profile)
    try:
        return FitPage(profile=profile, answer=run(profile, req))
    except InputError as exc:
        return FitPage(profile=profile, refused=exc)


def estimate_request(profile: Stands, req: FitRequest, result: Fit) -> EstimateRequest:
    """Return the estimate a fit holds, as ``POST /api/v1/estimate`` takes it.

    The patient, segments and motion of ``req`` at the settings' phase 2, wearing the
    profile's device, rated per leg worn at the settings' assist with the profile's safety
    factor and no gear (docs/design/fit.md, The settings).
    """
    rating = result.profile.estimate_rating(result.settings.assist_fraction)
    motion = req.motion.model_copy(update={"phase2_duration_s": result.settings.phase2_duration_s})
    return EstimateRequest(
        patient=req.patient,
        segments=req.segments,
        motion=motion,
        device=profile.device,
        rating=RatingIn(
            safety_factor=rating.safety_factor,
            leg_share=rating.leg_share,
            assist_fraction=rating.assist_fraction,
        ),
    )


def _covered(heaviest_kg: float | None) -> tuple[float | None, Covered]:
    """Return the heaviest patient as the contract gives it: a mass, or null and why."""
    if heaviest_kg is None:
        return None, "none"
    if math.isinf(heaviest_kg):
        return None, "all"
    return heaviest_kg, "up_to"


def _document(profile: Stands, result: Fit, estimate: Any) -> dict[str, Any]:
    """Return the contract's answer of ``result`` as plain data, before validation."""
    heaviest, covered = _covered(result.heaviest_patient_kg)
    settings = result.settings
    sim = result.closed_loop
    return {
        "device": {"id": profile.id, "version": profile.version, "name": profile.name},
        "verdict": "fits" if result.fits else "does_not_fit",
        "joints": {
            name: {
                "passes": j.passes,
                "limiting": j.limiting,
                "margin": j.margin,
                "checks": {key: vars(check) for key, check in j.checks.items()},
                "actuators": j.actuators,
                "leg_share": j.leg_share,
                "rated_peak_torque_nm": j.rated_peak_torque_nm,
                "capacity_nm": j.capacity_nm,
            }
            for name, j in result.joints.items()
        },
        "fastest_phase2_duration_s": vars(result.fastest_phase2_duration_s),
        "max_assist_fraction": result.max_assist_fraction,
        "heaviest_patient_kg": heaviest,
        "heaviest_patient_covered": covered,
        "settings": {
            "phase1_duration_s": settings.phase1_duration_s,
            "phase2_duration_s": settings.phase2_duration_s,
            "assist_fraction": settings.assist_fraction,
            "joint_torque_limit_nm": dict(settings.joint_torque_limit_nm),
            "passes": settings.passes,
        },
        "estimate": estimate,
        "closed_loop": None
        if sim is None
        else {"outcome": "stands" if sim.stands else "fails", "reasons": [vars(r) for r in sim.reasons]},
    }


def pace_limited_by(response: FitResponse) -> list[str]:
    """Return the limits that set the device's fastest phase 2 (the longest of them), in order."""
    fastest = response.fastest_phase2_duration_s
    if fastest.device is None:
        return [name for name in PACE_LIMITS if getattr(fastest, name) is None]
    return [name for name in PACE_LIMITS if getattr(fastest, name) == fastest.device]


def setpoints_csv(answer: FitAnswer, control_rate_hz: float) -> str:
    """Return the planned rise at the settings as the controller's setpoints, CSV.

    Columns ``time_s``, ``phase``, then per powered joint ``<joint>_angle_deg``,
    ``<joint>_speed_deg_s`` and ``<joint>_feedforward_nm`` (one actuator, joint side); one
    row every 1 / rate from sitting to standing, the last at standing
    (:func:`estimator.fit.setpoints`).
    """
    plan = setpoints(answer.fit, control_rate_hz)
    header = ["time_s", "phase"]
    columns: list[list[Any]] = [plan.time_s.tolist(), [int(p) for p in plan.phase]]
    for joint in plan.angle_deg:
        header += [f"{joint}_angle_deg", f"{joint}_speed_deg_s", f"{joint}_feedforward_nm"]
        columns += [
            plan.angle_deg[joint].tolist(),
            plan.speed_deg_s[joint].tolist(),
            plan.feedforward_nm[joint].tolist(),
        ]
    return rows_csv(header, zip(*columns, strict=True))


def live_choices(store: Store) -> list[tuple[str, str]]:
    """Return the live profiles as (id, name), by name; none when the store does not answer.

    The calculator offers them; it must still calculate while the database is away.
    """
    try:
        return [(record.id, record.current.name) for record in store.profiles()]
    except SQLAlchemyError:
        return []


def summary(store: Store, profile_id: str, patient: EstimateRequest) -> FitAnswer | str:
    """Return the calculator's patient fitted to stored profile ``profile_id``, or why not in words.

    The patient's segments, motion and assist are the calculator's; the duty cycle is the
    fit's default. The patient's own ad-hoc device, if any, is left out: the fit puts the
    profile's device on.
    """
    req = FitRequest(
        patient=patient.patient,
        segments=patient.segments,
        motion=patient.motion,
        assist_fraction=patient.rating.assist_fraction,
    )
    try:
        return fitted(store, profile_id, req)
    except ProblemError as exc:
        return gettext(fit_words.CHOICE_GONE).format(detail=exc.problem.detail)
    except InputError as exc:
        return gettext(fit_words.CHOICE_GONE).format(detail=exc.message)
