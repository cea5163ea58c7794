"""An independent rigid-body engine for the cross-check: Pinocchio's RNEA.

Pinocchio (Carpentier et al. 2019, "The Pinocchio C++ library", IEEE/SICE SII; PyPI package
``pin``, imported as ``pinocchio``) computes inverse dynamics by the recursive Newton-Euler
algorithm on a spatial-algebra model of the chain. This module shares no dynamics code with
:mod:`estimator.mechanics.dynamics`: it takes only the resolved segment values and the sampled joint
motion, builds its own model, and compares. Pinocchio is detected once and cached; without
it :func:`engine_info` is None and :func:`cross_check` raises :class:`EngineUnavailableError`.

Model: z up, x forward, joints about the sagittal (y) axis. Positive rotation about +y
tilts a link's top end forward, so the ankle turns about +y (dorsiflexion), the knee about
-y (flexion tilts the thigh back) and the hip about +y (flexion tilts the trunk forward):
each joint's coordinate equals our angle. Net joint moments, signed as docs/design/physics.md, are minus
the generalised forces RNEA returns.

A worn device (docs/design/device.md) is built into the engine's model as bodies of its own,
not as our combined links: :func:`worn_bodies` lists every rigid body the lumped chain
carries, one leg at a time (each leg's own segment, a residual limb, each device part once
per leg it is worn on, a HAT part once; a prosthesis' replaced segments left out, feet parts
too since the fixed foot puts them in no joint moment), and :func:`build_worn_model` appends
each to its link's joint with ``appendBodyToJoint``. Pinocchio then sums the spatial
inertias itself, so its moments check :func:`estimator.device.worn_body.wear`'s combination
(mass, centre and parallel-axis inertia per link) rather than repeat it. The only code the
two share is :func:`estimator.device.residual_limb.residual_segment`, the residual limb's own
values.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from functools import cache
from types import ModuleType
from typing import Any, Final

import numpy as np
from numpy.typing import NDArray

from estimator.body.anthropometry import Body
from estimator.device.parts import Device, DevicePart
from estimator.device.residual_limb import residual_segment
from estimator.device.worn_body import WornBody

FloatArray = NDArray[np.float64]

ENGINE_NAME: Final = "pinocchio"
#: Standard gravity, written out here rather than imported, so that this module stays
#: independent of the numpy path. [m/s^2]
GRAVITY: Final = 9.80665
#: Joint names (also those of the URDF and OpenSim exports) and their axes.
JOINT_NAMES: Final = ("ankle_dorsiflexion", "knee_flexion", "hip_flexion")
JOINT_AXES: Final = ((0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.0, 1.0, 0.0))
LINK_NAMES: Final = ("shank", "thigh", "hat")
#: A difference above this is a bug, not a tolerance (issue #3). [N*m]
AGREEMENT_NM: Final = 1e-6


class EngineUnavailableError(RuntimeError):
    """The Pinocchio engine is not installed."""


@dataclass(frozen=True)
class EngineInfo:
    """The detected engine."""

    name: str
    version: str


@cache
def _pinocchio() -> ModuleType | None:
    try:
        return importlib.import_module("pinocchio")
    except ImportError:
        return None


def engine_info() -> EngineInfo | None:
    """Return the installed engine's name and version, or None (detected once)."""
    pin = _pinocchio()
    if pin is None:
        return None
    return EngineInfo(ENGINE_NAME, str(pin.__version__))


def require() -> Any:
    """Return the ``pinocchio`` module (detected once).

    Raises
    ------
    EngineUnavailableError
        When Pinocchio is not installed.
    """
    pin = _pinocchio()
    if pin is None:
        raise EngineUnavailableError(
            "the Pinocchio engine is not installed on this server (PyPI package 'pin')"
        )
    return pin


@dataclass(frozen=True)
class LinkValues:
    """One lumped link as the engine sees it (both legs for shank and thigh)."""

    #: Mass. [kg]
    mass_kg: float
    #: Lower joint to upper joint. [m]
    length_m: float
    #: Centre of mass from the lower joint. [m]
    com_from_lower_m: float
    #: About the centre of mass, sagittal axis. [kg*m^2]
    inertia_kg_m2: float


def links(body: Body) -> tuple[LinkValues, LinkValues, LinkValues]:
    """Return shank, thigh and HAT as lumped links with centres of mass from below."""
    s, t, h = body.shank, body.thigh, body.hat
    return (
        LinkValues(2.0 * s.mass_kg, s.length_m, s.length_m - s.com_m, 2.0 * s.inertia_kg_m2),
        LinkValues(2.0 * t.mass_kg, t.length_m, t.length_m - t.com_m, 2.0 * t.inertia_kg_m2),
        LinkValues(h.mass_kg, h.length_m, h.com_m, h.inertia_kg_m2),
    )


@dataclass(frozen=True)
class RigidBody:
    """One rigid body on a link of the worn model, as one leg (or the HAT) carries it."""

    #: "shank", "thigh" or "hat" for the patient's own segment; "residual_thigh" or
    #: "residual_shank" for a residual limb; "device_<segment>_<k>" for the k-th device part on
    #: that segment (from 1).
    name: str
    #: The link it rides on: 0 shank, 1 thigh, 2 HAT (:data:`LINK_NAMES`).
    link: int
    #: One leg's (or the HAT's). [kg]
    mass_kg: float
    #: Its centre of mass from the link's lower joint. [m]
    com_from_lower_m: float
    #: About its own centre of mass, sagittal axis. [kg*m^2]
    inertia_kg_m2: float
    #: How many the lumped chain carries: one per leg it is on, a HAT body once.
    count: int
    #: The device part's index in ``device.parts``; None for the patient's own segments.
    part: int | None = None


def worn_bodies(patient: Body, device: Device | None) -> tuple[RigidBody, ...]:
    """Return every body the lumped chain carries: the patient's segments and the device's parts.

    The patient's own segment of a link comes first (``name`` the link's), once per leg that
    still has it whole; then a residual limb, then the device's parts on the links in the
    order of ``device.parts``. Feet parts are left out: the foot is fixed to the floor. With
    ``device`` None these are the patient's segments alone, the same values as :func:`links`.
    """
    replacement = device.replacement if device is not None else None
    fraction = device.residual_length_fraction if device is not None else None
    out: list[RigidBody] = []
    for k, name in enumerate(LINK_NAMES):
        segment = patient.segment(name)
        if name == "hat":
            out.append(RigidBody(name, k, segment.mass_kg, segment.com_m, segment.inertia_kg_m2, 1))
            continue
        legs = 2
        residual = None
        if replacement is not None and name in replacement.replaces:
            legs = 1  # the prosthesis' leg has lost it; the other leg keeps it
        elif replacement is not None and name == replacement.residual and fraction is not None:
            legs, residual = 1, residual_segment(segment, fraction)  # the prosthesis' leg's
        # The legs' centres are measured from the upper joint (knee, hip).
        out.append(
            RigidBody(name, k, segment.mass_kg, segment.length_m - segment.com_m, segment.inertia_kg_m2, legs)
        )
        if residual is not None:
            out.append(
                RigidBody(
                    f"residual_{name}",
                    k,
                    residual.mass_kg,
                    segment.length_m - residual.com_m,
                    residual.inertia_kg_m2,
                    1,
                )
            )
    if device is not None:
        out += _device_bodies(patient, device)
    return tuple(out)


def _device_bodies(patient: Body, device: Device) -> list[RigidBody]:
    out: list[RigidBody] = []
    numbered = dict.fromkeys(LINK_NAMES, 0)
    for i, part in enumerate(device.parts):
        if part.segment not in numbered:
            continue  # a foot part: on the fixed foot, in no joint moment
        numbered[part.segment] += 1
        length = patient.segment(part.segment).length_m
        along = part.com_from_joint_m if part.com_from_joint_m is not None else 0.5 * length
        # Shank parts are placed from the knee, thigh parts from the hip (both the link's
        # upper joint), HAT parts from the hip (its lower joint).
        from_lower = along if part.segment == "hat" else length - along
        out.append(
            RigidBody(
                name=f"device_{part.segment}_{numbered[part.segment]}",
                link=LINK_NAMES.index(part.segment),
                mass_kg=part.mass_kg,
                com_from_lower_m=from_lower,
                inertia_kg_m2=part.inertia_kg_m2 or 0.0,
                count=_legs_carrying(device, part),
                part=i,
            )
        )
    return out


def _legs_carrying(device: Device, part: DevicePart) -> int:
    """Return how many of ``part`` the lumped chain carries (device.md, "Counting")."""
    return 1 if part.segment == "hat" else device.leg_count


def _joints(lengths: tuple[float, ...]) -> tuple[Any, list[int]]:
    """Return an empty-bodied ``pinocchio.Model`` of the three joints, and their ids."""
    pin = require()
    model = pin.Model()
    model.gravity = pin.Motion(np.array([0.0, 0.0, -GRAVITY]), np.zeros(3))
    parent, offset, ids = 0, 0.0, []
    for name, axis, length in zip(JOINT_NAMES, JOINT_AXES, lengths, strict=True):
        placement = pin.SE3(np.eye(3), np.array([0.0, 0.0, offset]))
        parent = model.addJoint(parent, pin.JointModelRevoluteUnaligned(np.array(axis)), placement, name)
        ids.append(parent)
        offset = length
    return model, ids


def build_model(chain: tuple[LinkValues, ...]) -> Any:
    """Return a ``pinocchio.Model`` of the chain on a fixed foot, standard gravity.

    The inertia tensor is isotropic about the centre of mass: in motion about y only its
    yy element enters, and y stays a principal axis, so the others are immaterial.
    """
    pin = require()
    model, joints = _joints(tuple(link.length_m for link in chain))
    for joint, link in zip(joints, chain, strict=True):
        inertia = pin.Inertia(
            link.mass_kg,
            np.array([0.0, 0.0, link.com_from_lower_m]),
            np.eye(3) * link.inertia_kg_m2,
        )
        model.appendBodyToJoint(joint, inertia, pin.SE3.Identity())
    return model


def build_worn_model(patient: Body, device: Device | None) -> Any:
    """Return a ``pinocchio.Model`` of ``patient`` wearing ``device``, each body on its own.

    Every body of :func:`worn_bodies` is appended to its link's joint once per leg that
    carries it, placed at its centre of mass (the frame's origin, so its lever is zero),
    and Pinocchio combines them. The links keep the patient's lengths.
    """
    pin = require()
    model, joints = _joints(tuple(patient.segment(name).length_m for name in LINK_NAMES))
    for body in worn_bodies(patient, device):
        inertia = pin.Inertia(body.mass_kg, np.zeros(3), np.eye(3) * body.inertia_kg_m2)
        centre = pin.SE3(np.eye(3), np.array([0.0, 0.0, body.com_from_lower_m]))
        for _ in range(body.count):
            model.appendBodyToJoint(joints[body.link], inertia, centre)
    return model


def rnea_moments(model: Any, q: FloatArray, qd: FloatArray, qdd: FloatArray) -> FloatArray:
    """Return net joint moments (ankle plantarflexor, knee and hip extensor), (n, 3). [N*m]

    One ``pinocchio.rnea`` call per sample.
    """
    pin = require()
    data = model.createData()
    tau = np.array([pin.rnea(model, data, q[i], qd[i], qdd[i]) for i in range(q.shape[0])])
    return -tau


def mass_matrix(model: Any, q: FloatArray) -> FloatArray:
    """Return ``pinocchio.crba``'s joint-space mass matrix at each sample, (n, 3, 3). [kg*m^2]"""
    pin = require()
    data = model.createData()
    out = np.empty((q.shape[0], 3, 3))
    for i in range(q.shape[0]):
        upper = np.triu(pin.crba(model, data, q[i]))
        out[i] = upper + np.triu(upper, 1).T
    return out


@dataclass(frozen=True)
class CrossCheck:
    """How far the engine's moments are from ours over every sample and joint."""

    #: The engine that ran.
    engine: str
    #: The version of the engine that ran.
    version: str
    #: Largest |ours - engine| over all samples and joints. [N*m]
    max_abs_difference_nm: float
    #: Largest, over joints, of that joint's largest difference over its largest |moment|.
    max_relative_difference: float
    #: Instants compared.
    samples: int
    #: True when ``max_abs_difference_nm`` is within :data:`AGREEMENT_NM`.
    agrees: bool


def compare(ours: FloatArray, engine: FloatArray) -> CrossCheck:
    """Return the cross-check of two (n, 3) moment arrays on the same samples."""
    info = engine_info()
    if info is None:
        raise EngineUnavailableError("the Pinocchio engine is not installed on this server")
    diff = np.abs(ours - engine)
    scale = np.maximum(np.abs(engine).max(axis=0), np.finfo(float).tiny)
    worst = float(diff.max())
    return CrossCheck(
        engine=info.name,
        version=info.version,
        max_abs_difference_nm=worst,
        max_relative_difference=float((diff.max(axis=0) / scale).max()),
        samples=int(ours.shape[0]),
        agrees=worst <= AGREEMENT_NM,
    )


def cross_check(
    body: Body,
    q: FloatArray,
    qd: FloatArray,
    qdd: FloatArray,
    ours: FloatArray,
    worn: WornBody | None = None,
) -> CrossCheck:
    """Return the engine's verdict on ``ours``, the numpy path's moments on these samples.

    Parameters
    ----------
    body : Body
        The body ``ours`` ran on. Without a device it is the patient's, and the engine
        builds it as :func:`links`.
    q, qd, qdd : ndarray (n, 3)
        The samples' joint angles, speeds and accelerations. [rad], [rad/s], [rad/s^2]
    ours : ndarray (n, 3)
        Our net joint moments at them. [N*m]
    worn : WornBody or None
        The device worn. When given, the engine builds ``worn.patient`` with ``worn.device``
        as bodies of its own (:func:`build_worn_model`) and does not read ``body``, the
        combined links: that is what it checks.

    Raises
    ------
    EngineUnavailableError
        When Pinocchio is not installed.
    """
    model = build_model(links(body)) if worn is None else build_worn_model(worn.patient, worn.device)
    return compare(ours, rnea_moments(model, q, qd, qdd))
