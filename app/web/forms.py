"""The technician's form: values as typed, in their units, to a contract request and back.

The form is a plain GET form, so a result page can be bookmarked and printed. Every value
is kept as typed to re-show it; numbers are converted exactly to SI (1 lb = 0.45359237 kg,
1 in = 0.0254 m) and the request is validated by the same schema as the API, so the limits
are the contract's. A refused value comes back as a message next to its field, in the unit
the technician chose. The fields themselves are in :mod:`app.web.form_fields`, the Device
section in :mod:`app.web.device_form`, the units in :mod:`app.web.units`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from decimal import Decimal
from typing import Any, Final, get_args

import annotated_types
from pydantic import BaseModel, ValidationError

from app.contract.device import DeviceIn
from app.contract.estimate import HEIGHT_LIMITS_M, EstimateRequest
from app.contract.words import model_schema, page_message
from app.i18n import N_, _
from app.web import slips, units
from app.web.device_form import device_field, device_request
from app.web.form_fields import (
    BY_NAME,
    CHOICES,
    FIELD_NAMES,
    NUMBERS,
    PACES,
    PERCENT,
    PHASE1_SHARE,
    POSTURE_FIELDS,
    SEGMENT_FIELDS,
    TEXTS,
    field_for,
    noun,
)
from app.web.units import KG_PER_LB, M_PER_IN


@dataclass
class Form:
    """What was typed, and what was wrong with it.

    Attributes
    ----------
    values : dict of str to str
        Every field as typed (choices defaulted).
    errors : dict of str to str
        Field name to a message saying what is allowed.
    """

    values: dict[str, str]
    errors: dict[str, str] = field(default_factory=dict)
    #: The segment of each part in the request last made (``device.parts[i]``), in order.
    part_segments: list[str] = field(default_factory=list)

    @property
    def submitted(self) -> bool:
        """True when the technician sent the form (a body mass is its first field)."""
        return "mass" in self.values and self.values.get("submitted", "") == "1"

    def refuse(self, name: str, message: str) -> None:
        """Record the first message for field ``name``, the errors kept in the form's order."""
        if name in self.errors:
            return
        self.errors[name] = message
        order = {n: i for i, n in enumerate(FIELD_NAMES)}
        self.errors = dict(sorted(self.errors.items(), key=lambda item: order.get(item[0], len(order))))

    def field_of(self, path: str) -> str:
        """Return the form field that fills contract field ``path`` of the request last made.

        A device part is named by its index in the request (``device.parts[1].mass_kg``, or
        the schema's location ``device.parts.1.mass_kg``), the index of a segment's part.
        """
        if path.startswith("device."):
            return device_field(
                path.removeprefix("device.").replace("[", ".").replace("]", ""),
                self.values.get("device", ""),
                self.part_segments,
            )
        return field_for(path, self.values)

    def number(self, name: str) -> float | None:
        """Return field ``name`` as a number, or None if empty or refused (and then say why)."""
        if name in self.errors:
            return None
        value, wanted = _typed_number(self.values.get(name, ""))
        if wanted:
            example = _(", for example 72.5") if name == "mass" and wanted == N_("a number") else ""
            self.refuse(
                name,
                _("Enter {noun} as {wanted}{example}.").format(
                    noun=noun(name), wanted=_(wanted), example=example
                ),
            )
        return value


def read(query: Mapping[str, str]) -> Form:
    """Return the form as typed (unknown parameters ignored, choices defaulted)."""
    values = {name: str(query.get(name, "")).strip() for name in FIELD_NAMES}
    for name in TEXTS:
        values[name] = values[name][:200]  # a name, re-shown as typed; the contract allows 80
    for name, allowed in CHOICES.items():
        if values[name] not in allowed:
            values[name] = allowed[0]
    for name in ASKED:
        values[slips.sure(name)] = str(query.get(slips.sure(name), "")).strip()
    values["submitted"] = "1" if "mass" in query else ""
    return Form(values)


#: Per-cent fields a fraction is easily typed in: 0.3 asks whether 30 % was meant.
ASKED: Final = ("assist", "eff")


@dataclass(frozen=True)
class Bound:
    """One end of a contract field's range: its value and whether the value itself is allowed."""

    value: float
    inclusive: bool


def _limits(path: str) -> tuple[Bound | None, Bound | None]:
    """Return the contract's (lowest, highest) bound of ``path``."""
    model: Any = EstimateRequest
    info = None
    for part in path.split("."):
        info = model.model_fields[part]
        inner = [
            a
            for a in (info.annotation, *get_args(info.annotation))
            if isinstance(a, type) and issubclass(a, BaseModel)
        ]
        model = inner[0] if inner else None
    lo = hi = None
    if info is None:
        raise ValueError(f"{path!r} names no field of EstimateRequest")
    metadata = list(info.metadata)
    for arg in get_args(info.annotation):  # Optional[Annotated[float, Field(...)]]
        metadata += list(getattr(arg, "__metadata__", ()))
        for meta in getattr(arg, "__metadata__", ()):
            metadata += list(getattr(meta, "metadata", ()))
    for meta in metadata:
        if isinstance(meta, annotated_types.Ge):
            lo = Bound(float(meta.ge), inclusive=True)  # type: ignore[arg-type]
        if isinstance(meta, annotated_types.Gt):
            lo = Bound(float(meta.gt), inclusive=False)  # type: ignore[arg-type]
        if isinstance(meta, annotated_types.Le):
            hi = Bound(float(meta.le), inclusive=True)  # type: ignore[arg-type]
        if isinstance(meta, annotated_types.Lt):
            hi = Bound(float(meta.lt), inclusive=False)  # type: ignore[arg-type]
    return lo, hi


def plain(x: float, digits: int = 3) -> str:
    """Return ``x`` to ``digits`` significant digits as a plain number (10000, not 1e+04)."""
    return format(Decimal(f"{x:.{digits}g}"), "f")


def _range_message(name: str, values: Mapping[str, str]) -> str:
    """Return 'Enter <field> from <lo> to <hi> <unit>.' in the unit the technician chose.

    An open end reads "above" or "below": the message offers only what the rule takes.
    """
    lo, hi = _limits(BY_NAME[name].path)
    factor, unit = display_unit(name, values)
    named = _("the height") if name.startswith("height") else noun(name)
    if lo is not None and hi is not None and lo.inclusive and hi.inclusive:
        span = _("from {low} to {high}").format(low=plain(lo.value / factor), high=plain(hi.value / factor))
    else:
        ends = []
        if lo is not None:
            lower = _("at least {value}") if lo.inclusive else _("above {value}")
            ends.append(lower.format(value=plain(lo.value / factor)))
        if hi is not None:
            upper = _("at most {value}") if hi.inclusive else _("below {value}")
            ends.append(upper.format(value=plain(hi.value / factor)))
        span = ends[0] if len(ends) == 1 else _("{lower} and {upper}").format(lower=ends[0], upper=ends[1])
    return _("Enter {noun} {span}.").format(noun=named, span=f"{span} {_(unit)}".strip())


def display_unit(name: str, values: Mapping[str, str]) -> tuple[float, str]:
    """Return (SI value per displayed unit, unit text) of field ``name`` as set in the form."""
    if name == "mass":
        return (KG_PER_LB, "lb") if values.get("mass_unit") == "lb" else (1.0, "kg")
    if name in ("height", "height_ft", "height_in"):
        unit = values.get("height_unit")
        if unit == "ftin":
            return M_PER_IN, N_("in in total")
        return (0.01, "cm") if unit == "cm" else (1.0, "m")
    if name == "seat":
        return (M_PER_IN, "in") if values.get("seat_unit") == "in" else (0.01, "cm")
    if name in PERCENT:
        return 0.01, "%"
    if name.startswith("dev_") and name.endswith("_mass"):
        return (KG_PER_LB, "lb") if values.get("device_unit") == "lb" else (1.0, "kg")
    return 1.0, BY_NAME[name].unit


def _typed_number(text: str) -> tuple[float | None, str]:
    """Return the number typed (decimal comma accepted; None when empty) and, if refused, what to enter."""
    text = text.strip().replace(",", ".")
    if not text:
        return None, ""
    try:
        value = float(text)
    except ValueError:
        return None, N_("a number")
    return (value, "") if math.isfinite(value) else (None, N_("a finite number"))


def page_number(text: str, noun: str, name: str, errors: dict[str, str]) -> float | None:
    """Return a number typed on a sizing page (decimal comma accepted), None when empty.

    Refused, ``errors[name]`` says so naming the field by ``noun`` ("the heaviest body
    mass"), as the calculator's own messages do, so two refusals never read the same.
    """
    value, wanted = _typed_number(text)
    if wanted:
        errors.setdefault(name, _("Enter {noun} as {wanted}.").format(noun=noun, wanted=_(wanted)))
    return value


def _within(path: str, x: float) -> bool:
    """Return True when the contract takes ``x`` (in its own unit) for ``path``."""
    lo, hi = _limits(path)
    above = lo is None or x > lo.value or (lo.inclusive and x == lo.value)
    below = hi is None or x < hi.value or (hi.inclusive and x == hi.value)
    return above and below


def _asked_percent(form: Form, name: str, value: float) -> bool:
    """Return True when per-cent field ``name`` looks typed as a fraction: then it is asked about."""
    path = BY_NAME[name].path
    question = slips.percent(name, noun(name), value, form.values, lambda x: _within(path, x / 100.0))
    if question is not None:
        form.refuse(name, question)
    return question is not None


def _height_m(form: Form) -> float | None:
    if form.values["height_unit"] == "ftin":
        feet, inches = form.number("height_ft"), form.number("height_in")
        if "height_ft" in form.errors or "height_in" in form.errors:
            return None
        if feet is None and inches is None:
            form.refuse("height_ft", _("Enter the height (feet and inches)."))
            return None
        return units.feet_and_inches(feet, inches)
    value = form.number("height")
    if value is None:
        form.refuse("height", _("Enter the height."))
        return None
    unit = form.values["height_unit"]
    question = slips.height("height", value, unit, form.values["height"], HEIGHT_LIMITS_M)
    if question is not None:
        form.refuse("height", question)
        return None
    return units.metres(value, unit)


def _put(target: dict[str, Any], path: str, value: float | str) -> None:
    *parents, leaf = path.split(".")
    for part in parents:
        target = target.setdefault(part, {})
    target[leaf] = value


#: The fields a patient cannot be made without.
PATIENT_FIELDS: Final = ("mass", "height", "height_ft", "height_in", "sex")


def _data(form: Form) -> dict[str, Any]:
    """Return the contract request of the accepted values, refusing what cannot be read.

    A field already refused is left out, so the contract's default stands in for it.
    """
    v = form.values
    request: dict[str, Any] = {"patient": {"sex": v["sex"], "anthropometry": v["table"]}}
    mass = form.number("mass")
    if mass is None:
        form.refuse("mass", _("Enter the body mass."))
    else:
        request["patient"]["body_mass_kg"] = units.kilograms(mass, v["mass_unit"])
    height = _height_m(form)
    if height is not None:
        request["patient"]["height_m"] = height
    if not v["sex"]:
        form.refuse("sex", _("Choose female or male (it selects the segment table)."))
    if v["pace"] != "custom":
        total = PACES[v["pace"]]
        _put(request, "motion.phase1_duration_s", PHASE1_SHARE * total)
        _put(request, "motion.phase2_duration_s", (1.0 - PHASE1_SHARE) * total)
    seat = form.number("seat")
    if seat is not None:
        _put(request, "motion.seat_height_m", seat * (M_PER_IN if v["seat_unit"] == "in" else 0.01))
    _put(request, "rating.leg_share", 1.0 if v["legs"] == "one" else 0.5)
    _put(request, "motion.trajectory", v["trajectory"])
    for f in NUMBERS:
        if f.name in ("mass", "height", "height_ft", "height_in", "seat"):
            continue
        if f.name in ("t1", "t2") and v["pace"] != "custom":
            continue
        value = form.number(f.name)  # empty: the contract's default, as the hints say
        if value is not None and f.name in ASKED and _asked_percent(form, f.name, value):
            continue
        if value is not None:
            _put(request, f.path, value / 100.0 if f.name in PERCENT else value)
    device = device_request(form)
    if device is not None:
        request["device"] = device
    return request


def refuse_contract(form: Form, err: Mapping[str, Any]) -> None:
    """Name one refusal of the contract (an EstimateRequest location) beside the field that filled it."""
    name = form.field_of(".".join(str(p) for p in err["loc"]))
    words = (
        _("Shorten the device's name to at most {n} characters.").format(
            n=err.get("ctx", {}).get("max_length")
        )
        if name == "device_name"
        else page_message(err, model_schema(EstimateRequest), _("the value"))
    )
    form.refuse(name, _range_message(name, form.values) if name in BY_NAME else words)


def device_in(form: Form) -> DeviceIn | None:
    """Return the Device section's device as the contract takes it, None for nothing worn.

    The device is checked on its own, so a page that takes one besides other fields (the
    population) names its refusals in ``form.errors`` as the calculator does, every one at
    once (the values already refused are left out); then None.
    """
    device = device_request(form)
    if device is None:
        return None
    try:
        checked = DeviceIn.model_validate(device)
    except ValidationError as exc:
        for err in exc.errors(include_url=False, include_input=False):
            refuse_contract(form, {**err, "loc": ("device", *err["loc"])})
        return None
    return None if form.errors else checked


def accepted_request(form: Form) -> EstimateRequest | None:
    """Return the request of the values the contract accepts, every refused one in ``form.errors``.

    Every field is read and checked in one go, so the technician hears of every refused value
    at once; the refused ones are left to their defaults, so the rest can still be checked
    further (by the estimator). None when the patient itself was refused.
    """
    try:
        return EstimateRequest.model_validate(_data(form))
    except ValidationError as exc:
        for err in exc.errors(include_url=False, include_input=False):
            refuse_contract(form, err)
    if any(name in form.errors for name in PATIENT_FIELDS):
        return None
    try:
        return EstimateRequest.model_validate(_data(form))
    except ValidationError:  # a refusal that names no form field: nothing more to check
        return None


def to_request(form: Form) -> EstimateRequest | None:
    """Return the contract request the form describes, or None with ``form.errors`` filled."""
    request = accepted_request(form)
    return None if form.errors else request


@dataclass(frozen=True)
class Entered:
    """A value typed under Advanced, for the report: it replaced a table value or a default.

    Attributes
    ----------
    label : str
        The field's label.
    value : str
        The number as typed (a decimal comma read as a point).
    unit : str
        Its unit.
    table : str or None
        The table's value it replaced, in the same unit; None for postures (defaults or
        solved angles, in the postures row of the report).
    """

    label: str
    value: str
    unit: str
    table: str | None


def entered_advanced(values: Mapping[str, str], table: Mapping[str, str]) -> list[Entered]:
    """Return the values typed under Advanced in the form's order, each with its table value."""
    return [
        Entered(f.label, values[f.name].replace(",", "."), f.unit, table.get(f.name))
        for f in (*SEGMENT_FIELDS, *POSTURE_FIELDS)
        if values.get(f.name)
    ]
