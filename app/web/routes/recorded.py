"""The technician's upload of a recorded rise: moments and ratings for the motion as measured.

GET shows the form for the patient the calculator's query names (or, opened directly, with
the patient's own fields); POST (multipart) reads
the file in memory, never storing it, and shows the same results as the calculator with
the recorded angles drawn over the modelled ones.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Final

from fastapi import APIRouter, Request, Response
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import HTMLResponse

from app.contract import refusals
from app.contract.estimate import EstimateRequest, ProfileOut
from app.contract.joints import ANGLE
from app.heavy import turn
from app.i18n import N_, _
from app.middleware import BodyTooLargeError
from app.service.estimate import (
    Processing,
    forces_from_upload,
    page_recorded,
    profile_of,
    recording_from_upload,
)
from app.settings import Settings
from app.web import charts, forms, patient, words
from app.web.routes.calculator import result_context
from app.web.templating import page_context, render
from estimator.errors import InputError
from estimator.joints import JOINTS
from estimator.recorded.smoothing import DEFAULT_CUTOFF_HZ

router = APIRouter(include_in_schema=False)
#: The page's own numbers as first shown, each with how messages name it.
NUMBERS: Final = {
    "seat_off": ("", N_("the seat-off time")),
    "cutoff": (f"{DEFAULT_CUTOFF_HZ:g}", N_("the cut-off frequency")),
    "start": ("", N_("the time to analyse from")),
    "end": ("", N_("the time to analyse to")),
    "ankle_x": ("", N_("the ankle's forward position")),
    "ankle_z": ("", N_("the ankle's height")),
}
#: The page's tick boxes: no chair, and forces whose x points backward.
BOXES: Final = ("no_chair", "x_backward")
#: The page's name of each estimator field an error can name.
PAGE_FIELDS: Final = {
    "seat_off_time_s": "seat_off",
    "cutoff_hz": "cutoff",
    "start_time_s": "start",
    "end_time_s": "end",
    "ankle_x_m": "ankle_x",
    "ankle_z_m": "ankle_z",
}


async def _text(upload: object, part: str, errors: dict[str, str], limit: int) -> tuple[str | None, str]:
    """Return an uploaded part's text and name, or (None, "") with the error, if it is not text."""
    if upload is None or isinstance(upload, str) or not getattr(upload, "filename", ""):
        return None, ""
    raw = await upload.read(limit + 1)  # type: ignore[attr-defined]
    if len(raw) > limit:
        errors[part] = _("The file is larger than {size} MB.").format(size=f"{limit / 1e6:g}")
        return None, ""
    try:
        return raw.decode("utf-8-sig"), str(getattr(upload, "filename", ""))
    except UnicodeDecodeError:
        errors[part] = _("The file must be UTF-8 text (CSV or OpenSim .mot/.sto).")
        return None, ""


@dataclass
class RecordedForm:
    """The upload form: its numbers and boxes as typed, the files' text, and what was refused."""

    values: dict[str, str] = field(default_factory=lambda: {k: v for k, (v, _noun) in NUMBERS.items()})
    errors: dict[str, str] = field(default_factory=dict)
    typed: dict[str, str] | None = None
    text: str | None = None
    name: str = ""
    plates: str | None = None

    @classmethod
    async def read(cls, request: Request, settings: Settings) -> RecordedForm:
        """Return the form of ``request``: empty for a GET, the posted fields and files for a POST."""
        form = cls()
        if request.method != "POST":
            return form
        try:
            posted = await request.form()
        except BodyTooLargeError:  # cut off as it streamed (the Guard let it in): said in words
            form.errors["file"] = words.file_too_large(settings.max_body_bytes, whole_form=True)
            return form
        try:
            form.typed = {k: v.strip() for k, v in posted.items() if isinstance(v, str)}
            form.values.update({k: form.typed[k] for k in NUMBERS if k in form.typed})
            form.values.update({box: "on" if box in form.typed else "" for box in BOXES})
            limit = settings.max_upload_bytes
            form.text, form.name = await _text(posted.get("file"), "file", form.errors, limit)
            if form.text is None and "file" not in form.errors:
                form.errors["file"] = _("Choose the recording to upload.")
            form.plates, _plates_name = await _text(posted.get("forces"), "forces", form.errors, limit)
        finally:
            await posted.close()  # nothing of the upload outlives the request
        return form

    def numbers(self) -> dict[str, float | None] | None:
        """Return the page's numbers (None where empty), or None with the refused ones' errors set."""
        number = {
            k: forms.page_number(self.values[k], _(noun), k, self.errors)
            for k, (_first, noun) in NUMBERS.items()
        }
        return None if self.errors else number

    async def results(self, request: Request, estimate_request: EstimateRequest) -> dict[str, Any]:
        """Return the results' context for the uploaded recording, or {} with the refusal set.

        The analysis waits for its turn among the server's heavy work and runs off the event loop.
        """
        number = self.numbers()
        if number is None or self.text is None:
            return {}
        cutoff = number["cutoff"]
        try:
            wrench = forces_from_upload(
                self.plates, number["ankle_x"], number["ankle_z"], bool(self.values.get("x_backward"))
            )
            recording = recording_from_upload(self.name, self.text, estimate_request.patient.sex)
            how = Processing(
                seat_off_time_s=number["seat_off"],
                cutoff_hz=DEFAULT_CUTOFF_HZ if cutoff is None else cutoff,
                chair=not self.values.get("no_chair"),
                forces=wrench,
                start_time_s=number["start"],
                end_time_s=number["end"],
            )
            async with turn(request):
                result, modelled = await run_in_threadpool(page_recorded, estimate_request, recording, how)
        except InputError as exc:
            part = "forces" if exc.field.startswith("forces") else "file"
            where = PAGE_FIELDS.get(exc.field, part)
            self.errors[where] = (
                f"{refusals.place(exc.field)}: {refusals.translated(exc.message)}"
                if where in ("file", "forces")
                else refusals.translated(exc.message)
            )
            return {}
        rec, mod = profile_of(result.response), profile_of(modelled)
        return {
            **result_context(estimate_request, result),
            "angle_chart": charts.angle_chart(rec.time_s, _angles(rec), mod.time_s, _angles(mod)),
        }


def _angles(profile: ProfileOut) -> dict[str, Sequence[float]]:
    """Return a profile's angle per joint [deg]."""
    return {j: getattr(profile, f"{j}_{ANGLE[j]}_deg") for j in JOINTS}


@router.api_route("/recorded", methods=["GET", "POST"], response_class=HTMLResponse)
async def recorded_page(request: Request) -> Response:
    """Return the upload form, and the results of an uploaded recording."""
    upload = await RecordedForm.read(request, request.app.state.settings)
    patient_form, estimate_request = patient.read(request.query_params, upload.typed)
    upload.errors.update(patient_form.errors)
    context = page_context(
        request,
        patient_query=request.url.query,
        patient_in_query="mass" in request.query_params,
        result=None,
        patient=None if estimate_request is None else estimate_request.patient,
        form=forms.Form(values={**patient_form.values, **upload.values}, errors=upload.errors),
    )
    if estimate_request is not None and upload.text is not None and not upload.errors:
        context.update(await upload.results(request, estimate_request))
    return render(request, "recorded.html", context, upload.errors)
