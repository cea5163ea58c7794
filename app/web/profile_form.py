"""The device profile form (``/devices/new``, ``/devices/{id}/edit``): values as typed to a profile and back.

The device is the calculator's Device section, read by its own code (:mod:`app.web.device_form`,
:func:`app.web.forms.device_in`), so its fields, units and messages are the calculator's. Each
joint (ankle, knee, hip) is powered or not; a powered one has its motor and gearbox (the motor
check's fields, :mod:`app.web.motor_fields`) and how many actuators act there on each leg.
The profile is validated by the contract's own :class:`~app.contract.profiles.DeviceProfileIn`,
each refusal named beside the field that filled it, in the page's words (:mod:`app.web.words`).

Back from a stored profile, each segment's parts show as the one part the form has per
segment. Several parts on one segment are combined where that is exact (all with a centre, or
none: the same mass, centre and inertia about it); a device whose parts cannot be combined
exactly is not shown in the form (:func:`values_of` says why), so saving never changes it
unasked.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from decimal import Decimal
from typing import Any, Final

from pydantic import ValidationError

from app.contract.device import DeviceIn, DevicePartIn
from app.contract.profiles import ActuatorIn, DeviceProfileIn, too_small
from app.contract.words import model_schema, page_message
from app.i18n import _
from app.web import forms, motor_fields, words
from app.web.device_form import SECTION_FIELDS
from estimator.device import PART_SEGMENTS
from estimator.joints import JOINTS

#: The profile's own fields, before the device.
OWN_FIELDS: Final = ("name", "notes", "safety_factor")


def joint_fields(joint: str) -> tuple[str, ...]:
    """Return the form fields of ``joint``'s actuators: powered, motor name, motor values, count."""
    motor = tuple(f"{joint}_{suffix}" for suffix, *_ in motor_fields.MOTOR_FIELDS)
    return (f"{joint}_powered", f"{joint}_motor", *motor, f"{joint}_count")


#: Every field in the order the form shows them, the refusals listed in it.
FIELD_ORDER: Final = (
    *OWN_FIELDS,
    *SECTION_FIELDS,
    "powered",
    *(name for joint in JOINTS for name in joint_fields(joint)),
)
#: What a new profile's form shows at first.
NEW_VALUES: Final = {
    "safety_factor": "1.5",
    "device": "exoskeleton",
    "device_legs": "both",
    "device_unit": "kg",
    **{f"{joint}_count": "1" for joint in JOINTS},
}


def read(posted: Mapping[str, Any]) -> forms.Form:
    """Return the form as typed: its own fields stripped, the Device section's read as the calculator does."""
    values = {name: str(posted.get(name, "")).strip() for name in FIELD_ORDER if name != "powered"}
    typed = forms.read({k: v for k, v in posted.items() if isinstance(v, str)}).values
    values.update({name: typed[name] for name in SECTION_FIELDS})
    for joint in JOINTS:
        values[f"{joint}_powered"] = "1" if values[f"{joint}_powered"] == "1" else ""
    return forms.Form(values)


def new_form() -> forms.Form:
    """Return the form of a new profile, its defaults filled in."""
    return read(NEW_VALUES)


def _ordered(form: forms.Form) -> None:
    order = {name: i for i, name in enumerate(FIELD_ORDER)}
    form.errors = dict(sorted(form.errors.items(), key=lambda item: order.get(item[0], len(order))))


def _actuators(values: Mapping[str, str], errors: dict[str, str]) -> dict[str, Any]:
    """Return the contract's ``actuators`` of the powered joints as typed (refusals in ``errors``)."""
    actuators: dict[str, Any] = {}
    for joint in JOINTS:
        if values[f"{joint}_powered"] != "1":
            continue
        motor: dict[str, Any] = {
            "name": values[f"{joint}_motor"],
            **motor_fields.read(values, f"{joint}_", words.motor_owner(joint), errors),
        }
        count = forms.page_number(
            values[f"{joint}_count"], words.actuator_count(joint), f"{joint}_count", errors
        )
        actuator: dict[str, Any] = {"motor": motor}
        if count is not None:
            actuator["actuators"] = int(count) if count.is_integer() else count
        actuators[joint] = actuator
    if not actuators:
        errors["powered"] = _(words.NO_POWERED_JOINT)
    return actuators


def _field_and_words(err: Mapping[str, Any]) -> tuple[str, str]:
    """Return the field and the page's words for one refusal of :class:`DeviceProfileIn`."""
    loc = tuple(str(p) for p in err["loc"])
    kind = str(err.get("type", ""))
    schema = model_schema(DeviceProfileIn)
    if loc[0] == "name":
        if kind == "string_too_short":
            return "name", _(words.NAME_MISSING)
        return "name", words.name_too_long() if kind == "string_too_long" else _(words.NAME_ONE_LINE)
    if loc[0] == "notes":
        return "notes", words.notes_too_long()
    if loc[0] == "safety_factor":
        return "safety_factor", page_message(err, schema, _(words.SAFETY_FACTOR), unit="")
    if loc[0] == "actuators" and len(loc) >= 3 and loc[1] in JOINTS:
        joint = loc[1]
        if loc[2] == "actuators":
            return f"{joint}_count", page_message(err, schema, words.actuator_count(joint), unit="")
        if loc[3:4] == ("name",):
            return f"{joint}_motor", words.motor_name_missing(joint)
        return motor_fields.refusal(err, schema, loc[3:], f"{joint}_", words.motor_owner(joint))
    return "powered", _(words.NO_POWERED_JOINT)


def _too_small(form: forms.Form, profile: DeviceProfileIn) -> None:
    """Refuse the motors too small to be a joint's actuator (the contract's rule), in the page's words."""
    for problem in too_small(profile):
        _actuators, joint, _motor, key = problem.field.split(".")
        motor = profile.actuators[joint].motor  # type: ignore[index]
        if key == "peak_torque_nm":
            at_joint = motor.peak_torque_nm * motor.gear_ratio * motor.gear_efficiency
            form.errors.setdefault(f"{joint}_peak", words.too_weak(joint, at_joint))
        else:
            form.errors.setdefault(
                f"{joint}_speed", words.too_slow(joint, motor.max_speed_rpm / motor.gear_ratio)
            )


def profile_of(form: forms.Form) -> DeviceProfileIn | None:
    """Return the profile the form describes, or None with every refusal in ``form.errors``, in order."""
    values = form.values
    worn = forms.Form(values={name: values[name] for name in SECTION_FIELDS})
    device: DeviceIn | None = None
    if values["device"] == "none":
        form.errors["device"] = _(words.KIND_MISSING)
    else:
        device = forms.device_in(worn)
        form.errors.update(worn.errors)
    safety = forms.page_number(values["safety_factor"], _(words.SAFETY_FACTOR), "safety_factor", form.errors)
    body: dict[str, Any] = {
        "name": values["name"],
        "notes": values["notes"],
        "device": device or {"kind": "exoskeleton"},
        "actuators": _actuators(values, form.errors),
    }
    if safety is not None:
        body["safety_factor"] = safety
    try:
        profile = DeviceProfileIn.model_validate(body)
    except ValidationError as exc:
        for err in exc.errors(include_url=False, include_input=False):
            name, message = _field_and_words(err)
            form.errors.setdefault(name, message)
        profile = None
    if profile is not None and device is not None:
        _too_small(form, profile)
    _ordered(form)
    return None if form.errors else profile


def shown(value: float, scale: int = 1) -> str:
    """Return a stored number as the form shows it (times ``scale``): its shortest digits, no exponent."""
    text = format(Decimal(repr(value)) * scale, "f")
    return text.rstrip("0").rstrip(".") if "." in text else text


def combined(parts: Sequence[DevicePartIn]) -> DevicePartIn | None:
    """Return the parts on one segment as one part with the same mass, centre and inertia; None if not exact.

    Exact when every part has a centre (the masses' centre, and the inertia about it by the
    parallel-axis theorem) or none has (all at the middle of the link, their inertias added).
    """
    if len(parts) == 1:
        return parts[0]
    mass = sum(p.mass_kg for p in parts)
    inertias = [p.inertia_kg_m2 for p in parts]
    inertia = None if all(i is None for i in inertias) else sum(i or 0.0 for i in inertias)
    centres = [p.com_from_joint_m for p in parts]
    if all(c is None for c in centres):
        return DevicePartIn(
            segment=parts[0].segment,
            mass_kg=_digits(mass),
            inertia_kg_m2=None if inertia is None else _digits(inertia),
        )
    if any(c is None for c in centres) or mass <= 0.0:
        return None
    centre = sum(p.mass_kg * (p.com_from_joint_m or 0.0) for p in parts) / mass
    spread = sum(p.mass_kg * ((p.com_from_joint_m or 0.0) - centre) ** 2 for p in parts)
    return DevicePartIn(
        segment=parts[0].segment,
        mass_kg=_digits(mass),
        com_from_joint_m=_digits(centre),
        inertia_kg_m2=_digits((inertia or 0.0) + spread),
    )


def _digits(value: float) -> float:
    """Return a combined value to 12 significant digits: 0.25 m, not the sums' 0.24999999999999997."""
    return float(f"{value:.12g}")


def _device_values(device: DeviceIn) -> tuple[dict[str, str], list[str]]:
    """Return the Device section's values of ``device`` and the segments whose parts were combined.

    Raises ValueError naming a segment whose parts cannot be combined exactly.
    """
    values = {
        "device": device.kind,
        "device_name": device.name or "",
        "device_legs": device.legs if device.kind == "exoskeleton" and device.legs else "both",
        "side": device.side or "",
        "replaces": "shank_foot" if "shank" in device.replaces else "foot",
        "residual": ""
        if device.residual_length_fraction is None
        else shown(device.residual_length_fraction, 100),
        "device_unit": "kg",
    }
    merged = []
    for segment in PART_SEGMENTS:
        on = [p for p in device.parts if p.segment == segment]
        part = combined(on) if on else None
        if on and part is None:
            raise ValueError(segment)
        if len(on) > 1:
            merged.append(segment)
        for key, value in (
            ("mass", part.mass_kg if part else None),
            ("com", part.com_from_joint_m if part else None),
            ("inertia", part.inertia_kg_m2 if part else None),
        ):
            values[f"dev_{segment}_{key}"] = "" if value is None else shown(value)
    return values, merged


def _actuator_values(joint: str, actuator: ActuatorIn | None) -> dict[str, str]:
    if actuator is None:
        return {name: "" for name in joint_fields(joint)} | {f"{joint}_count": "1"}
    motor = actuator.motor
    values = {
        f"{joint}_powered": "1",
        f"{joint}_motor": motor.name,
        f"{joint}_count": str(actuator.actuators),
    }
    for suffix, key, *_unused in motor_fields.MOTOR_FIELDS:
        value = getattr(motor, key)
        values[f"{joint}_{suffix}"] = "" if value is None else shown(value, 100 if suffix == "eff" else 1)
    return values


def values_of(profile: DeviceProfileIn) -> tuple[forms.Form | None, list[str]]:
    """Return the form showing ``profile`` and the segments whose parts it shows combined.

    None (with the segment that could not be combined) when the form cannot show the device
    exactly.
    """
    try:
        device, merged = _device_values(profile.device)
    except ValueError as exc:
        return None, [str(exc)]
    values = {
        "name": profile.name,
        "notes": profile.notes,
        "safety_factor": shown(profile.safety_factor),
        **device,
    }
    for joint in JOINTS:
        values.update(_actuator_values(joint, profile.actuators.get(joint)))
    return read(values), merged
