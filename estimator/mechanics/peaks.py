"""Peaks of sampled signals: the grid's largest magnitude, refined between grid points.

Two questions recur. The peak of one sampled signal: the largest grid magnitude, refined
by the vertex of the parabola through it and its two neighbours (:func:`grid_peaks`). And
the peak of a family of signals a(s) + lambda b(s), one per patient, where every grid
instant is a line in lambda: the instant with the largest magnitude at a given lambda lies
on the upper envelope of those lines or of their negatives, found once per family
(:func:`upper_envelope`) and then looked up for any number of lambdas in O(log n)
(:class:`LineFamilies`). A family's columns may come in blocks, each following a lambda of
its own (the two phases of a rise), so that one look-up serves them all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Final

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IndexArray = NDArray[np.intp]

_AROUND = np.array([-1, 0, 1])


def parabola(y0: FloatArray, y1: FloatArray, y2: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Return (offset, value) of the vertex of the parabola through three equally spaced values.

    ``offset`` is in grid steps from the middle value (clipped to +-1). Where the middle
    value is not a strict interior maximum (no negative curvature) the middle value is
    returned with offset 0.
    """
    half_difference = 0.5 * (y0 - y2)
    curvature = y0 + y2 - (y1 + y1)
    peaked = curvature < 0.0
    offset = np.minimum(np.maximum(half_difference / np.where(peaked, curvature, -np.inf), -1.0), 1.0)
    return offset, y1 - 0.5 * half_difference * offset


def around(index: IndexArray, n: int) -> IndexArray:
    """Return each index with its two neighbours, reflected at the ends of a grid of n. (..., 3)

    Index -1 reads 1 and n reads n - 2: a maximum at an end sees equal neighbours, so
    :func:`parabola` leaves it where it is, which is exact there.
    """
    return np.asarray(_around_table(n)[index])


@lru_cache(maxsize=16)
def _around_table(n: int) -> IndexArray:
    """Return row i: i and its neighbours as :func:`around` reflects them on a grid of n. (n, 3)

    One look-up per call instead of the reflection's arithmetic on every index.
    """
    at = np.arange(n)[:, None] + _AROUND
    last = n - 1
    return np.asarray(last - np.abs(last - np.abs(at)))


def grid_peaks(s: FloatArray, values: FloatArray) -> tuple[FloatArray, FloatArray, IndexArray]:
    """Return (s*, value*, i*): each column's largest magnitude, refined between grid points.

    Parameters
    ----------
    s : ndarray (n,)
        Uniform grid of normalised instants.
    values : ndarray (..., n, k)
        A smooth signal per column sampled on ``s``.

    Returns
    -------
    s_star, value : ndarray (..., k)
        Instant and signed value of the peak: the vertex of the parabola through the largest
        grid magnitude and its two neighbours (the grid point itself at the ends of the grid,
        where a maximum is exact already). On a 1025-point grid this is within 5e-9 of a
        400,001-point grid for the rises tested, far inside docs/design/physics.md's 0.01 %.
    index : ndarray (..., k)
        The grid index of the largest magnitude.
    """
    n, k = values.shape[-2], values.shape[-1]
    rows = np.moveaxis(values, -2, -1).reshape(-1, n)  # one row per signal
    magnitude = np.abs(rows)
    index = np.argmax(magnitude, axis=1)
    y = np.take_along_axis(magnitude, around(index, n), axis=1)
    offset, peak = parabola(y[:, 0], y[:, 1], y[:, 2])
    sign = np.sign(rows[np.arange(len(rows)), index])
    shape = (*values.shape[:-2], k)
    s_star = s[index] + offset * (s[1] - s[0])
    return s_star.reshape(shape), (sign * peak).reshape(shape), index.reshape(shape)


#: Lines within this share of the largest |a| + lambda |b| of the family's envelope are kept as
#: candidates: far above rounding (some 1e-16), so a line a float comparison could rank first
#: is never left out. [-]
LEAD_TOLERANCE: Final = 1e-9
#: Lambdas at which the lines leading somewhere in a range are first sought. [-]
_PROBES: Final = 9
#: A family asked about lambdas spanning more than this ratio gets the envelopes of all its
#: lines, serving every lambda; a narrower range, those of the lines that can lead there. [-]
WIDE_RANGE: Final = 2.0


def line_peaks(a: FloatArray, b: FloatArray, lam: FloatArray) -> tuple[FloatArray, IndexArray]:
    """Return (value*, i*) of the lines a_i + lambda b_i at each ``lam``: :func:`grid_peaks` of their values.

    ``a``, ``b`` are (n,) on a uniform grid of instants, ``lam`` (k,); each (k,). The same
    numbers as ``grid_peaks(s, a[:, None] + b[:, None] * lam)`` (its value and index), bit for
    bit, with only the instants that can lead somewhere over ``lam`` evaluated at every
    lambda (:func:`leading_instants`) and the refinement's neighbours.
    """
    ordered = np.sort(lam)
    probes = ordered[np.unique(np.linspace(0, len(lam) - 1, _PROBES).round().astype(np.intp))]
    rows = leading_instants(a, b, probes)
    # (k, candidates), each a + b lambda; summed in place, since numpy's check before it
    # reuses a temporary this large costs more than the sum.
    values = b[rows] * lam[:, None]
    values += a[rows]
    index = rows[np.argmax(np.abs(values), axis=1)]  # the candidates in order: ties go first
    near = around(index, len(a))
    y = np.abs(a[near] + b[near] * lam[:, None])
    _, peak = parabola(y[:, 0], y[:, 1], y[:, 2])
    return np.asarray(np.sign(a[index] + b[index] * lam) * peak), np.asarray(index)


def leading_instants(a: FloatArray, b: FloatArray, probes: FloatArray) -> IndexArray:
    """Return, in order, the instants whose |a_i + lambda b_i| can be largest in the probes' range.

    ``probes`` (m,) are sorted lambdas, their first and last the range's ends. Each |line|
    is the larger of a line and its negative. H, the upper envelope of the lines leading at
    the probes, lies under the family's envelope E everywhere; a line that leads at some
    lambda reaches E there, so it reaches H. |a_i + lambda b_i| - H is the larger of two
    concave piecewise-linear functions whose kinks are H's, so its largest value over the
    range is at an end or a kink of H: testing those few lambdas is exact. A line short of
    H there by more than :data:`LEAD_TOLERANCE` of the family's scale leads nowhere in the
    range, rounding included.
    """
    lo, hi = float(probes[0]), float(probes[-1])
    # A row per lambda: numpy's loops then run along the instants, not along a few lambdas.
    values = a + b * probes[:, None]
    top = np.argmax(np.abs(values), axis=1)
    sign = np.sign(values[np.arange(len(probes)), top])
    la, lb = sign * a[top], sign * b[top]  # the probes' leading lines, signed to lead
    scale = float(np.abs(a).max() + max(abs(lo), abs(hi)) * np.abs(b).max())
    slack = LEAD_TOLERANCE * scale
    with np.errstate(divide="ignore", invalid="ignore"):
        cross = ((la[:, None] - la[None, :]) / (lb[None, :] - lb[:, None])).ravel()
    cross = cross[(cross > lo) & (cross < hi)]
    # H's kinks: the crossings where both lines are on H (within rounding; more costs nothing).
    on = la + lb * cross[:, None]
    cross = cross[(on >= on.max(axis=1, keepdims=True) - slack).sum(axis=1) >= 2]
    # Once each: probes led by one line give its crossings many times over.
    at = np.unique(np.concatenate([[lo, hi], cross]))
    envelope = (la + lb * at[:, None]).max(axis=1)
    reach = np.abs(a + b * at[:, None])
    return np.flatnonzero((reach >= (envelope - slack)[:, None]).any(axis=0))


def upper_envelope(a: FloatArray, b: FloatArray) -> tuple[IndexArray, FloatArray]:
    """Return the upper envelope of the lines a_i + lambda b_i over lambda >= 0.

    Returns (lines, breaks): line ``lines[k]`` is the largest for lambda between
    ``breaks[k - 1]`` and ``breaks[k]`` (0 before the first break, infinity after the
    last). The convex-hull trick: the line largest at lambda = 0 starts the envelope, the
    steeper lines follow in order of slope, and a line that another pair overtakes before
    it can lead is dropped (Preparata and Shamos 1985, ch. 3). Only lines that no other
    line beats in both intercept and slope can lead anywhere, so the others are set aside
    first. Exact up to rounding: at a break the two lines tie.
    """
    # Highest intercept first; of those the steepest; of identical lines the latest instant.
    by_intercept = np.lexsort((-np.arange(len(a)), -b, -a))
    slopes = b[by_intercept]
    steeper = np.concatenate([[True], slopes[1:] > np.maximum.accumulate(slopes)[:-1]])
    keep: list[int] = []
    # Python floats, the same doubles as numpy's, but each scalar operation far cheaper.
    a_, b_ = a.tolist(), b.tolist()
    # From the line leading at lambda = 0 on, by slope: each steeper than all before it.
    for i in by_intercept[steeper].tolist():
        while len(keep) >= 2:
            i1, i2 = keep[-2], keep[-1]
            # i2 leads only if i overtakes i1 later than i2 does.
            if (a_[i1] - a_[i]) * (b_[i2] - b_[i1]) <= (a_[i1] - a_[i2]) * (b_[i] - b_[i1]):
                keep.pop()
            else:
                break
        keep.append(i)
    lines = np.array(keep, dtype=np.intp)
    breaks = (a[lines[:-1]] - a[lines[1:]]) / (b[lines[1:]] - b[lines[:-1]])
    return lines, breaks


@dataclass(frozen=True)
class _Envelopes:
    """A :class:`LineFamilies`' envelopes: per block, the lines leading between breaks."""

    #: Each block's sorted breaks, of all its envelopes; list of ndarray (m_g,).
    breaks: list[FloatArray]
    #: Where each block's stretches start in the tables below: block g's m_g + 1 stretches
    #: between its breaks follow the block before's; ndarray (blocks,).
    offsets: IndexArray
    #: Per stretch, the grid index of the line leading each envelope of its block: column c's
    #: envelope is 2c, that of its negatives 2c + 1; ndarray (sum of m_g + 1, 2w).
    line: IndexArray
    #: That line's value at lambda = 0 and its slope (last axis), of the signal itself (not
    #: negated): one gather reads both; ndarray (sum of m_g + 1, 2w, 2).
    lines: FloatArray


@dataclass(frozen=True, eq=False)
class LineFamilies:
    """Signals a_k(s) + lambda b_k(s) on one grid of instants, in blocks sharing a lambda; by identity."""

    #: Each signal's value at lambda = 0, per grid instant; ndarray (n, k). [-]
    a: FloatArray
    #: Each signal's slope in lambda, per grid instant; ndarray (n, k). [-]
    b: FloatArray
    #: The k columns are this many equal consecutive blocks, block g following lambda_g (the
    #: phases of a rise, each with its own duration). 1 by default.
    blocks: int = 1

    def __post_init__(self) -> None:
        if self.blocks < 1 or self.a.shape[1] % self.blocks:
            raise ValueError(f"{self.a.shape[1]} columns do not make {self.blocks} equal blocks")

    def _envelopes(self, lam: FloatArray) -> _Envelopes:
        """Each block's 2w upper envelopes (of its w columns' lines, and of their negatives), merged.

        Over the lambdas asked for so far: built again, over the union, when ``lam`` (p,
        blocks) leaves that range, and over every lambda once a block's range is wide.
        """
        if self._built:
            every, low, high, envelopes = self._built[0]
            if every:  # a shared rise's usual state: no range to check
                return envelopes
            lo, hi = lam.min(axis=0), lam.max(axis=0)
            if np.all(low <= lo) and np.all(hi <= high):
                return envelopes
            lo, hi = np.minimum(lo, low), np.maximum(hi, high)
        else:
            lo, hi = lam.min(axis=0), lam.max(axis=0)
        every = bool(np.any(hi > WIDE_RANGE * lo))
        if every:
            lo, hi = np.zeros(self.blocks), np.full(self.blocks, np.inf)
        envelopes = self._build(lo, hi)
        self._built[:] = [(every, lo, hi, envelopes)]
        return envelopes

    @cached_property
    def _built(self) -> list[tuple[bool, FloatArray, FloatArray, _Envelopes]]:
        """The envelopes last built and what they serve: every lambda, or per block a range; or none."""
        return []

    def _build(self, lo: FloatArray, hi: FloatArray) -> _Envelopes:
        """Return the envelopes that serve block g's lambdas from ``lo[g]`` to ``hi[g]`` (0 to inf: all).

        A narrower range is served by the envelopes of the only lines that can lead there
        (:func:`leading_instants`): within it they are the whole family's, break for break.
        """
        width = self.a.shape[1] // self.blocks
        breaks, lines, ab = [], [], []
        for g in range(self.blocks):
            columns = range(g * width, (g + 1) * width)
            envelopes = []
            for c in columns:
                a, b = self.a[:, c], self.b[:, c]
                if math.isinf(hi[g]):
                    rows: IndexArray = np.arange(len(a))
                else:
                    rows = leading_instants(a, b, np.unique(np.linspace(lo[g], hi[g], _PROBES)))
                for sign in (1.0, -1.0):
                    kept, at = upper_envelope(sign * a[rows], sign * b[rows])
                    envelopes.append((rows[kept], at))
            merged = np.unique(np.concatenate([at for _, at in envelopes]))
            lower_ends = np.concatenate([[-np.inf], merged])  # a lambda in each stretch
            line = np.stack(
                [kept[np.searchsorted(at, lower_ends, side="right")] for kept, at in envelopes], axis=1
            )
            column = np.repeat(np.asarray(columns), 2)  # of each envelope
            breaks.append(merged)
            lines.append(line)
            ab.append(self._lines[line, column])
        offsets = np.cumsum([0] + [len(line) for line in lines[:-1]])
        return _Envelopes(breaks, offsets, np.concatenate(lines), np.concatenate(ab))

    @cached_property
    def _lines(self) -> FloatArray:
        """a and b side by side, (n, k, 2): one gather reads a line's value and slope."""
        return np.stack([self.a, self.b], axis=-1)

    @cached_property
    def _columns(self) -> IndexArray:
        """Each column's number, (k, 1), to gather every column at its own instants."""
        return np.arange(self.a.shape[1])[:, None]

    def largest(self, lam: FloatArray) -> IndexArray:
        """Return the grid index of each column's largest |a + lambda b| at its block's ``lam``. (p, k)

        ``lam`` is (p, blocks): one lambda per block and patient.
        """
        env = self._envelopes(lam)
        p = len(lam)
        stretch = np.empty((p, self.blocks), dtype=np.intp)
        for g, at in enumerate(env.breaks):
            stretch[:, g] = np.searchsorted(at, lam[:, g], side="right")
        stretch += env.offsets
        lines = env.lines[stretch]  # (p, blocks, 2w, 2)
        value = (lines[..., 0] + lam[:, :, None] * lines[..., 1]).reshape(p, -1)  # (p, 2k)
        index = env.line[stretch].reshape(p, -1)
        return np.asarray(np.where(value[:, 0::2] >= -value[:, 1::2], index[:, 0::2], index[:, 1::2]))

    def peak(self, lam: FloatArray) -> tuple[IndexArray, FloatArray, FloatArray, FloatArray]:
        """Return, per row of ``lam`` (p, blocks) and column, the peak's index, offset [steps], |value|, sign.

        The vertex of the parabola through the largest grid magnitude and its neighbours;
        each (p, k).
        """
        index = self.largest(lam)
        lines = self._lines[around(index, len(self.a)), self._columns]  # (p, k, 3, 2)
        p, k = index.shape
        # Each block's lambda broadcast over its columns, the columns split by block.
        blocked = (p, self.blocks, k // self.blocks, 3)
        a, b = lines[..., 0].reshape(blocked), lines[..., 1].reshape(blocked)
        y = (a + lam[:, :, None, None] * b).reshape(p, k, 3)
        magnitude = np.abs(y)
        offset, value = parabola(magnitude[..., 0], magnitude[..., 1], magnitude[..., 2])
        return index, offset, value, np.sign(y[..., 1])
