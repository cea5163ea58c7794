"""The simpler models the field also uses, on the same motion: ankle moments to compare.

- Telescopic inverted pendulum (TIP; Papa E, Cappozzo A 1999, J Biomech 32:1205-1212): the
  whole body as a point mass at its centre of mass on a massless leg of varying length
  from the ankle. Moment balance about the ankle gives the plantarflexor moment

      M_tip = m g x + m (x z'' - z x''),

  and the leg force is the floor force along the leg, F . c / |c|, with F = m (c'' + g z).
- Single inverted pendulum (SIP; e.g. Winter DA 1995, Gait Posture 3:193-214, for quiet
  standing): the same point mass on a rigid leg of fixed length l (here the mean distance
  from ankle to centre of mass over the rise), at the leg angle theta of the centre of mass:

      M_sip = m g l sin(theta) - m l^2 theta''.

Both take the three links' centre of mass (x forward, z up from the ankle) from the same
joint motion as the three-link model; the three-link moment adds what the point mass
leaves out: the segments' rotation about their own centres and their relative motion.
Only phase 2 counts: in phase 1 the seat carries part of the weight.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from estimator.mechanics.dynamics import STANDARD_GRAVITY, Chain, FloatArray, centre_of_mass
from estimator.motion.scenario import Phase


@dataclass(frozen=True)
class SimplerModels:
    """Peak ankle moments of the simpler models beside the three-link one, phase 2."""

    #: The three-link model's largest |plantarflexor moment|. [N*m]
    three_link_ankle_nm: float
    #: The TIP's largest |plantarflexor moment|. [N*m]
    tip_ankle_nm: float
    #: The SIP's largest |plantarflexor moment|. [N*m]
    sip_ankle_nm: float
    #: Largest TIP leg force. [N]
    tip_leg_force_n: float
    #: (TIP - three-link) / three-link. [%]
    tip_difference_percent: float
    #: (SIP - three-link) / three-link. [%]
    sip_difference_percent: float


def tip(
    chain: Chain, phase: Phase, gravity: float = STANDARD_GRAVITY, com: FloatArray | None = None
) -> tuple[FloatArray, FloatArray]:
    """Return the TIP's ankle moment [N*m] and leg force [N] along ``phase``, each (n,).

    ``com`` is the chain's centre of mass along the phase, if already known.
    """
    mass = float(chain.total_mass)
    c = centre_of_mass(chain, phase.samples.q) if com is None else com
    accel = phase.floor / mass - np.array([0.0, gravity])
    x, z = c[:, 0], c[:, 1]
    moment = mass * gravity * x + mass * (x * accel[:, 1] - z * accel[:, 0])
    leg = np.sum(phase.floor * c, axis=1) / np.hypot(c[:, 0], c[:, 1])
    return np.asarray(moment), np.asarray(leg)


def single_pendulum(
    chain: Chain, phase: Phase, gravity: float = STANDARD_GRAVITY, com: FloatArray | None = None
) -> FloatArray:
    """Return the SIP's ankle moment along ``phase``. [N*m], (n,)

    theta'' is taken by second-order finite differences on the phase's uniform grid; ``com``
    is the chain's centre of mass along the phase, if already known.
    """
    mass = float(chain.total_mass)
    c = centre_of_mass(chain, phase.samples.q) if com is None else com
    theta = np.arctan2(c[:, 0], c[:, 1])
    length = float(np.mean(np.hypot(c[:, 0], c[:, 1])))
    t = phase.time_s
    dt = float(t[-1] - t[0]) / (len(t) - 1)  # uniform: a scalar spacing is exact and cheaper
    theta_dd = np.gradient(np.gradient(theta, dt, edge_order=2), dt, edge_order=2)
    return np.asarray(mass * gravity * length * np.sin(theta) - mass * length**2 * theta_dd)


def compare(chain: Chain, phase2: Phase, gravity: float = STANDARD_GRAVITY) -> SimplerModels:
    """Return the simpler models' peaks beside the three-link ankle's, over ``phase2``."""
    three = float(np.max(np.abs(phase2.moment[:, 0])))
    com = centre_of_mass(chain, phase2.samples.q)
    tip_moment, leg = tip(chain, phase2, gravity, com)
    sip_moment = single_pendulum(chain, phase2, gravity, com)
    tip_peak, sip_peak = float(np.max(np.abs(tip_moment))), float(np.max(np.abs(sip_moment)))
    return _beside(three, tip_peak, sip_peak, float(np.max(leg)))


def _beside(three: float, tip_peak: float, sip_peak: float, leg_force: float) -> SimplerModels:
    """Return the peaks as :class:`SimplerModels`, each pendulum against the three links."""
    scale = three if three > 0 else 1.0
    return SimplerModels(
        three_link_ankle_nm=three,
        tip_ankle_nm=tip_peak,
        sip_ankle_nm=sip_peak,
        tip_leg_force_n=leg_force,
        tip_difference_percent=100.0 * (tip_peak - three) / scale,
        sip_difference_percent=100.0 * (sip_peak - three) / scale,
    )
