"""The closed-form law: each joint's peak moment from body mass, height and phase duration.

For a patient whose proportions come from a table (masses proportional to M, lengths to H,
inertias to M H^2) moving through a fixed posture set, the equations of motion in
:mod:`estimator.mechanics.dynamics` split, at each normalised instant s of a phase of duration T, into
a gravity part proportional to M g H and an inertial part proportional to M H^2 / T^2:

    moment_j(s) = M g H [a_j(s) + lambda b_j(s)],   lambda = H / (g T^2),

with a_j and b_j dimensionless and fixed by the table, sex and postures. The peak over the
phase is therefore exactly ``M g H F_j(lambda)`` with

    F_j(lambda) = max_s |a_j(s) + lambda b_j(s)|,

the upper envelope of a family of straight lines in lambda, one line per instant. We keep
the few instants whose lines make up that envelope over the validity range (heights
1.2-2.1 m and phase durations 0.3-5 s) to within
:data:`~estimator.estimate.envelope.FIT_TOLERANCE`, chosen greedily where the envelope is
worst; every kept line is the exact moment of one instant of the motion, so the law never
overstates the dynamics and is exact at the instants kept. Coefficients are rounded to
:data:`~estimator.estimate.envelope.SIGNIFICANT_DIGITS` and the rounded law is the one used
and shown, so a technician redoing it by hand gets the same number.

The envelopes are fitted in :mod:`estimator.estimate.envelope`. A patient wearing a device
(docs/design/device.md) has a law of their own: the upper envelope of their own unit rise
(:func:`law_of`), each line split into the patient's term and the device's
(:mod:`estimator.estimate.device_split`) so a technician sees what the device costs.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
from numpy.typing import NDArray

from estimator.body.anthropometry import table_unit
from estimator.estimate.device_split import DeviceLines
from estimator.estimate.envelope import Envelope, fit_envelope
from estimator.joints import JOINTS, LOADED
from estimator.mechanics.dynamics import STANDARD_GRAVITY, FloatArray
from estimator.motion.posture import Posture
from estimator.motion.trajectory import Trajectory
from estimator.motion.unit_rise import UnitRise, unit_rise


@dataclass(frozen=True)
class Governing:
    """The line of the law that gives one patient's peak."""

    #: Which phase (1 or 2).
    phase: int
    #: Which of its lines (0-based).
    line: int
    #: The line's intercept; with a device, the patient's per kg of M. [-]
    intercept: float
    #: The line's slope; with a device, the patient's per kg of M. [-]
    slope: float
    #: lambda = H / (g T^2) of that phase for this patient. [-]
    lam: float
    #: M g H (intercept + slope lambda), with a device plus m_d g H (device_intercept +
    #: device_slope lambda): the whole peak. [N*m]
    peak_nm: float
    #: m_d, the worn device's moving mass; 0 without a device. [kg]
    device_mass_kg: float = 0.0
    #: The intercept of the device's term per kg of m_d (module notes); 0 without a device. [-]
    device_intercept: float = 0.0
    #: The slope of the device's term per kg of m_d (module notes); 0 without a device. [-]
    device_slope: float = 0.0


@dataclass(frozen=True, eq=False)
class Law:
    """The closed-form law for one (table, sex, posture set, trajectory); compared by identity."""

    #: ``envelopes[joint][phase]`` is the :class:`Envelope` of that joint in that phase (phase 1
    #: for the hip only).
    envelopes: dict[str, dict[int, Envelope]]
    #: m_d, the moving mass of the device the law's patient wears, whose term the envelopes
    #: carry; 0 without a device. [kg]
    device_mass_kg: float = 0.0

    @cached_property
    def has_device(self) -> bool:
        """True when the lines carry a worn device's own term."""
        return any(env.device_intercepts for envs in self.envelopes.values() for env in envs.values())

    def peaks(
        self,
        body_mass_kg: FloatArray,
        height_m: FloatArray,
        durations_s: FloatArray,
        gravity: float = STANDARD_GRAVITY,
    ) -> FloatArray:
        """Return the law's peak |moment| per patient and joint, both legs. [N*m], (p, 3)

        ``body_mass_kg`` and ``height_m`` are (p,), ``durations_s`` is (p, 2).
        """
        phase, gather, intercepts, slopes = self._lines
        lam = (height_m / gravity)[:, None] / (durations_s[:, phase] ** 2)  # (p, envelopes)
        if self.has_device:
            c, e = self._device_lines
            mass = body_mass_kg[:, None, None]
            lines = mass * (intercepts + slopes * lam[..., None]) + self.device_mass_kg * (
                c + e * lam[..., None]
            )
            both = lines.max(axis=-1)[:, gather]  # per g H
            return np.asarray((gravity * height_m)[:, None] * np.maximum(both[..., 0], both[..., 1]))
        values = (intercepts + slopes * lam[..., None]).max(axis=-1)  # (p, envelopes)
        both = values[:, gather]  # (p, 3 joints, 2): a joint with one envelope has it twice
        return np.asarray(
            (body_mass_kg * gravity * height_m)[:, None] * np.maximum(both[..., 0], both[..., 1])
        )

    @cached_property
    def _device_lines(self) -> tuple[FloatArray, FloatArray]:
        """The device's terms in :attr:`_lines`' order and padding (0 past each envelope's lines)."""
        envs = [env for name in JOINTS for _, env in sorted(self.envelopes[name].items())]
        width = max(len(env.intercepts) for env in envs)
        c = np.zeros((len(envs), width))
        e = np.zeros((len(envs), width))
        for row, env in enumerate(envs):
            c[row, : len(env.device_intercepts)] = env.device_intercepts
            e[row, : len(env.device_slopes)] = env.device_slopes
        return c, e

    @cached_property
    def _lines(self) -> tuple[NDArray[np.intp], NDArray[np.intp], FloatArray, FloatArray]:
        """The envelopes as arrays: phase index (e,), per joint its envelopes (3, 2), lines (e, L) twice.

        Lines are padded with intercept -inf; a joint with one envelope names it twice.
        """
        envs = [
            (p - 1, j, env)
            for j, name in enumerate(JOINTS)
            for p, env in sorted(self.envelopes[name].items())
        ]
        width = max(len(env.intercepts) for _, _, env in envs)
        a = np.full((len(envs), width), -np.inf)
        b = np.zeros((len(envs), width))
        gather = np.full((len(JOINTS), 2), -1)
        count = [0] * len(JOINTS)
        for row, (_, j, env) in enumerate(envs):
            a[row, : len(env.intercepts)] = env.intercepts
            b[row, : len(env.slopes)] = env.slopes
            gather[j, count[j]] = row
            count[j] += 1
        gather[:, 1] = np.where(gather[:, 1] < 0, gather[:, 0], gather[:, 1])
        return np.array([p for p, _, _ in envs]), gather, a, b

    def governing(
        self,
        joint: str,
        body_mass_kg: float,
        height_m: float,
        phase1_duration_s: float,
        phase2_duration_s: float,
        gravity: float = STANDARD_GRAVITY,
    ) -> Governing:
        """Return the line that sets ``joint``'s peak for this patient, to redo by hand."""
        durations = {1: phase1_duration_s, 2: phase2_duration_s}
        best: Governing | None = None
        for phase, env in sorted(self.envelopes[joint].items()):
            lam = height_m / (gravity * durations[phase] ** 2)
            line = self._highest_line(env, phase, lam, body_mass_kg, height_m, gravity)
            if best is None or line.peak_nm > best.peak_nm:
                best = line
        if best is None:
            raise ValueError(f"the law has no envelope for {joint!r}; valid: {', '.join(self.envelopes)}")
        return best

    def _highest_line(
        self, env: Envelope, phase: int, lam: float, body_mass_kg: float, height_m: float, gravity: float
    ) -> Governing:
        """Return the line of ``env`` that is highest at ``lam`` for this patient."""
        if env.device_intercepts:
            m_d = self.device_mass_kg
            values = [
                body_mass_kg * (a + b * lam) + m_d * (c + e * lam)
                for a, b, c, e in zip(
                    env.intercepts, env.slopes, env.device_intercepts, env.device_slopes, strict=True
                )
            ]
            per_value = gravity * height_m
        else:
            m_d = 0.0
            values = [a + b * lam for a, b in zip(env.intercepts, env.slopes, strict=True)]
            per_value = body_mass_kg * gravity * height_m
        k = max(range(len(values)), key=values.__getitem__)
        return Governing(
            phase=phase,
            line=k,
            intercept=env.intercepts[k],
            slope=env.slopes[k],
            lam=lam,
            peak_nm=per_value * values[k],
            device_mass_kg=m_d,
            device_intercept=env.device_intercepts[k] if env.device_intercepts else 0.0,
            device_slope=env.device_slopes[k] if env.device_intercepts else 0.0,
        )

    def equation(self, joint: str) -> str:
        """Return the law for ``joint`` as a line of text a technician can evaluate."""
        return self.equations[joint]

    @cached_property
    def equations(self) -> dict[str, str]:
        """The law of each joint as text (the law is fixed once derived, and so is its text)."""
        return {joint: self._text(joint) for joint in self.envelopes}

    def _text(self, joint: str) -> str:
        envs = self.envelopes[joint]
        parts = [envs[p].text(f"L{p}") for p in sorted(envs)]
        body = parts[0] if len(parts) == 1 else f"max({', '.join(parts)})"
        where = ", ".join(f"L{p} = H/(g*T{p}^2)" for p in sorted(envs))
        if self.has_device:
            return (
                f"peak {joint} moment [N*m] = g*H * {body}; {where}; M body mass [kg], "
                f"m_d = {self.device_mass_kg:.1f} kg the device's moving mass (on shank, thigh "
                f"and HAT), H height [m], T1, T2 phase durations [s], g = {STANDARD_GRAVITY} m/s^2"
            )
        return (
            f"peak {joint} moment [N*m] = M*g*H * {body}; {where}; M body mass [kg], "
            f"H height [m], T1, T2 phase durations [s], g = {STANDARD_GRAVITY} m/s^2"
        )

    def coefficients(self, joint: str) -> dict[str, dict[str, list[float]]]:
        """Return per phase the intercepts, slopes and instants of ``joint``'s envelope."""
        return {
            f"phase{p}": {
                "intercepts": list(env.intercepts),
                "slopes": list(env.slopes),
                "instants": list(env.instants),
                **(
                    {
                        "device_intercepts": list(env.device_intercepts),
                        "device_slopes": list(env.device_slopes),
                    }
                    if env.device_intercepts
                    else {}
                ),
            }
            for p, env in sorted(self.envelopes[joint].items())
        }


@lru_cache(maxsize=256)
def derive(
    table: str, sex: str, seated: Posture, seat_off: Posture, standing: Posture, trajectory: Trajectory
) -> Law:
    """Return the law for the table's proportions moving through the given postures.

    Derived once per (table, sex, posture set, trajectory) and cached: both trajectories
    depend on time only through s and on the body only through its proportions, so the
    lines are exact for every patient of the table.
    """
    return law_of(unit_rise(table_unit(table, sex), seated, seat_off, standing, trajectory))


def law_of(unit: UnitRise, device: DeviceLines | None = None) -> Law:
    """Return the law of one unit rise: its own upper envelopes, split with a device's term if given."""
    return Law(
        {
            joint: {p: fit_envelope(unit, p, j, device=device) for p in (1, 2) if LOADED[p][j]}
            for j, joint in enumerate(JOINTS)
        },
        device_mass_kg=0.0 if device is None else device.mass_kg,
    )
