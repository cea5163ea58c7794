"""JSON shapes of how a recorded rise was processed (``recording`` of an EstimateResponse)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from pydantic import Field

from app.contract.base import _Out
from app.contract.joints import per_joint


class TopDownJointOut(_Out):
    """One joint's kinematics-only moment, beside the bottom-up one the plates give."""

    peak_moment_nm: float = Field(
        description="Largest |moment| over phase 2 from the angles alone (top-down), both legs [N*m]."
    )


class ResidualOut(_Out):
    """Measured minus implied floor wrench over phase 2, as OpenSim's residual reports."""

    force_peak_n: float = Field(description="Largest |measured minus implied floor force| [N].")
    force_rms_n: float = Field(description="RMS of |measured minus implied floor force| [N].")
    ankle_moment_peak_nm: float = Field(
        description="Largest |measured minus implied floor moment about the ankle| [N*m]."
    )


class BandJointOut(_Out):
    """The spread of one joint's peak over noise draws like the recording's own."""

    peak_low_nm: float = Field(
        description="2.5th percentile of the peak |moment| over the draws, both legs [N*m]."
    )
    peak_high_nm: float = Field(description="97.5th percentile of the peak |moment| over the draws [N*m].")
    angle_noise_deg: float = Field(
        description="The joint angle's noise: RMS of raw minus low-passed recorded angle [deg]."
    )


# Built at import by app.contract.joints; mypy sees plain models, read joint by joint.
if TYPE_CHECKING:
    TopDownOut = _Out
    UncertaintyOut = _Out
    RisePeaksOut = _Out
else:
    RisePeaksOut = per_joint(
        "RisePeaksOut",
        "One rise's peak of each joint.",
        float,
        "Largest |{joint} moment| over the phases it is loaded in, both legs [N*m].",
    )
    TopDownOut = per_joint(
        "TopDownOut",
        "The kinematics-only (top-down) peaks of the three joints.",
        TopDownJointOut,
        "The {joint}, {positive} positive.",
    )
    UncertaintyOut = per_joint(
        "UncertaintyOut",
        "Each peak's band: the angles' noise estimated from the file and replayed over many draws.\n\n"
        "Peaks of noisy signals are biased upwards, so the band tends to sit above the true peak;\n"
        "it is the spread of the estimate, not a confidence interval around the truth.",
        BandJointOut,
        "The {joint}'s peak.",
        after={"draws": (int, Field(description="Noise draws, each processed as the recording was."))},
    )


class RiseOut(_Out):
    """One rise found in the part analysed, analysed with its own seat-off and phases."""

    start_time_s: float = Field(
        description="Where the rise starts: where the sit-down before it ends (its knee stops flexing), "
        "or the start of the part analysed, on the file's own time [s]."
    )
    seat_off_time_s: float | None = Field(
        description="The rise's seat-off on the file's own time; null for a rise without a chair [s]."
    )
    standing_time_s: float = Field(
        description="When the rise reaches standing (knee extension ends), on the file's own time [s]."
    )
    end_time_s: float = Field(
        description="Where the rise ends: where the sit-down after it starts (its knee starts flexing), "
        "or the end of the part analysed, on the file's own time [s]."
    )
    peak_moment_nm: RisePeaksOut = Field(description="The rise's peak of each joint, both legs [N*m].")


class RecordingOut(_Out):
    """How a recorded motion was processed."""

    seat_off_time_s: float | None = Field(
        description="Seat-off on the file's own time axis (of several rises, the one shown: the largest "
        "knee moment's); null for a rise without a chair [s]."
    )
    seat_off_detected: bool = Field(description="True when detected (onset of knee extension).")
    chair: bool = Field(description="False for a rise without a chair: all of it is phase 2.")
    cutoff_hz: float | None = Field(description="Low-pass cut-off; null when unfiltered [Hz].")
    start_time_s: float = Field(description="Start of the part analysed, on the file's own time [s].")
    end_time_s: float = Field(description="End of the part analysed, on the file's own time [s].")
    duration_s: float = Field(
        description="The part analysed: the recorded sit-to-stand, or the rise without a chair [s]."
    )
    rises: list[RiseOut] = Field(
        default_factory=list,
        description="Each rise found in the part analysed, earliest first, the sit-downs between them "
        "left out; one item for a file of one rise. joints give each joint's largest peak of any rise.",
    )
    force_plates: bool = Field(
        default=False,
        description="True when force plates were given: joints then hold phase 2's bottom-up moments, "
        "from the measured floor force, as OpenSim's Inverse Dynamics computes them.",
    )
    top_down: TopDownOut | None = Field(
        default=None, description="With force plates: the kinematics-only peaks beside the bottom-up ones."
    )
    residual: ResidualOut | None = Field(
        default=None, description="With force plates: measured minus implied floor wrench."
    )
    uncertainty: UncertaintyOut | None = Field(
        default=None,
        description="Each peak's 2.5-97.5 % band over noise draws; peaks of noisy signals are biased "
        "upwards, so it tends to sit above the true peak.",
    )
