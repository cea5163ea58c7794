"""The device's controller: what it commands, and its PD gains.

The patient gives (1 - assist_fraction) of the planned net moment, feed-forward. The
device's command for the joint is, for ``computed_torque``, the rest of the planned inverse
dynamics (assist_fraction of the planned moment plus armature times the planned
acceleration) plus PD on the error; for ``pd``, the PD alone (gravity left to the error, as
plain position control does). PD gains follow from a bandwidth f and damping ratio zeta on
each joint's inertia I at seat-off (the mass matrix's diagonal, armature included):
Kp = I (2 pi f)^2, Kd = 2 zeta I (2 pi f), both legs together. Each actuator gives
leg_share of the command.

The controller is digital at ``sample_rate_hz``: it reads the state at each sample and holds
its torque until the next (zero-order hold).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final, Literal

import numpy as np

from estimator.estimate.compute import Estimate
from estimator.mechanics import engine
from estimator.mechanics.dynamics import FloatArray

ControllerKind = Literal["computed_torque", "pd"]
CONTROLLERS: Final[tuple[ControllerKind, ...]] = ("computed_torque", "pd")


@dataclass(frozen=True)
class Controller:
    """How the device follows the plan."""

    #: "computed_torque" (planned inverse dynamics plus PD) or "pd" (PD alone).
    kind: ControllerKind = "computed_torque"
    #: Closed-loop bandwidth the derived gains aim at. [Hz]
    bandwidth_hz: float = 4.0
    #: Damping ratio the derived gains aim at. [-]
    damping_ratio: float = 1.0
    #: Proportional gains per joint (ankle, knee, hip), both legs together; None:
    #: derived. [N*m/rad]
    kp_nm_per_rad: tuple[float | None, float | None, float | None] = (None, None, None)
    #: Derivative gains per joint (ankle, knee, hip), both legs together; None:
    #: derived. [N*m*s/rad]
    kd_nm_s_per_rad: tuple[float | None, float | None, float | None] = (None, None, None)


def gains(model: Any, result: Estimate, controller: Controller) -> tuple[FloatArray, FloatArray]:
    """Return Kp and Kd per joint: given, or from bandwidth and damping on the inertia at seat-off.

    [N*m/rad], [N*m*s/rad], (3,) each, both legs together; ``model`` is the three-joint
    Pinocchio model (armature included).
    """
    pin = engine.require()
    inertia = np.diag(pin.crba(model, model.createData(), result.scenario.seat_off.q.copy())).copy()
    omega = 2.0 * math.pi * controller.bandwidth_hz
    kp = [inertia[j] * omega**2 if k is None else k for j, k in enumerate(controller.kp_nm_per_rad)]
    kd = [
        2.0 * controller.damping_ratio * inertia[j] * omega if k is None else k
        for j, k in enumerate(controller.kd_nm_s_per_rad)
    ]
    return np.array(kp), np.array(kd)
