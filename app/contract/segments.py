"""The body's segments in the JSON contract: the overrides a request sends, the values answered.

Shank and thigh are per leg, the foot per foot; a response's ``model.segments`` fits a
request's ``segments`` as is. A link's values (mass, length, centre of mass, inertia) make
one shape, :func:`link_model`, for these segments and for the chain's links
(:mod:`app.contract.device`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Final, Literal

from pydantic import Field, create_model

from app.contract.base import _Out, _Strict

# ---------------------------------------------------------------------------- request


class _SegmentBase(_Strict):
    mass_kg: float | None = Field(default=None, gt=0.0, le=300.0, description="Mass [kg].")
    length_m: float | None = Field(default=None, gt=0.0, le=1.5, description="Joint-to-joint length [m].")
    inertia_kg_m2: float | None = Field(
        default=None,
        gt=0.0,
        le=100.0,
        description="Moment of inertia about the centre of mass, sagittal axis [kg*m^2].",
    )


class ShankOverride(_SegmentBase):
    """Per-leg shank values (knee to ankle); omitted fields keep the table value."""

    com_from_knee_m: float | None = Field(
        default=None, ge=0.0, le=1.5, description="Centre of mass below the knee [m]."
    )


class ThighOverride(_SegmentBase):
    """Per-leg thigh values (hip to knee); omitted fields keep the table value."""

    com_from_hip_m: float | None = Field(
        default=None, ge=0.0, le=1.5, description="Centre of mass below the hip [m]."
    )


class HatOverride(_SegmentBase):
    """Head-arms-trunk values (hip to vertex); omitted fields keep the table value."""

    com_from_hip_m: float | None = Field(
        default=None, ge=0.0, le=1.5, description="Centre of mass above the hip [m]."
    )


class FootOverride(_Strict):
    """The foot on the floor (or the shoe, or a prosthetic foot): it sets the base of support.

    Give two of length, heel and toe, and the third follows (length = toe - heel); omitted
    fields keep the table's foot.
    """

    mass_kg: float | None = Field(
        default=None, gt=0.0, le=20.0, description="One foot; in the mass budget only [kg]."
    )
    length_m: float | None = Field(default=None, gt=0.0, le=0.6, description="Heel to toe tip [m].")
    ankle_height_m: float | None = Field(
        default=None, gt=0.0, le=0.3, description="Ankle joint centre over the floor [m]."
    )
    heel_m: float | None = Field(
        default=None,
        ge=-0.5,
        le=0.5,
        description="Back of the heel relative to the ankle, x forward (behind: negative) [m].",
    )
    toe_m: float | None = Field(
        default=None, ge=-0.5, le=0.5, description="Toe tip relative to the ankle, x forward [m]."
    )


class Segments(_Strict):
    """Overrides of the table values; shank and thigh per leg. A response's model.segments fits as is."""

    shank: ShankOverride | None = Field(default=None, description="Per-leg shank overrides.")
    thigh: ThighOverride | None = Field(default=None, description="Per-leg thigh overrides.")
    hat: HatOverride | None = Field(default=None, description="Head-arms-trunk overrides.")
    foot: FootOverride | None = Field(default=None, description="Foot (base of support) overrides.")


# --------------------------------------------------------------------------- response


Link = Literal["shank", "thigh", "hat"]
#: Each link's centre of mass: the field that holds it, and its words.
COM: Final[dict[Link, tuple[str, str]]] = {
    "shank": ("com_from_knee_m", "Centre of mass below the knee [m]."),
    "thigh": ("com_from_hip_m", "Centre of mass below the hip [m]."),
    "hat": ("com_from_hip_m", "Centre of mass above the hip [m]."),
}


def link_model(
    name: str, doc: str, segment: Link, *, mass: str, length: str, inertia: str, com: str | None = None
) -> type[_Out]:
    """Return the model of one link's values: mass, length, centre of mass and inertia, in that order.

    ``segment`` (shank, thigh or hat) names the centre-of-mass field (:data:`COM`); the other
    arguments describe the fields, ``com`` where the centre's own words do not do.
    """
    com_field, com_description = COM[segment]
    fields: dict[str, Any] = {
        "mass_kg": (float, Field(description=mass)),
        "length_m": (float, Field(description=length)),
        com_field: (float, Field(description=com or com_description)),
        "inertia_kg_m2": (float, Field(description=inertia)),
    }
    return create_model(name, __base__=_Out, __doc__=doc, **fields)


# Built at import; mypy sees plain response models (code reads them as documents).
if TYPE_CHECKING:
    ShankOut = _Out
    ThighOut = _Out
    HatOut = _Out
else:
    _PER_LEG = {"mass": "Per leg [kg].", "inertia": "Per leg, about the CoM, sagittal axis [kg*m^2]."}
    ShankOut = link_model(
        "ShankOut",
        "One shank (knee to lateral malleolus).",
        "shank",
        length="Knee to ankle joint centre [m].",
        **_PER_LEG,
    )
    ThighOut = link_model(
        "ThighOut",
        "One thigh (hip to knee joint centre).",
        "thigh",
        length="Hip to knee joint centre [m].",
        **_PER_LEG,
    )
    HatOut = link_model(
        "HatOut",
        "Head, arms (folded across the chest) and trunk.",
        "hat",
        mass="Head, both arms and trunk [kg].",
        length="Hip to vertex [m].",
        com="Centre of mass above the hip, along the trunk [m].",
        inertia="About the CoM, sagittal axis [kg*m^2].",
    )


class FootOut(_Out):
    """One foot: fixed to the floor, massless in the dynamics, the base of support."""

    mass_kg: float = Field(description="One foot; in the mass budget only [kg].")
    length_m: float = Field(description="Heel to toe tip [m].")
    ankle_height_m: float = Field(description="Ankle joint centre over the floor [m].")
    heel_m: float = Field(description="Heel relative to the ankle, x forward [m].")
    toe_m: float = Field(description="Toe tip relative to the ankle [m].")


class SegmentsOut(_Out):
    """The resolved segments (table values with any overrides)."""

    shank: ShankOut = Field(description="Per leg; the model carries two.")
    thigh: ThighOut = Field(description="Per leg; the model carries two.")
    hat: HatOut = Field(description="Head-arms-trunk.")
    foot: FootOut = Field(description="Per foot; sets the base of support.")
