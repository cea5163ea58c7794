"""The page of the closed-loop simulation: will these motors stand this patient up?

The patient comes from the calculator's query, or is typed here when the page is opened
directly (a GET form, so it then travels in the query too). The motors start at
the patient's rating (a motor exactly at it, :func:`app.service.simulate.rated_motors`) and
can be edited; the route makes one call into :mod:`app.service.simulate` and hands the
result to ``templates/simulate.html``. A plain function, so it runs in the thread pool: a
simulation takes a few tenths of a second.
"""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any, Final

from fastapi import APIRouter, Request, Response
from fastapi.responses import HTMLResponse
from pydantic import ValidationError

from app.contract.simulate import MotorsIn, SimulateRequest
from app.contract.words import model_schema, page_message
from app.service.simulate import rated_motors, run_simulation
from app.service.sizing import gear_efficiency
from app.web import charts, forms
from app.web.templating import TEMPLATES
from estimator import __version__
from estimator.errors import InputError
from estimator.joints import JOINTS

router = APIRouter(include_in_schema=False)

#: Each motor field: form suffix, contract field, label, unit.
MOTOR_FIELDS: Final = (
    ("cont", "continuous_torque_nm", "Continuous torque", "N·m"),
    ("peak", "peak_torque_nm", "Peak torque", "N·m"),
    ("speed", "max_speed_rpm", "No-load speed", "rpm"),
    ("ratio", "gear_ratio", "Gear ratio", ":1"),
    ("eff", "gear_efficiency", "Gear efficiency", "%"),
    ("inertia", "rotor_inertia_kg_m2", "Rotor inertia", "kg·m²"),
    ("power", "max_power_w", "Power limit (optional)", "W"),
)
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
        motor: dict[str, Any] = {"name": f"{joint} motor"}
        for suffix, key, label, _ in MOTOR_FIELDS:
            noun = f"the {joint} motor's {label.lower().removesuffix(' (optional)')}"
            x = forms.page_number(values.get(f"{joint}_{suffix}", ""), noun, f"{joint}_{suffix}", errors)
            if x is not None:
                motor[key] = gear_efficiency(x) if suffix == "eff" else x
        motors[joint] = motor
    control = {
        name: forms.page_number(values.get(name, ""), noun, name, errors)
        for name, noun in (
            ("bandwidth", "the bandwidth"),
            ("damping", "the damping ratio"),
            ("rate", "the sample rate"),
        )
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
    fields = {key: (suffix, label, unit) for suffix, key, label, unit in MOTOR_FIELDS}
    where = {"bandwidth_hz": "bandwidth", "damping_ratio": "damping", "sample_rate_hz": "rate"}
    nouns = {"bandwidth": "the bandwidth", "damping": "the damping ratio", "rate": "the sample rate"}
    try:
        return SimulateRequest.model_validate(body)
    except ValidationError as exc:
        schema = model_schema(SimulateRequest)
        for err in exc.errors(include_url=False, include_input=False):
            loc = [str(p) for p in err["loc"]]
            if loc[:1] == ["motors"] and len(loc) == 2:  # the one check of the whole motor
                message = "Enter a peak torque no smaller than the continuous torque."
                errors.setdefault(f"{loc[1]}_peak", message)
            elif loc[:1] == ["motors"] and len(loc) > 2:
                suffix, label, unit = fields.get(loc[2], fields["peak_torque_nm"])
                noun = f"the {loc[1]} motor's {label.lower().removesuffix(' (optional)')}"
                scale = 0.01 if suffix == "eff" else 1.0  # the page takes per cent
                errors.setdefault(f"{loc[1]}_{suffix}", page_message(err, schema, noun, scale, unit))
            else:
                name = where.get(loc[-1], "rate")
                errors.setdefault(name, page_message(err, schema, nouns[name]))
        return None


def _every(values: list[Any], step: int) -> list[Any]:
    return values[::step] + ([values[-1]] if (len(values) - 1) % step else [])


@router.get("/simulate", response_class=HTMLResponse)
def simulate_page(request: Request) -> Response:
    """Return the simulated rise with the motors of the form (at first, motors at the rating)."""
    query = request.query_params
    patient_form = forms.read(query)
    values = {name: query.get(name, default).strip() for name, default in CONTROL_DEFAULTS.items()}
    if values["controller"] not in ("computed_torque", "pd"):
        values["controller"] = "computed_torque"
    errors: dict[str, str] = {}
    context: dict[str, Any] = {
        "version": __version__,
        "today": datetime.now(UTC).date().isoformat(),
        "query": request.url.query,
        "motor_fields": MOTOR_FIELDS,
        "result": None,
        "patient_hidden": [
            (k, v) for k, v in patient_form.values.items() if v and k != "submitted" and k in query
        ],
    }
    estimate_request = forms.to_request(patient_form) if patient_form.submitted else None
    if estimate_request is None:  # opened directly, or a patient typed here that needs fixing
        errors.update(patient_form.errors)
        context["form"] = forms.Form(values={**patient_form.values, **values}, errors=errors)
        return _render(request, context, errors)
    context["patient"] = estimate_request.patient
    try:
        rated: MotorsIn | None = rated_motors(estimate_request)
    except InputError as exc:
        rated = None
        errors["patient"] = exc.message
    for joint in JOINTS:
        motor = getattr(rated, joint) if rated is not None else None
        for suffix, key, _, _ in MOTOR_FIELDS:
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
            errors[field + "_peak" if field in JOINTS else "rate"] = exc.message
        else:
            context.update(
                result=response,
                seat_off_s=simulation.request.motion.phase1_duration_s,
                **_charts_for(response, simulation.request.motion.phase1_duration_s),
            )
    return _render(request, context, errors)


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


def _render(request: Request, context: dict[str, Any], errors: dict[str, str]) -> Response:
    response: Response = TEMPLATES.TemplateResponse(
        request, "simulate.html", context, status_code=422 if errors else 200
    )
    response.headers["Cache-Control"] = "no-store"
    return response
