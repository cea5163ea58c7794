"""The form's Device section: what the patient wears, to the contract's ``device`` and back.

Only the chosen kind's inputs are read (the page shows only those): legs for an
exoskeleton; the leg, what it replaces and the residual limb for a prosthesis. A part is a
segment whose mass is given; its centre and inertia are optional. A refusal of the contract's
``device`` is named back to the field that filled it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Final

from app.i18n import _
from app.web.form_fields import (
    DEVICE_FIELDS,
    DEVICE_LABELS,
    DEVICE_PART_FIELDS,
    PART_LABELS,
    REPLACES,
    REPLACES_LABELS,
)
from app.web.units import KG_PER_LB
from estimator.device import PART_SEGMENTS

if TYPE_CHECKING:
    from app.web.forms import Form

#: The Device section's fields (templates/_device.html), as a page other than the calculator keeps them.
SECTION_FIELDS: Final = (
    "device",
    "device_name",
    "device_legs",
    "side",
    "replaces",
    "device_unit",
    *(f.name for f in DEVICE_FIELDS),
)


def section_context(values: Mapping[str, str]) -> dict[str, Any]:
    """Return what the Device section's template reads besides the form, for the ``values`` typed."""
    return {
        "device_labels": DEVICE_LABELS,
        "replaces_labels": REPLACES_LABELS,
        "device_part_fields": DEVICE_PART_FIELDS,
        "device_unit": values["device_unit"],
    }


def device_request(form: Form) -> dict[str, Any] | None:
    """Return the contract's device of the Device section, None for nothing worn.

    ``form.part_segments`` becomes the segments of the request's parts, in its order.
    """
    v = form.values
    form.part_segments = []
    kind = v["device"]
    if kind == "none":
        return None
    device: dict[str, Any] = {"kind": kind}
    if v["device_name"] and "device_name" not in form.errors:
        device["name"] = v["device_name"]
    one_leg = kind == "prosthesis" or v["device_legs"] == "one"
    if kind == "exoskeleton":
        device["legs"] = v["device_legs"]
    if one_leg and v["side"]:
        device["side"] = v["side"]
    if kind == "prosthesis":
        device["replaces"] = list(REPLACES[v["replaces"]])
        residual = form.number("residual")
        if residual is not None:
            device["residual_length_fraction"] = residual / 100.0
    factor = KG_PER_LB if v["device_unit"] == "lb" else 1.0
    parts = []
    for segment in PART_SEGMENTS:
        mass, com, inertia = (form.number(f"dev_{segment}_{key}") for key in ("mass", "com", "inertia"))
        if mass is None:
            if f"dev_{segment}_mass" not in form.errors and (
                v[f"dev_{segment}_com"] or v[f"dev_{segment}_inertia"]
            ):
                form.refuse(
                    f"dev_{segment}_mass",
                    _("Enter the {part} part's mass, or clear its centre and inertia.").format(
                        part=_(PART_LABELS[segment]).lower()
                    ),
                )
            continue
        part: dict[str, Any] = {"segment": segment, "mass_kg": mass * factor}
        if com is not None:
            part["com_from_joint_m"] = com
        if inertia is not None:
            part["inertia_kg_m2"] = inertia
        parts.append(part)
        form.part_segments.append(segment)
    if not parts and not any(f"dev_{s}_mass" in form.errors for s in PART_SEGMENTS):
        form.refuse(
            "dev_thigh_mass",
            f"Enter the mass of at least one part of the {kind}: its weight is what it costs.",
        )
    device["parts"] = parts
    return device


def device_field(path: str, kind: str, part_segments: list[str]) -> str:
    """Return the form field that fills ``path`` of the contract's device (``parts.1.mass_kg``).

    A part is named by its index in the request, the index of a segment's part in
    ``part_segments``; ``kind`` is the device chosen.
    """
    parts = path.split(".")
    if parts[0] == "parts" and len(parts) > 1 and parts[1].isdigit():
        index, leaf = int(parts[1]), parts[2] if len(parts) > 2 else "mass_kg"
        segment = part_segments[index] if index < len(part_segments) else PART_SEGMENTS[0]
        key = {"com_from_joint_m": "com", "inertia_kg_m2": "inertia"}.get(leaf, "mass")
        return f"dev_{segment}_{key}"
    if parts[0] == "residual_length_fraction":
        return "residual"
    if parts[0] == "replaces":
        return "replaces"
    if parts[0] == "name":
        return "device_name"
    if parts[0] in ("legs", "side"):
        return "device_legs" if kind == "exoskeleton" else "side"
    return "device"
