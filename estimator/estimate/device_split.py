"""A worn device's split of the closed-form law's lines: the patient's term and the device's.

A patient wearing a device (docs/design/device.md) has proportions of their own: the device's
mass is fixed in kg, not a share of M. Their law is the upper envelope of their own unit
rise (:func:`estimator.estimate.closed_form.law_of`), with the same tolerance. The moments
are linear in every mass on a given motion, so each kept line, the combined chain's
M g H (A_i + lambda B_i), splits on that same motion into the patient's part and the device's:

    M g H (A_i + lambda B_i) = g H [M (a_i + lambda b_i) + m_d (c_i + lambda e_i)],

with c_i, e_i the moments of the device's parts alone (a chain of them, per kg of its
moving mass m_d, :func:`estimator.device.worn_body.device_body`) at the line's instant, and
a_i, b_i those of the patient's own links as worn (a prosthesis' replaced segments gone,
:func:`estimator.device.worn_body.worn_patient`), per kg of M, on the same motion. The
equation shows the device's term so a technician sees what the device costs; the four
coefficients are rounded and the rounded split is the law used. They are computed at the
kept lines' instants only (:meth:`DeviceLines.at`): each instant's moments are its own row
of the dynamics, so they are those of the whole grid's, a few dozen rows instead of 1025.
"""

from __future__ import annotations

from dataclasses import dataclass

from estimator.body.anthropometry import Body
from estimator.mechanics.dynamics import Chain, FloatArray, gravity_moments, joint_moments
from estimator.mechanics.peaks import IndexArray
from estimator.motion.unit_rise import UnitRise


@dataclass(frozen=True, eq=False)
class DeviceLines:
    """A worn device's share of a unit rise's lines, to split the law (module notes); by identity."""

    #: m_d, the device's moving mass. [kg]
    mass_kg: float
    #: m_d / M. [-]
    ratio: float
    #: The unit rise whose motion both chains move through.
    unit: UnitRise
    #: The patient's own links as worn, per kg of M and per m of H.
    patient: Chain
    #: The device's parts alone, per kg of m_d and per m of H.
    device: Chain

    def at(self, phase: int, instants: IndexArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Return a, b, c and e at grid ``instants`` of ``phase``, (m, 3) each. [-]

        a and b: the patient's own links' gravity moments per M g H and inertial moments
        per M H^2 / T^2; c and e: the device's parts', per kg of m_d instead of M (module notes).
        """
        motion = self.unit.phase(phase).motion
        q, qd, qdd = motion.q[instants], motion.qd[instants], motion.qdd[instants]
        a, c = (gravity_moments(chain, q, gravity=1.0) for chain in (self.patient, self.device))
        b, e = (joint_moments(chain, q, qd, qdd, gravity=0.0) for chain in (self.patient, self.device))
        return a, b, c, e


def device_lines(
    unit: UnitRise, patient: Body, device: Body, body_mass_kg: float, height_m: float
) -> DeviceLines | None:
    """Return a worn device's split of ``unit``'s lines; None when its parts on the links weigh nothing.

    ``patient`` and ``device`` are, at full size, the patient's links as the device leaves
    them and the device's parts alone (:func:`estimator.device.worn_body.worn_patient`,
    :func:`estimator.device.worn_body.device_body`), on the patient of ``body_mass_kg`` and
    ``height_m`` whose worn proportions ``unit`` holds. Each is moved through ``unit``'s own
    motion: a, b per kg of M, c, e per kg of the device's moving mass.
    """
    device_chain = Chain.from_body(device)
    m_d = float(device_chain.total_mass)
    if m_d <= 0.0:
        return None
    return DeviceLines(
        mass_kg=m_d,
        ratio=m_d / body_mass_kg,
        unit=unit,
        patient=_per_unit(Chain.from_body(patient), body_mass_kg, height_m),
        device=_per_unit(device_chain, m_d, height_m),
    )


def _per_unit(chain: Chain, mass_kg: float, height_m: float) -> Chain:
    """Return ``chain`` per kg of ``mass_kg`` and per m of ``height_m``."""
    return Chain(
        mass=chain.mass / mass_kg,
        length=chain.length / height_m,
        com=chain.com / height_m,
        inertia=chain.inertia / (mass_kg * height_m**2),
    )
