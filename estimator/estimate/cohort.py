"""Patients who share one unit rise, summarised together: peaks, RMS, speed, power, balance.

Patients of the same proportions, postures and trajectory (every table patient of one
table, sex and set of motion rules) differ only in mass M, height H and phase durations T.
Each of their moments is M g H (a(s) + lambda b(s)) with lambda = H / (g T^2)
(:mod:`estimator.motion.unit_rise`), so every figure is a look-up in the unit rise's lines at the
patient's lambdas, scaled. The same array code serves one patient and a million; patients
are taken :data:`CHUNK` at a time to bound memory.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from functools import cached_property
from typing import Final

import numpy as np
from numpy.typing import NDArray

from estimator.joints import JOINTS, LOADED
from estimator.mechanics.dynamics import STANDARD_GRAVITY, FloatArray
from estimator.motion.unit_rise import UnitRise

#: Patients summarised at once: bounds the temporaries at some 5 MB each.
CHUNK: Final = 4096
#: LOADED as a (phase, joint) mask.
_LOADED: Final = np.array([LOADED[1], LOADED[2]], dtype=float)


@dataclass(frozen=True)
class Cohort:
    """Patients sharing one unit rise, as arrays over patients (p,)."""

    #: Their shared proportions, postures and trajectory.
    unit: UnitRise
    #: Sizes: body masses; ndarray (p,). [kg]
    mass_kg: FloatArray
    #: Sizes: heights; ndarray (p,). [m]
    height_m: FloatArray
    #: Phase 1 and phase 2 durations; ndarray (p, 2). [s]
    durations_s: FloatArray
    #: Gravitational acceleration. [m/s^2]
    gravity: float = STANDARD_GRAVITY

    @property
    def lam(self) -> FloatArray:
        """lambda = H / (g T^2) per patient and phase. [-], (p, 2)"""
        return np.asarray(self.height_m[:, None] / (self.gravity * self.durations_s * self.durations_s))

    @property
    def weight_height(self) -> FloatArray:
        """M g H per patient. [N*m], (p,)"""
        return np.asarray(self.mass_kg * self.gravity * self.height_m)


@dataclass(frozen=True)
class JointSummary:
    """What one joint needs over the rise (both legs together)."""

    #: Largest |moment| in phase 1; None for ankle and knee (the seat carries them). [N*m]
    phase1_peak_nm: float | None
    #: Largest |moment| in phase 2. [N*m]
    phase2_peak_nm: float
    #: Largest |moment| over the rise. [N*m]
    peak_nm: float
    #: The moment at that instant, with its sign (docs/design/physics.md). [N*m]
    peak_signed_nm: float
    #: When it occurs, from the start of phase 1. [s]
    peak_time_s: float
    #: Root mean square moment over the phases in which the joint is loaded (hip: both; ankle,
    #: knee: phase 2). [N*m]
    rms_nm: float
    #: Largest |angular velocity|. [deg/s]
    peak_speed_deg_s: float
    #: Largest |moment x angular velocity|. [W]
    peak_power_w: float


@dataclass(frozen=True)
class CohortSummary:
    """Per-patient, per-joint figures of a :class:`Cohort`, each (p, 3) unless noted."""

    #: Signed moment at each phase's largest magnitude; ndarray (p, 2, 3). [N*m]
    phase_peak: FloatArray
    #: Its normalised instant; ndarray (p, 2, 3). [-]
    phase_peak_s: FloatArray
    #: The grid index nearest it; ndarray (p, 2, 3).
    phase_peak_index: NDArray[np.intp]
    #: As :attr:`JointSummary.rms_nm`; ndarray (p, 3).
    rms_nm: FloatArray
    #: As :attr:`JointSummary.peak_speed_deg_s`; ndarray (p, 3).
    peak_speed_deg_s: FloatArray
    #: As :attr:`JointSummary.peak_power_w`; ndarray (p, 3).
    peak_power_w: FloatArray
    #: Phase-2 centre of pressure's rear extreme relative to the ankle; ndarray (p,). [m]
    cop_min_m: FloatArray
    #: Phase-2 centre of pressure's front extreme relative to the ankle; ndarray (p,). [m]
    cop_max_m: FloatArray
    #: The motion needs the floor to pull at some instant; ndarray (p,) of bool.
    floor_pulls: NDArray[np.bool_]

    @cached_property
    def peak_nm(self) -> FloatArray:
        """Largest |moment| over the phases each joint is loaded in. [N*m], (p, 3)"""
        return np.asarray((np.abs(self.phase_peak) * _LOADED).max(axis=1))

    def joints(self, durations_s: tuple[float, float], patient: int) -> dict[str, JointSummary]:
        """Return patient ``patient``'s summary of every joint, by name (``durations_s`` theirs [s])."""
        # The patient's rows as floats at once: one conversion per array, not per number.
        peak, peak_s = self.phase_peak[patient].tolist(), self.phase_peak_s[patient].tolist()
        rms, speed = self.rms_nm[patient].tolist(), self.peak_speed_deg_s[patient].tolist()
        power = self.peak_power_w[patient].tolist()
        t1, t2 = durations_s
        out = {}
        for j, name in enumerate(JOINTS):
            p1, p2 = peak[0][j], peak[1][j]
            first = LOADED[1][j] and abs(p1) >= abs(p2)  # the phase that sets the peak
            signed = p1 if first else p2
            out[name] = JointSummary(
                phase1_peak_nm=abs(p1) if LOADED[1][j] else None,
                phase2_peak_nm=abs(p2),
                peak_nm=abs(signed),
                peak_signed_nm=signed,
                peak_time_s=peak_s[0][j] * t1 if first else t1 + peak_s[1][j] * t2,
                rms_nm=rms[j],
                peak_speed_deg_s=speed[j],
                peak_power_w=power[j],
            )
        return out

    def joint(self, durations_s: tuple[float, float], patient: int, j: int) -> JointSummary:
        """Return patient ``patient``'s summary of joint ``j`` (``durations_s`` theirs [s])."""
        return self.joints(durations_s, patient)[JOINTS[j]]


def summarise(cohort: Cohort) -> CohortSummary:
    """Return every patient's peaks, RMS, speed, power and centre-of-pressure extremes.

    All from the unit rise's lines, :data:`CHUNK` patients at a time; no dynamics is
    evaluated here.
    """
    p = len(cohort.mass_kg)
    parts = [_summarise(cohort, slice(lo, lo + CHUNK)) for lo in range(0, p, CHUNK)]
    if len(parts) == 1:
        return parts[0]
    return CohortSummary(
        *(np.concatenate([getattr(part, f.name) for part in parts]) for f in fields(CohortSummary))
    )


def _summarise(cohort: Cohort, rows: slice) -> CohortSummary:
    unit = cohort.unit
    durations = cohort.durations_s[rows]  # (p, 2)
    height = cohort.height_m[rows]
    lam = cohort.lam[rows]
    peaks = unit.peaks(lam)
    index, offset, magnitude, sign = peaks.index, peaks.offset, peaks.magnitude, peaks.sign
    weight_height = (cohort.mass_kg[rows] * cohort.gravity * height)[:, None, None]  # (p, 1, 1)
    lam_ = lam[..., None]  # (p, 2, 1)
    # Integral of moment^2 over each phase's time, (p, 2, 3), from the unit integrals of a^2, a b, b^2.
    a2, ab2, b2 = unit.squares
    squares = (weight_height * weight_height * durations[..., None]) * (a2 + lam_ * (ab2 + lam_ * b2))
    power = weight_height * magnitude[:, :, 1] / durations[..., None]
    lowest, highest, pulls = unit.cop_extremes(height, height / (cohort.gravity * durations[:, 1] ** 2))
    n = len(unit.phases[0].s)
    return CohortSummary(
        phase_peak=weight_height * sign[:, :, 0] * magnitude[:, :, 0],
        phase_peak_s=(index + offset)[:, :, 0] / (n - 1),
        phase_peak_index=index[:, :, 0],
        rms_nm=np.sqrt((squares * _LOADED).sum(axis=1) / (durations @ _LOADED)),
        peak_speed_deg_s=(unit.loaded_speed / durations[..., None]).max(axis=1),
        peak_power_w=(power * _LOADED).max(axis=1),
        cop_min_m=lowest,
        cop_max_m=highest,
        floor_pulls=pulls,
    )
