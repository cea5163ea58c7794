"""The rises in a recording: several in one file (the five-times sit-to-stand), the sit-downs left out.

The knee tells sitting from standing: seated it is flexed some 90-105 deg, standing nearly
straight. Over the part analysed, on the filtered motion sampled at
:data:`estimator.recorded.smoothing.RATE_HZ`:

1. the file's own range of knee flexion, from its :data:`RANGE_PERCENTILE`-th to its
   ``100 - RANGE_PERCENTILE``-th percentile (a spike in an unfiltered file moves neither);
2. each instant seated when the knee lies in the top third of that range
   (:data:`SEATED_FRACTION`), standing in the bottom third (:data:`STANDING_FRACTION`),
   neither between; a spell of either lasting under :data:`MIN_SPELL_S` is ignored;
3. a rise is a seated spell followed by a standing one, a sit-down the reverse. Each
   boundary is an onset rule like seat-off's, on the sit-down's knee flexion: a rise ends
   where the sit-down after it starts, the last instant before its fastest knee flexion at
   which flexion ran below :data:`SEAT_OFF_FRACTION` of that peak, and the next rise starts
   where the sit-down ends, the first such instant after it. The first rise starts at the
   part's start, the last ends at its end, unless a sit-down lies beyond them. A rise that
   barely touches the seat starts :data:`LEAST_LEAN_S` before its seat-off at the latest,
   so that it keeps a phase 1. A rise shorter than
   :data:`estimator.recorded.recording.MIN_DURATION_S` is none.

A part with no seated spell followed by a standing one, or whose knee moves less than
:data:`MIN_RANGE_DEG`, is one rise, all of it, as is every part without a chair: the part
is then analysed as it always was. So is a part holding one rise from rest to rest.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise
from typing import Final

import numpy as np
from numpy.typing import NDArray

from estimator.mechanics.dynamics import FloatArray
from estimator.recorded.recording import MIN_DURATION_S
from estimator.recorded.smoothing import RATE_HZ, SmoothMotion

#: Seat-off is the last instant before the fastest knee extension at which extension ran
#: below this fraction of that peak; standing the first after it, and the sit-downs'
#: ends the same on their knee flexion.
SEAT_OFF_FRACTION: Final = 0.05
#: The least trunk lean and the least rise a seat-off leaves inside its rise. [s]
SEAT_OFF_MARGIN_S: Final = 0.05
#: A rise that barely touches the seat starts this long before its seat-off at the latest:
#: twice the least lean a seat-off must leave, so that its phase 1 is never refused. [s]
LEAST_LEAN_S: Final = 2.0 * SEAT_OFF_MARGIN_S
#: The knee's range is taken between these percentiles of its flexion over the part. [%]
RANGE_PERCENTILE: Final = 1.0
#: Seated: knee flexion at or above the file's least plus this fraction of its range. On the
#: model's rise (seated knee 105 deg, :data:`estimator.motion.posture.DEFAULT_SEATED_KNEE_DEG`;
#: standing 0) that is 70 deg: a raised seat still counts as seated, the last third of a
#: rise does not. Relative to the file's own range, so that neither its seat nor an offset
#: of its angles matters.
SEATED_FRACTION: Final = 2.0 / 3.0
#: Standing: knee flexion at or below the file's least plus this fraction of its range (35
#: deg on the model's rise): a patient who stands with the knees somewhat bent still
#: stands, and the band between, a third of the range wide, keeps the angles' noise (under
#: a degree) from switching one to the other.
STANDING_FRACTION: Final = 1.0 / 3.0
#: A seated or standing spell shorter than this is ignored: under half a period of the
#: default 4 Hz cut-off, it is no posture held but a spike or a knee passing the threshold
#: and back. [s]
MIN_SPELL_S: Final = 0.1
#: A knee moving less than this over the part shows no sitting and standing apart: the part
#: is one rise. Seated and standing knees differ by 70 deg or more (105 deg on the model's
#: rise). [deg]
MIN_RANGE_DEG: Final = 30.0


@dataclass(frozen=True)
class RiseSpan:
    """One rise's part of the recording, on the file's own time. [s]"""

    start_s: float
    end_s: float


def detect_seat_off(motion: SmoothMotion) -> float:
    """Return the onset of knee extension: seat-off by the three-link model's phases. [s]"""
    t = np.linspace(motion.start_s, motion.end_s, 4001)
    extension = -motion.at(t).qd[:, 1]
    peak = int(np.argmax(extension))
    slow = np.flatnonzero(extension[: peak + 1] < SEAT_OFF_FRACTION * extension[peak])
    return float(t[slow[-1]]) if slow.size else float(t[0])


def standing_time(motion: SmoothMotion, seat_off_s: float) -> float:
    """Return when the rise from ``seat_off_s`` reaches standing: the end of knee extension. [s]

    The first instant after the fastest knee extension at which extension ran below
    :data:`SEAT_OFF_FRACTION` of that peak; the rise's end if it never does.
    """
    if not seat_off_s < motion.end_s:
        return motion.end_s
    t: FloatArray = np.linspace(seat_off_s, motion.end_s, 4001)
    extension = -motion.at(t).qd[:, 1]
    peak = int(np.argmax(extension))
    slow = np.flatnonzero(extension[peak:] < SEAT_OFF_FRACTION * extension[peak])
    return float(t[peak + slow[0]]) if slow.size else motion.end_s


def find_rises(motion: SmoothMotion) -> tuple[RiseSpan, ...]:
    """Return the rises in ``motion``'s part analysed, earliest first (module notes).

    One rise, the whole part, when the part shows no sitting followed by standing.
    """
    whole = (RiseSpan(motion.start_s, motion.end_s),)
    n = max(round((motion.end_s - motion.start_s) * RATE_HZ) + 1, 2)
    t = np.linspace(motion.start_s, motion.end_s, n)
    samples = motion.at(t)
    knee = np.degrees(samples.q[:, 1])
    low, high = np.percentile(knee, [RANGE_PERCENTILE, 100.0 - RANGE_PERCENTILE])
    if not high - low >= MIN_RANGE_DEG:
        return whole
    label = np.where(knee >= low + SEATED_FRACTION * (high - low), 1, 0)
    label = np.where(knee <= low + STANDING_FRACTION * (high - low), -1, label)
    spells = _spells(label, max(round(MIN_SPELL_S * RATE_HZ), 1))
    flexion = samples.qd[:, 1]
    # Each sit-down, standing spell to seated one: (last still instant before, first after).
    sit_downs = {
        i: _sit_down(t, flexion, spells[i][1], spells[i + 1][2])
        for i in range(len(spells) - 1)
        if (spells[i][0], spells[i + 1][0]) == (-1, 1)
    }
    rises = []
    for i in range(len(spells) - 1):
        if (spells[i][0], spells[i + 1][0]) != (1, -1):
            continue
        start = sit_downs[i - 1][1] if i - 1 in sit_downs else motion.start_s
        end = sit_downs[i + 1][0] if i + 1 in sit_downs else motion.end_s
        seat_off = detect_seat_off(_part(motion, start, end))
        start = min(start, max(seat_off - LEAST_LEAN_S, motion.start_s))
        if end - start >= MIN_DURATION_S:
            rises.append(RiseSpan(start, end))
    return tuple(rises) or whole


def _part(motion: SmoothMotion, start_s: float, end_s: float) -> SmoothMotion:
    """Return ``motion`` over ``start_s``-``end_s`` alone, still filtered over the whole file."""
    return SmoothMotion(start_s, end_s, motion.spline, motion.cutoff_hz, motion.recorded_s)


def _sit_down(t: FloatArray, flexion: FloatArray, first: int, last: int) -> tuple[float, float]:
    """Return a sit-down's start and end [s]: around its fastest ``flexion`` in samples ``first``-``last``.

    The last instant before and the first after the fastest flexion at which flexion ran
    below :data:`SEAT_OFF_FRACTION` of that peak; the search's ends where it never does.
    """
    peak = first + int(np.argmax(flexion[first:last]))
    slow = flexion < SEAT_OFF_FRACTION * flexion[peak]
    before = np.flatnonzero(slow[first : peak + 1])
    after = np.flatnonzero(slow[peak:last])
    start = t[first + before[-1]] if before.size else t[first]
    end = t[peak + after[0]] if after.size else t[last - 1]
    return float(start), float(end)


def _spells(label: NDArray[np.int_], least: int) -> list[tuple[int, int, int]]:
    """Return the seated (1) and standing (-1) spells of ``label`` as (kind, first, last + 1).

    Runs shorter than ``least`` samples and the instants between the bands (0) are dropped,
    and neighbours of one kind merged.
    """
    change = np.flatnonzero(np.diff(label)) + 1
    edges = np.concatenate([[0], change, [len(label)]])
    spells: list[tuple[int, int, int]] = []
    for a, b in pairwise(edges.tolist()):
        kind = int(label[a])
        if kind == 0 or b - a < least:
            continue
        if spells and spells[-1][0] == kind:
            spells[-1] = (kind, spells[-1][1], b)
        else:
            spells.append((kind, a, b))
    return spells
