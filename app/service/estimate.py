"""The one code path from a validated request to a contract response.

Every front end calls in here and none computes anything itself: the CLI calls :func:`run`
and :func:`export_text`; the API has its single estimates computed together by its
coalescer and calls :func:`finish` on each, :func:`run_many` for a batch and
:func:`run_recorded` for an upload; the pages call :func:`page` and :func:`page_recorded`.
:mod:`app.service.response` writes the response; the helpers here read an upload's
recording and forces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from app.contract.device import DeviceIn
from app.contract.estimate import (
    EstimateRequest,
    EstimateResponse,
    Patient,
    PostureIn,
    ProfileOut,
    SegmentsOut,
)
from app.service.response import Document, respond, segments_document
from estimator.body.anthropometry import table_body
from estimator.device import Device, DevicePart
from estimator.errors import InputError
from estimator.estimate.cautions import no_patient_can_follow
from estimator.estimate.closed_form import Governing
from estimator.estimate.compute import Estimate, cross_check, estimate, estimate_many
from estimator.estimate.inputs import Angles, EstimateInput, FootValues, SegmentValues
from estimator.estimate.profile import PostureGeometry, Profile, posture_geometry, profile
from estimator.estimate.rating import Rating
from estimator.export.formats import export
from estimator.joints import JOINTS
from estimator.mechanics.engine import CrossCheck
from estimator.mechanics.forces import FloorWrench, read_forces
from estimator.recorded.analysis import RecordedEstimate, estimate_recorded
from estimator.recorded.recording import Recording, read_csv, read_mot


def _angles(posture: PostureIn) -> Angles:
    return Angles(
        ankle_dorsiflexion_deg=posture.ankle_dorsiflexion_deg,
        knee_flexion_deg=posture.knee_flexion_deg,
        hip_flexion_deg=posture.hip_flexion_deg,
    )


def device_of(device: DeviceIn | None) -> Device | None:
    """Return the estimator's device for a validated contract device (None for none).

    Raises
    ------
    estimator.errors.InputError
        For a device that cannot be (``replaces`` on an exoskeleton, a prosthesis on both
        legs, ...), naming the contract field.
    """
    if device is None:
        return None
    return Device(
        kind=device.kind,
        legs=device.legs,
        parts=tuple(
            DevicePart(p.segment, p.mass_kg, p.com_from_joint_m, p.inertia_kg_m2) for p in device.parts
        ),
        replaces=tuple(device.replaces),
        residual_length_fraction=device.residual_length_fraction,
        name=device.name,
    )


def to_domain(req: EstimateRequest) -> EstimateInput:
    """Return the estimator's request for a validated contract request.

    Raises
    ------
    estimator.errors.InputError
        For a device that cannot be (:func:`device_of`).
    """
    segs = req.segments
    overrides: dict[str, SegmentValues] = {}
    if segs.shank is not None:
        s = segs.shank
        overrides["shank"] = SegmentValues(s.mass_kg, s.length_m, s.com_from_knee_m, s.inertia_kg_m2)
    if segs.thigh is not None:
        t = segs.thigh
        overrides["thigh"] = SegmentValues(t.mass_kg, t.length_m, t.com_from_hip_m, t.inertia_kg_m2)
    if segs.hat is not None:
        h = segs.hat
        overrides["hat"] = SegmentValues(h.mass_kg, h.length_m, h.com_from_hip_m, h.inertia_kg_m2)
    f = segs.foot
    foot = None if f is None else FootValues(f.mass_kg, f.length_m, f.ankle_height_m, f.heel_m, f.toe_m)
    m, r = req.motion, req.rating
    return EstimateInput(
        body_mass_kg=req.patient.body_mass_kg,
        height_m=req.patient.height_m,
        sex=req.patient.sex,
        anthropometry=req.patient.anthropometry,
        segments=overrides,
        foot=foot,
        trajectory=m.trajectory,
        seated=_angles(m.seated),
        seat_off_hip_flexion_deg=m.seat_off_hip_flexion_deg,
        standing=_angles(m.standing),
        seat_height_m=m.seat_height_m,
        phase1_duration_s=m.phase1_duration_s,
        phase2_duration_s=m.phase2_duration_s,
        rating=Rating(
            safety_factor=r.safety_factor,
            leg_share=r.leg_share,
            assist_fraction=r.assist_fraction,
            gear_ratio=r.gear_ratio,
            gear_efficiency=r.gear_efficiency,
        ),
        device=device_of(req.device),
    )


@dataclass(frozen=True)
class Processing:
    """How an uploaded recording is processed: the upload's options, as the API names them.

    ``start_time_s`` and ``end_time_s`` bound the part analysed on the file's own time
    (None: the file's own ends); :func:`estimator.recorded.analysis.estimate_recorded` says the rest.
    """

    seat_off_time_s: float | None
    cutoff_hz: float
    chair: bool
    forces: FloorWrench | None
    start_time_s: float | None
    end_time_s: float | None


def _estimate_recorded(req: EstimateRequest, recording: Recording, how: Processing) -> RecordedEstimate:
    return estimate_recorded(
        to_domain(req),
        recording,
        how.seat_off_time_s,
        how.cutoff_hz,
        how.chair,
        how.forces,
        how.start_time_s,
        how.end_time_s,
    )


def page_recorded(
    req: EstimateRequest, recording: Recording, how: Processing
) -> tuple[PageResult, EstimateResponse]:
    """Return the result page's content for a recorded rise, and the modelled rise beside it.

    The modelled rise is the same patient and device through the model's postures with the
    recording's phase durations, for the angle chart.
    """
    full = req.model_copy(update={"include_profile": True, "include_simpler_models": True})
    result = _estimate_recorded(full, recording, how)
    sc = result.scenario
    recorded = PageResult(
        response=finish(full, result),
        profile=profile(result),
        postures=posture_geometry(result),
        governing={},  # no closed form for a recording
    )
    motion = full.motion.model_copy(
        update={
            "phase1_duration_s": sc.phase1_duration_s or full.motion.phase1_duration_s,
            "phase2_duration_s": sc.phase2_duration_s,
        }
    )
    modelled = run(full.model_copy(update={"motion": motion, "cross_check": False}))
    return recorded, modelled


def recording_from_upload(name: str, text: str, sex: str = "male", side: str = "mean") -> Recording:
    """Return the recording in an uploaded CSV or OpenSim motion/storage file (by name, or its header).

    ``sex`` places the trunk's segments of an OpenSim full-body motion, read right and left
    averaged or on one ``side`` ("r", "l").

    Raises
    ------
    estimator.errors.InputError
        For a file the reader refuses, naming its line and column.
    """
    is_opensim = name.lower().endswith((".mot", ".sto")) or "endheader" in text[:4000].lower()
    return read_mot(text, sex, side) if is_opensim else read_csv(text)


def forces_from_upload(
    text: str | None, ankle_x_m: float | None, ankle_z_m: float | None, x_backward: bool = False
) -> FloorWrench | None:
    """Return the floor wrench of an uploaded forces file about the given ankle; None without one.

    Raises
    ------
    estimator.errors.InputError
        Naming ``ankle_x_m`` or ``ankle_z_m`` when the ankle is missing or not finite with a
        forces file, ``forces`` when the ankle comes without one, and the forces part's
        column for a file the reader refuses.
    """
    ankle = {"ankle_x_m": ankle_x_m, "ankle_z_m": ankle_z_m}
    if text is None:
        given = [name for name, value in ankle.items() if value is not None]
        if given:
            raise InputError(
                "forces",
                f"{' and '.join(given)} place the ankle in a forces file: upload it as the forces part",
            )
        return None
    position = []
    for name, value in ankle.items():
        if value is None:
            raise InputError(
                name,
                "the ankle joint centre's position in the forces file's frame is needed with force plates",
            )
        if not math.isfinite(value):
            raise InputError(name, "must be a finite number")
        position.append(value)
    return read_forces(text, position[0], position[1], x_backward)


def run_recorded(req: EstimateRequest, recording: Recording, how: Processing) -> EstimateResponse:
    """Return the contract response for ``req``'s patient over a recorded motion.

    Raises
    ------
    estimator.errors.InputError
        For an impossible patient or a recording the processing cannot carry.
    """
    return finish(req, _estimate_recorded(req, recording, how))


def run_many(requests: list[EstimateRequest]) -> list[EstimateResponse | InputError]:
    """Return each request's response, or why there is none, in order (patients of a kind together).

    Raises
    ------
    estimator.mechanics.engine.EngineUnavailableError
        When any request asks for a cross-check on a server without Pinocchio.
    """
    inputs: list[EstimateInput | InputError] = []
    for r in requests:
        try:
            inputs.append(to_domain(r))
        except InputError as exc:  # a device that cannot be: this request alone is refused
            inputs.append(exc)
    results = iter(estimate_many([i for i in inputs if not isinstance(i, InputError)]))
    answers: list[EstimateResponse | InputError] = []
    for req, given in zip(requests, inputs, strict=True):
        result = given if isinstance(given, InputError) else next(results)
        answers.append(result if isinstance(result, InputError) else finish(req, result))
    return answers


def segments_of(patient: Patient) -> SegmentsOut:
    """Return the table segments the model assumes for ``patient``."""
    return SegmentsOut.model_validate(table_segments(patient))


def table_segments(patient: Patient) -> Document:
    """Return :func:`segments_of` as the contract's plain document."""
    return segments_document(
        table_body(patient.anthropometry, patient.body_mass_kg, patient.height_m, patient.sex)
    )


def run(req: EstimateRequest) -> EstimateResponse:
    """Return the contract response for a validated request.

    Raises
    ------
    estimator.errors.InputError
        For physically impossible input.
    estimator.mechanics.engine.EngineUnavailableError
        For a cross-check on a server without Pinocchio.
    """
    return finish(req, estimate(to_domain(req)))


def profile_of(response: EstimateResponse) -> ProfileOut:
    """Return the response's profile, which its request asked for.

    Raises
    ------
    RuntimeError
        If the request did not ask for it (a bug in the caller).
    """
    if response.profile is None:
        raise RuntimeError("the response has no profile: ask for include_profile")
    return response.profile


def finish(req: EstimateRequest, result: Estimate) -> EstimateResponse:
    """Return the contract response for ``req`` from its estimate (cross-checked if asked).

    Raises
    ------
    estimator.mechanics.engine.EngineUnavailableError
        For a cross-check on a server without Pinocchio.
    """
    return respond(req, result, _check(req, result))


def _check(req: EstimateRequest, result: Estimate) -> CrossCheck | None:
    """Return the engine's cross-check of ``result`` when ``req`` asks for one."""
    return cross_check(result) if req.cross_check else None


def export_text(req: EstimateRequest, fmt: str) -> str:
    """Return the request's model or motion as ``fmt`` ("urdf", "osim" or "mot")."""
    return export(estimate(to_domain(req)), fmt)


@dataclass(frozen=True)
class PageResult:
    """Everything the result page shows: the API's response and what the pictures need.

    Attributes
    ----------
    response : EstimateResponse
        Exactly what ``POST /api/v1/estimate`` answers, simpler models included.
    profile : estimator.estimate.compute.Profile
        The sampled rise as arrays, for the pictures.
    postures : dict of str to PostureGeometry
        Seated, seat-off and standing at the patient's proportions.
    governing : dict of str to Governing
        Per joint, the line of the closed-form law that sets this patient's peak.
    """

    response: EstimateResponse
    profile: Profile
    postures: dict[str, PostureGeometry]
    governing: dict[str, Governing]
    #: No patient can follow the motion (its caution says why): the ratings are not to be read.
    cannot_follow: bool = False


def page(req: EstimateRequest) -> PageResult:
    """Return the result page's content for a validated request.

    The pictures read the sampled rise as arrays (``profile``); the page shows the simpler
    models beside the three-link ankle.
    """
    full = req.model_copy(update={"include_simpler_models": True})
    result = estimate(to_domain(full))
    law, r = result.closed_form.law, result.request
    return PageResult(
        response=finish(full, result),
        profile=profile(result),
        postures=posture_geometry(result),
        governing={
            j: law.governing(j, r.body_mass_kg, r.height_m, r.phase1_duration_s, r.phase2_duration_s)
            for j in JOINTS
        },
        cannot_follow=no_patient_can_follow(result.balance),
    )
