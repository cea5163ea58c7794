"""Joint trajectories of the two phases of the rise: minimum jerk, and the balanced rise.

Flash T, Hogan N (1985) The coordination of arm movements: an experimentally confirmed
mathematical model. J Neurosci 5(7):1688-1703, eq. (2): for s = t / T in [0, 1],

    q(s) = q0 + (q1 - q0) f(s),   f(s) = 10 s^3 - 15 s^4 + 6 s^5,

with zero velocity and acceleration at both ends. Phase 1 (the seated lean) always moves
this way; so does phase 2 under ``"joint_minimum_jerk"``.

The balanced rise (``"balanced"``, the default phase 2; docs/design/physics.md, Motion): ankle and knee
move as above, and the trunk's tilt theta is solved at each instant so that the horizontal
position X of the three links' centre of mass follows the same minimum-jerk shape from its
seat-off value X0 to its standing value X1. With link tilts phi_a (shank, thigh, HAT) and
nu_a = sum_i m_i l_ia (:attr:`estimator.mechanics.dynamics.Chain.coupling`), the centre of mass is at
M3 X = sum_a nu_a sin(phi_a), so

    y = sin(theta) = [M3 X(s) - nu_1 sin(phi_1) - nu_2 sin(phi_2)] / nu_3,

theta on the principal branch, and the chain rule gives its derivatives exactly:
theta' = y' / cos(theta), theta'' = (y'' + sin(theta) theta'^2) / cos(theta). Why: people
keep the centre of mass over the feet while the knees extend (Schenkman M et al. 1990,
Phys Ther 70:638-648; Sloot LH et al. 2020, J Biomech 109:109932), and the three-link
sit-to-stand models of the field plan the centre of mass in Cartesian space (Music J et al.
2008; Bahar N et al. 2014; Miskon A et al. 2015). nu scales as mass times length, so the
motion depends on the body's proportions only, and on time only through s.

Each phase-2 trajectory is one entry of :data:`TRAJECTORY_KINDS`: its path, and what the
unit rise, the sensitivities, the cautions, the contract and the pages ask of it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import NDArray

from estimator.errors import InputError
from estimator.mechanics.dynamics import Chain, tilts

FloatArray = NDArray[np.float64]

#: A phase-2 trajectory's name: a key of :data:`TRAJECTORY_KINDS` (:func:`trajectory_kind` checks it).
Trajectory = str
#: The request fields that decide whether a balanced path exists: the seat-off posture
#: (seated ankle and knee, seat-off hip) and the standing one.
BALANCED_FIELDS: Final = ("motion.seat_off_hip_flexion_deg", "motion.seated", "motion.standing")

#: Peak of d/ds (10 s^3 - 15 s^4 + 6 s^5), reached at s = 1/2.
PEAK_SPEED_FACTOR: Final = 15.0 / 8.0


@dataclass(frozen=True)
class Samples:
    """Joint trajectories at a set of instants of one phase."""

    #: Normalised time t / T within the phase; ndarray (n,). [-]
    s: FloatArray
    #: Joint angles, columns ankle dorsiflexion, knee flexion, hip flexion;
    #: ndarray (n, 3). [rad]
    q: FloatArray
    #: Joint velocities, columns as ``q``; ndarray (n, 3). [rad/s]
    qd: FloatArray
    #: Joint accelerations, columns as ``q``; ndarray (n, 3). [rad/s^2]
    qdd: FloatArray


def shape(s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the minimum-jerk profile and its first two s-derivatives, each shaped like s."""
    s2 = s * s
    return (
        s2 * s * (10.0 + s * (-15.0 + 6.0 * s)),
        s2 * (30.0 + s * (-60.0 + 30.0 * s)),
        s * (60.0 + s * (-180.0 + 120.0 * s)),
    )


def minimum_jerk(start: FloatArray, end: FloatArray, duration_s: float, s: FloatArray) -> Samples:
    """Return the rest-to-rest minimum-jerk motion from ``start`` to ``end`` at instants ``s``.

    Parameters
    ----------
    start, end : ndarray (..., 3)
        Joint angles at the start and end of the phase, one row per body. [rad]
    duration_s : float
        Phase duration T. [s]
    s : ndarray (n,)
        Normalised instants t / T in [0, 1]. [-]

    Returns
    -------
    Samples
        q, qd, qdd shaped (..., n, 3).
    """
    f, fd, fdd = shape(s)
    delta = (end - start)[..., None, :]
    return Samples(
        s=s,
        q=start[..., None, :] + f[:, None] * delta,
        qd=fd[:, None] * (delta / duration_s),
        qdd=fdd[:, None] * (delta / duration_s**2),
    )


def joint_minimum_jerk(
    chain: Chain, start: FloatArray, end: FloatArray, duration_s: float, s: FloatArray
) -> Samples:
    """Return :func:`minimum_jerk` as a phase-2 path: all three joints in joint space.

    ``chain`` is not needed (the path does not depend on the body); it is taken so that every
    :attr:`TrajectoryKind.path` is called alike. Shapes as :func:`minimum_jerk`.
    """
    return minimum_jerk(start, end, duration_s, s)


def balanced(chain: Chain, start: FloatArray, end: FloatArray, duration_s: float, s: FloatArray) -> Samples:
    """Return the balanced rise from ``start`` to ``end`` at instants ``s`` (module notes).

    Parameters
    ----------
    chain : Chain
        Link parameters, (3,) or (..., 3) to match ``start`` and ``end``.
    start, end : ndarray (..., 3)
        Joint angles at seat-off and standing. [rad]
    duration_s, s
        As in :func:`minimum_jerk`, and so are the shapes returned.

    Raises
    ------
    InputError
        When no trunk tilt puts the centre of mass on the path at some instant (|y| >= 1),
        or the trunk starts or ends beyond the horizontal (off the principal branch).
    """
    m = balanced_or_nan(chain, start, end, duration_s, s)
    if np.isnan(m.q).any():
        raise InputError(
            BALANCED_FIELDS[0],
            "no trunk tilt keeps the centre of mass on a balanced path from this seat-off "
            "posture to this standing one (the trunk would have to lean past the horizontal); "
            "change the seated, seat-off or standing angles, or choose the joint_minimum_jerk "
            "trajectory",
            also=BALANCED_FIELDS[1:],
        )
    return m


def balanced_or_nan(
    chain: Chain, start: FloatArray, end: FloatArray, duration_s: float, s: FloatArray
) -> Samples:
    """:func:`balanced` with NaN where (or, for a start or end off the branch, wherever) it has no path.

    For many bodies at once (a row each), where one impossible body must not stop the rest.
    """
    _, nu = chain.coupling
    nu = nu[..., None, :]  # (..., 1, 3) against instants
    f, fd, fdd = shape(s)
    f, fd, fdd = f[:, None], fd[:, None], fdd[:, None]
    start_, delta = start[..., None, :], (end - start)[..., None, :]
    # Ankle and knee: minimum jerk; the legs' tilts phi_1 = a, phi_2 = a - k.
    legs = start_[..., :2] + f * delta[..., :2]
    legs_d = fd * delta[..., :2] / duration_s
    legs_dd = fdd * delta[..., :2] / duration_s**2
    phi = np.stack([legs[..., 0], legs[..., 0] - legs[..., 1]], axis=-1)
    phi_d = np.stack([legs_d[..., 0], legs_d[..., 0] - legs_d[..., 1]], axis=-1)
    phi_dd = np.stack([legs_dd[..., 0], legs_dd[..., 0] - legs_dd[..., 1]], axis=-1)
    # M3 X at the ends, and along the minimum-jerk path between them.
    moment_start = np.sum(nu[..., 0, :] * np.sin(tilts(start)), axis=-1)[..., None]
    moment_end = np.sum(nu[..., 0, :] * np.sin(tilts(end)), axis=-1)[..., None]
    travel = moment_end - moment_start
    sin_phi, cos_phi = np.sin(phi), np.cos(phi)
    nu_legs, nu_hat = nu[..., :2], nu[..., 2]
    y = (moment_start + travel * f[:, 0] - np.sum(nu_legs * sin_phi, axis=-1)) / nu_hat
    y_d = (travel * fd[:, 0] / duration_s - np.sum(nu_legs * cos_phi * phi_d, axis=-1)) / nu_hat
    y_dd = (
        travel * fdd[:, 0] / duration_s**2
        - np.sum(nu_legs * (cos_phi * phi_dd - sin_phi * phi_d**2), axis=-1)
    ) / nu_hat
    reachable = np.abs(y) < 1.0
    # The path must start and end at the postures themselves: their trunk on the branch.
    hat_ends = np.stack([tilts(start)[..., 2], tilts(end)[..., 2]], axis=-1)
    on_branch = np.all(np.abs(hat_ends) < 0.5 * np.pi, axis=-1)[..., None]
    valid = reachable & on_branch
    y = np.where(valid, y, np.nan)
    cos_theta = np.sqrt(1.0 - y * y)
    theta = np.arcsin(y)
    theta_d = y_d / cos_theta
    theta_dd = (y_dd + y * theta_d**2) / cos_theta
    # Hip flexion = HAT tilt - thigh tilt.
    hip = theta - phi[..., 1]
    hip_d = theta_d - phi_d[..., 1]
    hip_dd = theta_dd - phi_dd[..., 1]
    shape_ = np.broadcast_shapes(legs.shape[:-1], hip.shape)
    return Samples(
        s=s,
        q=np.concatenate([np.broadcast_to(legs, (*shape_, 2)), hip[..., None]], axis=-1),
        qd=np.concatenate([np.broadcast_to(legs_d, (*shape_, 2)), hip_d[..., None]], axis=-1),
        qdd=np.concatenate([np.broadcast_to(legs_dd, (*shape_, 2)), hip_dd[..., None]], axis=-1),
    )


#: A phase-2 path: (chain, start [rad], end [rad], duration_s [s], s [-]) -> Samples.
PhasePath = Callable[[Chain, FloatArray, FloatArray, float, FloatArray], Samples]


@dataclass(frozen=True)
class TrajectoryKind:
    """One way phase 2 can move, and what each consumer asks of it."""

    #: Its key in :data:`TRAJECTORY_KINDS`, the contract's ``motion.trajectory``.
    name: str
    #: Phase 2's motion for one body or several (chain and postures with leading row axes);
    #: raises InputError where a body has no such motion.
    path: PhasePath
    #: The same for many bodies at once, NaN where a body has none, so that one impossible body
    #: does not stop the rest (the sensitivities' perturbed bodies).
    rows: PhasePath
    #: True when the hip is solved, not minimum jerk: its peak speed is then the grid's, not
    #: 15/8 of its travel.
    solved_hip: bool
    #: How the contract's description of ``motion.trajectory`` names it.
    summary: str
    #: The calculator's choice.
    label: str
    #: The report's words for the motion, under "Timing".
    timing: str
    #: What else to change, besides the postures, when no pace of it keeps the centre of
    #: pressure on the feet (a clause that follows "change the postures").
    off_the_feet: str


#: Phase-2 trajectories (docs/design/physics.md, Motion); the first is the default. A new
#: trajectory is one entry here.
TRAJECTORY_KINDS: Final[Mapping[str, TrajectoryKind]] = {
    kind.name: kind
    for kind in (
        TrajectoryKind(
            name="balanced",
            path=balanced,
            rows=balanced_or_nan,
            solved_hip=True,
            summary="ankle and knee minimum jerk, the trunk keeping the centre of mass on a "
            "minimum-jerk path over the feet",
            label="Balanced: the trunk keeps the centre of mass over the feet (default)",
            timing="balanced rise: minimum-jerk ankle and knee, the trunk keeping the centre of "
            "mass on a minimum-jerk path over the feet",
            off_the_feet=" or the foot",
        ),
        TrajectoryKind(
            name="joint_minimum_jerk",
            path=joint_minimum_jerk,
            rows=joint_minimum_jerk,
            solved_hip=False,
            summary="all three joints minimum jerk in joint space, for comparison with joint-space studies",
            label="All three joints together in joint space (to compare with joint-space studies)",
            timing="all three joints minimum jerk in joint space",
            off_the_feet=" or the balanced trajectory",
        ),
    )
}
#: The trajectories' names, the default first.
TRAJECTORIES: Final = tuple(TRAJECTORY_KINDS)
DEFAULT_TRAJECTORY: Final = TRAJECTORIES[0]


def trajectory_kind(name: str) -> TrajectoryKind:
    """Return the trajectory called ``name``, or raise ValueError listing the valid names."""
    if name not in TRAJECTORY_KINDS:
        raise ValueError(f"unknown trajectory {name!r}; valid: {', '.join(TRAJECTORIES)}")
    return TRAJECTORY_KINDS[name]
