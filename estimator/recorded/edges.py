"""A recording cut in motion: how much its peaks are the filter's guess beyond the file's ends.

A zero-lag filter extends the angles beyond a file's ends. Where the patient was at rest
there, any extension gives the same accelerations; where the file was cut in motion, they
are a guess. :func:`cut_in_motion` refilters the angles as if the patient had stood still
beyond the ends (:func:`estimator.recorded.smoothing.still_beyond_the_ends`) and names the
ends whose guess moves a peak.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Final

import numpy as np
from scipy.interpolate import BSpline

from estimator.joints import JOINTS, LOADED
from estimator.mechanics.dynamics import joint_moments
from estimator.mechanics.forces import plated_moments
from estimator.motion.scenario import Phase, Scenario
from estimator.recorded.recording import Recording
from estimator.recorded.smoothing import SmoothMotion, still_beyond_the_ends

#: A knee or hip peak that moves by more than this fraction when the filter assumes the
#: patient stood still beyond the file's ends, instead of going on at the same pace, is the
#: filter's guess: the file was cut in motion. Measured (odd against even padding): synthetic
#: rises from rest to rest move them by at most 0.08 % (10 seeds of 0.1 and 0.3 deg noise),
#: the lab squat analysed within the whole file by under 0.1 %; a rise cut in its middle by
#: 18-167 %, a squat cut at its bottom by 12-16 %.
EDGE_SENSITIVITY: Final = 0.05
#: The joints checked. Not the ankle: without plates its peak is unreliable and moves with the
#: angles' noise alone (by up to 45 % at 0.1 deg on the balanced rise), with plates it does
#: not depend on the angles at all.
CUT_CHECKED: Final = ("knee", "hip")


def cut_in_motion(
    phases: Sequence[Phase],
    motion: SmoothMotion,
    scenario: Scenario,
    recording: Recording,
    wrench: BSpline | None = None,
) -> dict[str, dict[str, float]]:
    """Return the ends of the file cut in motion ("start", "end"): the joints whose peak they move.

    ``phases`` are every rise's phases, ``motion`` the processed recording. Each checked
    joint's (:data:`CUT_CHECKED`) peak over its loaded phases (of every rise) is recomputed with
    the angles filtered as if the patient had stood still beyond the file's ends
    (:func:`still_beyond_the_ends`); a relative change above :data:`EDGE_SENSITIVITY` is put
    down to the end nearer the instant where the moment changed most. Empty for an unfiltered
    motion.
    """
    still = still_beyond_the_ends(recording, motion)
    if still is None:
        return {}
    chain, g = scenario.chain, scenario.gravity
    middle = sum(motion.recorded_s) / 2.0
    reported, other, change = np.zeros(3), np.zeros(3), np.zeros(3)
    changed_at = np.zeros(3)
    for phase in phases:
        if phase.time_s[-1] == phase.time_s[0]:
            continue
        m = still.at(phase.time_s)
        moment = joint_moments(chain, m.q, m.qd, m.qdd, g)
        if phase.number == 2 and wrench is not None:
            moment, _, _ = plated_moments(chain, m.q, m.qd, m.qdd, g, moment, wrench(phase.time_s))
        loaded = np.array(LOADED[phase.number])
        reported = np.maximum(reported, np.where(loaded, np.max(np.abs(phase.moment), axis=0), 0.0))
        other = np.maximum(other, np.where(loaded, np.max(np.abs(moment), axis=0), 0.0))
        difference = np.where(loaded, np.abs(moment - phase.moment), 0.0)
        larger = np.max(difference, axis=0) > change
        change = np.where(larger, np.max(difference, axis=0), change)
        changed_at = np.where(larger, phase.time_s[np.argmax(difference, axis=0)], changed_at)
    found: dict[str, dict[str, float]] = {}
    for j, name in enumerate(JOINTS):
        relative = abs(other[j] / reported[j] - 1.0) if reported[j] > 0 else 0.0
        if name in CUT_CHECKED and relative > EDGE_SENSITIVITY:
            found.setdefault("start" if changed_at[j] < middle else "end", {})[name] = float(relative)
    return found


def cut_caution(end: str, joints: dict[str, float], motion: SmoothMotion) -> str:
    """Return the caution for an end of the file cut in motion."""
    first, last = motion.recorded_s
    at, side, field = (first, "before", "start_time_s") if end == "start" else (last, "after", "end_time_s")
    by = ", ".join(f"{name} {100 * change:.0f} %" for name, change in joints.items())
    return (
        f"The file {end}s in motion (at {at:.2f} s): had the patient stood still {side} it, the "
        f"peaks would differ by {by}; a filter can only guess what a file does not hold. Record "
        f"half a second more {side} the rise and give {field} for the part to analyse."
    )
