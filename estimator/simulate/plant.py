"""The plant: the estimate's chain in Pinocchio, with the rotors as armature, and each phase's plan.

The plant is the estimate's own three-link chain as the URDF export describes it
(:func:`estimator.export.formats.to_urdf`), loaded into Pinocchio (Carpentier et al. 2019), with
each joint's reflected rotor inertia as its armature,

    armature_j = J_rotor n^2 / leg_share,

J_rotor n^2 per actuator and 1 / leg_share actuators sharing the joint (two for a bilateral
device). Forward dynamics are ``pinocchio.aba``; in phase 1 the seat holds shank and thigh,
so the plant is the trunk alone on a hip at its seated place (``pinocchio.buildReducedModel``
with ankle and knee locked), and in phase 2 and the hold after it, all three joints.

Torques are generalised forces in the engine's sense (dorsiflexion and flexion positive,
the opposite of the reported moments), both legs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from estimator.errors import InputError
from estimator.estimate.compute import Estimate
from estimator.export.formats import to_urdf
from estimator.mechanics import engine
from estimator.mechanics.dynamics import FloatArray, joint_moments, mass_matrix
from estimator.simulate.controller import ControllerKind
from estimator.simulate.motor import Actuator
from estimator.sizing.duty import Motor

#: Most RK4 steps one simulation may take (the default takes 4,300): a stiffer loop is
#: refused rather than run for minutes.
MAX_STEPS: Final = 40_000
#: RK4 steps are kept to h |lambda| <= this on the loop's fastest mode (its stable reach is 2.79).
RK4_REACH: Final = 2.0
#: Hip index: the one joint of phase 1.
HIP: Final = 2

#: Forward dynamics: (q, qd, tau) to qdd of the joints a phase moves.
Forward = Callable[[FloatArray, FloatArray, FloatArray], FloatArray]


@dataclass(frozen=True)
class Device:
    """The device as the loop sees it: its controller, gains, rotors and actuators."""

    #: The controller's kind ("computed_torque" or "pd").
    kind: ControllerKind
    #: Leg share: what one actuator gives of the command. [-]
    share: float
    #: Reflected rotor inertia per joint, all its actuators; ndarray (3,). [kg*m^2]
    armature: FloatArray
    #: Proportional gains, both legs together; ndarray (3,). [N*m/rad]
    kp: FloatArray
    #: Derivative gains, both legs together; ndarray (3,). [N*m*s/rad]
    kd: FloatArray
    #: Per joint (ankle, knee, hip).
    actuators: list[Actuator]


def armature(motors: list[Motor], leg_share: float) -> FloatArray:
    """Return each joint's reflected rotor inertia, J_rotor n^2 / leg_share. [kg*m^2], (3,)"""
    return np.array([m.rotor_inertia_kg_m2 * m.gear_ratio**2 / leg_share for m in motors])


def models(result: Estimate, armature: FloatArray) -> tuple[Any, Any]:
    """Return the Pinocchio models of phase 2 (three joints) and phase 1 (the hip on the seated legs)."""
    pin = engine.require()
    model = pin.buildModelFromXML(to_urdf(result))
    # URDF carries no gravity (estimator.export.formats).
    model.gravity = pin.Motion(np.array([0.0, 0.0, -engine.GRAVITY]), np.zeros(3))
    model.armature = armature.copy()
    locked = [model.getJointId(name) for name in engine.JOINT_NAMES[:HIP]]
    seated = pin.buildReducedModel(model, locked, result.scenario.seated.q.copy())
    seated.armature = armature[HIP:].copy()
    return model, seated


def forward_dynamics(model: Any) -> Forward:
    """Return ``model``'s forward dynamics (``pinocchio.aba`` on its own data)."""
    pin = engine.require()
    data = model.createData()

    def forward(q: FloatArray, qd: FloatArray, tau: FloatArray) -> FloatArray:
        return np.asarray(pin.aba(model, data, q, qd, tau))

    return forward


def steps(duration_s: float, rate_hz: float) -> tuple[int, float]:
    """Return a whole number of steps of about 1 / rate_hz over ``duration_s``, and their length. [s]"""
    n = max(1, round(duration_s * rate_hz))
    return n, duration_s / n


def _substeps(result: Estimate, q: FloatArray, joints: list[int], device: Device, h: float) -> int:
    """Return how many RK4 steps each sample interval needs for the loop's fastest mode.

    The closed loop linearised about the planned postures ``q`` (m, 3), x' = A x with
    A = [[0, 1], [-M^-1 Kp, -M^-1 Kd]] on the moving ``joints``; RK4 is stable for h |lambda|
    up to about 2.8 (on the negative real axis), kept to :data:`RK4_REACH`.
    """
    mass = mass_matrix(result.scenario.chain, q)[:, joints][:, :, joints] + np.diag(device.armature[joints])
    inverse = np.linalg.inv(mass)
    n = len(joints)
    a = np.zeros((len(q), 2 * n, 2 * n))
    a[:, :n, n:] = np.eye(n)
    a[:, n:, :n] = -inverse * device.kp[joints]
    a[:, n:, n:] = -inverse * device.kd[joints]
    fastest = float(np.abs(np.linalg.eigvals(a)).max())
    return max(1, math.ceil(h * fastest / RK4_REACH))


@dataclass(frozen=True)
class Phase:
    """One phase as the integrator runs it: its joints, dynamics and the plan at every stage.

    Plan arrays hold the instants t_k + i h / (2 m), i = 0..2m, of every sample interval k
    (m RK4 steps of h / m each, at their starts, midpoints and ends), shared between
    neighbouring intervals: index 2 m k + i.
    """

    joints: list[int]
    forward: Forward
    time_s: FloatArray  # (n,) the samples
    step_s: float  # h
    substeps: int  # m
    base: list[list[float]]  # feed-forward + Kp q_plan + Kd qd_plan of the device, per stage
    patient: list[list[float]]  # the patient's torque, per stage
    planned: FloatArray  # (n, 3) the plan at the samples


@dataclass(frozen=True)
class Span:
    """Which joints a phase moves, under which dynamics, over which time. [s]"""

    joints: list[int]
    forward: Forward
    start_s: float
    duration_s: float
    last: bool  # the simulation's last phase: it ends on a sample of its own


def plan(result: Estimate, device: Device, span: Span, rate_hz: float, budget: int) -> Phase:
    """Return one phase's samples and its plan: the estimate's motion, or standing still past its end.

    ``budget`` is how many RK4 steps the phase may take.

    Raises
    ------
    InputError
        When the loop is too stiff to integrate within ``budget``.
    """
    sc = result.scenario
    start_s, duration_s, joints = span.start_s, span.duration_s, span.joints
    n, h = steps(duration_s, rate_hz)
    samples = np.asarray(start_s + h * np.arange(n + int(span.last)), dtype=np.float64)
    if start_s >= sc.duration_s:
        q_plan = np.broadcast_to(sc.standing.q, (len(samples), 3)).copy()
    else:
        q_plan = sc.motion_at(samples).q
    m = _substeps(result, q_plan, joints, device, h)
    if m * n > budget:
        raise InputError(
            "controller",
            f"these gains make the loop so stiff that it needs {m} integration steps per sample, "
            f"more than {MAX_STEPS} in all: lower the gains or the bandwidth",
        )
    stages = np.asarray(start_s + (h / (2 * m)) * np.arange(2 * m * n + 1), dtype=np.float64)
    if start_s >= sc.duration_s:
        q = np.broadcast_to(sc.standing.q, (len(stages), 3)).copy()
        qd = qdd = np.zeros_like(q)
    else:
        motion = sc.motion_at(np.minimum(stages, start_s + duration_s))
        q, qd, qdd = motion.q, motion.qd, motion.qdd
    links = -joint_moments(sc.chain, q, qd, qdd, sc.gravity)
    assist = result.request.rating.assist_fraction
    feedforward = (
        assist * links + device.armature * qdd if device.kind == "computed_torque" else np.zeros_like(q)
    )
    base = feedforward + device.kp * q + device.kd * qd
    return Phase(
        joints=joints,
        forward=span.forward,
        time_s=samples,
        step_s=h,
        substeps=m,
        base=base[:, joints].tolist(),
        patient=((1.0 - assist) * links)[:, joints].tolist(),
        planned=q_plan,
    )
