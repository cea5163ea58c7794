"""The unit rise: both phases of a body of unit size, from which every patient's rise scales.

The equations of motion (:mod:`estimator.mechanics.dynamics`) are linear in mass and separate into a
gravity part and an inertial part. For a patient of mass M and height H whose body has the
proportions of a unit body (masses per kg of M, lengths per m of H, inertias per kg*m^2 of
M H^2), moving through a phase of duration T, at every normalised instant s

    moment(s) = M g H (a(s) + lambda b(s)),        lambda = H / (g T^2),
    floor(s)  = M g (lambda f(s) + m z),

with a and b the inverse dynamics of the unit body at unit gravity without motion and at
unit time without gravity, f its rate of change of momentum and m its links' mass per kg.
Both trajectories (:mod:`estimator.motion.trajectory`) depend on time only through s and on the
body only through its proportions, so this is exact algebra, not an approximation: the
tests compare the scaled moments with Newton-Euler and Pinocchio at the patient's own size.
:class:`UnitRise` holds a, b and f on a grid of :data:`GRID_POINTS` instants per phase,
computed once per proportions, postures and trajectory (:func:`unit_rise`, cached); f and
the integrals of the squares when first asked for, since a search over body masses builds
rises it reads only a and b of.

Every peak a patient can have is then the peak of a line family a + lambda b
(:class:`estimator.mechanics.peaks.LineFamily`), and the centre of pressure a ratio of two such lines
(:mod:`estimator.mechanics.balance`): both depend on the patient through lambda alone.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Final

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import simpson

from estimator.body.anthropometry import Body
from estimator.joints import LOADED
from estimator.mechanics.balance import CopSearch, balanced_lambdas, cop_on_lines
from estimator.mechanics.dynamics import Chain, FloatArray, floor_force, gravity_moments, joint_moments
from estimator.mechanics.peaks import LineFamilies, grid_peaks
from estimator.motion.posture import Posture
from estimator.motion.trajectory import PEAK_SPEED_FACTOR, Samples, Trajectory, minimum_jerk, trajectory_kind

#: Instants per phase on the analysis grid (odd, for Simpson's rule).
GRID_POINTS: Final = 1025
#: Every PROFILE_STRIDE-th grid instant makes the profile and the centre-of-pressure track (129 per phase).
PROFILE_STRIDE: Final = 8


def profile_instants(n1: int, n2: int) -> tuple[slice, slice]:
    """Return the profile's instants in phases of ``n1`` and ``n2``: every PROFILE_STRIDE-th.

    Seat-off, phase 1's last instant and phase 2's first, appears once: in phase 2.
    """
    return slice(0, n1 - 1, PROFILE_STRIDE), slice(0, n2, PROFILE_STRIDE)


def phase_motion(
    chain: Chain,
    number: int,
    start: Posture,
    end: Posture,
    trajectory: Trajectory,
    duration_s: float,
    s: FloatArray,
) -> Samples:
    """Return phase ``number``'s motion at instants ``s``: phase 1 minimum jerk, phase 2 by ``trajectory``."""
    kind = trajectory_kind(trajectory)
    if number == 2:
        return kind.path(chain, start.q, end.q, duration_s, s)
    return minimum_jerk(start.q, end.q, duration_s, s)


@dataclass(frozen=True, eq=False)
class UnitPhase:
    """One phase of the unit body (M = 1 kg, H = 1 m, g = 1 m/s^2, T = 1 s) on the grid."""

    #: 1 or 2.
    number: int
    #: Posture at the start of the phase. [rad]
    start: Posture
    #: Posture at the end of the phase. [rad]
    end: Posture
    #: Normalised instants; ndarray (n,). [-]
    s: FloatArray
    #: Joint angles [rad] and their first two derivatives with respect to s.
    motion: Samples
    #: a: moments of the still postures under unit gravity; ndarray (n, 3). [-]
    gravity: FloatArray
    #: b: moments of the motion without gravity; ndarray (n, 3). [-]
    inertial: FloatArray
    #: Largest |dq/ds| per joint: 15/8 |q1 - q0| for a minimum-jerk joint (exact), the grid's
    #: refined peak for the balanced rise's solved hip; ndarray (3,). [rad]
    peak_speed: FloatArray
    #: The unit body's chain, for the figures derived on demand.
    chain: Chain

    @cached_property
    def momentum_rate(self) -> FloatArray:
        """f: rate of change of the links' momentum (x, z); ndarray (n, 2). [-]

        On demand, as :attr:`squares`: a search over body masses reads neither.
        """
        m = self.motion
        return floor_force(self.chain, m.q, m.qd, m.qdd, gravity=0.0)

    @cached_property
    def squares(self) -> FloatArray:
        """Rows: integrals over s of a^2, a b, b^2 per joint (Simpson's rule); ndarray (3, 3). [-]"""
        a, b, s = self.gravity, self.inertial, self.s
        return np.stack(
            [simpson(a * a, x=s, axis=0), simpson(a * b, x=s, axis=0), simpson(b * b, x=s, axis=0)]
        )

    @property
    def extension_speed(self) -> FloatArray:
        """w = -dq/ds: the speed at which a positive (extensor) moment does work, per unit time. (n, 3)"""
        return np.asarray(-self.motion.qd)


def _unit_phase(chain: Chain, number: int, start: Posture, end: Posture, trajectory: Trajectory) -> UnitPhase:
    s = np.linspace(0.0, 1.0, GRID_POINTS)
    m = phase_motion(chain, number, start, end, trajectory, 1.0, s)
    speed = PEAK_SPEED_FACTOR * np.abs(end.q - start.q)
    if number == 2 and trajectory_kind(trajectory).solved_hip:
        _, hip_speed, _ = grid_peaks(s, m.qd[:, 2:])
        speed[2] = abs(float(hip_speed[0]))
    a = gravity_moments(chain, m.q, gravity=1.0)
    b = joint_moments(chain, m.q, m.qd, m.qdd, gravity=0.0)
    return UnitPhase(
        number=number,
        start=start,
        end=end,
        s=s,
        motion=m,
        gravity=a,
        inertial=b,
        peak_speed=speed,
        chain=chain,
    )


@dataclass(frozen=True)
class UnitPeaks:
    """The peaks of a unit rise at given lambdas, per (lambda, phase, kind, joint): (u, 2, 2, 3).

    Kind 0 is the moment a + lambda b, kind 1 the power times T, (a + lambda b) w.
    """

    #: Grid index of the largest magnitude.
    index: NDArray[np.intp]
    #: The refined peak's position from that index, in grid steps (within +-1).
    offset: FloatArray
    #: The refined largest magnitude, per M g H. [-]
    magnitude: FloatArray
    #: The signal's sign there (+1 plantarflexor or extensor, -1 the other way, 0 if none).
    sign: FloatArray


@dataclass(frozen=True, eq=False)
class UnitRise:
    """Both phases of a unit body through one posture set and trajectory; compared by identity."""

    #: The proportions: masses per kg, lengths per m of height.
    body: Body
    #: Its lumped chain.
    chain: Chain
    #: Phase 1 and phase 2.
    phases: tuple[UnitPhase, UnitPhase]
    #: How phase 2 moves (:data:`estimator.motion.trajectory.TRAJECTORIES`).
    trajectory: Trajectory

    @cached_property
    def link_mass(self) -> float:
        """Mass of the three links per kg of body mass. [-]"""
        return float(self.chain.total_mass)

    @cached_property
    def floor_mass(self) -> float:
        """Mass the floor carries at rest per kg of body mass: the links and a device's feet parts. [-]"""
        return self.link_mass + self.body.foot.device_mass_kg

    def phase(self, number: int) -> UnitPhase:
        """Return phase 1 or 2."""
        if number not in (1, 2):
            raise ValueError(f"unknown phase {number!r}; valid: 1, 2")
        return self.phases[number - 1]

    @cached_property
    def signals(self) -> LineFamilies:
        """Every peak-bearing signal as line families: columns (phase, kind, joint), 12, a block per phase.

        Kind 0 is the moment a + lambda b, kind 1 the power times T, (a + lambda b) w.
        """
        a, b = [], []
        for ph in self.phases:
            w = ph.extension_speed
            a += [ph.gravity, ph.gravity * w]
            b += [ph.inertial, ph.inertial * w]
        return LineFamilies(np.concatenate(a, axis=1), np.concatenate(b, axis=1), blocks=2)

    def peaks(self, lam: FloatArray) -> UnitPeaks:
        """Return every signal's peak at per-phase lambdas ``lam`` (p, 2), each (p, 2, 2, 3)."""
        shape = (len(lam), 2, 2, 3)
        index, offset, magnitude, sign = self.signals.peak(lam)
        return UnitPeaks(
            index.reshape(shape), offset.reshape(shape), magnitude.reshape(shape), sign.reshape(shape)
        )

    @cached_property
    def cop_lines(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Phase-2 centre of pressure per H as (c + lambda d) / (m + lambda e) on the grid: c, d, e (n,).

        From x_cop = (M_pf - h_a F_x + m_f g x_f) / (F_z + m_f g) with M_pf / (M g H) =
        a + lambda b and F / (M g) = lambda f + m z (module notes); m is :attr:`floor_mass`,
        and a device's feet parts (m_f at x_f, :class:`~estimator.body.anthropometry.Foot`)
        add the constant m_f x_f / (M H) to c.
        """
        ph = self.phases[1]
        c = ph.gravity[:, 0] + self.body.foot.device_moment_kg_m
        d = ph.inertial[:, 0] - self.body.foot.ankle_height_m * ph.momentum_rate[:, 0]
        return c, d, ph.momentum_rate[:, 1]

    def cop_track(self, height_m: FloatArray, lam: FloatArray) -> FloatArray:
        """Return the phase-2 CoP of patients of heights ``height_m`` at ``lam`` (u,), every 8th instant.

        Relative to the ankle, NaN where the floor pulls. [m], (u, 129)
        """
        c, d, e = self.cop_lines
        track = slice(None, None, PROFILE_STRIDE)
        return cop_on_lines((c[track], d[track], e[track]), self.floor_mass, height_m, lam)

    def cop_extremes(
        self, height_m: FloatArray, lam: FloatArray
    ) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
        """Return the phase-2 CoP's lowest and highest [m] and whether the floor pulls, per patient (u,)."""
        return self._cop_search.extremes(height_m, lam)

    @cached_property
    def _cop_search(self) -> CopSearch:
        """:attr:`cop_lines` arranged for the extremes' search, every PROFILE_STRIDE-th instant first."""
        return CopSearch(self.cop_lines, self.floor_mass, PROFILE_STRIDE)

    @cached_property
    def balanced_lambdas(self) -> tuple[float, float] | None:
        """The interval of lambda = H / (g T2^2) whose phase 2 keeps the CoP on the feet, or None.

        Per instant, from :attr:`cop_lines` and the unit body's foot (the conditions of
        :mod:`estimator.mechanics.balance`); the same for every patient of these proportions.
        """
        c, d, e = self.cop_lines
        m, foot = self.floor_mass, self.body.foot
        alpha = np.stack([c - foot.heel_m * m, foot.toe_m * m - c, np.full_like(c, m)])
        beta = np.stack([d - foot.heel_m * e, foot.toe_m * e - d, e])
        return balanced_lambdas(alpha, beta)

    @cached_property
    def loaded_speed(self) -> FloatArray:
        """Peak speed times T per phase and joint, zero where the joint is unloaded. [deg], (2, 3)"""
        loaded = np.array([LOADED[1], LOADED[2]], dtype=float)
        return np.asarray(np.degrees(np.stack([ph.peak_speed for ph in self.phases])) * loaded)

    @cached_property
    def squares(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The phases' integrals of a^2, 2 a b and b^2 per joint, each (2 phases, 3 joints).

        The integral of (a + lambda b)^2 is then squares[0] + lambda (squares[1] + lambda squares[2]).
        """
        rows = np.stack([ph.squares for ph in self.phases])
        return rows[:, 0], 2.0 * rows[:, 1], rows[:, 2]


@lru_cache(maxsize=128)
def unit_rise(
    body: Body, seated: Posture, seat_off: Posture, standing: Posture, trajectory: Trajectory
) -> UnitRise:
    """Return the unit rise of proportions ``body`` through the postures (cached).

    Raises
    ------
    InputError
        For a balanced rise no trunk tilt can follow (:func:`estimator.motion.trajectory.balanced`).
    """
    chain = Chain.from_body(body)
    return UnitRise(
        body=body,
        chain=chain,
        phases=(
            _unit_phase(chain, 1, seated, seat_off, trajectory),
            _unit_phase(chain, 2, seat_off, standing, trajectory),
        ),
        trajectory=trajectory,
    )
