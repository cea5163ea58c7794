"""The fit of a stored device to a patient, for the technician: the page, its settings sheet, the setpoints.

``/devices/{id}/fit`` shows the stored device (its current version, or ``?version=n``) and a
GET form for the patient (the calculator's fields and units), the pace, the assist and the
duty cycle; sent, it shows the fit below the form. ``/sheet`` is the same fit on one A4 page
for the patient's file, ``/setpoints.csv`` the controller's setpoints at the settings. Each
route reads the form (:mod:`app.web.fit_form`), makes one call into :mod:`app.service.fit`
and hands the result to its template or download. Nothing about the patient is stored; the
pages are never cached, and the access log omits query
strings.

The fit itself runs in a worker thread (:func:`app.heavy.in_thread`): a patient's first fit
takes some tens of milliseconds of a core.
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

from fastapi import APIRouter, Request, Response
from fastapi.responses import HTMLResponse

from app.contract.problems import MEDIA_TYPE, FieldProblem, Problem, invalid
from app.heavy import in_thread
from app.i18n import gettext
from app.service import fit
from app.service.files import attachment
from app.service.fit_words import CHECK_WORDS, ENTER_MASS, PACE_WORDS
from app.web import fit_form, form_fields, units, verdicts
from app.web.answer import of_fit
from app.web.templating import TEMPLATES, page_context

router = APIRouter(include_in_schema=False)


async def _shown(request: Request, profile_id: str) -> tuple[fit_form.FitForm, fit.FitPage]:
    """Return the form of ``request`` and what the page of ``profile_id`` shows for it."""
    typed = fit_form.read(request.query_params)
    store = request.app.state.store
    shown = await in_thread(request, fit.page, store, profile_id, typed.version, typed.request)
    if shown.refused is not None:
        fit_form.refuse(typed.form, shown.refused)
    return typed, shown


def _context(
    request: Request, profile_id: str, typed: fit_form.FitForm, shown: fit.FitPage
) -> dict[str, Any]:
    answer = shown.answer
    return page_context(
        request,
        profile_id=profile_id,
        form=typed.form,
        carried=typed.carried,
        asked_version=typed.version,
        asked=typed.request,
        part_labels=form_fields.PART_LABELS,
        choices=form_fields.CHOICES,
        pace_labels=form_fields.PACE_LABELS,
        conversions=units.conversions(typed.form.values) if typed.form.submitted else {},
        profile=shown.profile,
        problem=shown.problem,
        result=None if answer is None else answer.response,
        limited_by=[] if answer is None else fit.pace_limited_by(answer.response),
        actuators=None
        if answer is None
        else of_fit(fit.actuator_figures(answer), answer.fit.profile.safety_factor),
        at_speed={} if answer is None else fit.speed_points(answer),
        check_verdict=verdicts.verdict,
        check_words=CHECK_WORDS,
        pace_words=PACE_WORDS,
        printed_at=datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
    )


def _status(shown: fit.FitPage, errors: dict[str, str]) -> int:
    if shown.problem is not None:
        return shown.problem.status
    return 422 if errors else 200


def _page(request: Request, template: str, context: dict[str, Any], status: int) -> Response:
    response: Response = TEMPLATES.TemplateResponse(request, template, context, status_code=status)
    response.headers["Cache-Control"] = "no-store"  # it describes a patient
    return response


@router.get("/devices/{profile_id}/fit", response_class=HTMLResponse)
async def fit_page(profile_id: str, request: Request) -> Response:
    """Return the stored device and the patient's form, and the fit once the form is sent."""
    typed, shown = await _shown(request, profile_id)
    context = _context(request, profile_id, typed, shown)
    return _page(request, "fit.html", context, _status(shown, typed.form.errors))


@router.get("/devices/{profile_id}/fit/sheet", response_class=HTMLResponse)
async def fit_sheet(profile_id: str, request: Request) -> Response:
    """Return the fit's settings on one A4 page for the patient's file; the form until there is a fit."""
    typed, shown = await _shown(request, profile_id)
    context = _context(request, profile_id, typed, shown)
    if shown.answer is None:
        if not typed.form.submitted and shown.problem is None:
            typed.form.refuse("mass", gettext(ENTER_MASS))
        return _page(request, "fit.html", context, _status(shown, typed.form.errors))
    return _page(request, "fit_sheet.html", context, 200)


@router.get("/devices/{profile_id}/fit/setpoints.csv")
async def fit_setpoints(profile_id: str, request: Request) -> Response:
    """Return the controller's setpoints at the fit's settings as CSV, or the problem to fix."""
    typed, shown = await _shown(request, profile_id)
    if shown.answer is not None and typed.request is not None:
        text = await in_thread(request, fit.setpoints_csv, shown.answer, typed.request.control_rate_hz)
        headers = {**attachment(fit.SETPOINTS_FILENAME), "Cache-Control": "no-store"}
        return Response(text, media_type="text/csv", headers=headers)
    problem: Problem | None = shown.problem
    if problem is None:
        if not typed.form.submitted:
            typed.form.refuse("mass", gettext(ENTER_MASS))
        problem = invalid([FieldProblem(field=k, message=v) for k, v in typed.form.errors.items()])
    return Response(problem.model_dump_json(), status_code=problem.status, media_type=MEDIA_TYPE)
