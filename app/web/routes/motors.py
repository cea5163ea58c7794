"""The motor check page: candidate motors against a patient's rise and duty cycle.

The patient comes from the calculator's query, or is typed on the page when it is opened
directly; one candidate can be typed in, or a CSV of candidates uploaded (POST, read in
memory, never stored). The form reads itself, refuses what it must and makes one call into
:mod:`app.service.sizing`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Final

from fastapi import APIRouter, Request, Response
from fastapi.responses import HTMLResponse
from pydantic import ValidationError

from app.contract import refusals
from app.contract.estimate import EstimateRequest
from app.contract.problems import FieldProblem
from app.contract.sizing import DutyCycleIn, MotorCheckRequest, MotorCheckResponse, MotorIn
from app.contract.words import model_schema
from app.i18n import N_, _
from app.middleware import BodyTooLargeError
from app.service.estimate import to_domain
from app.service.sizing import MOTOR_CSV_FORMAT, motor_check, motors_from_csv
from app.web import answer, forms, motor_fields, patient, verdicts, words
from app.web.templating import page_context, render
from estimator.errors import InputError

router = APIRouter(include_in_schema=False)

#: The candidate's fields on the page: its name, then a motor's (:mod:`app.web.motor_fields`).
MOTOR_FIELDS: Final = (
    ("m_name", "name", N_("Motor name"), ""),
    *((f"m_{suffix}", key, label, unit) for suffix, key, label, unit in motor_fields.MOTOR_FIELDS),
)
#: The duty cycle's fields and what they show at first: rises per hour, standing time [s].
DUTY_DEFAULTS: Final = {"rises": "20", "stand": "30"}


def _motor_form(values: Mapping[str, str], errors: dict[str, str]) -> MotorIn | None:
    """Return the candidate typed in, or None when none was (or with ``errors`` set)."""
    if not values.get("m_peak"):
        return None
    body: dict[str, Any] = {
        "name": values.get("m_name") or "candidate",
        **motor_fields.read(values, "m_", motor_fields.OWNER, errors),
    }
    if errors:
        return None
    try:
        return MotorIn.model_validate(body)
    except ValidationError as exc:
        for err in exc.errors(include_url=False, include_input=False):
            field, message = motor_fields.refusal(
                err, model_schema(MotorIn), err["loc"], "m_", motor_fields.OWNER
            )
            errors.setdefault(field, message)
        return None


@dataclass
class MotorsForm:
    """What the page was sent: the query and posted fields, and an uploaded motor list."""

    query: Mapping[str, str]
    data: dict[str, str]
    posted: bool
    upload: str | None = None
    #: Why the uploaded file was refused unread ("" when it was not).
    upload_error: str = ""
    #: The status of the page: 413 when the whole form was over the server's limit.
    status: int | None = None

    @classmethod
    async def read(cls, request: Request, limit_bytes: int) -> MotorsForm:
        """Return the form of ``request``; a motor list over ``limit_bytes`` is refused."""
        form = cls(request.query_params, dict(request.query_params), request.method == "POST")
        if not form.posted:
            return form
        try:
            posted = await request.form()
        except BodyTooLargeError:  # cut off as it streamed: the page says so, in words
            limit = request.app.state.settings.max_body_bytes
            form.upload_error = words.file_too_large(limit, whole_form=True)
            form.status = 413
            return form
        try:
            form.data.update({k: v.strip() for k, v in posted.items() if isinstance(v, str)})
            upload = posted.get("file")
            if upload is not None and not isinstance(upload, str) and upload.filename:
                raw = await upload.read(limit_bytes + 1)
                if len(raw) > limit_bytes:
                    form.upload_error = words.file_too_large(limit_bytes)
                else:
                    form.upload = raw.decode("utf-8-sig", errors="replace")
        finally:
            await posted.close()  # the upload lives in memory or a temporary file: release it now
        return form

    def _duty(self, errors: dict[str, str]) -> DutyCycleIn | None:
        try:
            return DutyCycleIn.model_validate(
                {
                    "rises_per_hour": float(self.data.get("rises", DUTY_DEFAULTS["rises"])),
                    "standing_dwell_s": float(self.data.get("stand", DUTY_DEFAULTS["stand"])),
                }
            )
        except (ValueError, ValidationError):
            errors["rises"] = _("Enter rises per hour (above 0, at most 600) and a standing time in seconds.")
            return None

    def _candidates(
        self, values: Mapping[str, str], errors: dict[str, str]
    ) -> tuple[list[MotorIn], list[FieldProblem]]:
        motors, problems = ([], []) if self.upload is None else motors_from_csv(self.upload)
        if self.upload_error:
            errors["file"] = self.upload_error
        single = _motor_form(values, errors)
        if single is not None:
            motors.append(single)
        if not motors and not problems and not errors:
            errors["m_peak"] = _("Type in a candidate motor or choose a CSV file of candidates.")
        return motors, problems

    def render(self, request: Request) -> Response:
        """Return the page: the form, and once submitted the check or what was refused."""
        patient_form, estimate_request = patient.read(self.query, self.data if self.posted else None)
        errors: dict[str, str] = dict(patient_form.errors)
        values = {
            **patient_form.values,
            **{k: self.data.get(k, d) for k, d in DUTY_DEFAULTS.items()},
            **{f: self.data.get(f, "") for f, *_ in MOTOR_FIELDS},
        }
        context = page_context(
            request,
            form=forms.Form(values=values, errors=errors),
            motor_fields=MOTOR_FIELDS,
            verdict=verdicts.criterion_verdict,
            csv_format=MOTOR_CSV_FORMAT,
            result=None,
            csv_problems=[],
            patient_query=request.url.query,
            patient=None if estimate_request is None else estimate_request.patient,
            patient_in_query="mass" in self.query,
        )
        if not self.posted and "rises" not in self.data:
            return render(request, "motors.html", context, {})
        duty = self._duty(errors)
        motors, problems = self._candidates(values, errors)
        context["csv_problems"] = problems
        if estimate_request is not None and duty is not None and motors and not problems and not errors:
            context["result"] = result = self._check(estimate_request, duty, motors, errors)
            if result is not None:
                context["answer"] = answer.of_motor_check(result, to_domain(estimate_request).rating)
        response = render(request, "motors.html", context, {**errors, **({"file": "x"} if problems else {})})
        response.status_code = self.status or response.status_code
        return response

    @staticmethod
    def _check(
        estimate_request: EstimateRequest, duty: DutyCycleIn, motors: list[MotorIn], errors: dict[str, str]
    ) -> MotorCheckResponse | None:
        try:
            return motor_check(MotorCheckRequest(request=estimate_request, duty_cycle=duty, motors=motors))
        except InputError as exc:
            errors["rises"] = refusals.translated(exc.message)
            return None


@router.api_route("/motors", methods=["GET", "POST"], response_class=HTMLResponse)
async def motors_page(request: Request) -> Response:
    """Return the duty-cycle and motor form for a patient, and the check once submitted."""
    form = await MotorsForm.read(request, request.app.state.settings.max_csv_bytes)
    return form.render(request)
