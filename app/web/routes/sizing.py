"""Pages for sizing one device: a patient's sweep and a population (the motors: :mod:`.motors`).

Each route reads its form, makes one call into :mod:`app.service.sizing` and hands the result to
its template; a refused value re-shows the form with the message beside the field.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Final, Literal

from fastapi import APIRouter, Request, Response
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import HTMLResponse
from pydantic import ValidationError

from app.contract import refusals
from app.contract.estimate import HEIGHT_LIMITS_M, EstimateRequest
from app.contract.sizing import (
    SWEEP_LIMITS,
    PopulationRequest,
    PopulationResponse,
    SweepRequest,
    SweepResponse,
)
from app.contract.words import model_schema, page_message
from app.heavy import turn
from app.i18n import N_, gettext
from app.service.sizing import population, population_rating, sweep
from app.web import forms, sizing_charts, slips, units
from app.web.answer import of_population
from app.web.device_form import SECTION_FIELDS, section_context
from app.web.form_fields import CHOICES, PACE_LABELS, PACES, PHASE1_SHARE
from app.web.templating import page_context, render
from estimator.body.anthropometry import DEFAULT_TABLE, TABLES
from estimator.errors import InputError
from estimator.joints import JOINTS

router = APIRouter(include_in_schema=False)

#: What a sweep page sweeps: body mass and height.
Swept = Literal["body_mass_kg", "height_m"]
#: Sweep spans around the patient, as shares of the patient's own value, within the contract's limits.
SWEEP_SPANS: Final = {"body_mass_kg": (0.6, 1.4), "height_m": (0.85, 1.15)}
POPULATION_DEFAULTS: Final = {"mass_min": "40", "mass_max": "140", "height_min": "150", "height_max": "200"}
#: The heights' fields in feet and inches, shown for the height unit "ftin".
POPULATION_FEET: Final = tuple(f"height_{end}_{part}" for end in ("min", "max") for part in ("ft", "in"))
#: How messages name the population form's fields.
POPULATION_NOUNS: Final = {
    "mass_min": N_("the lightest body mass"),
    "mass_max": N_("the heaviest body mass"),
    "height_min": N_("the shortest height"),
    "height_max": N_("the tallest height"),
    "height_min_ft": N_("the shortest height's feet"),
    "height_min_in": N_("the shortest height's inches"),
    "height_max_ft": N_("the tallest height's feet"),
    "height_max_in": N_("the tallest height's inches"),
    "assist": N_("the assist level"),
    "sf": N_("the safety factor"),
    "cap_ankle": N_("the ankle's rated peak torque"),
    "cap_knee": N_("the knee's rated peak torque"),
    "cap_hip": N_("the hip's rated peak torque"),
}
#: Population fields shown in another unit than the contract's: (contract unit per page unit, unit).
#: The ranges' units are the technician's choice (:func:`app.web.forms.display_unit`).
POPULATION_UNITS: Final = {"assist": (0.01, "%"), **{f"cap_{j}": (1.0, "N·m") for j in JOINTS}}
#: Each range's kind, its contract field and its refusal when out of the limits or reversed.
RANGES: Final = {
    "mass": ("body_mass_kg", N_("Enter body masses from {low} to {high} {unit}, the lightest first.")),
    "height": ("height_m", N_("Enter heights from {low} to {high} {unit}, the shortest first.")),
}


def _sweep(estimate_request: EstimateRequest, parameter: Swept, value: float) -> SweepResponse:
    """Return the patient's ratings swept over ``parameter`` around its ``value``, 21 points."""
    (lo, hi), (low_share, high_share) = SWEEP_LIMITS[parameter], SWEEP_SPANS[parameter]
    return sweep(
        SweepRequest(
            request=estimate_request,
            parameter=parameter,
            min=max(lo, low_share * value),
            max=min(hi, high_share * value),
            points=21,
        )
    )


def _sweep_chart(answer: SweepResponse, value: float) -> sizing_charts.SweepChart:
    """Return the chart of a sweep's ratings per actuator, the patient's own ``value`` marked."""
    return sizing_charts.sweep_chart(
        answer.values, {j: s.rated_peak_torque_nm for j, s in answer.joints.items()}, value
    )


@router.get("/sweep", response_class=HTMLResponse)
def sweep_page(request: Request) -> Response:
    """Return how this patient's ratings change with body mass and with height."""
    form = forms.read(request.query_params)
    estimate_request = forms.to_request(form) if form.submitted else None
    context = page_context(request, form=form, result=None)
    if estimate_request is not None:
        mass, height = estimate_request.patient.body_mass_kg, estimate_request.patient.height_m
        by_mass = _sweep(estimate_request, "body_mass_kg", mass)
        by_height = _sweep(estimate_request, "height_m", height)
        context.update(
            result=True,
            mass=mass,
            height=height,
            mass_chart=_sweep_chart(by_mass, mass),
            height_chart=_sweep_chart(by_height, height),
            by_mass=by_mass,
            by_height=by_height,
        )
    return render(request, "sweep.html", context, form.errors)


def _population_request(
    values: dict[str, Any], errors: dict[str, str], worn: forms.Form
) -> PopulationRequest | None:
    """Return the population the form describes, or None with every refusal in ``errors``.

    ``worn`` holds the Device section, read and checked as the calculator reads it; its
    refusals follow the page's own in ``errors``.
    """

    def number(name: str, scale: float = 1.0) -> float | None:
        x = forms.page_number(str(values.get(name, "")), gettext(POPULATION_NOUNS[name]), name, errors)
        return None if x is None else x * scale

    mass = {end: number(f"mass_{end}") for end in ("min", "max")}
    body: dict[str, Any] = {
        "body_mass_kg": {
            k: None if m is None else units.kilograms(m, values["mass_unit"]) for k, m in mass.items()
        },
        "height_m": {end: _height(end, values, errors, number) for end in ("min", "max")},
        "sexes": values["sexes"],
        "anthropometry": values["table"],
        "paces": [
            {"phase1_duration_s": PHASE1_SHARE * t, "phase2_duration_s": (1 - PHASE1_SHARE) * t}
            for t in (PACES[p] for p in values["paces"])
        ],
        "rating": {"leg_share": 1.0 if values["legs"] == "one" else 0.5},
    }
    for name, key, scale in (("assist", "assist_fraction", 0.01), ("sf", "safety_factor", 1.0)):
        x = number(name, scale)
        if x is not None:
            body["rating"][key] = x
    if not values["sexes"]:
        errors["sex"] = gettext("Tick at least one sex: the device must serve someone.")
    if not values["paces"]:
        errors["pace"] = gettext("Tick at least one pace: the slowest and the fastest your patients use.")
    capacity = {j: number(f"cap_{j}") for j in JOINTS}
    if any(v is not None for v in capacity.values()):
        body["coverage"] = {j: v for j, v in capacity.items() if v is not None}
    assist = _assist_question(values, body)
    if assist is not None:
        errors.setdefault(assist.name, assist)
    device = forms.device_in(worn)
    errors.update(worn.errors)
    if errors:
        return None
    if device is not None:
        body["device"] = device
    try:
        return PopulationRequest.model_validate(body)
    except ValidationError as exc:
        for err in exc.errors(include_url=False, include_input=False):
            name, message = _population_refusal(err, values, body)
            errors.setdefault(name, message)
        return None


def _height(
    end: str, values: dict[str, Any], errors: dict[str, str], number: Callable[[str], float | None]
) -> float | None:
    """Return the shortest (``end`` "min") or tallest height in metres, read in the unit chosen. [m]

    Read as the calculator reads its patient's (:mod:`app.web.units`); a height typed in the
    other unit is asked about (:func:`app.web.slips.height`). None when empty or refused.
    """
    name, unit = f"height_{end}", values["height_unit"]
    if unit == "ftin":
        feet, inches = number(f"{name}_ft"), number(f"{name}_in")
        if f"{name}_ft" in errors or f"{name}_in" in errors:
            return None
        if feet is None and inches is None:
            noun = gettext(POPULATION_NOUNS[name])
            errors[f"{name}_ft"] = gettext("Enter {noun} (feet and inches).").format(noun=noun)
            return None
        return units.feet_and_inches(feet, inches)
    value = number(name)
    question = None if value is None else slips.height(name, value, unit, str(values[name]), HEIGHT_LIMITS_M)
    if question is not None:
        errors.setdefault(name, question)
        return None
    return None if value is None else units.metres(value, unit)


def _assist_question(values: dict[str, Any], body: dict[str, Any]) -> slips.Question | None:
    """Return the question the page asks before it computes of an assist typed as a fraction, if any."""
    assist = body["rating"].get("assist_fraction")
    noun = gettext(POPULATION_NOUNS["assist"])
    return None if assist is None else slips.percent("assist", noun, 100 * assist, values, lambda x: x > 0)


def _population_refusal(err: Any, values: dict[str, Any], body: dict[str, Any]) -> tuple[str, str]:
    """Return the form field a contract refusal names, and its message in the page's words and units."""
    loc = tuple(str(p) for p in err["loc"])
    name = _population_field(loc)
    kind = name.split("_")[0]
    if kind not in RANGES:
        scale, unit = POPULATION_UNITS.get(name, (1.0, None))
        noun = gettext(POPULATION_NOUNS[name])
        return name, page_message(err, model_schema(PopulationRequest), noun, scale, unit)
    key, refusal = RANGES[kind]
    scale, unit = forms.display_unit(kind, values)
    if err["type"] == "value_error":  # the range's own check: within the limits, lowest first
        lo, hi = SWEEP_LIMITS[key]
        ends = body[key]
        name = f"{kind}_{'max' if lo <= ends['min'] <= hi and not lo <= ends['max'] <= hi else 'min'}"
        low, high = (forms.plain(x / scale) for x in (lo, hi))
        message = gettext(refusal).format(low=low, high=high, unit=unit)
    else:
        message = page_message(
            err, model_schema(PopulationRequest), gettext(POPULATION_NOUNS[name]), scale, unit
        )
    return (f"{name}_ft" if kind == "height" and values["height_unit"] == "ftin" else name), message


def _population_field(loc: tuple[str, ...]) -> str:
    """Return the population form's field for a contract location (``("height_m", "max")``)."""
    if loc[:1] in (("body_mass_kg",), ("height_m",)):
        kind = "mass" if loc[0] == "body_mass_kg" else "height"
        return f"{kind}_{'max' if loc[1:2] == ('max',) else 'min'}"
    if loc[:2] == ("rating", "assist_fraction"):
        return "assist"
    if loc[:1] == ("coverage",) and len(loc) > 1 and loc[1] in JOINTS:
        return f"cap_{loc[1]}"
    return "sf" if loc[:1] == ("rating",) else "mass_min"


def _heatmaps(answer: PopulationResponse) -> dict[str, sizing_charts.Heatmap]:
    """Return each joint's map of the rated torque over the grid, and what a motor covers."""
    grid = answer.grid
    limit = answer.coverage.max_body_mass_kg if answer.coverage else None
    # Every other grid line is plenty on screen and keeps the page light.
    masses, heights = grid.masses_kg[::2], grid.heights_m[::2]
    return {
        j: sizing_charts.heatmap(
            masses,
            heights,
            [row[::2] for row in grid.rated_peak_torque_nm[j][::2]],
            None if limit is None else limit[::2],
        )
        for j in JOINTS
    }


@router.get("/population", response_class=HTMLResponse)
async def population_page(request: Request) -> Response:
    """Return the form for a population, and the rating that covers it once submitted.

    The population waits for its turn among the server's heavy work (with a device, every
    grid patient is computed: seconds) and runs off the event loop.
    """
    q = request.query_params
    submitted = "mass_min" in q
    values: dict[str, Any] = {name: q.get(name, default) for name, default in POPULATION_DEFAULTS.items()}
    for name in ("assist", "sure_assist", "sf", *POPULATION_FEET, *(f"cap_{j}" for j in JOINTS)):
        values[name] = q.get(name, "")
    for name in ("mass_unit", "height_unit"):  # the calculator's choices, its default first
        values[name] = q[name] if q.get(name) in CHOICES[name] else CHOICES[name][0]
    values["sexes"] = [s for s in q.getlist("sex") if s in ("female", "male")] or (
        [] if submitted else ["female", "male"]
    )
    values["paces"] = [p for p in q.getlist("pace") if p in PACES] or ([] if submitted else ["typical"])
    values["table"] = q["table"] if q.get("table") in TABLES else DEFAULT_TABLE
    values["legs"] = "one" if q.get("legs") == "one" else "both"
    typed = forms.read(q).values
    worn = forms.Form(values={name: typed[name] for name in SECTION_FIELDS})
    errors: dict[str, str] = {}
    context = page_context(
        request,
        form=forms.Form(
            values={**{k: v for k, v in values.items() if isinstance(v, str)}, **worn.values}, errors=errors
        ),
        **section_context(worn.values),
    )
    context.update(values=values, paces=PACE_LABELS, result=None)
    if submitted:
        req = _population_request(values, errors, worn)
        if req is not None:
            try:
                async with turn(request):
                    answer = await run_in_threadpool(population, req)
            except InputError as exc:  # a device these patients cannot wear
                name = worn.field_of(exc.field) if exc.field.startswith("device") else "mass_min"
                errors[name] = refusals.translated(exc.message)
            else:
                context.update(
                    result=answer,
                    request_model=req,
                    heatmaps=_heatmaps(answer),
                    answer=of_population(answer, population_rating(req)),
                )
    return render(request, "population.html", context, errors)
