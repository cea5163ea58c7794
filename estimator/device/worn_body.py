"""The patient wearing a device: the three links with the device's parts combined into them.

The combination (docs/design/device.md, "A device's own mass"). Each part is a rigid body on
one link, with mass m_i, centre s_i along the link and inertia J_i about its own centre.
A link that carries bodies i (the patient's segments and the device's parts, each counted
once per leg it is on) has

    M = sum m_i,   s = sum m_i s_i / M,   I = sum (J_i + m_i (s_i - s)^2),

the mass, the mass-weighted mean centre along the link and the inertia about that centre by
the parallel-axis theorem. This is exact for the planar chain: every term of the equations
of motion (``estimator.mechanics.dynamics``: mu, nu and the link inertias) is a sum over
the bodies on a link of m, m s and J + m s^2, which the three numbers above reproduce.

- A part on the shank, thigh or foot is per leg: ``legs: "both"`` puts it twice into the
  lumped chain, ``"one"`` once. A HAT part is counted once.
- A prosthesis (one leg) removes that leg's replaced biological segments and keeps the
  residual one above them, whole or shortened (:mod:`estimator.device.residual_limb`): with
  ``replaces: ["shank", "foot"]`` the lumped shank is the other leg's biological shank plus
  the prosthesis' shank parts, and the lumped thigh two thighs (one of them residual) plus
  the socket's thigh parts.
- The result is a :class:`~estimator.body.anthropometry.Body` whose each leg segment is half
  its lumped link, so ``Chain.from_body(worn.body)`` is the combined chain and every
  function of a body (resize, the unit rise, postures, the closed form, sensitivity) runs on
  it unchanged. Its ``com_m`` keeps the Body's convention (shank from the knee).

Feet parts: the foot is fixed to the floor, so a foot part's weight goes straight to the
floor and enters no joint moment; it does move the centre of pressure. Free body of the
feet (both together, fixed, massless but for the device's feet parts of total mass m_f at
mass-weighted x_f ahead of the ankle): the floor pushes with R at (x_cop, 0), the links push
on the feet at the ankle (0, h_a) with -F (F the floor force on the three links, the
links' momentum rate plus their weight) and the moment -M_pf (M_pf the plantarflexor
moment), gravity pulls m_f g down at x_f. Force balance: R_x = F_x, R_z = F_z + m_f g.
Moments about the ankle (counter-clockwise positive, x forward, z up):
x_cop R_z + h_a R_x - m_f g x_f - M_pf = 0, so

    x_cop = (M_pf - h_a F_x + m_f g x_f) / (F_z + m_f g),

which is docs/design/physics.md's massless-foot formula at m_f = 0. Still standing, it is
the mass-weighted mean of the links' centre of mass and the feet parts' x. Both added terms
are constants of the motion, so the CoP's numerator and denominator stay linear in
L = H / (g T2^2) and the fastest balanced rise is still found exactly. The worn body's foot
carries m_f and x_f (``Foot.device_mass_kg``, ``Foot.device_com_x_m``, which
:attr:`WornBody.feet_mass_kg` and :attr:`WornBody.feet_com_x_m` read), so every function
that reads a body's foot for the centre of pressure counts them.

The device alone (:func:`device_body`): the same parts lumped per link without the
patient's segments. The moments are linear in each link's m, m s and J + m s^2, so on any
one motion the worn chain's moments are the patient's remaining segments' plus these; the
closed form prints the device's term from them (``estimator.estimate.closed_form``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

from estimator.body.anthropometry import COM_REFERENCE, Body, Segment
from estimator.device.parts import PART_REFERENCE, Device, DevicePart
from estimator.device.residual_limb import FRUSTUM_COM_RANGE, residual_segment
from estimator.errors import InputError


@dataclass(frozen=True)
class WornBody:
    """The patient with the device on: the links the dynamics run on, and the feet parts."""

    #: Per-leg equivalent of the combined links: each leg segment is half its lumped link
    #: (``Chain.from_body(body)`` is the combined chain); ``foot`` is the patient's, with the
    #: feet parts' mass and centre in ``device_mass_kg`` and ``device_com_x_m``.
    body: Body
    #: The patient's own body, as resolved without the device.
    patient: Body
    #: The device worn.
    device: Device
    #: Link mass a prosthesis takes away: the replaced shank and the part of the residual
    #: segment the amputation took (the biological foot is massless in the dynamics and not
    #: counted). [kg]
    removed_mass_kg: float

    @property
    def feet_mass_kg(self) -> float:
        """Mass of the device's feet parts, every leg's; on the floor, in no joint moment. [kg]"""
        return self.body.foot.device_mass_kg

    @property
    def feet_com_x_m(self) -> float:
        """Their mass-weighted centre along x ahead of the ankle; 0 when they weigh nothing. [m]"""
        return self.body.foot.device_com_x_m

    @property
    def total_mass_kg(self) -> float:
        """The whole device's mass. [kg]"""
        return self.device.total_mass_kg

    @property
    def moving_mass_kg(self) -> float:
        """What the device puts on shank, thigh and HAT. [kg]"""
        return self.device.moving_mass_kg


#: A body on a link: (mass [kg], centre along the link in Body's convention [m], own
#: inertia [kg*m^2]), already multiplied by the number of legs it is on.
_Mass = tuple[float, float, float]


def wear(body: Body, device: Device) -> WornBody:
    """Return ``body`` wearing ``device``: the links combined with its parts (module notes).

    Raises
    ------
    InputError
        ``device.parts[i].com_from_joint_m`` for a part whose centre lies off its segment
        (beyond the patient's link, or off the foot between heel and toe);
        ``device.residual_length_fraction`` when the patient's residual segment has a centre
        of mass no tapered segment has.
    """
    for i, part in enumerate(device.parts):
        _check_on_segment(body, i, part)
    removed = 0.0
    links: dict[str, Segment] = {}
    for name in ("shank", "thigh"):
        segment = body.segment(name)
        masses, taken = _leg_masses(segment, name, device)
        removed += taken
        links[name] = _per_leg(segment.length_m, _combined([*masses, *_parts_on(body, name, device)]))
    hat = body.hat
    lumped_hat = _combined([(hat.mass_kg, hat.com_m, hat.inertia_kg_m2), *_parts_on(body, "hat", device)])
    feet = _parts_on(body, "foot", device)
    feet_mass = _added(m for m, _, _ in feet)
    feet_x = _added(m * x for m, x, _ in feet) / feet_mass if feet_mass > 0.0 else 0.0
    worn = Body(
        shank=links["shank"],
        thigh=links["thigh"],
        hat=Segment(lumped_hat[0], hat.length_m, lumped_hat[1], lumped_hat[2]),
        foot=replace(body.foot, device_mass_kg=feet_mass, device_com_x_m=feet_x),
    )
    return WornBody(body=worn, patient=body, device=device, removed_mass_kg=removed)


def worn_patient(body: Body, device: Device) -> Body:
    """Return the patient's own links as ``device`` leaves them, without its parts.

    A prosthesis' replaced segments are gone and a residual limb is cut; an exoskeleton
    leaves ``body``'s links as they are. With :func:`device_body` it makes the worn chain:
    on any motion, the worn chain's moments are the sum of theirs.
    """
    return wear(body, replace(device, parts=())).body


def device_body(body: Body, device: Device) -> Body:
    """Return the device's parts alone as a per-leg-equivalent body on ``body``'s links.

    Each link holds only the device's parts on it (counted per leg as in :func:`wear`), at
    their centre, of no mass where there are none; the foot is ``body``'s with the feet
    parts. ``Chain.from_body`` of it is the device's share of the worn chain.

    Raises
    ------
    InputError
        As :func:`wear`, for a part whose centre lies off its segment.
    """
    for i, part in enumerate(device.parts):
        _check_on_segment(body, i, part)
    links: dict[str, Segment] = {}
    for name in ("shank", "thigh", "hat"):
        parts = _parts_on(body, name, device)
        length = body.segment(name).length_m
        lumped = _combined(parts) if _added(m for m, _, _ in parts) > 0.0 else (0.0, 0.5 * length, 0.0)
        links[name] = (
            Segment(lumped[0], length, lumped[1], lumped[2]) if name == "hat" else _per_leg(length, lumped)
        )
    feet = _parts_on(body, "foot", device)
    feet_mass = _added(m for m, _, _ in feet)
    feet_x = _added(m * x for m, x, _ in feet) / feet_mass if feet_mass > 0.0 else 0.0
    foot = replace(body.foot, mass_kg=0.0, device_mass_kg=feet_mass, device_com_x_m=feet_x)
    return Body(shank=links["shank"], thigh=links["thigh"], hat=links["hat"], foot=foot)


def _leg_masses(segment: Segment, name: str, device: Device) -> tuple[list[_Mass], float]:
    """Return both legs' biological share of link ``name`` and the link mass removed. [kg]"""
    own: _Mass = (segment.mass_kg, segment.com_m, segment.inertia_kg_m2)
    replacement = device.replacement
    if replacement is None:
        return [(2.0 * segment.mass_kg, segment.com_m, 2.0 * segment.inertia_kg_m2)], 0.0
    if name in replacement.replaces:
        return [own], segment.mass_kg
    fraction = device.residual_length_fraction
    if name != replacement.residual or fraction is None:
        return [own, own], 0.0
    try:
        residual = residual_segment(segment, fraction)
    except ValueError:
        low, high = FRUSTUM_COM_RANGE
        raise InputError(
            "device.residual_length_fraction",
            f"the residual {name} is modelled as a tapered segment, whose centre of mass lies "
            f"{low:.0%} to {high:.0%} of its length from the {COM_REFERENCE[name]}; this "
            f"patient's {name} has it at {segment.com_m / segment.length_m:.0%}",
            also=(f"segments.{name}.com_from_{COM_REFERENCE[name]}_m",),
        ) from None
    kept: _Mass = (residual.mass_kg, residual.com_m, residual.inertia_kg_m2)
    return [own, kept], segment.mass_kg - residual.mass_kg


def _parts_on(body: Body, segment: str, device: Device) -> list[_Mass]:
    """Return the device's parts on ``segment``, each times the legs it is on."""
    return [
        (n * p.mass_kg, _centre(body, p), n * (p.inertia_kg_m2 or 0.0))
        for p in device.parts
        if p.segment == segment
        for n in (device.count(p),)
    ]


def _centre(body: Body, part: DevicePart) -> float:
    """Return the part's centre from its joint, the middle of its segment if it names none. [m]"""
    if part.com_from_joint_m is not None:
        return part.com_from_joint_m
    if part.segment == "foot":
        return 0.5 * (body.foot.heel_m + body.foot.toe_m)
    return 0.5 * body.segment(part.segment).length_m


def _check_on_segment(body: Body, i: int, part: DevicePart) -> None:
    com = part.com_from_joint_m
    if com is None:
        return
    joint = PART_REFERENCE[part.segment]
    if part.segment == "foot":
        low, high = body.foot.heel_m, body.foot.toe_m
        if not low <= com <= high:
            raise InputError(
                f"device.parts[{i}].com_from_joint_m",
                f"a foot part's centre ({com:.3f} m ahead of the ankle) must lie on the foot, "
                f"from the heel ({low:.3f} m) to the toe ({high:.3f} m)",
            )
        return
    length = body.segment(part.segment).length_m
    if not 0.0 <= com <= length:
        raise InputError(
            f"device.parts[{i}].com_from_joint_m",
            f"a {part.segment} part's centre ({com:.3f} m from the {joint}) must lie on the "
            f"patient's {part.segment}, 0 to {length:.3f} m from the {joint}",
        )


def _combined(masses: Sequence[_Mass]) -> _Mass:
    """Return the lumped (mass, centre, inertia about the centre) of bodies on one link.

    The centre is accumulated as a shift from the first body's, so bodies of no mass leave
    the patient's segment bit for bit as it was.
    """
    total = _added(m for m, _, _ in masses)
    origin = masses[0][1]
    centre = origin + _added(m * (s - origin) for m, s, _ in masses) / total
    inertia = _added(j + m * (s - centre) ** 2 for m, s, j in masses)
    return total, centre, inertia


def _per_leg(length_m: float, lumped: _Mass) -> Segment:
    """Return a lumped leg link as the per-leg segment a Body holds (half of it)."""
    mass, centre, inertia = lumped
    return Segment(mass_kg=0.5 * mass, length_m=length_m, com_m=centre, inertia_kg_m2=0.5 * inertia)


def _added(values: Iterable[float]) -> float:
    """Return ``values`` added left to right (not ``sum``, whose rounding changed in 3.12)."""
    total = 0.0
    for v in values:
        total += v
    return total
