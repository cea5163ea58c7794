"""Stored device profiles in the contract (docs/design/contract.md, Devices and their fit).

A profile is a device set up once and chosen by name: the device worn (:class:`DeviceIn`),
its actuators per powered joint (a motor with its gearbox, and how many act at that joint
on each leg worn), the safety factor the fit rates them with, and notes. Every change is a
new version; answers carry where the profile stands (``id``, ``version``, times, who made
the version). An export holds every profile with every version and goes back in as it
came out.
"""

from __future__ import annotations

import unicodedata
from datetime import datetime
from typing import Annotated, Any, Final, Literal

from pydantic import Field, StringConstraints, field_validator, model_validator

from app.contract.base import _Out, _Strict
from app.contract.device import DeviceIn
from app.contract.problems import FieldProblem
from app.contract.sizing import Joint, MotorIn
from app.contract.words import plain_number
from estimator.joints import JOINTS

#: Longest profile name, and longest notes. [characters]
NAME_LENGTH: Final = 100
NOTES_LENGTH: Final = 2000
#: Most actuators at one joint of one leg.
MAX_ACTUATORS: Final = 8
#: What an export file says it is, first thing: how a file that is not one is told apart.
EXPORT_FORMAT: Final = "sts-torque-device-profiles"
EXPORT_FORMAT_VERSION: Final = 1
#: A profile's id: a uuid4 as the store makes them.
UUID4_PATTERN: Final = r"^[0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}$"

# The least an actuator must do at its joint to be one (through its gearbox: peak torque x
# ratio x efficiency, top speed / ratio). Set far below any real need, so that only a typing
# slip (N*m for mN*m, a ratio for its inverse) is refused:
#: 0.1 N*m holds 100 g at 10 cm; the lightest patient the contract takes (10 kg) needs about
#: 1 N*m per kg at the knees to stand (docs/validation.md), a hundred times more. [N*m]
MIN_JOINT_PEAK_TORQUE_NM: Final = 0.1
#: A quarter turn a minute (1.5 deg/s): the knee's 90 degrees of extension in the slowest rise
#: the contract takes (phase 2 of 60 s) already average 1.5 deg/s, and peak near twice that. [rpm]
MIN_JOINT_SPEED_RPM: Final = 0.25

ProfileName = Annotated[str, StringConstraints(strip_whitespace=True, min_length=1, max_length=NAME_LENGTH)]


class ActuatorIn(_Strict):
    """The actuators at one powered joint: their motor with its gearbox, and how many on each leg worn."""

    motor: MotorIn = Field(description="Each actuator's motor and gearbox (motor-shaft values).")
    actuators: int = Field(
        default=1,
        ge=1,
        le=MAX_ACTUATORS,
        description="Actuators at this joint on each leg worn; each carries an equal share.",
    )


class DeviceProfileIn(_Strict):
    """A device profile: the device, its actuators per powered joint, and how they are rated."""

    name: ProfileName = Field(
        description="What it is chosen by (spaces around it dropped); unique among live profiles, "
        "case and repeated spaces aside."
    )
    device: DeviceIn = Field(description="The device worn (Device in the contract).")
    actuators: dict[Joint, ActuatorIn] = Field(
        min_length=1,
        description="Per powered joint (ankle, knee, hip): its actuators. A joint left out is unpowered; "
        "at least one is powered.",
    )
    safety_factor: float = Field(
        default=1.5, ge=1.0, le=10.0, description="What the fit multiplies each actuator's load by."
    )
    notes: str = Field(
        default="", max_length=NOTES_LENGTH, description="Anything the next reader should know."
    )

    @field_validator("name")
    @classmethod
    def _one_line(cls, value: str) -> str:
        # A name is shown and chosen in lists; a control character has no place there (and NUL none
        # in PostgreSQL text).
        if any(unicodedata.category(c) == "Cc" for c in value):
            raise ValueError("name must be one line of text, without tabs or control characters")
        return value

    @field_validator("actuators")
    @classmethod
    def _joint_order(cls, value: dict[str, ActuatorIn]) -> dict[str, ActuatorIn]:
        return {joint: value[joint] for joint in JOINTS if joint in value}


def too_small(profile: DeviceProfileIn) -> list[FieldProblem]:
    """Return the motors of ``profile`` too small to be a joint's actuator, each naming its field.

    Bounds: :data:`MIN_JOINT_PEAK_TORQUE_NM` and :data:`MIN_JOINT_SPEED_RPM` at the joint.
    """
    problems = []
    for joint, actuator in profile.actuators.items():
        motor, where = actuator.motor, f"actuators.{joint}.motor"
        at_joint = motor.peak_torque_nm * motor.gear_ratio * motor.gear_efficiency
        if at_joint < MIN_JOINT_PEAK_TORQUE_NM:
            problems.append(
                FieldProblem(
                    field=f"{where}.peak_torque_nm",
                    message=f"peak_torque_nm gives {plain_number(at_joint, 4)} N·m at the {joint} through "
                    f"the gearbox (x gear_ratio x gear_efficiency); an actuator needs at least "
                    f"{plain_number(MIN_JOINT_PEAK_TORQUE_NM)} N·m there. Motor values are at the motor "
                    "shaft, in N·m (not mN·m)",
                )
            )
        speed = motor.max_speed_rpm / motor.gear_ratio
        if speed < MIN_JOINT_SPEED_RPM:
            problems.append(
                FieldProblem(
                    field=f"{where}.max_speed_rpm",
                    message=f"max_speed_rpm gives {plain_number(speed, 4)} rpm at the {joint} through the "
                    f"gearbox (/ gear_ratio); an actuator needs at least {plain_number(MIN_JOINT_SPEED_RPM)} "
                    "rpm there, or even the slowest rise takes longer than 60 s",
                )
            )
    return problems


class _Stands(_Out):
    id: str = Field(description="The profile's id (a uuid4), for ever.")
    version: int = Field(description="This version: 1, 2, ... (every change is a new one).")
    made_by: str | None = Field(
        description="Label of the editor key that made this version; null without keys."
    )
    name: str = Field(description="What it is chosen by.")
    device: DeviceIn = Field(description="The device worn.")
    actuators: dict[str, ActuatorIn] = Field(description="Per powered joint: its actuators.")
    safety_factor: float = Field(description="What the fit multiplies each actuator's load by.")
    notes: str = Field(description="Notes.")


class DeviceProfileOut(_Stands):
    """A device profile at its current version."""

    created_at: datetime = Field(description="When version 1 was made (UTC).")
    updated_at: datetime = Field(description="When this, the current version, was made (UTC).")
    retired: bool = Field(description="Retired: kept and readable, no longer listed or changed.")
    retired_at: datetime | None = Field(description="When it was retired (UTC); null while live.")


class DeviceProfileVersionOut(_Stands):
    """One version of a device profile, as it was made."""

    created_at: datetime = Field(description="When this version was made (UTC).")
    retires: bool = Field(description="This version retired the profile (its content unchanged).")


class DeviceProfileList(_Out):
    """Device profiles at their current versions, by name."""

    profiles: list[DeviceProfileOut] = Field(description="Live ones, and retired ones if asked.")


class DeviceProfileVersions(_Out):
    """Every version of one profile, version 1 first."""

    id: str = Field(description="The profile's id.")
    versions: list[DeviceProfileVersionOut] = Field(description="Version 1 first.")


# Times in an export are ISO 8601 text: read as such even though requests are strict.
When = Annotated[datetime, Field(strict=False)]


class ExportedVersion(_Strict):
    """One version in an export."""

    version: int = Field(ge=1, description="1, 2, ... in order.")
    created_at: When = Field(description="When it was made (UTC, ISO 8601).")
    made_by: str | None = Field(max_length=NAME_LENGTH, description="Label of the key that made it.")
    retires: bool = Field(description="This version retired the profile.")
    profile: DeviceProfileIn = Field(description="The profile as this version had it.")


class ExportedProfile(_Strict):
    """One profile in an export, with its whole history."""

    id: str = Field(pattern=UUID4_PATTERN, description="The profile's id (a uuid4).")
    versions: list[ExportedVersion] = Field(min_length=1, description="Every version, version 1 first.")

    @model_validator(mode="after")
    def _a_whole_history(self) -> ExportedProfile:
        numbers = [v.version for v in self.versions]
        if numbers != list(range(1, len(numbers) + 1)):
            raise ValueError(f"versions must be numbered 1 to {len(numbers)} in order, not {numbers}")
        if any(v.retires for v in self.versions[:-1]):
            raise ValueError("only the last version may retire a profile: nothing changes after retiring")
        times = [v.created_at for v in self.versions]
        if times != sorted(times):
            raise ValueError("versions must be made in order: a later version has an earlier time")
        return self


class DeviceExport(_Strict):
    """Every device profile with every version: a backup, restored by POST /api/v1/devices/import."""

    format: Literal["sts-torque-device-profiles"] = Field(description="Says the file is an export.")
    format_version: Literal[1] = Field(description="The export's own version: 1.")
    exported_at: When = Field(description="When it was made (UTC).")
    product_version: str = Field(max_length=40, description="The STS Torque version that made it.")
    profiles: list[ExportedProfile] = Field(description="Every profile, retired ones too.")

    @field_validator("profiles")
    @classmethod
    def _each_profile_once(cls, value: list[ExportedProfile]) -> list[ExportedProfile]:
        ids = [p.id for p in value]
        if len(set(ids)) != len(ids):
            raise ValueError("a profile id appears twice: each profile comes once, with all its versions")
        return value


class ImportedOut(_Out):
    """What the import did with one profile."""

    id: str = Field(description="The profile's id.")
    name: str = Field(description="Its name at its last version.")
    detail: str = Field(description="What was done, or why not.")


class DeviceImportOut(_Out):
    """What an import did: profiles added, already here, and left alone because they clash."""

    added: list[ImportedOut] = Field(description="Absent here: added with their whole history.")
    unchanged: list[ImportedOut] = Field(description="Here already with the same history: nothing done.")
    conflicts: list[ImportedOut] = Field(
        description="Not added: the id is here with another history, or a live profile here has the name."
    )


def is_export(value: Any) -> bool:
    """Return True when parsed JSON ``value`` says it is an export (its ``format``)."""
    return isinstance(value, dict) and value.get("format") == EXPORT_FORMAT
