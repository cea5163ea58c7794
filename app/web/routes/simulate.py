"""The page of the closed-loop simulation: will these motors stand this patient up?

The patient comes from the calculator's query, or is typed here when the page is opened
directly (a GET form, so it then travels in the query too). The motors start at
the patient's rating (a motor exactly at it, :func:`app.service.simulate.rated_at`) and
can be edited; the route makes one call into :mod:`app.service.simulate` and hands the
result to ``templates/simulate.html``. A plain function, so it runs in the thread pool: a
simulation takes a few tenths of a second.
"""

from __future__ import annotations

from typing import Any, Final

from fastapi import APIRouter, Request, Response
from fastapi.responses import HTMLResponse
from pydantic import ValidationError

from app.contract import refusals
from app.contract.simulate import MotorsIn, SimulateRequest
from app.contract.words import model_schema, page_message
from app.heavy import HeavyTurn
from app.i18n import N_, gettext
from app.service.simulate import rated_at, run_simulation
from app.web import answer, charts, forms, motor_fields
from app.web.templating import page_context, render
from estimator.errors import InputError
from estimator.joints import JOINTS

router = APIRouter(include_in_schema=False)

#: The controller's fields and how messages name them.
CONTROL_NOUNS: Final = {
    "bandwidth": N_("the bandwidth"),
    "damping": N_("the damping ratio"),
    "rate": N_("the sample rate"),
}
#: Each controller's name in a sentence ("Under computed torque control").
CONTROLLER_WORDS: Final = {"computed_torque": N_("computed torque"), "pd": N_("pd")}
CONTROL_DEFAULTS: Final = {"controller": "computed_torque", "bandwidth": "4", "damping": "1", "rate": "1000"}
#: Points per chart curve at most.
CHART_POINTS: Final = 500


def _shown(key: str, value: float | None) -> str:
    if value is None:
        return ""
    return f"{100 * value:.4g}" if key == "gear_efficiency" else f"{value:.6g}"


def _request(values: dict[str, str], estimate_request: Any, errors: dict[str, str]) -> SimulateRequest | None:
    """Return the simulation the form describes, or None with ``errors`` filled."""
    motors: dict[str, dict[str, Any]] = {}
    for joint in JOINTS:
        motors[joint] = {
            "name": f"{joint} motor",
            **motor_fields.read(values, f"{joint}_", motor_fields.JOINT_OWNERS[joint], errors),
        }
    control = {
        name: forms.page_number(values.get(name, ""), gettext(noun), name, errors)
        for name, noun in CONTROL_NOUNS.items()
    }
    if errors:
        return None
    body = {
        "request": estimate_request.model_dump(exclude_none=True),
        "motors": motors,
        "controller": {
            "kind": values["controller"],
            **({"bandwidth_hz": control["bandwidth"]} if control["bandwidth"] is not None else {}),
            **({"damping_ratio": control["damping"]} if control["damping"] is not None else {}),
        },
        **({"sample_rate_hz": control["rate"]} if control["rate"] is not None else {}),
        "include_profile": True,
    }
    where = {"bandwidth_hz": "bandwidth", "damping_ratio": "damping", "sample_rate_hz": "rate"}
    try:
        return SimulateRequest.model_validate(body)
    except ValidationError as exc:
        schema = model_schema(SimulateRequest)
        for err in exc.errors(include_url=False, include_input=False):
            loc = [str(p) for p in err["loc"]]
            if loc[:1] == ["motors"] and len(loc) >= 2:
                owner = motor_fields.JOINT_OWNERS.get(str(loc[1]), motor_fields.OWNER)
                name, message = motor_fields.refusal(err, schema, loc[2:], f"{loc[1]}_", owner)
            else:
                name = where.get(loc[-1], "rate")
                message = page_message(err, schema, gettext(CONTROL_NOUNS[name]))
            errors.setdefault(name, message)
        return None


def _every(values: list[Any], step: int) -> list[Any]:
    return values[::step] + ([values[-1]] if (len(values) - 1) % step else [])


@router.get("/simulate", response_class=HTMLResponse, dependencies=[HeavyTurn])
def simulate_page(request: Request) -> Response:
    """Return the simulated rise with the motors of the form (at first, motors at the rating)."""
    query = request.query_params
    patient_form = forms.read(query)
    values = {name: query.get(name, default).strip() for name, default in CONTROL_DEFAULTS.items()}
    if values["controller"] not in ("computed_torque", "pd"):
        values["controller"] = "computed_torque"
    errors: dict[str, str] = {}
    context = page_context(
        request,
        motor_fields=motor_fields.MOTOR_FIELDS,
        controller_words=CONTROLLER_WORDS,
        result=None,
        patient_hidden=[
            (k, v) for k, v in patient_form.values.items() if v and k != "submitted" and k in query
        ],
    )
    estimate_request = forms.to_request(patient_form) if patient_form.submitted else None
    if estimate_request is None:  # opened directly, or a patient typed here that needs fixing
        errors.update(patient_form.errors)
        context["form"] = forms.Form(values={**patient_form.values, **values}, errors=errors)
        return render(request, "simulate.html", context, errors)
    context["patient"] = estimate_request.patient
    try:
        motors_at_rating, rise = rated_at(estimate_request)
        rated: MotorsIn | None = motors_at_rating
        context["answer"] = answer.of_rise(rise)
    except InputError as exc:
        rated = None
        errors["patient"] = refusals.translated(exc.message)
    for joint in JOINTS:
        motor = getattr(rated, joint) if rated is not None else None
        for suffix, key, _, _ in motor_fields.MOTOR_FIELDS:
            name = f"{joint}_{suffix}"
            values[name] = (
                query.get(name, "").strip() if "run" in query else _shown(key, getattr(motor, key, None))
            )
    context["form"] = forms.Form(values=values, errors=errors)
    simulation = None if errors else _request(values, estimate_request, errors)
    if simulation is not None:
        try:
            response, _ = run_simulation(simulation)
        except InputError as exc:
            field = exc.field.replace("motors.", "").replace(".", "_")
            errors[field + "_peak" if field in JOINTS else "rate"] = refusals.translated(exc.message)
        else:
            context.update(
                result=response,
                seat_off_s=simulation.request.motion.phase1_duration_s,
                **_charts_for(response, simulation.request.motion.phase1_duration_s),
            )
    return render(request, "simulate.html", context, errors)


def _charts_for(response: Any, seat_off_s: float) -> dict[str, Any]:
    p = response.profile
    step = max(1, len(p.time_s) // CHART_POINTS)
    t = _every(p.time_s, step)
    return {
        "tracking_chart": charts.angle_chart(
            t,
            {j: _every(getattr(p, f"{j}_simulated_deg"), step) for j in JOINTS},
            t,
            {j: _every(getattr(p, f"{j}_planned_deg"), step) for j in JOINTS},
        ),
        "limit_chart": charts.limit_chart(
            t,
            {j: _every(getattr(p, f"{j}_actuator_torque_nm"), step) for j in JOINTS},
            {j: _every(getattr(p, f"{j}_torque_limit_nm"), step) for j in JOINTS},
            seat_off_s,
            response.hold_start_s,
        ),
    }
