"""What one estimate is asked for, and how it is resolved into a body, postures and a scenario.

:class:`EstimateInput` is docs/design/contract.md's EstimateRequest as the domain sees it (the output
switches left to the front ends). Resolving it fills in the table's segments where none are
given, places the foot, and solves the postures the motion rules leave open (the balanced
seat-off, the knee for a seat height). Posture sets depend on the body's proportions and the
seat height over stature only, so table patients share them (cached).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields, replace
from functools import lru_cache
from typing import Final

from estimator.body.anthropometry import (
    COM_REFERENCE,
    DEFAULT_TABLE,
    SEGMENTS,
    Body,
    Foot,
    Segment,
    anthropometric_table,
    contract_name,
    resize,
    table_body,
    table_unit,
)
from estimator.device import Device, WornBody, wear
from estimator.errors import InputError
from estimator.estimate.rating import Rating
from estimator.mechanics.dynamics import Chain
from estimator.motion.posture import (
    DEFAULT_SEATED_ANKLE_DEG,
    DEFAULT_SEATED_KNEE_DEG,
    DEFAULT_STANDING_HIP_DEG,
    DEFAULT_STANDING_KNEE_DEG,
    Posture,
    balanced_seat_off_hip,
    balanced_standing_ankle,
    knee_for_seat_height,
    upright_hip,
)
from estimator.motion.scenario import Scenario
from estimator.motion.trajectory import DEFAULT_TRAJECTORY, Trajectory, trajectory_kind

#: (unit body, height factor) -> (seated, seat_off, standing): how postures follow from a body.
PostureRule = Callable[[Body, float], tuple[Posture, Posture, Posture]]


@dataclass(frozen=True)
class SegmentValues:
    """Overrides of one segment's table values; None keeps the table value."""

    #: Mass, per leg for shank and thigh. [kg]
    mass_kg: float | None = None
    #: Joint-to-joint length (HAT: hip to vertex). [m]
    length_m: float | None = None
    #: Centre of mass from the joint in ``COM_REFERENCE``. [m]
    com_m: float | None = None
    #: Moment of inertia about the centre of mass, sagittal axis, per leg. [kg*m^2]
    inertia_kg_m2: float | None = None


@dataclass(frozen=True)
class FootValues:
    """Overrides of the foot's geometry (a shoe or a prosthetic foot); None keeps the table's."""

    #: Mass of one foot; only in the mass budget. [kg]
    mass_kg: float | None = None
    #: Heel to toe tip; with one of heel and toe it places the other. [m]
    length_m: float | None = None
    #: Ankle joint centre over the floor. [m]
    ankle_height_m: float | None = None
    #: Heel along x relative to the ankle (x forward). [m]
    heel_m: float | None = None
    #: Toe tip along x relative to the ankle (x forward). [m]
    toe_m: float | None = None


#: How far a given foot length may differ from toe_m - heel_m: rounding, not a disagreement. [m]
FOOT_LENGTH_TOLERANCE_M: Final = 1e-6


@dataclass(frozen=True)
class Angles:
    """A posture as entered; None takes the default. [deg]"""

    ankle_dorsiflexion_deg: float | None = None
    knee_flexion_deg: float | None = None
    hip_flexion_deg: float | None = None


#: The motion rules of a request: seated angles, seat-off hip, standing angles and the seat
#: height per m of stature. Patients computed together share them.
MotionRules = tuple[Angles, float | None, Angles, float | None]


@dataclass(frozen=True)
class EstimateInput:
    """What one estimate needs (docs/design/contract.md EstimateRequest, without the output switches)."""

    #: Body mass. [kg]
    body_mass_kg: float
    #: Standing height. [m]
    height_m: float
    #: "female" or "male".
    sex: str
    #: A table of :data:`estimator.body.anthropometry.ANTHROPOMETRIC_TABLES`.
    anthropometry: str = DEFAULT_TABLE
    #: Overrides for "shank", "thigh", "hat".
    segments: Mapping[str, SegmentValues] = field(default_factory=dict)
    #: Overrides of the foot, which sets the base of support (contract ``segments.foot``).
    foot: FootValues | None = None
    #: How phase 2 moves: a trajectory of :data:`estimator.motion.trajectory.TRAJECTORY_KINDS`
    #: (docs/design/physics.md).
    trajectory: Trajectory = DEFAULT_TRAJECTORY
    #: Posture at the start of phase 1. [deg]
    seated: Angles = field(default_factory=Angles)
    #: Hip flexion at seat-off; None for the balanced default. [deg]
    seat_off_hip_flexion_deg: float | None = None
    #: Posture at the end of phase 2. [deg]
    standing: Angles = field(default_factory=Angles)
    #: Chair seat height; if given, solves the seated knee flexion. [m]
    seat_height_m: float | None = None
    #: Phase 1 duration. [s]
    phase1_duration_s: float = 0.7
    #: Phase 2 duration. [s]
    phase2_duration_s: float = 1.3
    #: Device settings.
    rating: Rating = field(default_factory=Rating)
    #: What the patient wears (docs/design/device.md); None for the patient alone.
    device: Device | None = None

    def __post_init__(self) -> None:
        anthropometric_table(self.anthropometry)
        trajectory_kind(self.trajectory)

    @property
    def overrides(self) -> bool:
        """True when the request overrides any table value (segments or foot)."""
        return bool(self.segments) or self.foot is not None

    @property
    def own_proportions(self) -> bool:
        """True when the patient's proportions are not the table's: overrides, or a device worn.

        A device's mass is fixed in kg, not a share of the body mass, so a patient wearing
        one shares a unit rise with nobody.
        """
        return self.overrides or self.device is not None


def proportions(request: EstimateInput, body: Body) -> Body:
    """Return the unit body of ``request``'s patient, whose body the dynamics run on is ``body``.

    Table patients share the table's exact proportions (and so one cached unit rise);
    overrides and a worn device give a patient proportions of their own.
    """
    if not request.own_proportions:
        return table_unit(request.anthropometry, request.sex)
    return resize(body, 1.0 / request.body_mass_kg, 1.0 / request.height_m)


def resolve_worn(request: EstimateInput) -> tuple[Body, WornBody | None]:
    """Return the body the dynamics run on, and the device worn (None for the patient alone).

    The patient's body is :func:`resolve_body` (the mass budget counts the patient's own
    segments only); a device is then worn on it (:func:`estimator.device.wear`) and the
    combined links are the body.

    Raises
    ------
    InputError
        As :func:`resolve_body`, and for a device that does not fit the patient
        (``device.*`` fields).
    """
    body = resolve_body(request)
    if request.device is None:
        return body, None
    worn = wear(body, request.device)
    return worn.body, worn


def resolve_body(request: EstimateInput) -> Body:
    """Return the table body with the request's overrides applied.

    Raises
    ------
    InputError
        When an override is impossible: a centre of mass beyond the segment's length,
        segments heavier than the patient, or a heel that is not behind the toe.
    """
    body = table_body(request.anthropometry, request.body_mass_kg, request.height_m, request.sex)
    if not request.overrides:
        return body
    foot = body.foot if request.foot is None else resolve_foot(body.foot, request.foot)
    resolved: dict[str, Segment] = {}
    for name in SEGMENTS:
        override = request.segments.get(name, SegmentValues())
        changes = {f.name: getattr(override, f.name) for f in fields(override)}
        segment = replace(body.segment(name), **{k: v for k, v in changes.items() if v is not None})
        if segment.com_m > segment.length_m:
            field_name = "com_m" if override.com_m is not None else "length_m"
            raise InputError(
                _segment_field(name, field_name),
                f"the centre of mass ({segment.com_m:.3f} m from the {COM_REFERENCE[name]}) "
                f"must lie within the segment ({segment.length_m:.3f} m long)",
            )
        resolved[name] = segment
    body = Body(shank=resolved["shank"], thigh=resolved["thigh"], hat=resolved["hat"], foot=foot)
    # Heavier measured segments just mean lighter other ones than the table says; only
    # links heavier than the whole patient are impossible.
    if body.link_mass_kg > request.body_mass_kg:
        heavy = [n for n in SEGMENTS if request.segments.get(n, SegmentValues()).mass_kg is not None]
        raise InputError(
            _segment_field(heavy[0] if heavy else "hat", "mass_kg"),
            f"two shanks, two thighs and the HAT ({body.link_mass_kg:.1f} kg) would weigh more "
            f"than the patient ({request.body_mass_kg:.1f} kg)",
        )
    return body


def resolve_foot(table: Foot, given: FootValues) -> Foot:
    """Return the table's foot with ``given`` values, the missing ones placed from the rest.

    The foot runs from the heel to the toe tip, so length = toe - heel: given two of the
    three, the third follows; given only the length, the heel keeps the table's share of
    it behind the ankle (:data:`estimator.body.anthropometry.HEEL_BEHIND_ANKLE_PER_FOOT`); given
    only the heel or the toe, the other end stays where the table puts it.

    Raises
    ------
    InputError
        When the heel is not behind the toe, or a length disagrees with heel and toe.
    """
    heel, toe, length = given.heel_m, given.toe_m, given.length_m
    if length is not None and heel is not None and toe is not None:
        if abs(toe - heel - length) > FOOT_LENGTH_TOLERANCE_M:
            raise InputError(
                "segments.foot.length_m",
                f"the foot's length ({length:.3f} m) must equal toe_m - heel_m "
                f"({toe - heel:.3f} m); give two of the three",
            )
    elif length is not None:
        if toe is not None:
            heel = toe - length
        else:
            if heel is None:
                heel = table.heel_m * length / table.length_m
            toe = heel + length
    heel = table.heel_m if heel is None else heel
    toe = table.toe_m if toe is None else toe
    if not heel < toe:
        raise InputError(
            "segments.foot.heel_m",
            f"the heel ({heel:.3f} m from the ankle, x forward) must lie behind the toe ({toe:.3f} m)",
        )
    return Foot(
        mass_kg=table.mass_kg if given.mass_kg is None else given.mass_kg,
        length_m=toe - heel if length is None else length,
        ankle_height_m=table.ankle_height_m if given.ankle_height_m is None else given.ankle_height_m,
        heel_m=heel,
        toe_m=toe,
    )


def _segment_field(segment: str, name: str) -> str:
    return f"segments.{segment}.{contract_name(segment, name)}"


def resolve_postures(request: EstimateInput, unit_body: Body) -> tuple[Posture, Posture, Posture]:
    """Return (seated, seat_off, standing) with defaults and solved angles filled in.

    ``unit_body`` holds the patient's proportions: every solved angle depends on them and
    on the seat height over stature only, so table patients share their posture sets
    (resolved once and cached).

    Raises
    ------
    InputError
        For a seat height the legs cannot reach, a seat height given together with the
        seated knee flexion, a seated posture no trunk lean can balance, or standing knee
        and hip angles no ankle angle can stand with the centre of mass in front of the ankle.
    """
    return postures_of(unit_body, motion_rules(request))


@lru_cache(maxsize=4096)
def postures_of(unit_body: Body, rules: MotionRules) -> tuple[Posture, Posture, Posture]:
    """Return the postures that ``rules`` give a body of proportions ``unit_body`` (cached).

    Raises
    ------
    InputError
        As :func:`resolve_postures`.
    """
    seated_in, seat_off_hip_deg, standing_in, seat_per_height = rules
    ankle = math.radians(_or(seated_in.ankle_dorsiflexion_deg, DEFAULT_SEATED_ANKLE_DEG))
    if seat_per_height is not None:
        if seated_in.knee_flexion_deg is not None:
            raise InputError(
                "motion.seat_height_m",
                "give either the seat height or the seated knee flexion, not both: the seat "
                "height decides the knee flexion",
            )
        knee = knee_for_seat_height(unit_body, 1.0, ankle, seat_per_height)
    else:
        knee = math.radians(_or(seated_in.knee_flexion_deg, DEFAULT_SEATED_KNEE_DEG))
    hip = (
        math.radians(seated_in.hip_flexion_deg)
        if seated_in.hip_flexion_deg is not None
        else upright_hip(ankle, knee)
    )
    seated = Posture(ankle, knee, hip)
    chain = Chain.from_body(unit_body)
    seat_off_hip = (
        math.radians(seat_off_hip_deg)
        if seat_off_hip_deg is not None
        else balanced_seat_off_hip(chain, seated)
    )
    # Standing: knee and hip as given (default straight); the ankle as given, or else the one
    # that puts the centre of mass where people stand it, in front of the ankle.
    standing_knee = math.radians(_or(standing_in.knee_flexion_deg, DEFAULT_STANDING_KNEE_DEG))
    standing_hip = math.radians(_or(standing_in.hip_flexion_deg, DEFAULT_STANDING_HIP_DEG))
    standing_ankle = (
        math.radians(standing_in.ankle_dorsiflexion_deg)
        if standing_in.ankle_dorsiflexion_deg is not None
        else balanced_standing_ankle(chain, 1.0, standing_knee, standing_hip)
    )
    standing = Posture(standing_ankle, standing_knee, standing_hip)
    return seated, Posture(ankle, knee, seat_off_hip), standing


def _or(value: float | None, default: float) -> float:
    return default if value is None else value


def scenario_of(request: EstimateInput) -> Scenario:
    """Return the resolved scenario of ``request``.

    Raises
    ------
    InputError
        For physically impossible input (see :func:`resolve_body`, :func:`resolve_postures`).
    """
    body, worn = resolve_worn(request)
    mass, height = request.body_mass_kg, request.height_m
    unit = proportions(request, body)
    seated, seat_off, standing = resolve_postures(request, unit)
    return Scenario(
        worn=worn,
        body=body,
        unit_body=unit,
        body_mass_kg=mass,
        height_m=height,
        seated=seated,
        seat_off=seat_off,
        standing=standing,
        phase1_duration_s=request.phase1_duration_s,
        phase2_duration_s=request.phase2_duration_s,
        trajectory=request.trajectory,
    )


def motion_rules(request: EstimateInput) -> MotionRules:
    """Return the motion rules of ``request`` (see :data:`MotionRules`)."""
    seat = None if request.seat_height_m is None else request.seat_height_m / request.height_m
    return (request.seated, request.seat_off_hip_flexion_deg, request.standing, seat)


@lru_cache(maxsize=256)
def posture_rule(rules: MotionRules) -> PostureRule:
    """Return ``rules`` as a function of a body and a height factor; one per rules, so it can key caches."""
    seated, seat_off_hip, standing, seat = rules

    def postures(unit_body: Body, height_factor: float) -> tuple[Posture, Posture, Posture]:
        scaled_seat = None if seat is None else seat / height_factor
        return postures_of(unit_body, (seated, seat_off_hip, standing, scaled_seat))

    return postures
