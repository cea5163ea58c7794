"""Centre of pressure under the feet during the rise, and whether it stays on the feet.

With the foot fixed to the floor and massless but for a worn device's feet parts (total
mass m_f, every leg's, at mass-weighted x_f ahead of the ankle), moment balance of the feet
about the ankle gives the centre of pressure relative to the ankle (x forward,
docs/design/physics.md; docs/design/device.md, "Feet parts and balance"):

    x_cop = (M_pf - h_a F_x + m_f g x_f) / (F_z + m_f g),

with M_pf the plantarflexor moment, F the floor's force on the three links and h_a the
ankle height (Winter 2009, sec. 5.2, for the same force-plate relation at m_f = 0). Only
phase 2 has the whole weight on the feet; in phase 1 the seat carries part of it.

The fastest balanced rise (docs/design/physics.md, Balance). On a modelled rise, at every instant of
phase 2, x_cop R_z / (M g) = H (c + L d) and R_z / (M g) = m + L e, with L = H / (g T2^2)
and m the mass the floor carries at rest per kg of M, links and feet parts
(:attr:`estimator.motion.unit_rise.UnitRise.cop_lines`; the feet parts' terms are
constants, in c and m). So "the floor pushes and the CoP lies between heel and toe" is,
per instant, three conditions alpha + L beta >= 0, each linear in L:

    c + L d - (heel / H)(m + L e) >= 0,   (toe / H)(m + L e) - c - L d >= 0,   m + L e >= 0.

Their intersection over all instants is an interval of L, found exactly per instant
(:func:`balanced_lambdas`); its ends are the fastest (and, rarely, the slowest) balanced
phase-2 durations T2 = sqrt(H / (g L)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from estimator.body.anthropometry import Foot
from estimator.mechanics.dynamics import STANDARD_GRAVITY
from estimator.mechanics.peaks import around, parabola

FloatArray = NDArray[np.float64]


def centre_of_pressure(
    plantarflexor_nm: FloatArray,
    floor_n: FloatArray,
    ankle_height_m: float | FloatArray,
    feet_mass_kg: float = 0.0,
    feet_com_x_m: float = 0.0,
    gravity: float = STANDARD_GRAVITY,
) -> FloatArray:
    """Return x_cop relative to the ankle, NaN where the floor does not push. [m], (..., n)

    Parameters
    ----------
    plantarflexor_nm : ndarray (..., n)
        Ankle moment, plantarflexor positive. [N*m]
    floor_n : ndarray (..., n, 2)
        Floor force on the links (F_x, F_z). [N]
    ankle_height_m : float or ndarray broadcastable to (..., n)
        Ankle joint centre over the floor. [m]
    feet_mass_kg, feet_com_x_m : float
        A device's feet parts, every leg's, and their centre ahead of the ankle
        (:class:`~estimator.body.anthropometry.Foot`); 0 for none. [kg], [m]
    gravity : float
        [m/s^2]
    """
    fx = floor_n[..., 0]
    fz = floor_n[..., 1] + feet_mass_kg * gravity
    pushing = fz > 0.0
    safe = np.where(pushing, fz, 1.0)
    moment = plantarflexor_nm - ankle_height_m * fx + feet_mass_kg * gravity * feet_com_x_m
    return np.asarray(np.where(pushing, moment / safe, np.nan))


def foot_centre_of_pressure(
    plantarflexor_nm: FloatArray, floor_n: FloatArray, foot: Foot, gravity: float = STANDARD_GRAVITY
) -> FloatArray:
    """Return :func:`centre_of_pressure` on ``foot``, its ankle height and feet parts. [m]"""
    return centre_of_pressure(
        plantarflexor_nm, floor_n, foot.ankle_height_m, foot.device_mass_kg, foot.device_com_x_m, gravity
    )


@dataclass(frozen=True)
class Balance:
    """The centre of pressure of phase 2 against the base of support."""

    #: Its rear extreme (NaN if the floor must pull everywhere). [m]
    cop_min_m: float
    #: Its front extreme (NaN if the floor must pull everywhere). [m]
    cop_max_m: float
    #: Base of support relative to the ankle: its heel end. [m]
    heel_m: float
    #: Base of support relative to the ankle: its toe end. [m]
    toe_m: float
    #: True when the floor pushes throughout and the CoP stays between heel and toe.
    within_support: bool
    #: True when the motion needs the floor to pull the feet down at some instant.
    floor_pulls: bool
    #: The shortest phase 2 of this motion and patient that keeps the CoP on the feet; None when
    #: no duration does, or for a recorded rise. [s]
    fastest_balanced_phase2_duration_s: float | None = None
    #: The longest such phase 2, when slower rises leave the feet too (rare: a base of support
    #: that excludes the still postures' centre of mass never admits any); None when every
    #: slower rise is balanced. [s]
    slowest_balanced_phase2_duration_s: float | None = None


def check(
    foot: Foot,
    cop_min_m: float,
    cop_max_m: float,
    floor_pulls: bool,
    fastest_s: float | None = None,
    slowest_s: float | None = None,
) -> Balance:
    """Return the support verdict for a phase-2 centre of pressure's extremes.

    NaN extremes mean the floor pulls throughout. ``fastest_s`` and ``slowest_s`` are the
    balanced durations of :func:`balanced_durations`, where known.
    """
    return Balance(
        cop_min_m=cop_min_m,
        cop_max_m=cop_max_m,
        heel_m=foot.heel_m,
        toe_m=foot.toe_m,
        within_support=(not floor_pulls) and foot.heel_m <= cop_min_m and cop_max_m <= foot.toe_m,
        floor_pulls=floor_pulls,
        fastest_balanced_phase2_duration_s=fastest_s,
        slowest_balanced_phase2_duration_s=slowest_s,
    )


def cop_on_lines(
    lines: tuple[FloatArray, FloatArray, FloatArray], floor_mass: float, height_m: FloatArray, lam: FloatArray
) -> FloatArray:
    """Return the centre of pressure relative to the ankle from its lines, NaN where the floor pulls.

    Parameters
    ----------
    lines : tuple of ndarray (n,) or (u, n)
        c, d, e with x_cop / H = (c + L d) / (floor_mass + L e) (module notes), at the
        instants wanted (the same for every patient, or a row each).
    floor_mass : float
        The mass the floor carries at rest per kg of body mass: the three links and a
        device's feet parts. [-]
    height_m, lam : ndarray (u,)
        Each patient's height H [m] and L = H / (g T2^2) [-].

    Returns
    -------
    ndarray (u, n)
        x_cop at each of the lines' instants. [m]
    """
    c, d, e = lines
    lam_ = lam[:, None]
    push = lam_ * e + floor_mass  # R_z / (M g)
    pushing = push > 0.0
    x = (lam_ * d + c) * height_m[:, None]
    return np.divide(x, push, out=np.full_like(x, np.nan), where=pushing)


@dataclass(frozen=True, eq=False)
class CopSearch:
    """A phase-2 centre of pressure's lines, arranged once for :meth:`extremes`; by identity."""

    #: c, d, e with x_cop / H = (c + L d) / (floor_mass + L e) (:func:`cop_on_lines`); tuple of
    #: ndarray (n,).
    lines: tuple[FloatArray, FloatArray, FloatArray]
    #: The mass the floor carries at rest per kg of body mass. [-]
    floor_mass: float
    #: The coarse search reads every ``stride``-th instant.
    stride: int

    @cached_property
    def _coarse(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The lines at every ``stride``-th instant."""
        c, d, e = (np.ascontiguousarray(x[:: self.stride]) for x in self.lines)
        return c, d, e

    @cached_property
    def _stacked(self) -> FloatArray:
        """c, d, e as the rows of one array (3, n): one gather reads a window of all three."""
        return np.stack(self.lines)

    @cached_property
    def _windows(self) -> NDArray[np.intp]:
        """Per coarse instant, the instants within ``stride`` of it, inside the grid. (k, 2 stride + 1)"""
        s, n = self.stride, len(self.lines[0])
        centre = np.minimum(np.maximum(np.arange(len(self._coarse[0])) * s, s), n - 1 - s)
        return np.asarray(centre[:, None] + np.arange(-s, s + 1))

    @cached_property
    def _lowest_e(self) -> float:
        """The smallest e: the floor pulls somewhere exactly when floor_mass + L min(e) <= 0."""
        return float(np.min(self.lines[2]))

    def extremes(
        self, height_m: FloatArray, lam: FloatArray
    ) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
        """Return each patient's lowest and highest centre of pressure [m], and whether the floor pulls.

        The extremes of a smooth track: searched on every ``stride``-th instant, then on
        every instant within ``stride`` of the best of those, and refined there by the
        parabola through the three instants around it where the floor pushes at all three
        (:func:`cop_on_lines` for the arguments; ``height_m``, ``lam`` (u,)). Both extremes
        of every patient are searched together, as arrays.
        """
        fm = self.floor_mass
        coarse = cop_on_lines(self._coarse, fm, height_m, lam)  # (u, k)
        # Both searches at once, the lowest as the highest of -x: rows (2, u), lowest first.
        sign = _SIGNS[:, None, None]
        best = np.argmax(np.fmax(sign * coarse, -np.inf), axis=2)  # NaN (the floor pulls) last
        c, d, e = self._stacked[:, self._windows[best]]  # each (2, u, 2 stride + 1)
        fine = sign * cop_on_lines((c, d, e), fm, height_m, lam)
        extremes = _SIGNS[:, None] * _refined_max(fine.reshape(-1, fine.shape[-1])).reshape(best.shape)
        return extremes[0], extremes[1], np.asarray(fm + lam * self._lowest_e <= 0.0)


#: The lowest and the highest value searched as the highest of -x and of x.
_SIGNS = np.array([-1.0, 1.0])


def _refined_max(y: FloatArray) -> FloatArray:
    """Return each row's largest finite value, refined between grid points where its neighbours are finite."""
    index = np.argmax(np.fmax(y, -np.inf), axis=1)  # NaN as the lowest
    triple = y[np.arange(len(y))[:, None], around(index, y.shape[1])]
    _, vertex = parabola(triple[:, 0], triple[:, 1], triple[:, 2])
    return np.asarray(np.where(np.isfinite(vertex), vertex, triple[:, 1]))


def balanced_lambdas(alpha: FloatArray, beta: FloatArray) -> tuple[float, float] | None:
    """Return the interval of L >= 0 where alpha + L beta >= 0 for every row, or None if empty.

    Parameters
    ----------
    alpha, beta : ndarray (k, n)
        Per condition and grid instant, the condition's value at L = 0 and its slope in L
        (module notes). [-]

    Returns
    -------
    (low, high) : tuple of float
        ``high`` is inf when no condition bounds L from above. Each bound is the grid's
        tightest instant, refined by the parabola through it and its two neighbours where
        they bound L on the same side (as the CoP's own extremes are refined).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        root = -alpha / beta  # where each condition changes sign
    falling = beta < 0.0
    rising = beta > 0.0
    if np.any(~falling & ~rising & (alpha < 0.0)):
        return None  # a condition false at every L (an instant at rest outside the feet)
    if np.any(falling & (alpha < 0.0)):
        return None  # false already at L = 0 and worse as L grows
    high = _tightest(np.where(falling, root, np.inf), upper=True)
    low = max(_tightest(np.where(rising & (alpha < 0.0), root, -np.inf), upper=False), 0.0)
    return (low, high) if low <= high else None


def _tightest(bound: FloatArray, upper: bool) -> float:
    """Return the smallest (``upper``) or largest finite bound, refined between instants."""
    sign = -1.0 if upper else 1.0  # look for the largest of sign * bound
    y = sign * bound
    finite = np.isfinite(y)
    if not finite.any():
        return float(-sign * np.inf)
    row = int(np.argmax(np.where(finite, y, -np.inf).max(axis=1)))
    return float(sign * _refined_max(y[row : row + 1])[0])


def balanced_durations(
    lambdas: tuple[float, float] | None, height_m: float, gravity: float
) -> tuple[float | None, float | None]:
    """Return (fastest, slowest) balanced phase-2 durations of a patient of ``height_m``. [s]

    From the interval of L = H / (g T2^2) of :func:`balanced_lambdas`: T2 = sqrt(H / (g L)).
    None where no duration is balanced (both), or every slower one is (the slowest).
    """
    if lambdas is None or lambdas[1] <= 0.0:
        return None, None
    low, high = lambdas
    fastest = 0.0 if high == math.inf else math.sqrt(height_m / (gravity * high))
    slowest = math.sqrt(height_m / (gravity * low)) if low > 0.0 else None
    return fastest, slowest
