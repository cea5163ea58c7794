"""The technician's calculator: one GET form at ``/`` with the results below it.

The route reads the form, makes one call into :mod:`app.service.estimate` and hands its result to
the template; the downloads hand the same result to JSON and CSV. A refused value re-shows
the form as typed, with the message beside the field and no results.

The routes are ``async`` although they never await: a page is short work under the GIL,
which a worker thread cannot run in parallel, so handing it to one would only add the
hand-off. The API's estimate runs on the loop for the same reason; the long sizing jobs
(sweep, population) stay in threads so the loop can answer between their GIL switches.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from datetime import UTC, datetime
from types import MappingProxyType
from typing import Any, Final

from fastapi import APIRouter, Request, Response
from fastapi.responses import HTMLResponse

from app.contract import refusals
from app.contract.estimate import EstimateRequest, EstimateResponse, Patient
from app.contract.problems import MEDIA_TYPE, FieldProblem, invalid
from app.heavy import in_thread
from app.i18n import N_
from app.service import fit
from app.service.estimate import PageResult, page, profile_of, run, table_segments, to_domain
from app.service.files import attachment, profile_csv
from app.web import answer, charts, form_fields, forms, units
from app.web.device_form import section_context
from app.web.templating import TEMPLATES
from estimator import __version__
from estimator.errors import InputError
from estimator.estimate.envelope import DURATION_RANGE_S, HEIGHT_RANGE_M
from estimator.estimate.rating import Rating
from estimator.joints import JOINTS
from estimator.mechanics.dynamics import STANDARD_GRAVITY

router = APIRouter(include_in_schema=False)

#: The patient whose table values the advanced fields show before anything is typed.
PLACEHOLDER_PATIENT: Final = {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}


def _solve(form: forms.Form) -> tuple[EstimateRequest | None, PageResult | None]:
    """Return the request and its result, or (request or None, None) with form errors set.

    Every refused value is reported at once. The estimator stops at the first impossible
    value it meets, so each one it refuses is set aside (its default stands in) and the
    rest is checked again, until the rest is accepted or nothing new is refused.
    """
    request = forms.accepted_request(form)
    while request is not None:
        try:
            result = page(request)
        except InputError as exc:
            name = form.field_of(exc.field)
            if name in form.errors:
                break
            form.refuse(name, refusals.translated(exc.message))
            request = forms.accepted_request(form)
        else:
            return (request, None) if form.errors else (request, result)
    return request, None


#: Each advanced segment field's name and where its value is in the contract's segments.
_SEGMENT_KEYS: Final = tuple((f.name, *f.path.split(".")[1:]) for f in form_fields.SEGMENT_FIELDS)


def _placeholders(request: EstimateRequest | None) -> Mapping[str, str]:
    """Return the table value behind each advanced field, for this patient if known."""
    return _BLANK_PLACEHOLDERS if request is None else _table_values(request.patient)


def _table_values(patient: Patient) -> dict[str, str]:
    segments = table_segments(patient)
    return {name: f"{segments[seg][key]:.4g}" for name, seg, key in _SEGMENT_KEYS}


#: The blank form's placeholders: the table patient's, the same on every page, so made once.
_BLANK_PLACEHOLDERS: Final = MappingProxyType(_table_values(Patient.model_validate(PLACEHOLDER_PATIENT)))


#: The changes the "if the patient were different" table shows: key, label, step in the key's unit.
WHAT_IF: Final = (
    ("body_mass", N_("+10 kg body mass"), 10.0),
    ("height", N_("+5 cm height"), 0.05),
    ("shank.mass_kg", N_("+1 kg per shank"), 1.0),
    ("shank.length_m", N_("+1 cm shank length"), 0.01),
    ("thigh.mass_kg", N_("+1 kg per thigh"), 1.0),
    ("thigh.length_m", N_("+1 cm thigh length"), 0.01),
    ("hat.mass_kg", N_("+5 kg trunk"), 5.0),
    ("hat.com_from_hip_m", N_("trunk centre of mass 1 cm higher"), 0.01),
)


def _what_if(result: PageResult, rating: Rating) -> list[tuple[str, str, list[tuple[str, float]]]]:
    """Return the table's rows: per change, each joint's change of the rated peak torque. [N*m]"""
    factor = rating.factor
    rows = []
    for key, label, step in WHAT_IF:
        changes = []
        for joint in JOINTS:
            s = getattr(result.response.sensitivity, joint)
            d = (
                s.body_mass_nm_per_kg
                if key == "body_mass"
                else s.height_nm_per_m
                if key == "height"
                else s.segments[key]
            )
            changes.append((joint, d * step * factor))
        rows.append((key, label, changes))
    return rows


def result_context(
    estimate_request: EstimateRequest, result: PageResult, form: forms.Form | None = None
) -> dict[str, Any]:
    """Return what the results part of a page (``_results.html``) shows.

    With the calculator's ``form``, the report also gives the values as typed, in their
    units, and every value typed under Advanced beside the table value it replaced.
    """
    rating = to_domain(estimate_request).rating
    balance = result.response.balance
    entered, conversions = [], {}
    if form is not None:
        entered = forms.entered_advanced(form.values, _table_values(estimate_request.patient))
        conversions = units.conversions(form.values)
    return {
        "answer": answer.of_estimate(result.response, rating),
        "entered": entered,
        "conversions": conversions,
        "result": result.response,
        "request_model": estimate_request,
        "governing": result.governing,
        "cannot_follow": result.cannot_follow,
        "moment_chart": charts.moment_chart(result.response, result.profile, rating),
        "posture_figure": charts.posture_figure(
            result.postures, balance.heel_m, balance.toe_m, (balance.cop_min_m, balance.cop_max_m)
        ),
        "what_if": _what_if(result, rating),
        "gravity": STANDARD_GRAVITY,
        "law_heights": HEIGHT_RANGE_M,
        "law_durations": DURATION_RANGE_S,
    }


@router.get("/", response_class=HTMLResponse)
async def index(request: Request) -> Response:
    """Return the form, and the results when it was submitted."""
    form = forms.read(request.query_params)
    estimate_request, result = _solve(form) if form.submitted else (None, None)
    store = request.app.state.store
    chosen = request.query_params.get("profile", "")[:40]
    context: dict[str, Any] = {
        "form": form,
        "choices": form_fields.CHOICES,
        "trajectory_labels": form_fields.TRAJECTORY_LABELS,
        "pace_labels": form_fields.PACE_LABELS,
        "segment_fields": form_fields.SEGMENT_FIELDS,
        "posture_fields": form_fields.POSTURE_FIELDS,
        "number_fields": form_fields.BY_NAME,
        **section_context(form.values),
        "placeholders": _placeholders(
            estimate_request if form.submitted and "mass" not in form.errors else None
        ),
        "version": __version__,
        "today": datetime.now(UTC).date().isoformat(),
        "gravity": STANDARD_GRAVITY,
        "law_heights": HEIGHT_RANGE_M,
        "law_durations": DURATION_RANGE_S,
        "query": request.url.query,
        "conversions": units.conversions(form.values) if form.submitted else {},
        "result": None,
        "profile_choices": fit.live_choices(store),
        "chosen_profile": chosen,
        "fit_summary": None,
    }
    if result is not None and estimate_request is not None:
        context.update(result_context(estimate_request, result, form))
        if chosen:  # the patient fitted to the stored device chosen beside the ad-hoc one
            context["fit_summary"] = await in_thread(request, fit.summary, store, chosen, estimate_request)
    status = 422 if form.errors else 200
    response: Response = TEMPLATES.TemplateResponse(request, "index.html", context, status_code=status)
    if form.submitted:
        response.headers["Cache-Control"] = "no-store"  # it describes a patient
    return response


def _download(request: Request) -> EstimateResponse | Response:
    """Return the form's answer as the API gives it, with the sampled rise, or the problem to fix.

    The page's own answer: its simpler models included, as on the page.
    """
    form = forms.read(request.query_params)
    if not form.submitted:
        form.errors["mass"] = "Enter the body mass."
    estimate_request = forms.to_request(form) if form.submitted else None
    if estimate_request is not None:
        try:
            return run(
                estimate_request.model_copy(update={"include_profile": True, "include_simpler_models": True})
            )
        except InputError as exc:
            form.errors[form.field_of(exc.field)] = refusals.translated(exc.message)
    problem = invalid([FieldProblem(field=k, message=v) for k, v in form.errors.items()])
    return Response(problem.model_dump_json(), status_code=problem.status, media_type=MEDIA_TYPE)


def _saved(
    request: Request, content: Callable[[EstimateResponse], str], media_type: str, name: str
) -> Response:
    """Return the form's answer as ``content`` writes it, a download named ``name``; or the problem."""
    result = _download(request)
    if isinstance(result, Response):
        return result
    headers = {**attachment(name), "Cache-Control": "no-store"}
    return Response(content(result), media_type=media_type, headers=headers)


@router.get("/result.json")
async def result_json(request: Request) -> Response:
    """Return the form's result as the API's JSON, to save."""
    return _saved(
        request, lambda r: r.model_dump_json(indent=2), "application/json", "sts-torque-estimate.json"
    )


@router.get("/result.csv")
async def result_csv(request: Request) -> Response:
    """Return the form's sampled rise as CSV, to save."""
    return _saved(request, lambda r: profile_csv(profile_of(r)), "text/csv", "sts-torque-profile.csv")
