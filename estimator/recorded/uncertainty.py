"""The band of a recorded rise's peaks: the angles' noise, estimated from the file and replayed.

1. The noise: per joint angle, the RMS of the residual between the raw recorded angles and
   their low-passed spline (:func:`estimator.recorded.smoothing.spline_of`) at the recording's own
   instants. A rise's content lies below the cut-off, so what the filter takes out is the
   measurement's noise (with a little of the motion's fastest content: an upper estimate).
   The residual is taken at the estimate's cut-off, or at the default one when the estimate
   is unfiltered (no filter leaves no residual, not no noise).
2. :data:`DRAWS` draws of white Gaussian noise of that size, added to the low-passed angles
   at the recorded instants (a parametric bootstrap: the filtered motion stands for the true
   one, so each draw is as noisy as the file, not sqrt(2) times as noisy), each
   processed as the recording was: the same resampling, filter and spline (all draws in one
   array), the same phases of every rise on a coarser grid (:data:`BAND_GRID_POINTS`; seat-offs
   held where the estimate put them), the same measured floor wrench for bottom-up moments,
   the same peaks (of several rises, the largest of any).
3. The band: the 2.5 and 97.5 percentiles of each joint's peak over the draws.

Peaks of noisy signals are biased upwards: the largest |x + e| tends to exceed the largest
|x|, by 0-26 % at 0.1 deg of noise on a synthetic rise (issue 20). The band is therefore
of the peak as estimated from a noisy file; it is not a confidence interval centred on the
true peak, and it tends to sit above it. The draws use a fixed seed, so a file always gives
the same band.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np
from scipy.interpolate import BSpline

from estimator.joints import LOADED
from estimator.mechanics.dynamics import FloatArray, joint_moments
from estimator.mechanics.forces import plated_moments
from estimator.mechanics.peaks import grid_peaks
from estimator.motion.scenario import Scenario
from estimator.motion.unit_rise import GRID_POINTS
from estimator.recorded.recording import Recording
from estimator.recorded.smoothing import DEFAULT_CUTOFF_HZ, RATE_PER_CUTOFF, recording_rate_hz, spline_of

#: Noise draws per estimate (issue 20 asks for at least 50; 100 steadies the 2.5 and 97.5
#: percentiles, which 50 draws put between the two most extreme).
DRAWS: Final = 100
#: Instants per phase for the draws: every 4th of the estimate's grid. A band needs its peaks
#: to 0.1 %, not docs/design/physics.md's 0.01 %, and the dynamics of 100 draws on the full grid cost
#: about 0.3 s, four times this.
BAND_GRID_POINTS: Final = (GRID_POINTS - 1) // 4 + 1
#: The draws' seed: the same file gives the same band.
SEED: Final = 20
#: Percentiles of the band. [%]
LOW_PERCENTILE: Final = 2.5
HIGH_PERCENTILE: Final = 97.5


@dataclass(frozen=True)
class PeakBand:
    """The spread of each joint's peak over noise draws."""

    #: Estimated noise of ankle, knee and hip angles (RMS); ndarray (3,). [rad]
    noise_rad: FloatArray
    #: 2.5 percentile of each joint's peak |moment|, both legs; ndarray (3,). [N*m]
    low_nm: FloatArray
    #: 97.5 percentile of each joint's peak |moment|, both legs; ndarray (3,). [N*m]
    high_nm: FloatArray
    #: Number of noise draws.
    draws: int


def low_passed_angles(recording: Recording, cutoff_hz: float) -> FloatArray:
    """Return the angles' low-passed spline at the recorded instants (n, 3), the noise's reference. [rad]

    At the estimate's cut-off, or the default one when the estimate is unfiltered (no
    filter leaves no residual, not no noise).
    """
    cutoff = cutoff_hz if cutoff_hz > 0 else DEFAULT_CUTOFF_HZ
    cutoff = min(cutoff, recording_rate_hz(recording) / RATE_PER_CUTOFF)
    return np.asarray(spline_of(recording.time_s, recording.angles, cutoff)(recording.time_s), dtype=float)


def peak_band(
    scenario: Scenario,
    recording: Recording,
    rises: Sequence[tuple[tuple[float, float], tuple[float, float]]],
    cutoff_hz: float,
    wrench: BSpline | None = None,
    draws: int = DRAWS,
    seed: int = SEED,
) -> PeakBand:
    """Return the band of each joint's peak over ``draws`` noisy copies of ``recording``.

    ``rises`` are the phases of each rise on the file's time [s] (phase 1 of no length for a
    rise without a chair); a draw's peak is its largest over them all, as the estimate's is
    (:mod:`estimator.recorded.several`); ``wrench`` the measured floor wrench's spline
    (:func:`estimator.recorded.smoothing.smooth_wrench`), if plates were given.
    """
    fitted = low_passed_angles(recording, cutoff_hz)
    noise = np.sqrt(np.mean((recording.angles - fitted) ** 2, axis=0))
    rng = np.random.default_rng(seed)
    t_raw = recording.time_s
    # Fresh noise on the low-passed angles, not on the raw ones, which carry the file's own:
    # each draw is then a file as noisy as the recording, not one with sqrt(2) times its noise.
    noisy = fitted[:, None, :] + noise * rng.standard_normal((len(t_raw), draws, 3))
    spline = spline_of(t_raw, noisy, cutoff_hz)  # one spline, (n, draws, 3)
    chain, g = scenario.chain, scenario.gravity
    s = np.linspace(0.0, 1.0, BAND_GRID_POINTS)
    peaks = np.zeros((draws, 3))
    for number, (a, b) in (phase for bounds in rises for phase in enumerate(bounds, start=1)):
        if b == a:  # no phase 1: nothing was held on a seat
            continue
        t = a + s * (b - a)
        q, qd, qdd = (np.moveaxis(spline(t, nu), 1, 0) for nu in range(3))  # (draws, n, 3)
        moment = joint_moments(chain, q, qd, qdd, g)
        if number == 2 and wrench is not None:
            moment, _, _ = plated_moments(chain, q, qd, qdd, g, moment, wrench(t))
        phase_peak = np.abs(grid_peaks(s, moment)[1])  # (draws, 3)
        peaks = np.maximum(peaks, np.where(LOADED[number], phase_peak, 0.0))
    low, high = np.percentile(peaks, [LOW_PERCENTILE, HIGH_PERCENTILE], axis=0)
    return PeakBand(noise_rad=noise, low_nm=low, high_nm=high, draws=draws)
