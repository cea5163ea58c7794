"""The upper envelope of a phase's lines: the few instants that make up a joint's peak.

A joint's peak over a phase of the closed-form law is ``M g H F_j(lambda)`` with F_j the
upper envelope of one straight line in lambda per instant (the argument is in
:mod:`estimator.estimate.closed_form`). :func:`fit_envelope` keeps the few instants whose
lines make up that envelope over the validity range to within :data:`FIT_TOLERANCE`, chosen
greedily where the envelope is worst, and rounds their coefficients to
:data:`SIGNIFICANT_DIGITS`: the rounded lines are the law used and shown.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import NDArray

from estimator.estimate.device_split import DeviceLines
from estimator.mechanics.dynamics import STANDARD_GRAVITY, FloatArray
from estimator.mechanics.peaks import line_peaks
from estimator.motion.unit_rise import UnitRise

#: Validity envelope the law is fitted over and tested on (issue #2).
HEIGHT_RANGE_M: Final = (1.2, 2.1)
DURATION_RANGE_S: Final = (0.3, 5.0)
#: lambda = H / (g T^2) over the envelope, widened by 5 % at both ends.
LAMBDA_RANGE: Final = (
    HEIGHT_RANGE_M[0] / (STANDARD_GRAVITY * DURATION_RANGE_S[1] ** 2) / 1.05,
    HEIGHT_RANGE_M[1] / (STANDARD_GRAVITY * DURATION_RANGE_S[0] ** 2) * 1.05,
)
#: Largest relative shortfall of the kept lines under the true envelope: half the 0.1 %
#: the law must meet. Halving it roughly doubles the lines (their count grows as
#: 1 / sqrt(tolerance)); 0.05 % keeps at most about a dozen per joint and phase.
FIT_TOLERANCE: Final = 5e-4
SIGNIFICANT_DIGITS: Final = 5
_LAMBDA_GRID: Final = np.geomspace(*LAMBDA_RANGE, 800)


#: Coefficients smaller than this are an exact zero seen through rounding (the balanced
#: rise's ankle has no gravity part: its centre of mass stays over the ankle). [-]
ZERO_COEFFICIENT: Final = 1e-12


def _round(x: float) -> float:
    if abs(x) < ZERO_COEFFICIENT:
        return 0.0
    return round(x, SIGNIFICANT_DIGITS - 1 - math.floor(math.log10(abs(x))))


@dataclass(frozen=True)
class Envelope:
    """Upper envelope of straight lines: F(lambda) = max_k (intercept_k + slope_k lambda)."""

    #: Line intercepts (dimensionless); with a device, the patient's per kg of M.
    intercepts: tuple[float, ...]
    #: Line slopes (dimensionless); with a device, the patient's per kg of M.
    slopes: tuple[float, ...]
    #: Normalised instant s = t / T in the phase that each line is the moment of.
    instants: tuple[float, ...]
    #: With a device, the intercept of each line's device term per kg of the device's moving
    #: mass (:mod:`estimator.estimate.device_split`); empty without one.
    device_intercepts: tuple[float, ...] = ()
    #: With a device, the slope of each line's device term per kg of the device's moving mass
    #: (:mod:`estimator.estimate.device_split`); empty without one.
    device_slopes: tuple[float, ...] = ()

    def text(self, variable: str) -> str:
        """Return the envelope as ``max(a + b*L, ...)`` in ``variable``.

        With a device, each line reads ``M*(a + b*L) + m_d*(c + e*L)``.
        """
        if self.device_intercepts:
            terms = [
                f"M*{_line(a, b, variable)} + m_d*{_line(c, e, variable)}"
                for a, b, c, e in zip(
                    self.intercepts, self.slopes, self.device_intercepts, self.device_slopes, strict=True
                )
            ]
            return f"({terms[0]})" if len(terms) == 1 else f"max({', '.join(terms)})"
        terms = [
            f"{a:.5g} {'-' if b < 0 else '+'} {abs(b):.5g}*{variable}"
            for a, b in zip(self.intercepts, self.slopes, strict=True)
        ]
        return f"({terms[0]})" if len(terms) == 1 else f"max({', '.join(terms)})"


def _line(a: float, b: float, variable: str) -> str:
    return f"({a:.5g} {'-' if b < 0 else '+'} {abs(b):.5g}*{variable})"


def fit_envelope(
    unit: UnitRise,
    phase: int,
    joint: int,
    lam: FloatArray = _LAMBDA_GRID,
    device: DeviceLines | None = None,
) -> Envelope:
    """Return the few lines whose envelope is within FIT_TOLERANCE of F_j over ``lam``.

    ``unit`` holds the patient's proportions through the posture set; ``joint`` indexes
    ankle, knee, hip; ``device`` splits each line into the patient's and a worn device's
    terms (:mod:`estimator.estimate.device_split`), both rounded, the rounded split the law.
    """
    ph = unit.phase(phase)
    a_grid, b_grid = ph.gravity[:, joint], ph.inertial[:, joint]
    # grid_peaks of every instant's line at every lambda, on the few that lead somewhere.
    peak, index = line_peaks(a_grid, b_grid, lam)
    # Each line is the exact moment of the grid instant nearest the peak: never above the
    # dynamics, below them by the parabola's refinement only (5e-9). Signed to be positive.
    sign = np.sign(peak)
    if device is None:
        columns = [sign * a_grid[index], sign * b_grid[index]]
        ratio = 0.0
    else:
        rows, where = np.unique(index, return_inverse=True)  # the few instants the lines are at
        columns = [sign * part[where, joint] for part in device.at(phase, rows)]
        ratio = device.ratio
    idx, rounded = _greedy(np.abs(peak), lam, columns, ratio)
    order = np.argsort(lam[idx])
    intercepts, slopes, *device_terms = (tuple(float(x[i]) for i in order) for x in rounded)
    instants = tuple(float(ph.s[index][idx][i]) for i in order)
    return Envelope(intercepts, slopes, instants, *device_terms)


def _greedy(
    truth: FloatArray, lam: FloatArray, columns: list[FloatArray], ratio: float
) -> tuple[NDArray[np.intp], list[FloatArray]]:
    """Return the lines kept (indices into ``lam``) and their rounded coefficients.

    ``columns`` are, per lambda, the line of the instant nearest its peak: intercepts and
    slopes, then with a device its intercepts and slopes per kg of m_d (``ratio`` = m_d / M).
    Each round adds the line of the lambda where the envelope falls furthest short: the
    envelope so far is the larger of the last one and that line (a maximum, exact in any order).
    """
    chosen: list[int] = []
    kept: list[list[float]] = [[] for _ in columns]  # each chosen line's coefficients, rounded once
    envelope = np.full(len(lam), -np.inf)
    floor = np.maximum(truth, np.finfo(float).tiny)
    worst = 0
    while True:
        chosen.append(worst)
        line = [_round(float(column[worst])) for column in columns]
        for value, values in zip(line, kept, strict=True):
            values.append(value)
        envelope = np.maximum(envelope, _lines([np.array([value]) for value in line], ratio, lam)[:, 0])
        # A joint the motion never loads (truth 0) is matched exactly by a zero line.
        shortfall = np.abs(truth - envelope) / floor
        worst = int(np.argmax(shortfall))
        if shortfall[worst] <= FIT_TOLERANCE or worst in chosen:
            return np.array(chosen), [np.array(values) for values in kept]


def _lines(rounded: list[FloatArray], ratio: float, lam: FloatArray) -> FloatArray:
    """Return each rounded line's value at each ``lam``, the device's term added if given. (lambdas, k)"""
    if len(rounded) == 2:
        intercepts, slopes = rounded
        return np.asarray(intercepts + slopes * lam[:, None])
    intercepts, slopes, device_intercepts, device_slopes = rounded
    lines_a = intercepts + ratio * device_intercepts
    lines_b = slopes + ratio * device_slopes
    return np.asarray(lines_a + lines_b * lam[:, None])
