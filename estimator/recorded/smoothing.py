"""A recording's angles resampled, low-passed and splined, as OpenSim's Inverse Dynamics Tool does.

1. resample to :data:`RATE_HZ` by cubic interpolation;
2. low-pass the angles with a zero-lag Butterworth filter (``scipy.signal.butter`` and
   ``filtfilt``) of :data:`FILTER_ORDER` run forwards and backwards, the cut-off raised so
   that the two passes together fall 3 dB at it (Winter 2009, sec. 3.4.4.3); default
   :data:`DEFAULT_CUTOFF_HZ`; a cut-off <= 0 turns filtering off. ``filtfilt`` extends each
   end by a short odd reflection (15 samples) and settles the filter on it, where OpenSim's
   tool reflects half the file: the two differ only near a file cut in motion, which
   :func:`estimator.recorded.edges.cut_in_motion` finds;
3. fit an interpolating quintic spline to the filtered angles
   (``scipy.interpolate.make_interp_spline``, k = 5) and differentiate it analytically for
   velocities and accelerations.

The floor wrench of force plates is resampled and filtered with the same cut-off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Final, Literal

import numpy as np
from scipy.interpolate import BSpline, make_interp_spline
from scipy.signal import butter, filtfilt

from estimator.errors import InputError
from estimator.mechanics.dynamics import FloatArray
from estimator.mechanics.forces import FloorWrench
from estimator.motion.trajectory import Samples
from estimator.recorded.recording import MIN_DURATION_S, MIN_SAMPLES, Recording

#: What the filter assumes beyond a recording's ends (:func:`spline_of`).
Padding = Literal["odd", "even"]

#: Default cut-off. Sit-to-stand is slower than gait (a rise's content lies below 2 Hz):
#: on a synthetic minimum-jerk rise 4 Hz changes the peaks by at most 0.3 %, while 6 Hz
#: lets marker-level noise (0.1 deg) through to the accelerations many times over.
DEFAULT_CUTOFF_HZ: Final = 4.0
RATE_HZ: Final = 200.0
#: Butterworth order; run forwards and backwards it falls 160 dB per decade, which an
#: acceleration (rising 80 dB per decade on white noise) needs to stay bounded.
FILTER_ORDER: Final = 4
#: Cut-off correction for the two passes: (2^(1/2) - 1)^(1 / (2 n)) (Winter 2009, eq. 3.16
#: for n = 2; 0.8956 for n = 4), so that together they fall 3 dB at the cut-off.
TWO_PASS_CORRECTION: Final = (2.0**0.5 - 1.0) ** (1.0 / (2 * FILTER_ORDER))
#: The sampling rate must be at least this many times the cut-off.
RATE_PER_CUTOFF: Final = 4.0


@dataclass(frozen=True)
class SmoothMotion:
    """The processed motion: a quintic spline of the filtered angles."""

    #: Start of the part analysed, by default of the whole recording (:meth:`within`). [s]
    start_s: float
    #: End of the part analysed, by default of the whole recording (:meth:`within`). [s]
    end_s: float
    #: Angles [rad] against time [s]; its derivatives give velocities and accelerations.
    spline: BSpline
    #: The filter's cut-off, None when unfiltered. [Hz]
    cutoff_hz: float | None
    #: The whole recording's first and last instant, over which the angles were filtered. [s]
    recorded_s: tuple[float, float]

    def at(self, t: FloatArray) -> Samples:
        """Return angles, velocities and accelerations at times ``t`` (n,)."""
        t = np.asarray(t, dtype=float)
        return Samples(s=t, q=self.spline(t), qd=self.spline(t, 1), qdd=self.spline(t, 2))

    def within(self, start_s: float | None, end_s: float | None) -> SmoothMotion:
        """Return the motion analysed from ``start_s`` to ``end_s`` (None: the recording's own end).

        The angles stay filtered over the whole recording, as OpenSim's Inverse Dynamics Tool
        filters the whole coordinates file and reports its ``time_range``: what comes before
        and after the part analysed is what lets the filter get its accelerations right.

        Raises
        ------
        InputError
            Naming ``start_time_s`` or ``end_time_s`` outside the recording, or a part shorter
            than a rise (:data:`estimator.recorded.recording.MIN_DURATION_S`).
        """
        first, last = self.recorded_s
        span = f"{first:.2f}-{last:.2f} s, the file's own time"
        start = first if start_s is None else float(start_s)
        end = last if end_s is None else float(end_s)
        for name, value in (("start_time_s", start), ("end_time_s", end)):
            if not (math.isfinite(value) and first - 1e-9 <= value <= last + 1e-9):
                raise InputError(name, f"{value:g} s lies outside the recording ({span})")
        if end <= start:
            raise InputError("end_time_s", f"{end:g} s must come after start_time_s, {start:g} s")
        if end - start < MIN_DURATION_S:
            raise InputError(
                "end_time_s" if end_s is not None else "start_time_s",
                f"the part analysed ({start:g}-{end:g} s) lasts {end - start:.2f} s; "
                f"a rise needs at least {MIN_DURATION_S} s",
            )
        return replace(self, start_s=max(start, first), end_s=min(end, last))


def smooth(recording: Recording, cutoff_hz: float = DEFAULT_CUTOFF_HZ) -> SmoothMotion:
    """Return the recording resampled, filtered and splined (cut-off <= 0: no filter).

    Raises
    ------
    InputError
        When the recording's rate is too coarse for the cut-off.
    """
    t = recording.time_s
    rate = recording_rate_hz(recording)
    filtered = cutoff_hz > 0
    if filtered and rate < RATE_PER_CUTOFF * cutoff_hz:
        raise InputError(
            "cutoff_hz",
            f"the recording's {rate:.1f} Hz is too coarse for a {cutoff_hz:g} Hz cut-off: record at "
            f"{RATE_PER_CUTOFF * cutoff_hz:g} Hz or more, or lower the cut-off",
        )
    return SmoothMotion(
        start_s=float(t[0]),
        end_s=float(t[-1]),
        spline=spline_of(t, recording.angles, cutoff_hz),
        cutoff_hz=cutoff_hz if filtered else None,
        recorded_s=(float(t[0]), float(t[-1])),
    )


def recording_rate_hz(recording: Recording) -> float:
    """Return the recording's mean sampling rate. [Hz]"""
    t = recording.time_s
    return float((len(t) - 1) / (t[-1] - t[0]))


def spline_of(t: FloatArray, angles: FloatArray, cutoff_hz: float, padding: Padding = "odd") -> BSpline:
    """Return the quintic spline of ``angles`` (n, ...) resampled and low-passed along time ``t`` (n,).

    Steps 1-3 of the module's processing; a cut-off <= 0 leaves the angles unfiltered. Extra
    axes (noise draws, joints) are carried through untouched. ``padding`` is what the filter
    assumes beyond the recording's ends (``scipy.signal.filtfilt``'s ``padtype``): "odd", as
    OpenSim's ``Signal::Pad``, that the motion went on at the same pace; "even", that the
    patient stood still there (:func:`still_beyond_the_ends`).
    """
    grid = _grid(float(t[0]), float(t[-1]))
    uniform = make_interp_spline(t, angles, k=3)(grid)
    return make_interp_spline(grid, _low_pass(grid, uniform, cutoff_hz, padding), k=5)


def still_beyond_the_ends(recording: Recording, motion: SmoothMotion) -> SmoothMotion | None:
    """Return ``motion`` filtered as if the patient had stood still before and after the recording.

    Where the patient was at rest at the file's ends, this changes nothing; where the file
    was cut in motion, it changes the accelerations near the cut, and so shows how much
    the moments there are the filter's guess. None for an unfiltered motion, which has no
    padding to assume.
    """
    if motion.cutoff_hz is None:
        return None
    spline = spline_of(recording.time_s, recording.angles, motion.cutoff_hz, padding="even")
    return replace(motion, spline=spline)


def smooth_wrench(wrench: FloorWrench, motion: SmoothMotion) -> BSpline:
    """Return force (x, z) and ankle moment, resampled and filtered as the angles, as a spline.

    Filtered over the whole span the forces share with the recording, as the angles are.
    """
    first, last = motion.recorded_s
    grid = _grid(max(first, float(wrench.time_s[0])), min(last, float(wrench.time_s[-1])))
    raw = np.column_stack([wrench.force_n, wrench.ankle_moment_nm])
    uniform = np.column_stack([np.interp(grid, wrench.time_s, raw[:, c]) for c in range(3)])
    cutoff = motion.cutoff_hz if motion.cutoff_hz is not None else 0.0
    return make_interp_spline(grid, _low_pass(grid, uniform, cutoff), k=3)


def _grid(start_s: float, end_s: float) -> FloatArray:
    """Return the uniform grid at :data:`RATE_HZ` over ``start_s``-``end_s``. [s]"""
    return np.linspace(start_s, end_s, max(round((end_s - start_s) * RATE_HZ) + 1, MIN_SAMPLES))


def _low_pass(
    grid: FloatArray, uniform: FloatArray, cutoff_hz: float, padding: Padding = "odd"
) -> FloatArray:
    """Return ``uniform`` (n, ...) on ``grid`` (n,) low-passed along time; cut-off <= 0: unchanged."""
    if cutoff_hz <= 0:
        return uniform
    fs = (len(grid) - 1) / (grid[-1] - grid[0])
    b, a = butter(FILTER_ORDER, min(cutoff_hz / TWO_PASS_CORRECTION / (fs / 2.0), 0.99))
    return np.asarray(filtfilt(b, a, uniform, axis=0, padtype=padding), dtype=float)
