"""One patient's rise: the resolved body, postures and timing, and its phases at full size."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from estimator.body.anthropometry import Body
from estimator.device.worn_body import WornBody
from estimator.mechanics.dynamics import STANDARD_GRAVITY, Chain, FloatArray
from estimator.motion.posture import Posture
from estimator.motion.trajectory import DEFAULT_TRAJECTORY, Samples, Trajectory
from estimator.motion.unit_rise import UnitRise, phase_motion, unit_rise


@dataclass(frozen=True)
class Scenario:
    """One patient: proportions, size, postures and timing."""

    #: The segments the dynamics run on, per leg for shank and thigh: the patient's as resolved,
    #: with a worn device's parts combined in (``worn``).
    body: Body
    #: Their proportions: ``body`` per kg of body mass and per m of height, except that table
    #: patients carry the table's own exact proportions.
    unit_body: Body
    #: The patient's size: body mass. [kg]
    body_mass_kg: float
    #: The patient's size: height. [m]
    height_m: float
    #: Start of phase 1. [rad]
    seated: Posture
    #: Seat-off: end of phase 1, start of phase 2. [rad]
    seat_off: Posture
    #: End of phase 2. [rad]
    standing: Posture
    #: Phase 1 duration. [s]
    phase1_duration_s: float
    #: Phase 2 duration. [s]
    phase2_duration_s: float
    #: How phase 2 moves (:data:`estimator.motion.trajectory.TRAJECTORIES`).
    trajectory: Trajectory = DEFAULT_TRAJECTORY
    #: Gravitational acceleration. [m/s^2]
    gravity: float = STANDARD_GRAVITY
    #: The device the patient wears, combined into ``body`` (which the dynamics run on); None
    #: for the patient alone. ``worn.patient`` is the patient's own body.
    worn: WornBody | None = None

    @property
    def patient_body(self) -> Body:
        """The patient's own body, without a worn device's parts: what the request's segments describe."""
        return self.body if self.worn is None else self.worn.patient

    @cached_property
    def chain(self) -> Chain:
        """The patient's lumped three-link chain."""
        return Chain.from_body(self.body)

    @cached_property
    def unit(self) -> UnitRise:
        """The cached unit rise of these proportions, postures and trajectory."""
        return unit_rise(self.unit_body, self.seated, self.seat_off, self.standing, self.trajectory)

    def endpoints(self, phase: int) -> tuple[Posture, Posture, float]:
        """Return (start posture, end posture, duration [s]) of phase 1 or 2."""
        if phase == 1:
            return self.seated, self.seat_off, self.phase1_duration_s
        if phase == 2:
            return self.seat_off, self.standing, self.phase2_duration_s
        raise ValueError(f"unknown phase {phase!r}; valid: 1, 2")

    def samples(self, phase: int, s: FloatArray) -> Samples:
        """Return the motion of ``phase`` at normalised instants ``s``."""
        start, end, duration = self.endpoints(phase)
        return phase_motion(self.chain, phase, start, end, self.trajectory, duration, s)

    def lam(self, phase: int) -> float:
        """lambda = H / (g T^2) of ``phase``. [-]"""
        _, _, duration = self.endpoints(phase)
        return self.height_m / (self.gravity * duration**2)

    def start_time_s(self, phase: int) -> float:
        """Return when ``phase`` starts, counted from the start of phase 1. [s]"""
        return 0.0 if phase == 1 else self.phase1_duration_s

    @property
    def duration_s(self) -> float:
        """Whole rise. [s]"""
        return self.phase1_duration_s + self.phase2_duration_s

    def motion_at(self, time_s: FloatArray) -> Samples:
        """Return the joint motion at times from the start of phase 1 (seat-off in phase 2).

        ``Samples.s`` holds each instant's normalised time within its own phase.
        """
        t = np.asarray(time_s, dtype=float)
        second = t >= self.phase1_duration_s
        s = np.where(
            second, (t - self.phase1_duration_s) / self.phase2_duration_s, t / self.phase1_duration_s
        )
        one, two = self.samples(1, s), self.samples(2, s)
        pick = second[:, None]
        return Samples(
            s=s,
            q=np.where(pick, two.q, one.q),
            qd=np.where(pick, two.qd, one.qd),
            qdd=np.where(pick, two.qdd, one.qdd),
        )


@dataclass(frozen=True)
class Phase:
    """One phase of one patient on the analysis grid."""

    #: 1 (seated lean) or 2 (rise).
    number: int
    #: Time from the start of phase 1; ndarray (n,). [s]
    time_s: FloatArray
    #: Joint motion at the grid instants. [rad], [rad/s], [rad/s^2]
    samples: Samples
    #: Net joint moments, both legs: ankle plantarflexor, knee and hip extensor;
    #: ndarray (n, 3). [N*m]
    moment: FloatArray
    #: Moment times the joint velocity in the moment's own positive direction; positive when the
    #: joint does work on the body; ndarray (n, 3). [W]
    power: FloatArray
    #: Floor force on the three links (F_x, F_z); ndarray (n, 2). [N]
    floor: FloatArray


def phases(scenario: Scenario) -> tuple[Phase, Phase]:
    """Return both phases of ``scenario`` on the analysis grid, scaled from its unit rise.

    moment = M g H (a + lambda b) and floor = M g (lambda f + m z) (:mod:`estimator.motion.unit_rise`).
    """
    out = []
    weight = scenario.body_mass_kg * scenario.gravity
    for ph in scenario.unit.phases:
        _, _, duration = scenario.endpoints(ph.number)
        lam = scenario.lam(ph.number)
        moment = np.asarray(weight * scenario.height_m * (ph.gravity + lam * ph.inertial))
        motion = Samples(ph.s, ph.motion.q, ph.motion.qd / duration, ph.motion.qdd / duration**2)
        floor = weight * lam * ph.momentum_rate
        floor[:, 1] += weight * scenario.unit.link_mass
        out.append(
            Phase(
                number=ph.number,
                time_s=scenario.start_time_s(ph.number) + ph.s * duration,
                samples=motion,
                moment=moment,
                # A positive (extensor, plantarflexor) moment does work while q decreases.
                power=-moment * motion.qd,
                floor=floor,
            )
        )
    return out[0], out[1]
