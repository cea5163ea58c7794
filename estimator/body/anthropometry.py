"""Segment masses, lengths, centres of mass and inertias from body mass, height and sex.

Two tables, each kept as data with its source and registered in :data:`ANTHROPOMETRIC_TABLES`
(the one place the contract, the pages and the cautions read them from):

- de Leva P (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters.
  J Biomech 29(9):1223-1230, Table 4 (sex-specific; the default).
- Winter DA (2009) Biomechanics and Motor Control of Human Movement, 4th ed., Table 4.1
  (Dempster 1955 cadavers, lengths from Drillis & Contini 1966). One table, from male
  cadavers, used for both sexes.

The model's HAT segment (head, arms, trunk) runs from the hip joint centre to the vertex.
For de Leva it combines the head (VERT-CERV), the trunk (CERV-MIDH) and both arms folded
across the chest, by the parallel-axis theorem (see :func:`_de_leva_hat`). Winter's table
has a HAT segment of its own.

Everything is per leg for shank and thigh; the model doubles them (docs/design/physics.md).
"""

from __future__ import annotations

import functools
import operator
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, replace
from functools import cache
from typing import Final

SEXES: Final = ("female", "male")
SEGMENTS: Final = ("shank", "thigh", "hat")

#: The joint each segment's centre-of-mass distance is measured from (contract field
#: ``com_from_<joint>_m``). de Leva gives the shank from the knee (KJC-LMAL) and the thigh
#: from the hip (HJC-KJC); the HAT is measured from the hip.
COM_REFERENCE: Final[Mapping[str, str]] = {"shank": "knee", "thigh": "hip", "hat": "hip"}

# de Leva 1996, Table 4. Per segment and sex: length [mm] at the reference stature,
# mass [% body mass], CoM [% length from the first endpoint], sagittal radius of
# gyration [% length]. Endpoints as in the paper.
DE_LEVA_1996: Final[Mapping[str, Mapping[str, tuple[float, float, float, float]]]] = {
    "female": {
        "head": (243.7, 6.68, 48.41, 27.1),  # VERT-CERV
        "trunk": (614.8, 42.57, 49.64, 30.7),  # CERV-MIDH
        "upper_arm": (275.1, 2.55, 57.54, 27.8),  # SJC-EJC
        "forearm": (264.3, 1.38, 45.59, 26.1),  # EJC-WJC
        "hand": (78.0, 0.56, 74.74, 53.1),  # WJC-MET3
        "thigh": (368.5, 14.78, 36.12, 36.9),  # HJC-KJC
        "shank": (432.3, 4.81, 44.16, 27.1),  # KJC-LMAL
        "foot": (228.3, 1.29, 40.14, 29.9),  # HEEL-TTIP
    },
    "male": {
        "head": (242.9, 6.94, 50.02, 30.3),
        "trunk": (603.3, 43.46, 51.38, 32.8),
        "upper_arm": (281.7, 2.71, 57.72, 28.5),
        "forearm": (268.9, 1.62, 45.74, 27.6),
        "hand": (86.2, 0.61, 79.00, 62.8),
        "thigh": (422.2, 14.16, 40.95, 32.9),
        "shank": (434.0, 4.33, 44.59, 25.5),
        "foot": (258.1, 1.37, 44.15, 25.7),
    },
}
#: de Leva 1996 reference statures [mm].
DE_LEVA_STATURE_MM: Final[Mapping[str, float]] = {"female": 1735.0, "male": 1741.0}
#: de Leva 1996, Table 4, trunk SUPR-MIDH length [mm]: suprasternale above mid-hip. We put
#: the shoulder joint centres at suprasternale height.
DE_LEVA_SUPR_MIDH_MM: Final[Mapping[str, float]] = {"female": 529.3, "male": 531.9}

# Winter 2009, Table 4.1 (Dempster). Per segment: mass [fraction of M], CoM from the proximal
# end [fraction of length], radius of gyration about the CoM [fraction of length], length
# [fraction of H, Drillis & Contini 1966 via Winter Fig. 4.1].
WINTER_2009: Final[Mapping[str, tuple[float, float, float, float]]] = {
    "foot": (0.0145, 0.50, 0.475, 0.152),  # length: foot length
    "shank": (0.0465, 0.433, 0.302, 0.246),  # knee -> ankle
    "thigh": (0.100, 0.433, 0.323, 0.245),  # hip -> knee
    "hat": (0.678, 0.626, 0.496, 0.288),  # greater trochanter -> glenohumeral joint
}
#: Winter 2009, Fig. 4.1: hip (greater trochanter) at 0.530 H, so the hip-to-vertex
#: length of the HAT is 0.470 H. Used only to draw the HAT; its dynamics use Table 4.1.
WINTER_HAT_TO_VERTEX: Final = 1.0 - 0.530

#: Ankle (lateral malleolus) height over the floor [fraction of H]: Drillis & Contini 1966,
#: via Winter 2009 Fig. 4.1. Used for both tables: de Leva's segments do not chain to
#: stature at the ankle.
ANKLE_HEIGHT_PER_H: Final = 0.039
#: Heel behind the ankle joint centre [fraction of foot length].
HEEL_BEHIND_ANKLE_PER_FOOT: Final = 0.20


def contract_name(segment: str, name: str) -> str:
    """Return the contract's name for a :class:`Segment` field (``com_m`` names its joint)."""
    return f"com_from_{COM_REFERENCE[segment]}_m" if name == "com_m" else name


@dataclass(frozen=True)
class Segment:
    """One link's inertial properties, per leg for shank and thigh."""

    #: Mass. [kg]
    mass_kg: float
    #: Joint-to-joint length (HAT: hip to vertex). [m]
    length_m: float
    #: Centre of mass from the joint named in :data:`COM_REFERENCE`. [m]
    com_m: float
    #: Moment of inertia about the centre of mass, sagittal axis. [kg*m^2]
    inertia_kg_m2: float


@dataclass(frozen=True)
class Foot:
    """The foot, fixed to the floor and massless in the dynamics."""

    #: Mass of one foot; only in the mass budget. [kg]
    mass_kg: float
    #: Heel to toe tip. [m]
    length_m: float
    #: Ankle joint centre over the floor. [m]
    ankle_height_m: float
    #: Heel along x, relative to the ankle (negative). [m]
    heel_m: float
    #: Toe tip along x, relative to the ankle. [m]
    toe_m: float
    #: A worn device's feet parts, every leg's together: on the floor, in no joint moment, in
    #: the floor's force and the centre of pressure (docs/design/device.md, "Feet parts and
    #: balance"). [kg]
    device_mass_kg: float = 0.0
    #: Their mass-weighted centre along x ahead of the ankle; 0 when they weigh nothing. [m]
    device_com_x_m: float = 0.0

    @property
    def device_moment_kg_m(self) -> float:
        """The feet parts' mass times their centre ahead of the ankle, m_f x_f. [kg*m]"""
        return self.device_mass_kg * self.device_com_x_m


@dataclass(frozen=True)
class Body:
    """The resolved patient: three links and the foot."""

    shank: Segment
    thigh: Segment
    hat: Segment
    foot: Foot

    def segment(self, name: str) -> Segment:
        """Return the segment called ``name`` ("shank", "thigh" or "hat")."""
        _check_key("segment", name, SEGMENTS)
        seg: Segment = getattr(self, name)
        return seg

    @property
    def link_mass_kg(self) -> float:
        """Mass the three links carry, both legs. [kg]"""
        return 2.0 * (self.shank.mass_kg + self.thigh.mass_kg) + self.hat.mass_kg


def _check_key(what: str, key: str, valid: tuple[str, ...]) -> None:
    if key not in valid:
        raise ValueError(f"unknown {what} {key!r}; valid: {', '.join(valid)}")


def _rod(mass: float, length: float, com_fraction: float, radius_fraction: float) -> Segment:
    return Segment(
        mass_kg=mass,
        length_m=length,
        com_m=com_fraction * length,
        inertia_kg_m2=mass * (radius_fraction * length) ** 2,
    )


def _foot(mass_kg: float, length_m: float, height_m: float) -> Foot:
    heel = -HEEL_BEHIND_ANKLE_PER_FOOT * length_m
    return Foot(
        mass_kg=mass_kg,
        length_m=length_m,
        ankle_height_m=ANKLE_HEIGHT_PER_H * height_m,
        heel_m=heel,
        toe_m=heel + length_m,
    )


def _added(values: Iterable[float]) -> float:
    """Return ``values`` added left to right.

    The tables' values must not depend on the interpreter: Python 3.12's ``sum`` compensates
    float rounding where 3.11's does not, which moved the HAT's last bits between them.
    """
    return functools.reduce(operator.add, values, 0.0)


def _de_leva_hat(sex: str, mass_kg: float, scale: float) -> Segment:
    """Return the de Leva HAT: head, trunk and both arms folded across the chest.

    Positions are along the HAT's long axis, upward from the hip (MIDH). The arms are
    placed as in a clinical chair-rise test with arms crossed: the upper arms hang along the
    trunk from the shoulder joint centres (at suprasternale height, de Leva's SUPR-MIDH
    row), the forearms and hands lie across the chest at elbow height. Forearms and hands
    are a few centimetres in front of the trunk; the link model keeps every centre of mass on
    the hip-vertex line, so they are projected onto it. A crossed forearm turns about its own
    long axis in sagittal motion; its inertia there (under 0.1 % of the HAT's) is neglected
    and forearms and hands count as point masses.
    """
    table = DE_LEVA_1996[sex]

    def part(name: str) -> tuple[float, float, float, float]:
        length_mm, mass_pct, com_pct, r_pct = table[name]
        length = length_mm * scale / 1000.0
        return mass_pct / 100.0 * mass_kg, length, com_pct / 100.0, r_pct / 100.0

    m_head, l_head, c_head, r_head = part("head")
    m_trunk, l_trunk, c_trunk, r_trunk = part("trunk")
    m_ua, l_ua, c_ua, r_ua = part("upper_arm")
    m_fa, _, _, _ = part("forearm")
    m_hand, _, _, _ = part("hand")
    shoulder = DE_LEVA_SUPR_MIDH_MM[sex] * scale / 1000.0

    # (mass [kg], CoM height above the hip [m], own inertia about its CoM [kg*m^2])
    parts = [
        (m_trunk, l_trunk * (1.0 - c_trunk), m_trunk * (r_trunk * l_trunk) ** 2),
        (m_head, l_trunk + l_head * (1.0 - c_head), m_head * (r_head * l_head) ** 2),
        (2.0 * m_ua, shoulder - c_ua * l_ua, 2.0 * m_ua * (r_ua * l_ua) ** 2),
        (2.0 * (m_fa + m_hand), shoulder - l_ua, 0.0),
    ]
    mass = _added(m for m, _, _ in parts)
    com = _added(m * z for m, z, _ in parts) / mass
    inertia = _added(i + m * (z - com) ** 2 for m, z, i in parts)
    return Segment(mass_kg=mass, length_m=l_trunk + l_head, com_m=com, inertia_kg_m2=inertia)


def de_leva_1996(body_mass_kg: float, height_m: float, sex: str) -> Body:
    """Return the body from de Leva 1996 Table 4, lengths scaled by height / reference stature."""
    _check_key("sex", sex, SEXES)
    table = DE_LEVA_1996[sex]
    scale = height_m * 1000.0 / DE_LEVA_STATURE_MM[sex]

    def rod(name: str) -> Segment:
        length_mm, mass_pct, com_pct, r_pct = table[name]
        return _rod(
            mass_pct / 100.0 * body_mass_kg,
            length_mm * scale / 1000.0,
            com_pct / 100.0,
            r_pct / 100.0,
        )

    foot_mm, foot_pct, _, _ = table["foot"]
    return Body(
        shank=rod("shank"),
        thigh=rod("thigh"),
        hat=_de_leva_hat(sex, body_mass_kg, scale),
        foot=_foot(foot_pct / 100.0 * body_mass_kg, foot_mm * scale / 1000.0, height_m),
    )


def winter_2009(body_mass_kg: float, height_m: float) -> Body:
    """Return the body from Winter 2009 Table 4.1 (Dempster; one male table)."""

    def rod(name: str) -> Segment:
        mass, com, radius, length = WINTER_2009[name]
        return _rod(mass * body_mass_kg, length * height_m, com, radius)

    # The HAT's CoM and radius are fractions of trochanter -> glenohumeral; its drawn length
    # runs on to the vertex.
    hat = replace(rod("hat"), length_m=WINTER_HAT_TO_VERTEX * height_m)
    foot_mass, _, _, foot_length = WINTER_2009["foot"]
    return Body(
        shank=rod("shank"),
        thigh=rod("thigh"),
        hat=hat,
        foot=_foot(foot_mass * body_mass_kg, foot_length * height_m, height_m),
    )


def _winter_2009_either_sex(body_mass_kg: float, height_m: float, sex: str) -> Body:
    """Return :func:`winter_2009`'s body, the same for both sexes (one male table)."""
    _check_key("sex", sex, SEXES)
    return winter_2009(body_mass_kg, height_m)


@dataclass(frozen=True)
class AnthropometricTable:
    """One segment table: the formula that builds a body, and the words that name it."""

    #: Its key in :data:`ANTHROPOMETRIC_TABLES`, the contract's ``patient.anthropometry``.
    name: str
    #: Where its numbers come from (author, year, table).
    source: str
    #: The table's own formula, (body_mass_kg [kg], height_m [m], sex) -> Body; refuses an
    #: unknown sex.
    build: Callable[[float, float, str], Body]
    #: How the contract's description of ``anthropometry`` names it.
    summary: str
    #: The calculator's choice and the report's "Segment table".
    label: str
    #: The population page's choice.
    short_label: str
    #: What an estimate with this table warns, per sex; a sex not named is not warned.
    caution: Mapping[str, str]
    #: Who the table was measured on, in words for a caution ("young adult athletes").
    population: str


#: The segment tables by name; the first is the default. A new table is one entry here.
ANTHROPOMETRIC_TABLES: Final[Mapping[str, AnthropometricTable]] = {
    t.name: t
    for t in (
        AnthropometricTable(
            name="de_leva_1996",
            source="de Leva P (1996) J Biomech 29(9):1223-1230, Table 4",
            build=de_leva_1996,
            summary="de Leva 1996 (sex-specific)",
            label="de Leva 1996 (J Biomech 29:1223), Table 4, sex-specific",
            short_label="de Leva 1996, sex-specific",
            caution={},
            # de Leva 1996 adjusts Zatsiorsky's data: Moscow physical-education students.
            population="young adult athletes",
        ),
        AnthropometricTable(
            name="winter_2009",
            source="Winter DA (2009) Biomechanics and Motor Control of Human Movement, Table 4.1",
            build=_winter_2009_either_sex,
            summary="Winter 2009 (Dempster, one male table)",
            label="Winter 2009 (Dempster), Table 4.1, one male table",
            short_label="Winter 2009 (Dempster), one male table",
            caution={
                "female": "Winter 2009 (Dempster) is one table measured on male cadavers; it ignores "
                "sex and may misstate a woman's segments: prefer de_leva_1996.",
                "male": "Winter 2009 (Dempster) is one table measured on male cadavers; it ignores sex.",
            },
            population="adults",
        ),
    )
}
#: The tables' names, the default first.
TABLES: Final = tuple(ANTHROPOMETRIC_TABLES)
DEFAULT_TABLE: Final = TABLES[0]


def anthropometric_table(name: str) -> AnthropometricTable:
    """Return the table called ``name``, or raise ValueError listing the valid names."""
    _check_key("anthropometry table", name, TABLES)
    return ANTHROPOMETRIC_TABLES[name]


def table_body(table: str, body_mass_kg: float, height_m: float, sex: str) -> Body:
    """Return the body from the named table (:data:`ANTHROPOMETRIC_TABLES`).

    The table's proportions (:func:`table_unit`) scaled to the patient: every table value
    is a fraction of body mass or of height (inertias of M H^2), so this is the table's
    own formula, arranged to compute it once per table and sex.
    """
    return resize(table_unit(table, sex), body_mass_kg, height_m)


@cache
def table_unit(table: str, sex: str) -> Body:
    """Return the table's proportions: the body of a 1 kg, 1 m patient (cached)."""
    return anthropometric_table(table).build(1.0, 1.0, sex)


def _resize(s: Segment, mass: float, length: float) -> Segment:
    return Segment(
        s.mass_kg * mass, s.length_m * length, s.com_m * length, s.inertia_kg_m2 * mass * length**2
    )


def resize(body: Body, mass_factor: float, length_factor: float) -> Body:
    """Return ``body`` with masses times ``mass_factor`` and lengths times ``length_factor``.

    Inertias scale with mass times length squared. ``resize(unit, M, H)`` is the patient of
    mass M and height H with the unit body's proportions; ``resize(body, 1/M, 1/H)`` the
    proportions of a patient's body.
    """
    f = body.foot
    foot = Foot(
        mass_kg=f.mass_kg * mass_factor,
        length_m=f.length_m * length_factor,
        ankle_height_m=f.ankle_height_m * length_factor,
        heel_m=f.heel_m * length_factor,
        toe_m=f.toe_m * length_factor,
        device_mass_kg=f.device_mass_kg * mass_factor,
        device_com_x_m=f.device_com_x_m * length_factor,
    )
    return Body(
        _resize(body.shank, mass_factor, length_factor),
        _resize(body.thigh, mass_factor, length_factor),
        _resize(body.hat, mass_factor, length_factor),
        foot,
    )


def total_mass_kg(body: Body) -> float:
    """Return the whole-body mass the body accounts for: links plus both feet. [kg]"""
    return body.link_mass_kg + 2.0 * body.foot.mass_kg
