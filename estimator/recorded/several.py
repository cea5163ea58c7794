"""One answer from several rises in a recording: each joint's largest peak over them.

A file of the five-times sit-to-stand holds five rises (:mod:`estimator.recorded.rises`),
each analysed with its own seat-off and phases within the whole filtered file. A device
must carry the hardest of them, so each joint reports, and is rated from, the rise with
its largest peak: the peak, its phases' figures, its RMS, speed and power and its
sensitivities all from that one rise, its instant from the start of the part analysed.
The joints may take their peaks from different rises. The balance is checked over every
rise's phase 2: the centre of pressure's rearmost and foremost over all of them. The
postures, durations and profile shown are those of the rise with the largest knee moment
(:func:`shown`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from estimator.body.anthropometry import Body
from estimator.device import WornBody
from estimator.errors import InputError
from estimator.estimate.cohort import JointSummary
from estimator.estimate.sensitivity import Sensitivity, fixed_motion_sensitivity
from estimator.joints import JOINTS
from estimator.mechanics.balance import Balance, check
from estimator.motion.scenario import Scenario
from estimator.recorded.rises import RiseSpan

if TYPE_CHECKING:
    from estimator.recorded.analysis import RecordedRise


def given_rise(spans: Sequence[RiseSpan], seat_off_time_s: float | None) -> int | None:
    """Return the index of the rise a given seat-off lies in; None when none was given.

    With one rise the seat-off is its own, wherever it lies (the rise's checks refuse it).

    Raises
    ------
    InputError
        Naming ``seat_off_time_s`` when it lies in none of several rises.
    """
    if seat_off_time_s is None:
        return None
    if len(spans) == 1:
        return 0
    for k, span in enumerate(spans):
        if span.start_s <= seat_off_time_s <= span.end_s:
            return k
    found = ", ".join(f"{s.start_s:.2f}-{s.end_s:.2f}" for s in spans)
    raise InputError(
        "seat_off_time_s",
        f"seat-off at {seat_off_time_s:.2f} s lies in none of the {len(spans)} rises found ({found} s, "
        "the file's own time); give one inside a rise, or leave it out to detect each rise's",
    )


def largest(rises: Sequence[RecordedRise]) -> tuple[int, ...]:
    """Return per joint (ankle, knee, hip) the rise with its largest peak, the earliest on a tie."""
    peaks = np.stack([rise.summary.peak_nm[0] for rise in rises])  # (rises, 3)
    return tuple(int(k) for k in np.argmax(peaks, axis=0))


def shown(rises: Sequence[RecordedRise]) -> int:
    """Return the index of the rise whose postures, durations and profile are shown: the largest knee's.

    The knee, since without force plates the ankle's peak is unreliable, and the hip's
    may fall in the seated lean; its extensors are what a rise needs most.
    """
    return largest(rises)[JOINTS.index("knee")]


def joints_over(
    rises: Sequence[RecordedRise], scenarios: Sequence[Scenario], start_s: float
) -> dict[str, JointSummary]:
    """Return each joint's summary from the rise with its largest peak, its instant from ``start_s``.

    ``scenarios`` are the rises' own (their phase durations); ``start_s`` the start of the part
    analysed, on the file's own time. [s]
    """
    out = {}
    for j, (name, k) in enumerate(zip(JOINTS, largest(rises), strict=True)):
        sc = scenarios[k]
        summary = rises[k].summary.joint((sc.phase1_duration_s, sc.phase2_duration_s), 0, j)
        offset = rises[k].motion.start_s - start_s
        out[name] = summary if offset == 0.0 else replace(summary, peak_time_s=summary.peak_time_s + offset)
    return out


def sensitivity_over(
    rises: Sequence[RecordedRise], unit: Body, mass_kg: float, height_m: float, worn: WornBody | None
) -> Sensitivity:
    """Return each joint's sensitivities at the peak it reports: in the rise with its largest."""
    index = largest(rises)
    each = {
        k: fixed_motion_sensitivity(unit, mass_kg, height_m, rises[k].phases, rises[k].summary, worn)
        for k in sorted(set(index))
    }
    if len(each) == 1:
        return each[index[0]]
    rows = [each[k] for k in index]
    return Sensitivity(
        body_mass_nm_per_kg=np.array([s.body_mass_nm_per_kg[j] for j, s in enumerate(rows)]),
        height_nm_per_m=np.array([s.height_nm_per_m[j] for j, s in enumerate(rows)]),
        segment_table=np.stack([s.segment_table[j] for j, s in enumerate(rows)]),
    )


def balance_over(rises: Sequence[RecordedRise], body: Body) -> Balance:
    """Return the balance over every rise's phase 2: the rearmost and foremost centre of pressure."""
    lows = [float(rise.summary.cop_min_m[0]) for rise in rises]
    highs = [float(rise.summary.cop_max_m[0]) for rise in rises]
    pulls = any(bool(rise.summary.floor_pulls[0]) for rise in rises)
    low = min((x for x in lows if not math.isnan(x)), default=math.nan)
    high = max((x for x in highs if not math.isnan(x)), default=math.nan)
    return check(body.foot, low, high, pulls)


def seat_off_words(rises: Sequence[RecordedRise], cut: str) -> str:
    """Return the caution that opens a recorded estimate of several rises: how it was processed."""
    times = ", ".join(f"{rise.seat_off_s:.2f}" for rise in rises)
    given = [k + 1 for k, rise in enumerate(rises) if not rise.seat_off_detected]
    how = "each detected at the onset of knee extension"
    if given:
        how = f"rise {given[0]}'s as given, the others detected at the onset of knee extension"
    k = shown(rises)
    return (
        f"Recorded motion ({cut}); {len(rises)} rises found, seat-off at {times} s (the file's time), "
        f"{how}. The sit-downs between them are left out; each joint reports and is rated from "
        f"its largest peak of any rise, and the postures and profile shown are rise {k + 1}'s, "
        "the largest knee moment."
    )
