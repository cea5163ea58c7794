"""One actuator's loads on one patient's rise, at many paces or at any assist, as arrays.

The motor check (:func:`estimator.sizing.duty.check_motor`) judges one estimate at one
pace. The fit asks where its checks stop passing: at which pace, which assist, which body
mass. Every figure of the check is a function of the unit rise's lines
(:mod:`estimator.motion.unit_rise`): at each grid instant i of a phase of duration T, with
lambda = H / (g T^2), the motor-shaft torque of one actuator is

    tau_i = A x_i - r_i,    x_i = M g H (a_i + lambda b_i) k / (n eta),    r_i = J n q''_i / T^2,

with A the assist fraction, k the rating's factor per unit of assist (share x safety
factor, :class:`estimator.estimate.rating.Rating`), n eta the gear
(:func:`estimator.estimate.rating.reduction`), J the rotor inertia and q'' = d^2q/ds^2; the
motor speed is omega_i = n |q'_i| / T. The check's figures are
:func:`estimator.sizing.duty.shaft_needs` of these samples, the one reduction
``check_motor`` makes of an estimate's (peak, cycle RMS by the same Simpson rule, speed,
torque-speed share, power), here for many phase-2 durations at once.

Three exact inversions follow from the lines:

- **Assist.** Each instant's torque is affine in A, so "|tau_i| under a limit" (peak,
  torque-speed, power: each instant's limit does not depend on A) is an interval of A per
  instant, and the cycle RMS, a quadratic in A, is one more: their intersection is the
  range of assists that pass (:meth:`JointLoads.assist_interval`).
- **Peak torque and pace.** Phase 2's torque is one line in lambda per instant:
  |alpha_i + lambda beta_i| <= capacity gives an interval of lambda per instant, and their
  intersection is the closed form of docs/design/physics.md ("Fastest pace a device can
  deliver") on every grid instant. The estimate reports the peak refined between grid
  instants (:func:`estimator.mechanics.peaks.grid_peaks`), a little above the grid's:
  lambda is then moved onto the refined peak, in closed form while the peak stays at one
  instant (:mod:`estimator.fit.intervals`; :meth:`JointLoads.torque_lambda`).
- **Torque-speed line and pace.** With u = 1 / T the torque is alpha_i + beta_i H u^2 / g
  and the speed grows as u, so each instant's "under the line" is two quadratics in u: the
  slowest pace at which one turns positive is exact (:meth:`JointLoads.torque_speed_onset`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import Final

import numpy as np

from estimator.estimate.rating import RPM_PER_RAD_S, Rating, reduction
from estimator.fit.intervals import (
    PEAK_TOLERANCE,
    affine_interval,
    line_interval,
    quadratic_interval,
    quadratic_onset,
    refine_root,
    vertex_root,
)
from estimator.joints import JOINTS, LOADED
from estimator.mechanics.dynamics import FloatArray, gravity_moments
from estimator.mechanics.peaks import IndexArray, grid_peaks
from estimator.motion.scenario import Scenario
from estimator.sizing.duty import (
    DutyCycle,
    Motor,
    ShaftSamples,
    capacities,
    cycle_times,
    rise_integral,
    shaft_needs,
    speed_limited_torque,
    speed_share,
)

#: Phase-2 ranges wider than this ratio are searched on every instant, not their leaders. [-]
WIDE_RANGE: Final = 2.0


@dataclass(frozen=True)
class PhaseLines:
    """One joint in one phase of the unit rise, zero where the phase does not load the joint."""

    #: Moment per M g H at lambda = 0, per grid instant. [-], (n,)
    a: FloatArray
    #: Its slope in lambda. [-], (n,)
    b: FloatArray
    #: dq/ds, the joint's speed per unit of normalised time. [rad], (n,)
    speed: FloatArray
    #: d^2q/ds^2. [rad], (n,)
    accel: FloatArray
    #: Largest |dq/ds|, as the estimate reports it (exact or refined). [rad]
    peak_speed: float


@dataclass(frozen=True, eq=False)
class JointLoads:
    """One actuator at one powered joint of one patient's rise; compared by identity.

    The rise's phase 1 keeps the scenario's duration; phase 2 takes any durations given.
    """

    #: The patient wearing the device, at the requested pace.
    scenario: Scenario
    #: The powered joint, a name of :data:`estimator.joints.JOINTS`.
    joint: str
    #: Each actuator's motor, with its gear.
    motor: Motor
    #: The actuator's rating at assist 1: its share and the safety factor.
    rating: Rating
    #: How often the patient rises.
    duty: DutyCycle

    @cached_property
    def phases(self) -> tuple[PhaseLines, PhaseLines]:
        """The joint's lines in phase 1 and phase 2."""
        j = JOINTS.index(self.joint)
        out = []
        for ph in self.scenario.unit.phases:
            on = 1.0 if LOADED[ph.number][j] else 0.0
            out.append(
                PhaseLines(
                    a=ph.gravity[:, j] * on,
                    b=ph.inertial[:, j] * on,
                    speed=ph.motion.qd[:, j] * on,
                    accel=ph.motion.qdd[:, j] * on,
                    peak_speed=float(ph.peak_speed[j]) * on,
                )
            )
        return out[0], out[1]

    @cached_property
    def load(self) -> float:
        """Motor-shaft torque per N*m of both-legs moment at assist 1: k / (n eta). [-]"""
        return self.rating.factor / reduction(self.motor.gear_ratio, self.motor.gear_efficiency)

    @property
    def weight_height(self) -> float:
        """M g H of the patient. [N*m]"""
        sc = self.scenario
        return sc.body_mass_kg * sc.gravity * sc.height_m

    @property
    def omega_max(self) -> float:
        """The motor's no-load speed. [rad/s]"""
        return self.motor.max_speed_rpm / RPM_PER_RAD_S

    @cached_property
    def still_moments(self) -> tuple[float, float]:
        """The joint's gravity moments standing and seated (the seat carrying ankle and knee). [N*m]"""
        sc = self.scenario
        j = JOINTS.index(self.joint)
        still = gravity_moments(sc.chain, np.stack([sc.standing.q, sc.seated.q]))
        return float(still[0, j]), float(still[1, j]) * (1.0 if LOADED[1][j] else 0.0)

    def shaft(
        self, phase: int, durations_s: FloatArray, instants: IndexArray | None = None
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Return x, r and omega of ``phase`` at each duration (k,), (k, n) each (module notes).

        The motor-shaft torque at assist A is A x - r [N*m]; omega is the motor speed
        [rad/s]. ``instants`` picks grid instants (all by default).
        """
        lines = self.phases[phase - 1]
        a, b, speed, accel = lines.a, lines.b, lines.speed, lines.accel
        if instants is not None:
            a, b, speed, accel = a[instants], b[instants], speed[instants], accel[instants]
        t = durations_s[:, None]
        sc = self.scenario
        lam = sc.height_m / (sc.gravity * t * t)
        x = self.weight_height * (a + lam * b) * self.load
        r = (self.motor.rotor_inertia_kg_m2 * self.motor.gear_ratio) * (accel / (t * t))
        omega = np.abs(speed / t) * self.motor.gear_ratio
        return x, r, omega

    def used(self, torque: FloatArray, omega: FloatArray) -> FloatArray:
        """Return the share of the torque available at each speed that ``torque`` takes, as check_motor."""
        return speed_share(torque, omega, self.motor)

    def needs(self, phase2_s: FloatArray, assist: float) -> dict[str, FloatArray]:
        """Return each check's need at each phase-2 duration ``phase2_s`` (k,), at ``assist``. (k,) each

        :func:`estimator.sizing.duty.shaft_needs` of the shaft's samples at those paces: the
        names and units of :func:`estimator.sizing.duty.check_motor`'s checks (motor shaft;
        "torque_speed" a share of 1), "power_w" only with a power limit, NaN cycle RMS where
        the cycle leaves no time to sit.
        """
        return self.needs_of(self.samples(phase2_s, assist))

    def needs_of(self, samples: ShaftSamples) -> dict[str, FloatArray]:
        """Return each check's need of ``samples`` (:meth:`samples`), as :meth:`needs`. (k,) each"""
        return shaft_needs(samples, self.motor, self.duty)

    def samples(self, phase2_s: FloatArray, assist: float) -> ShaftSamples:
        """Return the shaft's samples at each phase-2 duration ``phase2_s`` (k,), at ``assist``: k rises."""
        t1 = self.scenario.phase1_duration_s
        x1, r1, w1 = self.shaft(1, np.array([t1]))
        x2, r2, w2 = self.shaft(2, phase2_s)
        s1, s2 = (ph.s for ph in self.scenario.unit.phases)
        stand, seat = self.still_moments
        load = self.load * assist
        return ShaftSamples(
            torque=[assist * x1 - r1, assist * x2 - r2],
            omega=[w1, w2],
            time=[s1 * t1, s2 * phase2_s[:, None]],
            still=(np.asarray(stand * load), np.asarray(seat * load)),
            duration_s=t1 + phase2_s,
        )

    def capacities(self) -> dict[str, float]:
        """Return each check's capacity, as check_motor's (motor shaft; "torque_speed" 1)."""
        return capacities(self.motor)

    def margins(self, phase2_s: FloatArray, assist: float) -> dict[str, FloatArray]:
        """Return each check's margin (capacity - need) / capacity at each phase-2 duration. [-], (k,) each

        -inf where the capacity is 0 or the cycle leaves no time to sit.
        """
        return self.margins_of(self.needs(phase2_s, assist))

    def margins_of(self, needs: dict[str, FloatArray]) -> dict[str, FloatArray]:
        """Return each check's margin of ``needs`` (:meth:`needs`), as :meth:`margins`. [-], (k,) each"""
        return {name: margin(needs[name], cap) for name, cap in self.capacities().items()}

    def pace_need(self, name: str, phase2_s: FloatArray, assist: float) -> FloatArray:
        """Return "torque_speed" or "power_w" at each phase 2 (k,), as :meth:`needs`, on fewer instants.

        Only phase 2's instants that can hold the largest value somewhere between the
        fastest and the slowest of ``phase2_s`` are evaluated (:meth:`leaders`); phase 1 is
        the same at every phase 2. A bisection asks for ever narrower ranges: the leaders
        of a range inside the last one are sought among the last one's.
        """
        reduce = self._reductions[name]
        search = self._searches.get((name, assist))
        if search is None:
            x1, r1, w1 = self.shaft(1, np.array([self.scenario.phase1_duration_s]))
            search = (float(reduce(assist * x1 - r1, w1).max()), -math.inf, math.inf, None)
        first, lo, hi, among = search
        fastest, slowest = float(phase2_s.min()), float(phase2_s.max())
        if slowest > WIDE_RANGE * fastest:
            keep = None  # over so wide a range nearly every instant leads somewhere
        else:
            keep = self.leaders(
                name, fastest, slowest, assist, among if lo <= fastest and slowest <= hi else None
            )
        self._searches[(name, assist)] = (first, fastest, slowest, keep)
        x2, r2, w2 = self.shaft(2, phase2_s, keep)
        return np.asarray(np.maximum(first, reduce(assist * x2 - r2, w2).max(axis=1)))

    @cached_property
    def _searches(self) -> dict[tuple[str, float], tuple[float, float, float, IndexArray | None]]:
        """Per (criterion, assist): phase 1's value, the last range asked for, its leaders (None: all)."""
        return {}

    @cached_property
    def _reductions(self) -> dict[str, Callable[[FloatArray, FloatArray], FloatArray]]:
        """Per pace criterion, its value at each instant from torque and speed."""
        return {"torque_speed": self.used, "power_w": lambda torque, omega: np.abs(torque) * omega}

    def leaders(
        self, name: str, fastest_s: float, slowest_s: float, assist: float, among: IndexArray | None = None
    ) -> IndexArray:
        """Return the phase-2 instants whose ``name`` can be the largest for some phase 2 in the range.

        Each instant's torque is linear in lambda, so over the range its magnitude is at
        most the larger of its ends' (at least the smaller, or 0 where it changes sign); its
        speed grows with pace. An instant whose upper bound lies below another's lower
        bound never leads: it is left out, and the largest value is unchanged. ``among``
        holds the only instants that can lead (all by default).
        """
        x, r, omega = self.shaft(2, np.array([fastest_s, slowest_s]), among)
        torque = assist * x - r
        high = np.abs(torque).max(axis=0)
        low = np.where(torque[0] * torque[1] > 0.0, np.abs(torque).min(axis=0), 0.0)
        if name == "power_w":
            upper, lower = high * omega[0], low * omega[1]
        else:
            upper = self.used(high, omega[0])
            lower = self.used(low, omega[1])
        keep = np.flatnonzero(upper >= lower.max())
        return np.asarray(keep if among is None else among[keep])

    @cached_property
    def own_pace(self) -> tuple[tuple[float, FloatArray, FloatArray, FloatArray], ...]:
        """Per phase at the scenario's own durations: (T [s], x, r, omega (n,)), as :meth:`shaft`."""
        sc = self.scenario
        out = []
        for phase, t in ((1, sc.phase1_duration_s), (2, sc.phase2_duration_s)):
            x, r, omega = self.shaft(phase, np.array([t]))
            out.append((t, x[0], r[0], omega[0]))
        return tuple(out)

    def assist_interval(self) -> tuple[float, float] | None:
        """Return the assists at the scenario's own pace that pass every check, or None if none does.

        An interval (lo, hi) of A (module notes); the speed check does not depend on A, so
        when it fails no assist passes.
        """
        (_, x1, r1, w1), (_, x2, r2, w2) = self.own_pace
        x, r, omega = np.concatenate([x1, x2]), np.concatenate([r1, r2]), np.concatenate([w1, w2])
        m = self.motor
        if float(omega.max()) * RPM_PER_RAD_S > m.max_speed_rpm:
            return None
        limit = speed_limited_torque(m.peak_torque_nm, m.max_speed_rpm, omega)
        if m.max_power_w is not None:
            with np.errstate(divide="ignore"):
                limit = np.minimum(limit, np.where(omega > 0, m.max_power_w / omega, np.inf))
        rms = self._rms_interval()
        if rms is None:
            return None
        lo, hi = affine_interval(x, r, limit)
        lo, hi = max(lo, rms[0]), min(hi, rms[1])
        return (lo, hi) if lo <= hi else None

    def _rms_interval(self) -> tuple[float, float] | None:
        """Return the assists whose cycle RMS stays within the continuous torque, or None."""
        duty, phases = self.duty, self.own_pace
        period, sitting = cycle_times(phases[0][0] + phases[1][0], duty)
        if sitting < 0.0:
            return None
        repeats = 2.0 if duty.include_sit_down else 1.0
        # The cycle RMS's rule (check_motor's) on each product of the torque's terms.
        times = [ph.s * t for ph, (t, *_) in zip(self.scenario.unit.phases, phases, strict=True)]
        products = [np.stack([x * x, x * r, r * r]) for _, x, r, _ in phases]
        xx, xr, rr = rise_integral(products, times, axis=-1).tolist()
        stand, seat = self.still_moments
        still = (stand * self.load) ** 2 * duty.standing_dwell_s + (seat * self.load) ** 2 * sitting
        return quadratic_interval(
            repeats * xx + still, repeats * xr, repeats * rr - self.motor.continuous_torque_nm**2 * period
        )

    def torque_lambda(self, assist: float) -> float | None:
        """Return the largest phase-2 lambda whose refined peak torque stays within the peak, or None.

        Phase 1 at its own duration must pass too (None if it does not); inf when no
        instant's torque grows with pace (module notes).
        """
        cap = self.motor.peak_torque_nm
        sc = self.scenario
        lam1 = sc.height_m / (sc.gravity * sc.phase1_duration_s**2)
        if self.refined_peak(1, np.array([lam1]), assist)[0] > cap:
            return None
        alpha, beta = self.torque_lines(assist)
        bounds = line_interval(alpha, beta, cap)
        if bounds is None:
            return None
        if math.isinf(bounds[1]):
            return math.inf

        def excess(lam: FloatArray) -> FloatArray:
            return self.refined_peak(2, lam, assist) / cap - 1.0

        guess = vertex_root(alpha, beta, cap, bounds[1])
        if guess is not None and abs(float(excess(np.array([guess]))[0])) <= PEAK_TOLERANCE:
            return guess
        return refine_root(excess, bounds[1])

    def torque_lines(self, assist: float) -> tuple[FloatArray, FloatArray]:
        """Return phase 2's shaft torque at ``assist``, a line in lambda per instant: alpha, beta. [N*m], (n,)

        alpha + lambda beta = A x - r (module notes), the rotor's term -J n q'' g lambda / H in beta.
        """
        two, sc, m = self.phases[1], self.scenario, self.motor
        alpha = assist * self.weight_height * self.load * two.a
        beta = assist * self.weight_height * self.load * two.b - (
            m.rotor_inertia_kg_m2 * m.gear_ratio * two.accel * sc.gravity / sc.height_m
        )
        return alpha, beta

    def torque_speed_onset(self, assist: float, lo: float, hi: float) -> float:
        """Return the least u = 1 / T2 in [lo, hi] past which the torque-speed line is overrun, or inf. [1/s]

        ``lo`` when phase 1, at its own duration, overruns it already. Each phase-2 instant
        passes while |alpha + beta H u^2 / g| <= P (1 - n |q'| u / omega_max), P the peak
        torque (:meth:`torque_lines`, :func:`estimator.sizing.duty.speed_limited_torque`):
        two quadratics in u, inverted exactly (:func:`estimator.fit.intervals.quadratic_onset`).
        The check's share at a top speed reached with no torque at all is 0 where this counts
        it overrun: a single pace of a single instant, which no search would find either.
        """
        x1, r1, w1 = self.shaft(1, np.array([self.scenario.phase1_duration_s]))
        if float(self.used(assist * x1 - r1, w1).max()) > 1.0:
            return lo
        alpha, beta = self.torque_lines(assist)
        sc, cap = self.scenario, self.motor.peak_torque_nm
        bend = beta * (sc.height_m / sc.gravity)
        slope = cap * self.motor.gear_ratio * np.abs(self.phases[1].speed) / self.omega_max
        return quadratic_onset(
            np.concatenate([bend, -bend]),
            np.concatenate([slope, slope]),
            np.concatenate([alpha - cap, -alpha - cap]),
            lo,
            hi,
        )

    def refined_peak(self, phase: int, lam: FloatArray, assist: float) -> FloatArray:
        """Return the peak |shaft torque| of ``phase`` at each lambda, refined as in the estimate. [N*m]"""
        sc = self.scenario
        durations = np.sqrt(sc.height_m / (sc.gravity * lam))
        x, r, _ = self.shaft(phase, durations)
        s = self.scenario.unit.phases[phase - 1].s
        _, value, _ = grid_peaks(s, (assist * x - r).T)
        return np.asarray(np.abs(value))


def margin(need: FloatArray, capacity: float) -> FloatArray:
    """Return (capacity - need) / capacity, -inf for no capacity or an undefined need (check_motor's). [-]"""
    if capacity <= 0.0:
        return np.full_like(need, -np.inf)
    return np.asarray(np.where(np.isnan(need), -np.inf, (capacity - need) / capacity))
