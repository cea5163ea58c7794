"""What the device profile pages show of a profile: its rows in words and units, and what changed.

A profile reads as rows (label, value with its unit), in the form's order, so one version
can be shown whole and two compared row by row: the history's "what changed", and the
current version beside the values of an edit that came too late.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

from app.contract.profiles import DeviceProfileIn, DeviceProfileOut, DeviceProfileVersionOut
from app.i18n import _
from app.service.estimate import device_of
from app.web import motor_fields, words
from app.web.form_fields import BY_NAME, DEVICE_LABELS, REPLACES, REPLACES_LABELS
from app.web.profile_form import shown
from estimator.errors import InputError
from estimator.joints import JOINTS

#: Each part value's form field suffix and its key in the contract.
_PART_KEYS: Final = (("mass", "mass_kg"), ("com", "com_from_joint_m"), ("inertia", "inertia_kg_m2"))


@dataclass(frozen=True)
class Row:
    """One value of a profile: a key to compare by, its label, and the value in words with its unit."""

    key: str
    label: str
    value: str


@dataclass(frozen=True)
class Change:
    """One row that differs between two versions: its label and both values ("" where absent)."""

    label: str
    before: str
    after: str


def as_profile(stored: DeviceProfileOut | DeviceProfileVersionOut) -> DeviceProfileIn:
    """Return a stored profile (current or a version) as the contract takes one."""
    return DeviceProfileIn.model_validate(
        {
            "name": stored.name,
            "device": stored.device,
            "actuators": stored.actuators,
            "safety_factor": stored.safety_factor,
            "notes": stored.notes,
        }
    )


def _with_unit(value: float, unit: str, scale: int = 1) -> str:
    """Return a value and its unit as the pages write them: "2 kg", "90 %", and a ratio "100:1"."""
    return f"{shown(value, scale)}{'' if unit.startswith(':') else ' '}{unit}".strip()


def _device_rows(profile: DeviceProfileIn) -> list[Row]:
    device, labels = profile.device, words.PROFILE_ROWS
    rows = [Row("kind", _(labels["kind"]), _(DEVICE_LABELS[device.kind]))]
    if device.name:
        rows.append(Row("device_name", _(labels["device_name"]), device.name))
    legs = device.legs or ("one" if device.kind == "prosthesis" else "both")
    rows.append(Row("legs", _(labels["legs"]), _(words.LEGS[legs])))
    if device.side:
        rows.append(Row("side", _(labels["side"]), _(words.SIDES[device.side])))
    if device.replaces:
        choice = next((k for k, v in REPLACES.items() if set(v) == set(device.replaces)), None)
        text = _(REPLACES_LABELS[choice]) if choice else ", ".join(device.replaces)
        rows.append(Row("replaces", _(labels["replaces"]), text))
    if device.residual_length_fraction is not None:
        rows.append(
            Row("residual", _(labels["residual"]), _with_unit(device.residual_length_fraction, "%", 100))
        )
    seen: dict[str, int] = {}
    for part in device.parts:
        n = seen[part.segment] = seen.get(part.segment, 0) + 1
        for suffix, key in _PART_KEYS:
            value = getattr(part, key)
            if value is None and suffix != "mass":
                continue
            field = BY_NAME[f"dev_{part.segment}_{suffix}"]
            unit = field.unit if suffix != "mass" else "kg"
            rows.append(
                Row(
                    f"part.{part.segment}.{n}.{suffix}",
                    words.part_row(field.label, n),
                    _with_unit(value, unit),
                )
            )
    return rows


def _joint_rows(profile: DeviceProfileIn) -> list[Row]:
    rows = []
    for joint in JOINTS:
        actuator = profile.actuators.get(joint)
        if actuator is None:
            rows.append(Row(f"{joint}.motor", words.joint_row(joint, "motor"), _(words.UNPOWERED)))
            continue
        motor = actuator.motor
        rows.append(Row(f"{joint}.motor", words.joint_row(joint, "motor"), motor.name))
        for suffix, key, label, unit in motor_fields.MOTOR_FIELDS:
            value = getattr(motor, key)
            text = (
                _(words.NOT_GIVEN)
                if value is None
                else _with_unit(value, unit, 100 if suffix == "eff" else 1)
            )
            rows.append(Row(f"{joint}.{suffix}", words.joint_row(joint, label.lower()), text))
        rows.append(
            Row(f"{joint}.count", words.joint_row(joint, "actuators on each leg"), str(actuator.actuators))
        )
    return rows


def rows(profile: DeviceProfileIn) -> list[Row]:
    """Return every value of ``profile`` as a row, in the form's order."""
    labels = words.PROFILE_ROWS
    return [
        Row("name", _(labels["name"]), profile.name),
        Row("safety_factor", _(labels["safety_factor"]), _with_unit(profile.safety_factor, words.TIMES)),
        *_device_rows(profile),
        *_joint_rows(profile),
        Row("notes", _(labels["notes"]), profile.notes or _(words.NOT_GIVEN)),
    ]


def changes(before: list[Row], after: list[Row]) -> list[Change]:
    """Return the rows that differ from ``before`` to ``after``, in ``after``'s order, then those removed."""
    old = {row.key: row for row in before}
    new = {row.key: row for row in after}
    out = [Change(row.label, old[row.key].value if row.key in old else "", row.value) for row in after]
    out += [Change(row.label, row.value, "") for row in before if row.key not in new]
    return [c for c in out if c.before != c.after]


@dataclass(frozen=True)
class VersionChanges:
    """One version and what it changed from the version before it (version 1: nothing before)."""

    version: DeviceProfileVersionOut
    changes: list[Change]


def history(versions: list[DeviceProfileVersionOut]) -> list[VersionChanges]:
    """Return each version with what it changed, the newest first."""
    out, before = [], None
    for version in versions:
        now = rows(as_profile(version))
        out.append(VersionChanges(version, [] if before is None else changes(before, now)))
        before = now
    return out[::-1]


@dataclass(frozen=True)
class Listed:
    """A profile as the list shows it: its current version and its device's whole mass."""

    profile: DeviceProfileOut
    #: Every part of the device on every leg worn; None when the device cannot be worn as stored. [kg]
    total_mass_kg: float | None


def listed(profiles: list[DeviceProfileOut]) -> list[Listed]:
    """Return the profiles as the list shows them."""
    out = []
    for profile in profiles:
        try:
            worn = device_of(profile.device)
        except InputError:
            worn = None
        out.append(Listed(profile, None if worn is None else worn.total_mass_kg))
    return out
