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
coefficients are rounded and the rounded split is the law used.
"""

from __future__ import annotations

from dataclasses import dataclass

from estimator.body.anthropometry import Body
from estimator.mechanics.dynamics import Chain, FloatArray, gravity_moments, joint_moments
from estimator.motion.unit_rise import UnitRise


@dataclass(frozen=True)
class DeviceLines:
    """A worn device's share of a unit rise's lines, to split the law (module notes)."""

    #: m_d, the device's moving mass. [kg]
    mass_kg: float
    #: m_d / M. [-]
    ratio: float
    #: Per phase, c: the gravity moments of the device's parts alone per kg of m_d (per m_d g H)
    #: on the unit rise's own motion; tuple of ndarray (n, 3). [-]
    gravity: tuple[FloatArray, FloatArray]
    #: Per phase, e: the inertial moments of the device's parts alone per kg of m_d (per m_d H^2
    #: / T^2) on the unit rise's own motion; tuple of ndarray (n, 3). [-]
    inertial: tuple[FloatArray, FloatArray]
    #: Per phase, a: the gravity moments of the patient's own links as worn, per kg of M, on the
    #: same motion; tuple of ndarray (n, 3). [-]
    patient_gravity: tuple[FloatArray, FloatArray]
    #: Per phase, b: the inertial moments of the patient's own links as worn, per kg of M, on
    #: the same motion; tuple of ndarray (n, 3). [-]
    patient_inertial: tuple[FloatArray, FloatArray]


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
    a, b = _unit_moments(unit, Chain.from_body(patient), body_mass_kg, height_m)
    c, e = _unit_moments(unit, device_chain, m_d, height_m)
    return DeviceLines(
        mass_kg=m_d, ratio=m_d / body_mass_kg, gravity=c, inertial=e, patient_gravity=a, patient_inertial=b
    )


def _unit_moments(
    unit: UnitRise, chain: Chain, mass_kg: float, height_m: float
) -> tuple[tuple[FloatArray, FloatArray], tuple[FloatArray, FloatArray]]:
    """Return per phase ``chain``'s gravity and inertial moments on ``unit``'s motion, per kg and m."""
    per_kg = Chain(
        mass=chain.mass / mass_kg,
        length=chain.length / height_m,
        com=chain.com / height_m,
        inertia=chain.inertia / (mass_kg * height_m**2),
    )
    g1, g2 = (gravity_moments(per_kg, ph.motion.q, gravity=1.0) for ph in unit.phases)
    i1, i2 = (
        joint_moments(per_kg, ph.motion.q, ph.motion.qd, ph.motion.qdd, gravity=0.0) for ph in unit.phases
    )
    return (g1, g2), (i1, i2)
