"""JSON shapes for sizing one device: sweeps, populations and motor checks (docs/design/contract.md)."""

from __future__ import annotations

from typing import Annotated, Final, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from app.contract.base import _Out, _Strict
from app.contract.device import DeviceIn
from app.contract.estimate import (
    HEIGHT_LIMITS_M,
    MASS_LIMITS_KG,
    DurationS,
    EstimateRequest,
    GearEfficiency,
    RatingIn,
    Sex,
    Table,
    TrajectoryName,
)
from estimator.body.anthropometry import DEFAULT_TABLE
from estimator.motion.trajectory import DEFAULT_TRAJECTORY
from estimator.sizing.population import DEVICE_GRID, DEVICE_GRID_MAX, GRID_HEIGHTS, GRID_MASSES

Joint = Literal["ankle", "knee", "hip"]
#: A sweep and a population's ranges stay inside the patient limits of the contract.
SWEEP_LIMITS: Final = {"body_mass_kg": MASS_LIMITS_KG, "height_m": HEIGHT_LIMITS_M}
_UNITS: Final = {"body_mass_kg": "kg", "height_m": "m"}


class SweepRequest(_Strict):
    """One patient, with body mass or height swept over a range."""

    request: EstimateRequest = Field(
        description="The patient, motion and device; the swept value is replaced."
    )
    parameter: Literal["body_mass_kg", "height_m"] = Field(description="What to sweep.")
    min: float = Field(gt=0.0, description="First value [kg or m].")
    max: float = Field(gt=0.0, description="Last value [kg or m].")
    points: int = Field(default=21, ge=2, le=200, description="Values from min to max, evenly spaced.")

    @field_validator("min", "max")
    @classmethod
    def _within_limits(cls, value: float, info: ValidationInfo) -> float:
        parameter = info.data.get("parameter")
        if parameter is None:  # refused already, so no limits to check against
            return value
        lo, hi = SWEEP_LIMITS[parameter]
        if not lo <= value <= hi:
            raise ValueError(
                f"{info.field_name} of a {parameter} sweep must be from {lo:g} to {hi:g} {_UNITS[parameter]}"
            )
        if info.field_name == "max" and value < info.data.get("min", value):
            raise ValueError("max must not be below min")
        return value


class SweepJoint(_Out):
    """One joint along the sweep; null where that patient was refused."""

    peak_moment_nm: list[float | None] = Field(description="Both legs [N*m].")
    rated_peak_torque_nm: list[float | None] = Field(description="Per actuator [N*m].")


class SweepResponse(_Out):
    """Peaks along the sweep."""

    parameter: str = Field(description="What was swept.")
    values: list[float] = Field(description="The swept values [kg or m].")
    joints: dict[str, SweepJoint] = Field(description="Per joint: ankle, knee, hip.")
    problems: list[str | None] = Field(description="Why a value was refused, or null.")


class Range(_Strict):
    """An inclusive range."""

    min: float = Field(description="Lowest.")
    max: float = Field(description="Highest.")

    @model_validator(mode="after")
    def _ordered(self) -> Range:
        if self.max < self.min:
            raise ValueError("max must not be below min")
        return self


class Pace(_Strict):
    """Phase durations of one pace."""

    phase1_duration_s: DurationS = Field(default=0.7, description="Trunk lean [s].")
    phase2_duration_s: DurationS = Field(default=1.3, description="Rise [s].")


class Grid(_Strict):
    """Resolution of the population chart; with a device, the patients computed one by one."""

    masses: int | None = Field(
        default=None,
        ge=2,
        le=200,
        description=f"Body masses from min to max; omitted: {GRID_MASSES}, or {DEVICE_GRID} with a device.",
    )
    heights: int | None = Field(
        default=None,
        ge=2,
        le=200,
        description=f"Heights from min to max; omitted: {GRID_HEIGHTS}, or {DEVICE_GRID} with a device "
        f"(with a device, at most {DEVICE_GRID_MAX} masses x heights).",
    )


def _both_sexes() -> list[Sex]:
    return ["female", "male"]


class PopulationRequest(_Strict):
    """Everyone one device must serve (docs/design/contract.md, Population)."""

    model_config = _Strict.model_config | {
        "json_schema_extra": {
            "examples": [
                {
                    "body_mass_kg": {"min": 40, "max": 140},
                    "height_m": {"min": 1.5, "max": 2.0},
                    "sexes": ["female", "male"],
                    "anthropometry": DEFAULT_TABLE,
                    "motion": {"phase1_duration_s": 0.7, "phase2_duration_s": 1.3},
                    "rating": {"safety_factor": 1.5, "leg_share": 0.5},
                }
            ]
        }
    }

    body_mass_kg: Range = Field(
        description=f"Body masses to cover [kg], within {MASS_LIMITS_KG[0]:g}-{MASS_LIMITS_KG[1]:g}."
    )
    height_m: Range = Field(
        description=f"Heights to cover [m], within {HEIGHT_LIMITS_M[0]:g}-{HEIGHT_LIMITS_M[1]:g}."
    )
    sexes: list[Sex] = Field(default_factory=_both_sexes, min_length=1, description="Sexes.")
    anthropometry: Table = Field(default=DEFAULT_TABLE, description="Segment table.")
    trajectory: TrajectoryName = Field(
        default=DEFAULT_TRAJECTORY,
        description="Phase 2 of every patient's rise, as motion.trajectory of an estimate.",
    )
    motion: Pace = Field(default_factory=Pace, description="The pace, unless paces is given.")
    paces: list[Pace] | None = Field(
        default=None,
        min_length=1,
        max_length=10,
        description="Several paces, e.g. the slowest and fastest rise.",
    )
    rating: RatingIn = Field(default_factory=RatingIn, description="Device settings.")
    device: DeviceIn | None = Field(
        default=None,
        description="What every patient wears; its mass is fixed, so every grid patient is computed "
        "with it (method says so).",
    )
    coverage: dict[Joint, Annotated[float, Field(gt=0.0, le=10000.0)]] | None = Field(
        default=None,
        description="Rated peak torque per actuator a motor can give [N*m]: which patients it covers.",
    )
    grid: Grid = Field(default_factory=Grid, description="Chart resolution.")

    @field_validator("body_mass_kg", "height_m")
    @classmethod
    def _within_limits(cls, value: Range, info: ValidationInfo) -> Range:
        name = str(info.field_name)
        lo, hi = SWEEP_LIMITS[name]
        if not (value.min >= lo and value.max <= hi):
            raise ValueError(f"min and max must be from {lo:g} to {hi:g} {_UNITS[name]}")
        return value


class GoverningOut(_Out):
    """The patient who sets a joint's rating."""

    body_mass_kg: float = Field(description="[kg]")
    height_m: float = Field(description="[m]")
    sex: str = Field(description="female or male")
    phase1_duration_s: float = Field(description="[s]")
    phase2_duration_s: float = Field(description="[s]")


class PopulationJoint(_Out):
    """One joint's need over the population."""

    peak_moment_nm: float = Field(description="Largest need, both legs [N*m].")
    rated_peak_torque_nm: float = Field(description="The rating covering everyone, per actuator [N*m].")
    governing_patient: GoverningOut = Field(description="Who needs it.")
    rated_rms_torque_nm: float = Field(
        description="The governing patient's rated RMS torque over the rise [N*m]."
    )
    rated_peak_power_w: float = Field(description="The governing patient's rated peak power [W].")
    peak_speed_deg_s: float = Field(description="The governing patient's peak joint speed [deg/s].")


class PopulationGrid(_Out):
    """Rated torque per actuator over the mass-height grid (worst of sexes and paces)."""

    masses_kg: list[float] = Field(description="[kg]")
    heights_m: list[float] = Field(description="[m]")
    rated_peak_torque_nm: dict[str, list[list[float]]] = Field(description="Per joint, [mass][height] [N*m].")


class CoverageOut(_Out):
    """Which patients a given motor rating covers."""

    capacity_nm: dict[str, float] = Field(description="The rating asked about, per actuator [N*m].")
    max_body_mass_kg: list[float | None] = Field(
        description="Per grid height, the heaviest patient covered; null where none in the range is [kg]."
    )
    covered_fraction: float = Field(description="Share of the mass-height rectangle covered [-].")
    covered_fraction_by_joint: dict[str, float] = Field(
        description="Per joint asked about, the share its rating alone covers [-]."
    )
    limiting_joint: str = Field(description="The joint whose rating covers the least: the one that limits.")


class PopulationResponse(_Out):
    """The rating that covers everyone, who sets it, and how it was found."""

    joints: dict[str, PopulationJoint] = Field(description="Per joint: ankle, knee, hip.")
    method: str = Field(description="How the worst case was found.")
    exact: bool = Field(
        description="True when the worst case is proven for every patient in the ranges (the "
        "scaling-law argument held everywhere); false with a device, whose worst case is the worst "
        "grid patient."
    )
    grid: PopulationGrid = Field(description="The chart's data.")
    coverage: CoverageOut | None = Field(default=None, description="When a motor rating was given.")


class DutyCycleIn(_Strict):
    """How often the patient rises."""

    rises_per_hour: float = Field(ge=0.01, le=600.0, description="Complete cycles per hour [1/h].")
    standing_dwell_s: float = Field(
        default=30.0, ge=0.0, le=3600.0, description="Standing after each rise [s]."
    )
    include_sit_down: bool = Field(default=True, description="Count the sit-down (the rise reversed).")


class MotorIn(_Strict):
    """A candidate motor with its gearbox (motor-shaft values)."""

    name: str = Field(min_length=1, max_length=80, description="As you call it.")
    continuous_torque_nm: float = Field(ge=1e-4, le=1000.0, description="Continuous torque [N*m].")
    peak_torque_nm: float = Field(ge=1e-4, le=5000.0, description="Peak torque [N*m].")
    max_speed_rpm: float = Field(ge=1.0, le=100000.0, description="No-load top speed [rpm].")
    gear_ratio: float = Field(ge=1.0, le=10000.0, description="Motor turns per joint turn.")
    gear_efficiency: GearEfficiency = 0.9
    rotor_inertia_kg_m2: float = Field(default=0.0, ge=0.0, le=1.0, description="Rotor inertia [kg*m^2].")
    max_power_w: float | None = Field(
        default=None, ge=0.1, le=100000.0, description="Power limit, if any [W]."
    )

    @model_validator(mode="after")
    def _continuous_below_peak(self) -> MotorIn:
        if self.continuous_torque_nm > self.peak_torque_nm:
            raise ValueError("continuous_torque_nm must not exceed peak_torque_nm")
        return self


class MotorCsvRequest(_Strict):
    """The patient and the duty cycle, sent beside an uploaded motor list."""

    request: EstimateRequest = Field(description="The patient, motion and device.")
    duty_cycle: DutyCycleIn = Field(description="Rises per hour and the dwell after each.")


class MotorCheckRequest(MotorCsvRequest):
    """A patient's rise, a duty cycle and candidate motors."""

    motors: list[MotorIn] = Field(min_length=1, max_length=500, description="Candidates.")


class CycleJoint(_Out):
    """One joint over the duty cycle."""

    cycle_rms_moment_nm: float = Field(description="RMS net moment over the cycle, both legs [N*m].")
    rated_cycle_rms_torque_nm: float = Field(description="The continuous rating per actuator [N*m].")
    positive_work_j: float = Field(description="Work done on the body per rise, both legs [J].")
    negative_work_j: float = Field(description="Work absorbed per rise, both legs [J].")
    rated_peak_torque_nm: float = Field(
        description="The rise's rated peak torque per actuator, as an estimate's [N*m]."
    )
    rated_rms_torque_nm: float = Field(
        description="The rise's rated RMS torque per actuator, as an estimate's: not the cycle's [N*m]."
    )
    rated_peak_power_w: float = Field(description="The rise's rated peak power per actuator [W].")
    peak_speed_deg_s: float = Field(description="The rise's peak joint speed [deg/s].")


class CycleOut(_Out):
    """The duty cycle."""

    period_s: float = Field(description="One cycle [s].")
    sitting_dwell_s: float = Field(description="Seated part of it [s].")
    joints: dict[str, CycleJoint] = Field(description="Per joint.")


class CheckOut(_Out):
    """One criterion."""

    need: float = Field(description="What the joint needs of the motor, at the motor shaft.")
    capacity: float = Field(description="What the motor has.")
    margin_percent: float = Field(description="(capacity - need) / capacity [%].")
    passes: bool = Field(description="need <= capacity.")


class SpeedPointOut(_Out):
    """The instant closest to the motor's torque-speed line, where torque_speed is found (motor shaft)."""

    speed_rpm: float = Field(description="Motor speed there [rpm].")
    torque_nm: float = Field(description="Torque needed there [N*m].")
    available_torque_nm: float = Field(description="Torque the motor gives at that speed [N*m].")


class MotorJoint(_Out):
    """A motor against one joint."""

    passes: bool = Field(description="Every check passes.")
    checks: dict[str, CheckOut] = Field(
        description="peak_torque_nm, cycle_rms_torque_nm, speed_rpm, torque_speed (share of the "
        "torque available at each speed, at most 1) and, with a power limit, power_w."
    )
    at_speed: SpeedPointOut | None = Field(
        default=None, description="Where torque_speed is found: the instant taking the largest share."
    )


class MotorOut(_Out):
    """One candidate."""

    name: str = Field(description="As given.")
    joints: dict[str, MotorJoint] = Field(description="Per joint.")


class MotorCheckResponse(_Out):
    """Every candidate against every joint, and the smallest that passes per joint."""

    cycle: CycleOut = Field(description="Loads over the duty cycle.")
    motors: list[MotorOut] = Field(description="In the order given.")
    smallest_passing: dict[str, str | None] = Field(
        description="Per joint, the passing motor with the least continuous torque; null if none passes."
    )
