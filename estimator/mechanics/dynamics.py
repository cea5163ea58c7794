"""Inverse dynamics of the planar three-link chain (shank, thigh, HAT) on a fixed foot.

Derivation (Lagrange's equations; the same form as Winter 2009 ch. 5's link-segment model,
written for absolute angles as in Spong, Hutchinson & Vidyasagar 2006, Robot Modeling and
Control, sec. 7.4). Let phi_a be the tilt of link a from vertical, positive with its top end
forward (x anterior, z up, origin at the ankle): phi = A q with q = (ankle dorsiflexion,
knee flexion, hip flexion) and

    A = [[1, 0, 0], [1, -1, 0], [1, -1, 1]].

Link a carries mass m_a, its centre of mass r_a from its lower joint, length L_a and inertia
I_a about its centre of mass. The centre of mass of link i is at

    p_i = sum_a l_ia u(phi_a),  u(phi) = (sin phi, cos phi),
    l_ia = L_a (a < i), r_a (a = i), 0 (a > i).

With mu_ab = sum_i m_i l_ia l_ib and nu_a = sum_i m_i l_ia, the kinetic energy is
T = 1/2 phi_dot' D phi_dot with D_ab = mu_ab cos(phi_a - phi_b) + delta_ab I_a, the potential
energy V = g sum_a nu_a cos(phi_a), and Lagrange's equations give the generalised forces
conjugate to phi:

    Q_a = sum_b D_ab phi_ddot_b + sum_b mu_ab sin(phi_a - phi_b) phi_dot_b^2 - g nu_a sin(phi_a).

By virtual work the joint-space generalised forces are tau = A' Q; tau is positive in the
direction of dorsiflexion and flexion. The reported net joint moments (docs/design/physics.md: ankle
plantarflexor, knee and hip extensor positive) are therefore ``-tau``. The floor force on
the three links is the rate of change of their linear momentum plus their weight.

Every function broadcasts over leading axes: one sample, a motion (n, 3), or many patients
(p, n, 3), with chain parameters shaped (3,) or (p, 3) to match.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Final

import numpy as np
from numpy.typing import NDArray

from estimator.body.anthropometry import Body

FloatArray = NDArray[np.float64]

#: Standard gravity (ISO 80000-3). [m/s^2]
STANDARD_GRAVITY: Final = 9.80665

#: Tilts from joint angles: phi = JOINT_TO_TILT @ q (docs/design/physics.md, "Angles").
JOINT_TO_TILT: Final = np.array([[1.0, 0.0, 0.0], [1.0, -1.0, 0.0], [1.0, -1.0, 1.0]])


@dataclass(frozen=True)
class Chain:
    """Lumped link parameters of the three-link chain (both legs together)."""

    #: Link masses: two shanks, two thighs, HAT; ndarray (..., 3). [kg]
    mass: FloatArray
    #: Joint-to-joint lengths; only shank and thigh enter the dynamics; ndarray (..., 3). [m]
    length: FloatArray
    #: Centre of mass from the link's lower joint (ankle, knee, hip); ndarray (..., 3). [m]
    com: FloatArray
    #: Moment of inertia about the centre of mass, sagittal axis; ndarray (..., 3). [kg*m^2]
    inertia: FloatArray

    @classmethod
    def from_body(cls, body: Body) -> Chain:
        """Return the lumped chain of ``body`` (legs doubled, CoM from the lower joint)."""
        s, t, h = body.shank, body.thigh, body.hat
        return cls(
            mass=np.array([2.0 * s.mass_kg, 2.0 * t.mass_kg, h.mass_kg]),
            length=np.array([s.length_m, t.length_m, h.length_m]),
            com=np.array([s.length_m - s.com_m, t.length_m - t.com_m, h.com_m]),
            inertia=np.array([2.0 * s.inertia_kg_m2, 2.0 * t.inertia_kg_m2, h.inertia_kg_m2]),
        )

    @classmethod
    def stack(cls, chains: list[Chain]) -> Chain:
        """Return the chains as one, each parameter (k, 3): k bodies evaluated at once."""
        return cls(
            mass=np.stack([c.mass for c in chains]),
            length=np.stack([c.length for c in chains]),
            com=np.stack([c.com for c in chains]),
            inertia=np.stack([c.inertia for c in chains]),
        )

    @property
    def total_mass(self) -> FloatArray:
        """Mass of the three links. [kg], shape (...)"""
        return np.asarray(np.sum(self.mass, axis=-1))

    def lever_arms(self) -> FloatArray:
        """Return l_ia, the lever arm of tilt a in the position of CoM i. [m], (..., 3, 3)"""
        m = self.mass.shape[:-1]
        lever = np.zeros((*m, 3, 3))
        for i in range(3):
            lever[..., i, :i] = self.length[..., :i]
            lever[..., i, i] = self.com[..., i]
        return lever

    @cached_property
    def coupling(self) -> tuple[FloatArray, FloatArray]:
        """(mu, nu): mu_ab = sum_i m_i l_ia l_ib [kg*m^2] and nu_a = sum_i m_i l_ia [kg*m]."""
        lever = self.lever_arms()
        weighted = self.mass[..., :, None] * lever
        mu = np.einsum("...ia,...ib->...ab", weighted, lever)
        nu = np.sum(weighted, axis=-2)
        return mu, nu


def tilts(q: FloatArray) -> FloatArray:
    """Return segment tilts from vertical, top end forward positive. [rad], shape of q."""
    return np.asarray(q @ JOINT_TO_TILT.T)


def _tilt_mass_matrix(chain: Chain, phi: FloatArray) -> FloatArray:
    mu, _ = chain.coupling
    diff = phi[..., :, None] - phi[..., None, :]
    inertia = chain.inertia[..., None, :] * np.eye(3)
    return np.asarray(mu[..., None, :, :] * np.cos(diff) + inertia[..., None, :, :])


def mass_matrix(chain: Chain, q: FloatArray) -> FloatArray:
    """Return the joint-space mass matrix A' D(phi) A. [kg*m^2], shape (..., n, 3, 3)"""
    d = _tilt_mass_matrix(chain, tilts(q))
    return np.asarray(JOINT_TO_TILT.T @ d @ JOINT_TO_TILT)


def generalised_forces(
    chain: Chain,
    q: FloatArray,
    qd: FloatArray,
    qdd: FloatArray,
    gravity: float = STANDARD_GRAVITY,
) -> FloatArray:
    """Return tau, the joint-space generalised forces (dorsiflexion and flexion positive).

    Parameters
    ----------
    chain : Chain
        Link parameters, (3,) or (..., 3) for the leading axes of q.
    q, qd, qdd : ndarray (..., n, 3)
        Joint angles [rad], velocities [rad/s] and accelerations [rad/s^2].
    gravity : float
        Gravitational acceleration along -z. [m/s^2]

    Returns
    -------
    tau : ndarray (..., n, 3)
        Generalised forces for ankle, knee, hip. [N*m]
    """
    mu, nu = chain.coupling
    phi = tilts(q)
    phid = tilts(qd)
    phidd = tilts(qdd)
    diff = phi[..., :, None] - phi[..., None, :]
    mu_n = mu[..., None, :, :]
    inertia = chain.inertia[..., None, :]
    q_tilt = (
        np.einsum("...ab,...b->...a", mu_n * np.cos(diff), phidd)
        + inertia * phidd
        + np.einsum("...ab,...b->...a", mu_n * np.sin(diff), phid**2)
        - gravity * nu[..., None, :] * np.sin(phi)
    )
    return np.asarray(q_tilt @ JOINT_TO_TILT)


def joint_moments(
    chain: Chain,
    q: FloatArray,
    qd: FloatArray,
    qdd: FloatArray,
    gravity: float = STANDARD_GRAVITY,
) -> FloatArray:
    """Return net joint moments: ankle plantarflexor, knee and hip extensor positive. [N*m]

    Shape (..., n, 3), both legs together; the moments the muscles or the device supply.
    """
    return -generalised_forces(chain, q, qd, qdd, gravity)


def gravity_moments(chain: Chain, q: FloatArray, gravity: float = STANDARD_GRAVITY) -> FloatArray:
    """Return the net joint moments that hold still postures against gravity. [N*m], (..., n, 3)

    ``joint_moments`` with zero velocity and acceleration, from its gravity term alone:
    ``-(A' Q)`` with ``Q_a = -g nu_a sin(phi_a)``.
    """
    _, nu = chain.coupling
    return np.asarray((gravity * nu[..., None, :] * np.sin(tilts(q))) @ JOINT_TO_TILT)


def floor_force(
    chain: Chain,
    q: FloatArray,
    qd: FloatArray,
    qdd: FloatArray,
    gravity: float = STANDARD_GRAVITY,
) -> FloatArray:
    """Return the force the floor supplies to the three links through the feet. [N], (..., n, 2)

    Columns are (F_x, F_z): the links' rate of change of momentum plus their weight.
    """
    _, nu = chain.coupling
    phi = tilts(q)
    phid = tilts(qd)
    phidd = tilts(qdd)
    nu_n = nu[..., None, :]
    fx = np.sum(nu_n * (np.cos(phi) * phidd - np.sin(phi) * phid**2), axis=-1)
    fz = np.sum(nu_n * (-np.sin(phi) * phidd - np.cos(phi) * phid**2), axis=-1)
    fz = fz + gravity * chain.total_mass[..., None]
    return np.stack([fx, fz], axis=-1)


def centre_of_mass(chain: Chain, q: FloatArray) -> FloatArray:
    """Return the whole-body (three-link) centre of mass relative to the ankle. [m], (..., n, 2)"""
    _, nu = chain.coupling
    phi = tilts(q)
    total = chain.total_mass[..., None]
    weights = nu[..., :, None]  # (..., 3, 1): the sum over the links as one product
    x = (np.sin(phi) @ weights)[..., 0] / total
    z = (np.cos(phi) @ weights)[..., 0] / total
    return np.stack([x, z], axis=-1)


def joint_positions(chain: Chain, q: FloatArray) -> FloatArray:
    """Return ankle, knee, hip and the HAT's top end relative to the ankle. [m], (..., n, 4, 2)"""
    phi = tilts(q)
    step = chain.length[..., None, :, None] * np.stack([np.sin(phi), np.cos(phi)], axis=-1)
    zeros = np.zeros_like(step[..., :1, :])
    return np.concatenate([zeros, np.cumsum(step, axis=-2)], axis=-2)
