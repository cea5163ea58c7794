"""The device a patient wears, in the contract: its kind, legs and parts (docs/design/contract.md, Device).

A device's own mass moves with the patient and enters every moment
(:mod:`estimator.device`). The request names its parts; the response echoes the device
resolved (``model.device``, with its masses) and the three links the dynamics ran on
(``model.chain``, both legs together, device included).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from pydantic import Field

from app.contract.base import _Out, _Strict
from app.contract.segments import link_model
from estimator.device import KINDS, LEGS, PART_SEGMENTS

# The names the device registry holds, as Literals (as app.contract.estimate does for the
# tables): mypy checks them as strings.
if TYPE_CHECKING:
    DeviceKindName = str
    LegsName = str
    PartSegment = str
else:
    DeviceKindName = Literal[tuple(KINDS)]
    LegsName = Literal[LEGS]
    PartSegment = Literal[PART_SEGMENTS]
Replaced = Literal["shank", "foot"]
Side = Literal["left", "right"]

#: At most this many parts in one device.
MAX_PARTS = 40


class DevicePartIn(_Strict):
    """One part of the device on one segment; on a leg, per leg it is worn on."""

    segment: PartSegment = Field(description="The segment it is strapped to: shank, thigh, hat or foot.")
    mass_kg: float = Field(ge=0.0, le=100.0, description="Its mass, per leg on a leg [kg].")
    com_from_joint_m: float | None = Field(
        default=None,
        ge=-1.0,
        le=2.0,
        description="Its centre of mass along the segment: shank from the knee, thigh and hat from "
        "the hip, foot ahead of the ankle (negative behind it); omitted: the middle of the segment [m].",
    )
    inertia_kg_m2: float | None = Field(
        default=None,
        ge=0.0,
        le=50.0,
        description="Moment of inertia about its own centre of mass, sagittal axis; omitted: a point "
        "mass [kg*m^2].",
    )


class DeviceIn(_Strict):
    """What the patient wears: an exoskeleton or a prosthesis, and the parts it adds."""

    name: str | None = Field(default=None, max_length=80, description="As the clinic calls it.")
    kind: DeviceKindName = Field(description="exoskeleton or prosthesis.")
    legs: LegsName | None = Field(
        default=None,
        description="Legs it is worn on: an exoskeleton both (default) or one; a prosthesis one.",
    )
    parts: list[DevicePartIn] = Field(
        default_factory=list, max_length=MAX_PARTS, description="What the device adds, part by part."
    )
    replaces: list[Replaced] = Field(
        default_factory=list,
        description="Prosthesis only: the biological segments of its leg it replaces (their mass and "
        'inertia removed): ["foot"] an ankle-foot prosthesis, ["shank", "foot"] a knee-ankle-foot one.',
    )
    side: Side | None = Field(
        default=None,
        description="Worn on one leg: which, left or right; for the report only (the planar model "
        "treats both sides alike).",
    )
    residual_length_fraction: float | None = Field(
        default=None,
        gt=0.0,
        le=1.0,
        description="Prosthesis only: the share of the residual segment above it that remains (the "
        "thigh above a knee-ankle prosthesis, the shank above an ankle one), from its upper joint; "
        "omitted: the whole segment (a disarticulation).",
    )


class DeviceOut(DeviceIn):
    """The device as the model took it, with its masses."""

    legs: LegsName | None = Field(description="Legs it is worn on.")
    total_mass_kg: float = Field(description="The whole device, every leg's parts, feet parts included [kg].")
    moving_mass_kg: float = Field(description="What rides on shank, thigh and HAT [kg].")
    removed_mass_kg: float = Field(
        description="Biological link mass a prosthesis takes away (its replaced shank, the cut part of "
        "the residual segment) [kg]."
    )


if TYPE_CHECKING:
    ShankLinkOut = _Out
    ThighLinkOut = _Out
    HatLinkOut = _Out
else:
    #: What every link of the chain says of its values: both legs lumped, the device included.
    _LUMPED = {
        "mass": "Both legs for shank and thigh [kg].",
        "length": "Joint to joint (HAT: hip to vertex) [m].",
        "inertia": "About the link's centre of mass, sagittal axis [kg*m^2].",
    }
    ShankLinkOut = link_model("ShankLinkOut", "The lumped shank.", "shank", **_LUMPED)
    ThighLinkOut = link_model("ThighLinkOut", "The lumped thigh.", "thigh", **_LUMPED)
    HatLinkOut = link_model("HatLinkOut", "The HAT with any device parts on it.", "hat", **_LUMPED)


class ChainOut(_Out):
    """The three links the dynamics ran on: both legs together, the device's parts combined in."""

    shank: ShankLinkOut = Field(description="Two shanks (or what a prosthesis leaves), device parts in.")
    thigh: ThighLinkOut = Field(description="Two thighs, device parts in.")
    hat: HatLinkOut = Field(description="Head-arms-trunk, device parts in.")
