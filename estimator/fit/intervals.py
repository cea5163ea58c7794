"""Exact inversions of the fit: intervals of assist and of pace, onsets, and the root on a refined peak.

Each instant of a rise gives a load that is affine in the assist and linear in lambda =
H / (g T^2) (:mod:`estimator.fit.loads`), so "within the limit at every instant" is an
intersection of intervals, found exactly here; the cycle RMS is a quadratic in the assist, and
so is each instant's torque-speed condition in 1 / T (:func:`quadratic_onset`).
The peak the estimate reports is refined between grid instants, the vertex of a parabola
(:func:`estimator.mechanics.peaks.parabola`): :func:`vertex_root` solves for it in closed
form while the peak stays at one instant, and :func:`refine_root` brackets it otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Final

import numpy as np

from estimator.mechanics.dynamics import FloatArray
from estimator.mechanics.peaks import around

#: Relative tolerance of the refined peak torque on the capacity at the torque-limited pace. [-]
PEAK_TOLERANCE: Final = 1e-12


def affine_interval(x: FloatArray, r: FloatArray, limit: FloatArray) -> tuple[float, float]:
    """Return the A with |A x_i - r_i| <= limit_i at every i, as (lo, hi); lo > hi when none.

    Each instant bounds A on both sides where x_i != 0; where x_i = 0 it passes or fails
    whatever A is.
    """
    moving = x != 0.0
    if np.any(~moving & (np.abs(r) > limit)):
        return math.inf, -math.inf
    xs, rs, ls = x[moving], r[moving], limit[moving]
    ends = np.stack([(rs - ls) / xs, (rs + ls) / xs])
    lo = float(ends.min(axis=0).max()) if len(xs) else -math.inf
    hi = float(ends.max(axis=0).min()) if len(xs) else math.inf
    return lo, hi


def quadratic_interval(a2: float, a1: float, a0: float) -> tuple[float, float] | None:
    """Return the A with a2 A^2 - 2 a1 A + a0 <= 0 (a2 >= 0), or None if there is none."""
    if a2 <= 0.0:
        return (-math.inf, math.inf) if a0 <= 0.0 else None
    disc = a1 * a1 - a2 * a0
    if disc < 0.0:
        return None
    root = math.sqrt(disc)
    return (a1 - root) / a2, (a1 + root) / a2


def line_interval(alpha: FloatArray, beta: FloatArray, cap: float) -> tuple[float, float] | None:
    """Return the lambda >= 0 with |alpha_i + lambda beta_i| <= cap at every i, or None if none.

    Per instant two conditions, (cap - alpha) - lambda beta >= 0 and (cap + alpha) + lambda
    beta >= 0, each true on a half-line of lambda or everywhere or nowhere: the intersection
    is exact.
    """
    c = np.concatenate([cap - alpha, cap + alpha])  # each condition's value at lambda = 0
    d = np.concatenate([-beta, beta])  # and its slope
    if np.any((d <= 0.0) & (c < 0.0)):
        return None  # false at lambda = 0 and no better later
    with np.errstate(divide="ignore", invalid="ignore"):
        root = -c / d
    hi = float(np.min(np.where(d < 0.0, root, np.inf)))
    lo = max(float(np.max(np.where((d > 0.0) & (c < 0.0), root, -np.inf))), 0.0)
    return (lo, hi) if lo <= hi else None


def quadratic_onset(qa: FloatArray, qb: FloatArray, qc: FloatArray, lo: float, hi: float) -> float:
    """Return the least u in [lo, hi] past which some qa_i u^2 + qb_i u + qc_i > 0; inf if none there.

    Each row is positive on an open set of u: everywhere, outside its roots (qa > 0), between
    them (qa < 0) or on a half-line (qa = 0). Its infimum from lo on is lo where the row is
    positive there already, else the larger root (qa > 0), the smaller one if lo lies below
    it (qa < 0), or -qc / qb (qa = 0 < qb): exact, as :func:`line_interval` is for lines.
    """
    positive = (qa * lo + qb) * lo + qc > 0.0
    disc = qb * qb - 4.0 * qa * qc
    with np.errstate(divide="ignore", invalid="ignore"):
        # The root of the larger magnitude first, the other from the product: no cancellation.
        big = -0.5 * (qb + np.copysign(np.sqrt(disc), qb))
        first, second = big / qa, qc / big
        line = -qc / qb
    small, large = np.fmin(first, second), np.fmax(first, second)
    onset = np.where((qa > 0.0) & (disc >= 0.0), large, np.inf)
    onset = np.where((qa < 0.0) & (disc > 0.0) & (lo <= small), small, onset)
    onset = np.where((qa == 0.0) & (qb > 0.0), line, onset)
    least = float(np.where(positive, lo, onset).min(initial=np.inf))
    return least if least <= hi else math.inf


def vertex_root(alpha: FloatArray, beta: FloatArray, cap: float, start: float) -> float | None:
    """Return the lambda at or below ``start`` where the refined peak of |alpha + lambda beta| is ``cap``.

    The refined peak is the vertex of the parabola through the largest grid magnitude and
    its neighbours (:func:`estimator.mechanics.peaks.parabola`): with y_k = alpha_k +
    lambda beta_k at those three instants, v = y_1 - (y_0 - y_2)^2 / (8 (y_0 + y_2 - 2 y_1)).
    While the peak stays at the same instant, v = cap is a quadratic in lambda, solved here
    at ``start``'s instant; None when it has no root there. The caller checks the root.
    """
    y = alpha + start * beta
    i = int(np.argmax(np.abs(y)))
    sign = 1.0 if y[i] >= 0.0 else -1.0
    three = around(np.array([i]), len(y))[0]
    a0, a1, a2 = (sign * alpha[three]).tolist()
    b0, b1, b2 = (sign * beta[three]).tolist()
    c0, c1 = a0 + a2 - 2.0 * a1, b0 + b2 - 2.0 * b1  # the curvature, 8 c (y1 - cap) = d^2
    d0, d1 = a0 - a2, b0 - b2
    e0, e1 = a1 - cap, b1
    qa, qb, qc = 8.0 * c1 * e1 - d1 * d1, 8.0 * (c0 * e1 + c1 * e0) - 2.0 * d0 * d1, 8.0 * c0 * e0 - d0 * d0
    if qa == 0.0:
        roots = [-qc / qb] if qb != 0.0 else []
    else:
        disc = qb * qb - 4.0 * qa * qc
        if disc < 0.0:
            return None
        # The root of the larger magnitude first, the other from the product: no cancellation.
        big = -0.5 * (qb + math.copysign(math.sqrt(disc), qb))
        roots = [big / qa] + ([qc / big] if big != 0.0 else [])
    below = [r for r in roots if 0.0 < r <= start * (1.0 + 1e-9)]
    return max(below) if below else None


def refine_root(excess: Callable[[FloatArray], FloatArray], start: float) -> float | None:
    """Return the lambda just below ``start`` where ``excess`` (rising through 0) is 0, on its passing side.

    ``excess(start) >= 0``: the grid's bound, which the refined peak meets a little early.
    A bracket is found below it, then closed by the Illinois variant of regula falsi until
    the passing end is within :data:`PEAK_TOLERANCE` of 0. None when no bracket is found
    down to a billionth of ``start`` (the refined peak failing where the grid's passes).
    """

    def at(lam: float) -> float:
        return float(excess(np.array([lam]))[0])

    hi, f_hi = start, at(start)
    if f_hi <= 0.0:
        return start
    for step in (1e-6, 1e-4, 1e-2, 1e-1, 5e-1, 1.0 - 1e-9):
        lo = start * (1.0 - step)
        f_lo = at(lo)
        if f_lo <= 0.0:
            break
    else:
        return None
    # Illinois: when one end is kept twice, its partner's value is halved (for the step only).
    w_lo, w_hi, kept = f_lo, f_hi, 0
    for _ in range(100):
        if -f_lo <= PEAK_TOLERANCE or hi - lo <= 1e-15 * hi:
            break
        mid = hi - w_hi * (hi - lo) / (w_hi - w_lo)
        f_mid = at(mid)
        if f_mid > 0.0:
            hi, f_hi, w_hi = mid, f_mid, f_mid
            w_lo = w_lo / 2.0 if kept == -1 else w_lo
            kept = -1
        else:
            lo, f_lo, w_lo = mid, f_mid, f_mid
            w_hi = w_hi / 2.0 if kept == 1 else w_hi
            kept = 1
    return lo
