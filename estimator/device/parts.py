"""A device as the contract describes it: its kind, the legs it is worn on, and its parts.

:class:`Device` checks what it can without the patient when it is made (kind, legs,
replacements, each part's segment, mass and inertia); where a part's centre of mass lies on
the patient's link is checked when it is worn (:func:`estimator.device.worn_body.wear`).
Every refusal is an :class:`~estimator.errors.InputError` naming the contract field
(docs/design/contract.md, "Device").
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Final

from estimator.device.kinds import LEG_COUNT, LEGS, DeviceKind, Replacement, device_kind
from estimator.errors import InputError

#: Segments a part can ride on. Shank, thigh and foot parts are per leg it is worn on.
PART_SEGMENTS: Final = ("shank", "thigh", "hat", "foot")
#: The joint a part's ``com_from_joint_m`` is measured from: shank from the knee, thigh and
#: HAT from the hip (as the patient's own segments), foot forward from the ankle (x).
PART_REFERENCE: Final[Mapping[str, str]] = {
    "shank": "knee",
    "thigh": "hip",
    "hat": "hip",
    "foot": "ankle",
}
#: Segments of the moving chain (a foot part is fixed to the floor and moves with nothing).
MOVING_SEGMENTS: Final = ("shank", "thigh", "hat")
_LEG_WORDS: Final[Mapping[str, str]] = {"both": "both legs", "one": "one leg"}
#: Longest device name the contract accepts.
NAME_MAX_CHARS: Final = 80


@dataclass(frozen=True)
class DevicePart:
    """One part of a device, a rigid body on one segment."""

    #: "shank", "thigh", "hat" or "foot".
    segment: str
    #: Mass, per leg it is worn on for shank, thigh and foot parts. [kg]
    mass_kg: float
    #: Centre of mass along the segment from the joint in :data:`PART_REFERENCE` (foot: x ahead
    #: of the ankle, negative toward the heel); None puts it at the middle of the patient's
    #: segment (foot: halfway between heel and toe). [m]
    com_from_joint_m: float | None = None
    #: Moment of inertia about its own centre of mass, sagittal axis; None for a point
    #: mass. [kg*m^2]
    inertia_kg_m2: float | None = None


@dataclass(frozen=True, kw_only=True)
class Device:
    """A device the patient wears (contract ``device``), checked on creation.

    Raises
    ------
    InputError
        On a field that cannot describe a device: an unknown kind, legs the kind is not worn
        on, ``replaces`` on an exoskeleton or missing on a prosthesis, a residual limb
        without a prosthesis, an unknown segment, a negative or non-finite mass or inertia.
    """

    #: A name in :data:`estimator.device.kinds.KINDS`.
    kind: str
    #: "both" or "one"; None takes the kind's default (exoskeleton "both", prosthesis "one").
    legs: str | None = None
    #: What the device adds.
    parts: tuple[DevicePart, ...] = ()
    #: Prosthesis only: the biological segments of its leg it replaces, ("foot",) or ("shank",
    #: "foot").
    replaces: tuple[str, ...] = ()
    #: Prosthesis only: the share of the residual segment's length that remains, from its upper
    #: joint (0 < f <= 1; thigh from the hip after a transfemoral amputation, shank from the
    #: knee after a transtibial one); None keeps the whole segment (docs/design/device.md,
    #: "Residual limb").
    residual_length_fraction: float | None = None
    #: The device's name, up to 80 characters.
    name: str | None = None

    def __post_init__(self) -> None:
        # Lists from a parsed request become tuples, so a device stays hashable and frozen.
        object.__setattr__(self, "parts", tuple(self.parts))
        object.__setattr__(self, "replaces", tuple(self.replaces))
        _check_device(self)

    @property
    def kind_entry(self) -> DeviceKind:
        """Return the registry entry of the device's kind."""
        return device_kind(self.kind)

    @property
    def leg_count(self) -> int:
        """Return the number of legs it is worn on (2 or 1)."""
        return LEG_COUNT[self.legs or self.kind_entry.default_legs]

    @property
    def replacement(self) -> Replacement | None:
        """Return what a prosthesis replaces, None for a device that replaces nothing."""
        return self.kind_entry.replacement(self.replaces) if self.replaces else None

    def count(self, part: DevicePart) -> int:
        """Return how many of ``part`` the lumped model carries: once per leg, HAT parts once."""
        return 1 if part.segment == "hat" else self.leg_count

    @property
    def total_mass_kg(self) -> float:
        """Mass of the whole device, every leg's parts. [kg]"""
        return _added(self.count(p) * p.mass_kg for p in self.parts)

    @property
    def moving_mass_kg(self) -> float:
        """Mass the device puts on shank, thigh and HAT, which move (not the feet). [kg]"""
        return _added(self.count(p) * p.mass_kg for p in self.parts if p.segment in MOVING_SEGMENTS)


def _added(values: Iterable[float]) -> float:
    """Return ``values`` added left to right (not ``sum``, whose rounding changed in 3.12)."""
    total = 0.0
    for v in values:
        total += v
    return total


def _a(noun: str) -> str:
    """Return ``noun`` after its indefinite article: "an exoskeleton", "a prosthesis"."""
    return f"{'an' if noun[:1] in 'aeiou' else 'a'} {noun}"


def _check_device(device: Device) -> None:
    if device.name is not None and len(device.name) > NAME_MAX_CHARS:
        raise InputError("device.name", f"the device's name must be at most {NAME_MAX_CHARS} characters")
    kind = device_kind(device.kind)
    if device.legs is not None and device.legs not in LEGS:
        raise InputError("device.legs", f"unknown legs {device.legs!r}; valid: {', '.join(LEGS)}")
    if device.legs is not None and device.legs not in kind.legs:
        worn_on = " or ".join(_LEG_WORDS[v] for v in kind.legs)
        raise InputError(
            "device.legs", f"a {kind.name} is worn on {worn_on}; legs {device.legs!r} is not possible"
        )
    _check_replaces(device, kind)
    for i, part in enumerate(device.parts):
        _check_part(i, part)


def _check_replaces(device: Device, kind: DeviceKind) -> None:
    if not kind.replacements:
        if device.replaces:
            raise InputError(
                "device.replaces",
                f"{_a(kind.name)} is worn over the patient's own legs and replaces nothing; "
                "leave replaces out",
            )
        if device.residual_length_fraction is not None:
            raise InputError(
                "device.residual_length_fraction",
                f"only a prosthesis leaves a residual limb; leave it out for {_a(kind.name)}",
            )
        return
    choices = "; or ".join(f"{list(r.replaces)} for {r.summary}" for r in kind.replacements)
    if kind.replacement(device.replaces) is None:
        what = "must say" if not device.replaces else f"cannot replace {list(device.replaces)}; it must say"
        raise InputError(
            "device.replaces", f"a {kind.name} {what} which segments of its leg it replaces: {choices}"
        )
    fraction = device.residual_length_fraction
    if fraction is not None and not (math.isfinite(fraction) and 0.0 < fraction <= 1.0):
        raise InputError(
            "device.residual_length_fraction",
            "the residual limb's length is a fraction of the whole segment's: more than 0, at most 1",
        )


def _check_part(i: int, part: DevicePart) -> None:
    where = f"device.parts[{i}]"
    if part.segment not in PART_SEGMENTS:
        raise InputError(
            f"{where}.segment", f"unknown segment {part.segment!r}; valid: {', '.join(PART_SEGMENTS)}"
        )
    if not (math.isfinite(part.mass_kg) and part.mass_kg >= 0.0):
        raise InputError(f"{where}.mass_kg", "a part's mass must be zero or more kilograms")
    inertia = part.inertia_kg_m2
    if inertia is not None and not (math.isfinite(inertia) and inertia >= 0.0):
        raise InputError(f"{where}.inertia_kg_m2", "a part's moment of inertia must be zero or more")
    com = part.com_from_joint_m
    if com is not None and not math.isfinite(com):
        raise InputError(f"{where}.com_from_joint_m", "a part's centre of mass must be a distance in metres")
