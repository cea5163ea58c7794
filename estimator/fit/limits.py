"""The device's limits around one request: the fastest pace it delivers, the largest assist.

docs/design/physics.md, "Fastest pace a device can deliver". Phase 1 keeps the requested
duration throughout; each limit is the shortest phase 2 at which every powered joint's
actuator meets it, at the requested assist:

- ``torque``: the peak torque, in closed form on the rise's lines and made exact on the
  refined peak the estimate reports (:meth:`JointLoads.torque_lambda`);
- ``speed``: joint speed scales as 1 / T2, so T2 = (peak |dq/ds|) / (motor top speed /
  gear ratio), the peak as the estimate reports it;
- ``torque_speed``: each instant's condition is two quadratics in 1 / T2, inverted
  exactly (:meth:`JointLoads.torque_speed_onset`);
- ``power``: grows with pace, a cubic in 1 / T2 per instant; a vectorised bisection over
  many paces at a time brackets the slowest failing pace to
  :data:`PACE_TOLERANCE_S` (:func:`bisect_paces`);
- ``balance``: the fastest balanced phase 2 (:func:`estimator.mechanics.balance.balanced_durations`);
- ``device``: the longest of these.

A duration of 0 means that limit bounds no pace (no power limit, a balance that holds at
any pace); None that no phase 2 meets it (phase 1 or the still postures already break it).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np

from estimator.fit.loads import JointLoads, margin
from estimator.mechanics.balance import balanced_durations
from estimator.mechanics.dynamics import FloatArray

#: Phase-2 durations the bisection searches: 0.05 s to the contract's longest phase. [s]
PACE_SEARCH_S: Final = (0.05, 60.0)
#: Paces evaluated together in the bisection's first round, over the whole search, and in
#: each later round, inside the bracket (whose instants that can lead are few). [-]
FIRST_CANDIDATES: Final = 12
CANDIDATES: Final = 24
#: ... and in a last round that closes the bracket at once, at most this many. [-]
LAST_CANDIDATES: Final = 256
#: The bisection stops when the slowest failing and fastest passing paces are this close. [s]
PACE_TOLERANCE_S: Final = 1e-4
#: A pace found in closed form is given this share slower than its onset, so that it passes
#: whatever the rounding of the roots (far inside :data:`PACE_TOLERANCE_S`). [-]
ONSET_MARGIN: Final = 1e-9


@dataclass(frozen=True)
class FastestPace:
    """The shortest phase 2 the device delivers under each limit (module notes). [s]"""

    #: Under the actuators' peak torque.
    torque: float | None
    #: Under the motors' top speed.
    speed: float | None
    #: Under the motors' power limit (0 when no motor has one).
    power: float | None
    #: Under the motors' torque-speed lines.
    torque_speed: float | None
    #: Keeping the centre of pressure on the feet (the patient's, not the motors').
    balance: float | None
    #: The longest of these: the fastest phase 2 the device delivers; None if one is None.
    device: float | None


def fastest_phase2(loads: Sequence[JointLoads], assist: float) -> FastestPace:
    """Return the fastest phase 2 under each limit for the powered joints' ``loads`` at ``assist``."""
    sc = loads[0].scenario
    torque = _slowest([_torque_pace(one, assist) for one in loads])
    speed = _slowest([_speed_pace(one) for one in loads])
    torque_speed = _torque_speed_pace(loads, assist)
    power = bisect_paces(lambda name, t2: _pace_margin(loads, name, t2, assist), ("power_w",))["power_w"]
    balance, _ = balanced_durations(sc.unit.balanced_lambdas, sc.height_m, sc.gravity)
    return FastestPace(
        torque=torque,
        speed=speed,
        power=power,
        torque_speed=torque_speed,
        balance=balance,
        device=_slowest([torque, speed, power, torque_speed, balance]),
    )


def _slowest(durations: Sequence[float | None]) -> float | None:
    """Return the longest of ``durations``, None if any is None. [s]"""
    if any(t is None for t in durations):
        return None
    return max(t for t in durations if t is not None)


def _torque_pace(loads: JointLoads, assist: float) -> float | None:
    """Return the fastest phase 2 under the peak torque: T2 = sqrt(H / (g lambda_max)). [s]"""
    lam = loads.torque_lambda(assist)
    if lam is None:
        return None
    sc = loads.scenario
    return 0.0 if math.isinf(lam) else math.sqrt(sc.height_m / (sc.gravity * lam))


def _torque_speed_pace(loads: Sequence[JointLoads], assist: float) -> float | None:
    """Return the fastest phase 2 under the torque-speed lines, in closed form on the grid's instants. [s]

    The slowest pace of :data:`PACE_SEARCH_S` at which some instant overruns its line
    (:meth:`JointLoads.torque_speed_onset`), on its passing side by :data:`ONSET_MARGIN`;
    the fastest searched when none does there, None when the slowest does.
    """
    lo, hi = 1.0 / PACE_SEARCH_S[1], 1.0 / PACE_SEARCH_S[0]
    onset = min(one.torque_speed_onset(assist, lo, hi) for one in loads)
    if onset <= lo:
        return None
    return PACE_SEARCH_S[0] if math.isinf(onset) else (1.0 + ONSET_MARGIN) / onset


def _speed_pace(loads: JointLoads) -> float | None:
    """Return the fastest phase 2 under the top speed: peak |dq/ds| n / omega_max. [s]"""
    one, two = loads.phases
    n, top = loads.motor.gear_ratio, loads.omega_max
    if one.peak_speed * n / loads.scenario.phase1_duration_s > top:
        return None
    return two.peak_speed * n / top


def _pace_margin(loads: Sequence[JointLoads], name: str, phase2_s: FloatArray, assist: float) -> FloatArray:
    """Return the worst powered joint's margin of ``name`` at each phase 2; inf where no motor has it. (k,)"""
    out = np.full(len(phase2_s), np.inf)
    for one in loads:
        capacity = one.capacities().get(name)
        if capacity is not None:
            out = np.minimum(out, margin(one.pace_need(name, phase2_s, assist), capacity))
    return out


def bisect_paces(
    margins: Callable[[str, FloatArray], FloatArray], names: tuple[str, ...] = ("torque_speed", "power_w")
) -> dict[str, float | None]:
    """Return per criterion the fastest phase 2 above which every pace passes. [s]

    ``margins(name, paces)`` gives a criterion's margin at many phase-2 durations at once.
    A first round of :data:`FIRST_CANDIDATES` spans :data:`PACE_SEARCH_S` geometrically;
    each later round splits the bracket (the slowest failing pace, the next passing one)
    into :data:`CANDIDATES` paces, until it is within :data:`PACE_TOLERANCE_S`; the passing
    end is returned. A criterion met at the fastest pace searched gives that pace (0 when no
    motor has it), one failed at the slowest gives None.
    """
    out: dict[str, float | None] = {}
    for name in names:
        grid = np.geomspace(*PACE_SEARCH_S, FIRST_CANDIDATES)
        values = margins(name, grid)
        ok = values >= 0.0
        if np.all(np.isposinf(values)):
            out[name] = 0.0
        elif ok.all():
            out[name] = float(grid[0])
        elif not ok[-1]:
            out[name] = None
        else:
            last = int(np.flatnonzero(~ok)[-1])
            out[name] = _narrow(margins, name, float(grid[last]), float(grid[last + 1]))
    return out


def _narrow(margins: Callable[[str, FloatArray], FloatArray], name: str, lo: float, hi: float) -> float:
    """Return the passing end of a bracket (failing ``lo``, passing ``hi``) narrowed to the tolerance. [s]"""
    while hi - lo > PACE_TOLERANCE_S:
        # Enough paces to finish in this round when that takes few (few instants lead there).
        count = math.ceil((hi - lo) / PACE_TOLERANCE_S) - 1
        candidates = np.linspace(lo, hi, (count if count <= LAST_CANDIDATES else CANDIDATES) + 2)[1:-1]
        failing = np.flatnonzero(margins(name, candidates) < 0.0)
        if len(failing) == 0:
            hi = float(candidates[0])
            continue
        last = int(failing[-1])
        lo = float(candidates[last])
        hi = float(candidates[last + 1]) if last + 1 < len(candidates) else hi
    return hi


def max_assist(loads: Sequence[JointLoads]) -> float | None:
    """Return the largest assist in (0, 1] at which every powered joint passes every check, or None.

    Each joint's passing assists are an interval (:meth:`JointLoads.assist_interval`); the
    answer is the top of their intersection, capped at 1. None when no assist passes (a
    speed over the motor's top, or a rotor whose own inertia already overloads it).
    """
    lo, hi = 0.0, 1.0
    for one in loads:
        interval = one.assist_interval()
        if interval is None:
            return None
        lo, hi = max(lo, interval[0]), min(hi, interval[1])
    return hi if lo <= hi and hi > 0.0 else None
