"""The fit of a stored device profile to one patient (``POST /api/v1/devices/{id}/fit``).

The device and its actuators come from the stored profile (its current version, or
``?version=n``), never from the request. The answer is the contract's FitResponse, or with
``Accept: text/csv`` the planned rise at the settings as the controller's setpoints. A fit
takes some tens of milliseconds of a core (a patient never seen), so it runs in a worker
thread, one at a time per worker (:func:`app.heavy.in_thread`: the interpreter's lock runs it
anyway); with ``closed_loop`` it also simulates the rise (half a second), so it runs as a
simulation does: in a heavy-work turn, in the thread pool, not holding the fits' one thread.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query, Request, Response
from fastapi.concurrency import run_in_threadpool

from app.api.responses import BUSY_RESPONSE, answer_type, csv_download, json_or_csv, problem
from app.api.routes.devices import NOT_FOUND, ProfileId, StoreDep
from app.contract.fit import FitRequest, FitResponse
from app.heavy import in_thread, turn
from app.service import fit

router = APIRouter(tags=["devices"])

Version = Annotated[
    int | None,
    Query(ge=1, le=2**31 - 1, description="Fit this version of the profile; omitted: the current one."),
]


@router.post(
    "/devices/{profile_id}/fit",
    response_model=FitResponse,
    summary="Fit a stored device to a patient: verdict, limits and the settings to program",
    responses={
        **json_or_csv(
            "The fit (JSON), or with `Accept: text/csv` the planned rise at the settings as the "
            "controller's setpoints every 1 / control_rate_hz: time_s, phase and per powered joint "
            "<joint>_angle_deg, <joint>_speed_deg_s and <joint>_feedforward_nm (one actuator, joint "
            "side), numbers to 6 decimals, as a download.",
            "closed_loop asked for on a server without the Pinocchio engine.",
        ),
        404: NOT_FOUND,
        409: problem("The profile is retired: it is no longer fitted to patients."),
        503: BUSY_RESPONSE,
    },
)
async def fit_profile(
    profile_id: ProfileId, body: FitRequest, request: Request, store: StoreDep, version: Version = None
) -> FitResponse | Response:
    """Return the stored profile fitted to the patient, or its setpoints as CSV when asked for."""
    kind = answer_type(request)
    if body.closed_loop:  # a simulation's work: a heavy turn, not the lock-bound fits' thread
        async with turn(request):
            answer = await run_in_threadpool(fit.fitted, store, profile_id, body, version)
    else:
        answer = await in_thread(request, fit.fitted, store, profile_id, body, version)
    if kind == "text/csv":
        text = await in_thread(request, fit.setpoints_csv, answer, body.control_rate_hz)
        return csv_download(text, fit.SETPOINTS_FILENAME)
    return answer.response
