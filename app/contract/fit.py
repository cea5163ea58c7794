"""The fit of a stored device profile to one patient, in the contract (``POST /api/v1/devices/{id}/fit``).

docs/design/contract.md, "Devices and their fit"; the rules are docs/design/fit.md's. The
request names the patient, the motion, the duty cycle and the assist; the device and its
actuators come from the stored profile, never from the request. Every number of the answer
is finite: a limit the domain reports as infinite or absent is null, and a field beside it
says which (``heaviest_patient_covered``).
"""

from __future__ import annotations

from typing import Final, Literal

from pydantic import Field

from app.contract.base import _Out, _Strict
from app.contract.estimate import EstimateResponse, Motion, Patient
from app.contract.segments import Segments
from app.contract.simulate import VerdictOut
from app.contract.sizing import CheckOut, DutyCycleIn

#: The controller rates the setpoints are sampled at: the domain's own lower bound (the
#: simulation's), and an upper one that keeps the longest rise's CSV under 600,000 rows. [Hz]
CONTROL_RATE_LIMITS_HZ: Final = (100.0, 5000.0)
#: The rate of a controller not named, a common one for exoskeleton joint control. [Hz]
DEFAULT_CONTROL_RATE_HZ: Final = 500.0
#: The duty cycle of a request that gives none: the motor check page's first values.
DEFAULT_RISES_PER_HOUR: Final = 20.0


def _default_duty() -> DutyCycleIn:
    return DutyCycleIn(rises_per_hour=DEFAULT_RISES_PER_HOUR)


class FitRequest(_Strict):
    """A patient to fit the stored device to: who, how they rise, how often, how much help."""

    model_config = _Strict.model_config | {
        "json_schema_extra": {
            "examples": [
                {
                    "patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"},
                    "motion": {"phase1_duration_s": 0.7, "phase2_duration_s": 1.3},
                    "duty_cycle": {"rises_per_hour": 20, "standing_dwell_s": 30},
                    "assist_fraction": 1.0,
                }
            ]
        }
    }

    patient: Patient = Field(description="Who is standing up (required), as an estimate's patient.")
    segments: Segments = Field(
        default_factory=Segments, description="Overrides of the table values, as an estimate's."
    )
    motion: Motion = Field(
        default_factory=Motion,
        description="Postures, seat and phase durations, as an estimate's; phase 2 is the pace asked for.",
    )
    duty_cycle: DutyCycleIn = Field(
        default_factory=_default_duty,
        description=f"How often the patient rises; omitted: {DEFAULT_RISES_PER_HOUR:g} rises per hour, "
        "30 s standing, the sit-down counted.",
    )
    assist_fraction: float = Field(
        default=1.0, gt=0.0, le=1.0, description="Share of the net moment the device is to supply."
    )
    closed_loop: bool = Field(
        default=False,
        description="Also simulate the rise at the settings with the profile's motors (needs Pinocchio; "
        "heavy work, answered 503 when the server is busy).",
    )
    control_rate_hz: float = Field(
        default=DEFAULT_CONTROL_RATE_HZ,
        ge=CONTROL_RATE_LIMITS_HZ[0],
        le=CONTROL_RATE_LIMITS_HZ[1],
        description="The device's controller rate: the setpoints' samples (Accept: text/csv) and the "
        "closed loop's [Hz].",
    )


class FitDeviceOut(_Out):
    """Which stored profile was fitted."""

    id: str = Field(description="The profile's id.")
    version: int = Field(description="The version fitted: the current one, or the one asked for.")
    name: str = Field(description="Its name at that version.")


class FitJointOut(_Out):
    """One powered joint: one actuator's motor check at the pace and assist asked for."""

    passes: bool = Field(description="Every check passes.")
    limiting: str = Field(description="The check with the least margin, a key of checks.")
    margin: float = Field(description="That check's (capacity - need) / capacity; negative: it fails [-].")
    checks: dict[str, CheckOut] = Field(
        description="The motor check of one actuator at the motor shaft, as POST /api/v1/motor-check "
        "answers it: peak_torque_nm, cycle_rms_torque_nm, speed_rpm, torque_speed and, with a power "
        "limit, power_w."
    )
    actuators: int = Field(description="Actuators at this joint on each leg worn.")
    leg_share: float = Field(
        description="Share of the both-legs moment each carries: 1 / (legs x actuators) [-]."
    )
    rated_peak_torque_nm: float = Field(
        description="What one actuator needs at the joint: peak moment x share x assist x safety "
        "factor [N*m]."
    )
    capacity_nm: float = Field(
        description="What one actuator gives at the joint: motor peak x gear ratio x efficiency [N*m]."
    )


class FastestPaceOut(_Out):
    """The shortest phase 2 the device delivers under each limit, at the phase 1 and assist asked for.

    0: the limit bounds no pace; null: no phase 2 meets it (docs/design/physics.md, Fastest
    pace a device can deliver).
    """

    torque: float | None = Field(description="Under the actuators' peak torque [s].")
    speed: float | None = Field(description="Under the motors' top speed [s].")
    power: float | None = Field(description="Under the motors' power limits; 0 when none has one [s].")
    torque_speed: float | None = Field(description="Under the motors' torque-speed lines [s].")
    balance: float | None = Field(
        description="Keeping the centre of pressure on the feet: the patient's limit, not the motors' [s]."
    )
    device: float | None = Field(
        description="The longest of these: the fastest phase 2 the device delivers; null if any is null [s]."
    )


class FitSettingsOut(_Out):
    """What to program into the device for this patient (docs/design/fit.md, The settings)."""

    phase1_duration_s: float = Field(description="The seated lean, as asked [s].")
    phase2_duration_s: float = Field(
        description="The rise: as asked, or the device's fastest rounded up to the next 10 ms [s]."
    )
    assist_fraction: float = Field(
        description="As asked, or the largest the device delivers at this pace [-]."
    )
    joint_torque_limit_nm: dict[str, float] = Field(
        description="Per powered joint the controller's torque limit per actuator, joint side: the rated "
        "need at the settings, capped at the actuator's capacity [N*m]."
    )
    passes: bool = Field(description="Every powered joint passes every check at these settings.")


#: How far the device's cover of body mass reaches (``heaviest_patient_covered``).
Covered = Literal["up_to", "all", "none"]


class FitResponse(_Out):
    """A stored device fitted to one patient: the verdict first, then why, then what to program."""

    device: FitDeviceOut = Field(description="The profile fitted.")
    verdict: Literal["fits", "does_not_fit"] = Field(
        description="'fits' when every powered joint passes every check at the pace and assist asked for."
    )
    joints: dict[str, FitJointOut] = Field(description="Per powered joint; an unpowered one is absent.")
    fastest_phase2_duration_s: FastestPaceOut = Field(description="The fastest pace under each limit.")
    max_assist_fraction: float | None = Field(
        description="The largest assist at the pace asked for within every limit, at most 1; null when no "
        "assist passes (a speed no assist changes, or the rotor's own torque) [-]."
    )
    heaviest_patient_kg: float | None = Field(
        description="The heaviest patient of this height, sex and pace the device covers, to 0.1 kg; "
        "null unless heaviest_patient_covered is 'up_to' [kg]."
    )
    heaviest_patient_covered: Covered = Field(
        description="'up_to': patients up to heaviest_patient_kg; 'all': every body mass the contract "
        "takes (up to 350 kg); 'none': not even the lightest (10 kg, or the lightest whose rise can be "
        "planned under the device)."
    )
    settings: FitSettingsOut = Field(description="What to program.")
    estimate: EstimateResponse = Field(
        description="The patient wearing the device at the settings, as POST /api/v1/estimate answers "
        "it (rated per leg worn, no gear: rating.leg_share 1 / legs, the settings' assist)."
    )
    closed_loop: VerdictOut | None = Field(
        default=None,
        description="With closed_loop: whether the simulated rise at the settings stands the patient up.",
    )
