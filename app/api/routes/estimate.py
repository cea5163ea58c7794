"""Estimates: one patient, many patients at once, and a patient's own recorded rise."""

from __future__ import annotations

from contextlib import nullcontext
from typing import Annotated, Literal

from fastapi import APIRouter, Depends, File, Form, HTTPException, Request, Response, UploadFile
from fastapi.concurrency import run_in_threadpool

from app.api.coalescer import Coalescer
from app.api.responses import BUSY_RESPONSE, answer_type, csv_download, heavy, json_or_csv, json_text
from app.api.uploads import json_part, text_file
from app.contract.estimate import BatchItem, BatchRequest, BatchResponse, EstimateRequest, EstimateResponse
from app.contract.problems import Problem, ProblemError, from_input_error, validated
from app.heavy import LARGE_BATCH, turn
from app.i18n import gettext
from app.service.estimate import (
    Processing,
    finish,
    forces_from_upload,
    recording_from_upload,
    run_many,
    run_recorded,
    to_domain,
)
from app.service.files import peaks_csv, profile_csv
from app.service.response import profile_out
from app.settings import Settings, app_settings
from estimator.errors import InputError
from estimator.recorded.smoothing import DEFAULT_CUTOFF_HZ

router = APIRouter(tags=["estimate"])


@router.post(
    "/estimate",
    response_model=EstimateResponse,
    summary="One patient's joint torques and motor ratings",
    responses=json_or_csv(
        "The estimate (JSON), or with `Accept: text/csv` the sampled rise as CSV, numbers to 6 decimals.",
        "cross_check asked for on a server without the Pinocchio engine.",
    ),
)
async def estimate(body: EstimateRequest, request: Request) -> EstimateResponse | Response:
    """Return the EstimateResponse of the contract, or the profile CSV when asked for."""
    kind = answer_type(request)
    coalescer: Coalescer = request.app.state.coalescer
    result = await coalescer.estimate(to_domain(body))
    if kind == "text/csv":  # the sampled rise alone: the CSV holds nothing else
        return csv_download(profile_csv(profile_out(result)), "sts-torque-profile.csv")
    return finish(body, result)


@router.post(
    "/estimate/batch",
    response_model=BatchResponse,
    summary="Many patients in one call, vectorised",
    responses={
        **json_or_csv(
            "One item per request (JSON), or with `Accept: text/csv` one row per request: each joint's "
            "needs and ratings, numbers to 6 decimals, and a refused request's problem.",
            "An item asks for cross_check on a server without Pinocchio.",
        ),
        503: BUSY_RESPONSE,
    },
)
async def estimate_batch(
    body: BatchRequest, request: Request, settings: Annotated[Settings, Depends(app_settings)]
) -> BatchResponse | Response:
    """Return one item per request in order, or their peaks as CSV; a bad patient sinks no other.

    A batch of more than 100 requests first waits for its turn among the server's heavy
    work; every batch is computed in the thread pool, off the event loop.
    """
    kind = answer_type(request)
    if len(body.requests) > settings.max_batch:
        raise HTTPException(
            status_code=413,
            detail=gettext("A batch holds at most {n} requests; split it.").format(n=settings.max_batch),
        )
    async with turn(request) if len(body.requests) > LARGE_BATCH else nullcontext():
        batch = await run_in_threadpool(_batch, body)
    if kind == "text/csv":
        return csv_download(peaks_csv(batch), "sts-torque-peaks.csv")
    return batch


def _batch(body: BatchRequest) -> BatchResponse:
    """Return one item per request in order: its estimate, or the problem with it alone."""
    items: dict[int, BatchItem] = {}
    valid: list[tuple[int, EstimateRequest]] = []
    for i, raw in enumerate(body.requests):
        try:
            valid.append((i, validated(EstimateRequest, raw, whole="the request")))
        except ProblemError as exc:
            items[i] = _refused(exc.problem)
    answers = run_many([req for _, req in valid])
    for (i, _), answer in zip(valid, answers, strict=True):
        items[i] = (
            _refused(from_input_error(answer))
            if isinstance(answer, InputError)
            else BatchItem(ok=True, result=answer, problem=None)
        )
    return BatchResponse(results=[items[i] for i in range(len(body.requests))])


def _refused(refusal: Problem) -> BatchItem:
    return BatchItem(ok=False, result=None, problem=refusal)


#: The parts of a recorded estimate's form, as the OpenAPI document describes them.
RequestPart = Annotated[
    str,
    Form(
        description="EstimateRequest as JSON text; its motion is ignored.",
        json_schema_extra=json_text(EstimateRequest),
    ),
]
RecordingPart = Annotated[
    UploadFile,
    File(
        description="CSV with time_s and ankle_dorsiflexion_deg, knee_flexion_deg, hip_flexion_deg "
        "(or shank_tilt_deg, thigh_tilt_deg, hat_tilt_deg), or an OpenSim .mot/.sto: an IK "
        "result of the full-body model (pelvis_tilt, hip_flexion_r/_l, knee_angle_r/_l, "
        "lumbar_extension; arm_flex and elbow_flex where present) or our coordinate names."
    ),
]
SeatOffPart = Annotated[
    float | None, Form(description="Seat-off on the file's own time axis [s]; else detected.")
]
ChairPart = Annotated[
    bool, Form(description="false for a rise without a chair (a squat): all of it is phase 2.")
]
StartPart = Annotated[
    float | None,
    Form(
        description="Where the part to analyse starts, on the file's own time [s]; else the file's "
        "start. The whole file is filtered: record half a second or more before and after the rise."
    ),
]
EndPart = Annotated[
    float | None,
    Form(description="Where the part to analyse ends, on the file's own time [s]; else the file's end."),
]
SidePart = Annotated[
    Literal["mean", "r", "l"], Form(description="OpenSim motions: right and left averaged, or one side.")
]
CutoffPart = Annotated[float, Form(description="Low-pass cut-off [Hz]; 0 or less: no filter.", le=50.0)]
ForcesPart = Annotated[
    UploadFile | None,
    File(
        description="Optional force plates: an OpenSim external-loads .mot (per plate <p>_vx, _vy, "
        "_px, _py and the free moment; one or more plates, added) or a CSV with time_s, grf_x_n, "
        "grf_z_n, cop_x_m. With them phase 2's moments are bottom-up from the measured floor "
        "force; recording.top_down and recording.residual hold the kinematics-only peaks and the "
        "measured minus implied floor wrench."
    ),
]
AnkleXPart = Annotated[
    float | None,
    Form(description="With forces: the ankle joint centre's forward position in the forces' frame [m]."),
]
AnkleZPart = Annotated[
    float | None,
    Form(description="With forces: the ankle joint centre's height in the forces' frame (OpenSim y) [m]."),
]
BackwardPart = Annotated[
    bool, Form(description="true when the forces' x points backward (the patient faces -x).")
]


@router.post(
    "/estimate/recorded",
    summary="Moments and ratings for a patient's own recorded rise",
    **heavy(),
)
def estimate_recorded_route(
    request: RequestPart,
    file: RecordingPart,
    limits: Annotated[Settings, Depends(app_settings)],
    seat_off_time_s: SeatOffPart = None,
    chair: ChairPart = True,
    start_time_s: StartPart = None,
    end_time_s: EndPart = None,
    side: SidePart = "mean",
    cutoff_hz: CutoffPart = DEFAULT_CUTOFF_HZ,
    forces: ForcesPart = None,
    ankle_x_m: AnkleXPart = None,
    ankle_z_m: AnkleZPart = None,
    forces_x_backward: BackwardPart = False,
) -> EstimateResponse:
    """Return the EstimateResponse for the recorded motion; bad files are refused with line numbers."""
    body = json_part(EstimateRequest, request, "request")
    text = text_file(file, limits.max_upload_bytes)
    plates = None if forces is None else text_file(forces, limits.max_upload_bytes, "forces")
    wrench = forces_from_upload(plates, ankle_x_m, ankle_z_m, forces_x_backward)
    recording = recording_from_upload(file.filename or "", text, body.patient.sex, side)
    how = Processing(seat_off_time_s, cutoff_hz, chair, wrench, start_time_s, end_time_s)
    return run_recorded(body, recording, how)
