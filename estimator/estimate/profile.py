"""What the pictures and downloads show: the rise sampled, and the postures drawn.

The same for a modelled and a recorded rise: both are read from the estimate's phases on
the analysis grid, every :data:`estimator.motion.unit_rise.PROFILE_STRIDE`-th instant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from estimator.estimate.compute import Estimate
from estimator.joints import LOADED
from estimator.mechanics.dynamics import Chain, FloatArray, centre_of_mass, joint_positions
from estimator.motion.posture import HIP_ABOVE_SEAT_PER_H, Posture
from estimator.motion.unit_rise import profile_instants


@dataclass(frozen=True)
class Profile:
    """The rise sampled for plots and downloads (NaN where a value is undefined)."""

    #: From the start of phase 1; ndarray (n,). [s]
    time_s: FloatArray
    #: 1 or 2; ndarray (n,).
    phase: FloatArray
    #: Ankle dorsiflexion, knee flexion, hip flexion; ndarray (n, 3). [deg]
    angles_deg: FloatArray
    #: Net joint moments, both legs; NaN for ankle and knee in phase 1; ndarray (n, 3). [N*m]
    moment_nm: FloatArray
    #: Centre of pressure relative to the ankle; NaN in phase 1, and where the floor would have
    #: to pull; ndarray (n,). [m]
    cop_m: FloatArray


def profile(result: Estimate) -> Profile:
    """Return the rise every PROFILE_STRIDE-th analysis instant; seat-off appears once, in phase 2."""
    one, two = result.phases
    k1, k2 = profile_instants(len(one.time_s), len(two.time_s))
    t1, q1, m1 = one.time_s[k1], one.samples.q[k1], one.moment[k1]
    t2, q2, m2 = two.time_s[k2], two.samples.q[k2], two.moment[k2]
    m1 = np.where(np.array(LOADED[1]), m1, np.nan)
    return Profile(
        time_s=np.concatenate([t1, t2]),
        phase=np.concatenate([np.full(len(t1), 1.0), np.full(len(t2), 2.0)]),
        angles_deg=np.degrees(np.concatenate([q1, q2])),
        moment_nm=np.concatenate([m1, m2]),
        cop_m=np.concatenate([np.full(len(t1), np.nan), result.phase2_cop_m]),
    )


@dataclass(frozen=True)
class PostureGeometry:
    """Where a posture puts the body, for drawing: x forward from the ankle, z up from the floor."""

    #: Ankle, knee, hip and the HAT's top end (vertex); ndarray (4, 2). [m]
    points: FloatArray
    #: Centre of mass of the three links; ndarray (2,). [m]
    com: FloatArray
    #: Centre of pressure along x when the body stands still on its feet in this posture (under
    #: the centre of mass); None when seated (the seat carries part of it). [m]
    cop_m: float | None
    #: Seat surface under the hip while seated. [m]
    seat_height_m: float | None


def joints_and_com(chain: Chain, postures: tuple[Posture, ...]) -> tuple[FloatArray, FloatArray]:
    """Return ``postures``' ankle, knee, hip and HAT top (p, 4, 2) and centre of mass (p, 2).

    Relative to the ankle. [m]
    """
    q = np.stack([posture.q for posture in postures])
    return joint_positions(chain, q), centre_of_mass(chain, q)


def posture_geometry(result: Estimate) -> dict[str, PostureGeometry]:
    """Return the seated, seat-off and standing postures at the patient's proportions."""
    sc = result.scenario
    lift = np.array([0.0, sc.body.foot.ankle_height_m])
    points, com = joints_and_com(sc.chain, (sc.seated, sc.seat_off, sc.standing))
    points, com = points + lift, com + lift
    seat_gap = HIP_ABOVE_SEAT_PER_H * sc.height_m
    return {
        "seated": PostureGeometry(points[0], com[0], None, float(points[0, 2, 1] - seat_gap)),
        "seat_off": PostureGeometry(points[1], com[1], float(com[1, 0]), float(points[0, 2, 1] - seat_gap)),
        "standing": PostureGeometry(points[2], com[2], float(com[2, 0]), None),
    }
