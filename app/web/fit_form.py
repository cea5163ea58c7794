"""The fit page's form: the calculator's patient and pace, the assist, the duty cycle, the controller's rate.

A plain GET form like the calculator's, read by the calculator's rules (:mod:`app.web.forms`:
units, limits, messages), so a calculator's query opens the fit of the same patient. Of a
calculator's query only what describes the patient and their rise is kept: the device and
its rating come from the stored profile. What the calculator measured under Advanced
(segments, postures, the phase-2 motion) is not shown on the fit page but travels with it
as hidden fields, and counts.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Final

from pydantic import ValidationError

from app.contract import refusals
from app.contract.fit import DEFAULT_CONTROL_RATE_HZ, DEFAULT_RISES_PER_HOUR, FitRequest
from app.contract.words import model_schema, page_message
from app.i18n import gettext
from app.service.fit_words import FIELD_NOUNS, PROFILE_REFUSED
from app.web import forms
from app.web.form_fields import POSTURE_FIELDS, SEGMENT_FIELDS
from estimator.errors import InputError

#: The fields the fit page shows, of the calculator's.
SHOWN: Final = (
    "mass",
    "mass_unit",
    "height",
    "height_unit",
    "height_ft",
    "height_in",
    "sex",
    "table",
    "pace",
    "t1",
    "t2",
    "seat",
    "seat_unit",
    "assist",
)
#: The calculator's fields the page does not show but keeps: what was measured under Advanced.
CARRIED: Final = ("trajectory", *(f.name for f in (*SEGMENT_FIELDS, *POSTURE_FIELDS)))
#: The page's own fields and what they hold at first.
OWN: Final = {"rises": f"{DEFAULT_RISES_PER_HOUR:g}", "stand": "30", "rate": f"{DEFAULT_CONTROL_RATE_HZ:g}"}
#: Where each of the fit request's own fields is typed.
_OWN_PATHS: Final = {
    "duty_cycle.rises_per_hour": "rises",
    "duty_cycle.standing_dwell_s": "stand",
    "control_rate_hz": "rate",
    "assist_fraction": "assist",
}
#: The error key of a refusal of the stored device itself (no field of the page fills it).
PROFILE: Final = "profile"


@dataclass
class FitForm:
    """The fit page's form as typed, and the fit request it makes (None until it is whole)."""

    #: The fields as typed and what was refused, in the calculator's form.
    form: forms.Form
    #: The fit it asks for; None when not sent, or refused.
    request: FitRequest | None = None
    #: The profile's version asked for (``version`` in the query); None: the current one.
    version: int | None = None
    #: The fields kept but not shown: (name, value), as hidden inputs.
    carried: list[tuple[str, str]] = field(default_factory=list)


def read(query: Mapping[str, str]) -> FitForm:
    """Return the fit page's form of ``query``, its request made when the form was sent and is valid."""
    form = forms.read({name: query[name] for name in (*SHOWN, *CARRIED) if name in query})
    form.values.update({name: str(query.get(name, start)).strip()[:40] for name, start in OWN.items()})
    asked = str(query.get("version", ""))
    page = FitForm(
        form=form,
        version=int(asked) if asked.isdigit() and 0 < len(asked) < 10 else None,
        carried=[(name, form.values[name]) for name in CARRIED if query.get(name)],
    )
    if not form.submitted:
        return page
    patient = forms.accepted_request(form)
    own = _own_values(form)
    if patient is None or form.errors:
        return page
    body: dict[str, Any] = {
        "patient": patient.patient,
        "segments": patient.segments,
        "motion": patient.motion,
        "assist_fraction": patient.rating.assist_fraction,
        **own,
    }
    try:
        page.request = FitRequest.model_validate(body)
    except ValidationError as exc:
        schema = model_schema(FitRequest)
        for err in exc.errors(include_url=False, include_input=False):
            name = _OWN_PATHS.get(".".join(str(p) for p in err["loc"]), "rises")
            form.refuse(name, page_message(err, schema, gettext(FIELD_NOUNS.get(name, FIELD_NOUNS["rises"]))))
    return page


def _own_values(form: forms.Form) -> dict[str, Any]:
    """Return the duty cycle and rate typed, as the fit request takes them; refusals in ``form.errors``."""
    typed = {
        name: forms.page_number(form.values[name], gettext(FIELD_NOUNS[name]), name, form.errors)
        for name in OWN
    }
    duty = {
        key: value
        for key, value in (("rises_per_hour", typed["rises"]), ("standing_dwell_s", typed["stand"]))
        if value is not None
    }
    if typed["rises"] is None and "rises" not in form.errors:
        form.refuse("rises", gettext("Enter {noun}.").format(noun=gettext(FIELD_NOUNS["rises"])))
    out: dict[str, Any] = {"duty_cycle": duty}
    if typed["rate"] is not None:
        out["control_rate_hz"] = typed["rate"]
    return out


def refuse(form: forms.Form, exc: InputError) -> None:
    """Name the fit's refusal beside the field that filled it (the stored device's: at the top)."""
    for path in exc.fields:
        if path.startswith("device"):
            form.refuse(PROFILE, gettext(PROFILE_REFUSED).format(message=refusals.translated(exc.message)))
        else:
            form.refuse(_OWN_PATHS.get(path) or form.field_of(path), refusals.translated(exc.message))
