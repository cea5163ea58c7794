"""The planned rise sampled at the controller's rate: what the device's controller follows.

Per powered joint, at every controller sample from the start of phase 1 to standing: the
planned angle and angular velocity, and the feed-forward torque of one actuator, joint
side,

    feed-forward = planned net moment x leg share x assist fraction,

the physical share of the moment that actuator is to supply (``Rating.actuator_share``),
without the safety factor: the safety factor sizes a motor against what the model does
not know, and is no torque the patient needs. The rotor's own inertia torque is not in
it either: it is the drive's to add, from its own inertia. Signs are the reported
moments' (docs/design/physics.md: plantarflexor, extensor positive); in phase 1 the seat
carries ankle and knee and their feed-forward is 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from estimator.errors import InputError
from estimator.estimate.compute import Estimate
from estimator.fit.fitting import Fit, powered_shares
from estimator.joints import JOINTS, LOADED
from estimator.mechanics.dynamics import FloatArray, joint_moments
from estimator.simulate import SAMPLE_RATE_LIMITS_HZ


@dataclass(frozen=True)
class Setpoints:
    """The planned rise at the controller's samples, per powered joint (module notes)."""

    #: The controller's rate. [Hz]
    control_rate_hz: float
    #: Sample times from the start of phase 1, every 1 / rate, standing last. [s], (n,)
    time_s: FloatArray
    #: 1 in the seated lean, 2 from seat-off on. (n,)
    phase: NDArray[np.int_]
    #: Per powered joint its planned angle (docs/design/physics.md, Angles). [deg], (n,) each
    angle_deg: dict[str, FloatArray]
    #: Per powered joint its planned angular velocity. [deg/s], (n,) each
    speed_deg_s: dict[str, FloatArray]
    #: Per powered joint one actuator's feed-forward torque, joint side. [N*m], (n,) each
    feedforward_nm: dict[str, FloatArray]


def setpoints(source: Fit | Estimate, control_rate_hz: float) -> Setpoints:
    """Return the planned rise of a fit (at its settings) or of an estimate, at ``control_rate_hz``.

    A fit gives its powered joints with each actuator's share; an estimate all three
    joints, each at its own rating's share.

    Raises
    ------
    InputError
        For a rate outside :data:`estimator.simulate.SAMPLE_RATE_LIMITS_HZ`.
    """
    lo, hi = SAMPLE_RATE_LIMITS_HZ
    if not lo <= control_rate_hz <= hi:
        raise InputError("control_rate_hz", f"must lie within {lo:g}-{hi:g} Hz")
    result = source.estimate if isinstance(source, Fit) else source
    sc = result.scenario
    time_s = sample_times(sc.duration_s, control_rate_hz)
    motion = sc.motion_at(time_s)
    moment = joint_moments(sc.chain, motion.q, motion.qd, motion.qdd, sc.gravity)
    seated = time_s < sc.phase1_duration_s
    shares = powered_shares(source)
    index = {j: JOINTS.index(j) for j in shares}
    return Setpoints(
        control_rate_hz=control_rate_hz,
        time_s=time_s,
        phase=np.where(seated, 1, 2),
        angle_deg={j: np.degrees(motion.q[:, k]) for j, k in index.items()},
        speed_deg_s={j: np.degrees(motion.qd[:, k]) for j, k in index.items()},
        feedforward_nm={
            j: np.where(seated & (not LOADED[1][k]), 0.0, moment[:, k] * shares[j]) for j, k in index.items()
        },
    )


def sample_times(duration_s: float, rate_hz: float) -> FloatArray:
    """Return every 1 / ``rate_hz`` from 0 up to ``duration_s``, and ``duration_s`` itself last. [s]"""
    steps = math.floor(duration_s * rate_hz + 1e-9)
    times = np.arange(steps + 1) / rate_hz
    if duration_s - times[-1] > 1e-9 / rate_hz:
        times = np.append(times, duration_s)
    return np.asarray(times, dtype=np.float64)
