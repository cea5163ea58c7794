"""The heaviest patient of one height, sex and pace that a device covers.

The device's mass stays as it is while the patient's changes, so each mass is a patient of
proportions of their own, with a unit rise of their own (docs/design/device.md, "In the
estimate"): the search evaluates few masses. Moments grow with mass, so every check's
margin falls with it; the search steps from the patient towards the crossing (a first
guess with the need in proportion to the mass moved, the patient's and the device's parts on
the links, then secant steps), brackets it, and narrows the bracket
by regula falsi (the Illinois variant) on the grid of :data:`MASS_STEP_KG`, until one
multiple of the step passes and the next fails.

- A mass whose rise cannot be planned (a light patient under a heavy device, whose centre
  of mass no trunk lean brings over the feet) is no patient: below the patient the search
  stops at the lightest mass it can plan.
- ``math.inf``: the heaviest patient of :data:`MASS_RANGE_KG` (the contract's) is covered.
- None: not even the lightest patient the search can plan (at least the range's lightest)
  is covered.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Final

import numpy as np

from estimator.errors import InputError
from estimator.fit.loads import JointLoads
from estimator.mechanics.dynamics import FloatArray

#: The body masses searched: the contract's range for ``patient.body_mass_kg``. [kg]
MASS_RANGE_KG: Final = (10.0, 350.0)
#: The resolution: the answer is a multiple of it that passes, the next one failing. [kg]
MASS_STEP_KG: Final = 0.1
#: Most masses one search evaluates before it gives up (a margin that does not fall with mass).
MAX_EVALUATIONS: Final = 80

#: A patient's worst margin over the powered joints and checks at a body mass [kg]; -inf
#: where the rise of such a patient cannot be planned.
MarginOfMass = Callable[[float], float]
#: A point of the search: (mass [kg], its worst margin [-], its index on the grid of steps).
_Point = tuple[float, float, int]

_LIGHTEST: Final = round(MASS_RANGE_KG[0] / MASS_STEP_KG)
_HEAVIEST: Final = round(MASS_RANGE_KG[1] / MASS_STEP_KG)


def heaviest_patient(
    margin_of_mass: MarginOfMass, body_mass_kg: float, margin: float, carried_kg: float = 0.0
) -> float | None:
    """Return the heaviest multiple of :data:`MASS_STEP_KG` covered, inf, or None (module notes). [kg]

    ``margin`` is the worst margin of the patient at ``body_mass_kg``; ``carried_kg`` the
    mass that moves with every patient alike, the device's on the links, for the first guess.
    """
    known: dict[int, float] = {}

    def at(k: int) -> _Point:
        if k not in known:
            if len(known) >= MAX_EVALUATIONS:
                raise RuntimeError("the heaviest-patient search did not settle: the margin does not fall")
            known[k] = margin_of_mass(k * MASS_STEP_KG)
        return k * MASS_STEP_KG, known[k], k

    steps = body_mass_kg / MASS_STEP_KG
    if margin >= 0.0:
        found = _climb(at, (body_mass_kg, margin, math.floor(steps + 1e-9)), carried_kg)
        if found is None:
            return math.inf
    else:
        found = _descend(at, (body_mass_kg, margin, math.ceil(steps - 1e-9)), carried_kg)
        if found is None:
            return None
    return round(_narrow(at, *found) * MASS_STEP_KG, 9)


def _root(point: _Point, before: _Point) -> float | None:
    """Return where the line through two points' margins crosses 0, None if it is flat. [kg]"""
    (m, f, _), (m0, f0, _) = point, before
    return None if f == f0 else m - f * (m - m0) / (f - f0)


def _first_guess(mass_kg: float, margin: float, carried_kg: float) -> float:
    """Return the mass at which the need meets the capacity, the need in proportion to the mass moved. [kg]

    The mass moved is the patient's and ``carried_kg``, the device's on the links, which every
    patient carries alike: the need at mass m is the patient's, (1 - margin) of the capacity,
    times (m + carried) / (mass + carried). A first guess only; the grid's neighbours decide.
    With no device part, the need in proportion to the patient's mass.
    """
    return (mass_kg + carried_kg) / (1.0 - margin) - carried_kg


def _climb(at: Callable[[int], _Point], passing: _Point, carried_kg: float) -> tuple[_Point, _Point] | None:
    """Return a passing point and a heavier failing one, or None if the heaviest mass passes."""
    m, f, _ = passing
    guess = _first_guess(m, f, carried_kg) if f < 1.0 else 2.0 * m
    while True:
        k = min(max(math.ceil(guess / MASS_STEP_KG), passing[2] + 1), _HEAVIEST)
        point = at(k)
        if point[1] < 0.0:
            return passing, point
        if k == _HEAVIEST:
            return None
        root = _root(point, passing)
        guess = root if root is not None and root > point[0] else 2.0 * point[0] - passing[0]
        passing = point


def _descend(at: Callable[[int], _Point], failing: _Point, carried_kg: float) -> tuple[_Point, _Point] | None:
    """Return a passing point and a heavier failing one, or None if no lighter patient passes."""
    m, f, _ = failing
    guess, unplanned = _first_guess(m, f, carried_kg), _LIGHTEST - 1  # the lightest known mass with no rise
    while True:
        k = max(math.floor(guess / MASS_STEP_KG), unplanned + 1, _LIGHTEST)
        k = min(k, failing[2] - 1)
        if k <= unplanned or k < _LIGHTEST:
            return None
        point = at(k)
        if point[1] >= 0.0:
            return point, failing
        if math.isinf(point[1]):
            unplanned, guess = k, 0.5 * (k + failing[2]) * MASS_STEP_KG
            continue
        if k == _LIGHTEST:
            return None
        root = _root(point, failing)
        guess = root if root is not None and root < point[0] else 2.0 * point[0] - failing[0]
        failing = point


def _narrow(at: Callable[[int], _Point], low: _Point, high: _Point) -> int:
    """Return the grid index of the heaviest passing mass between a passing and a failing point."""
    (m_low, w_low, k_low), (m_high, w_high, k_high) = low, high
    kept = 0
    while k_high - k_low > 1:
        # A patient with no rise (margin -inf) gives no slope to follow: halve the bracket.
        finite = math.isfinite(w_high) and w_low != w_high
        guess = m_low + w_low * (m_high - m_low) / (w_low - w_high) if finite else 0.5 * (m_low + m_high)
        k = min(max(math.floor(guess / MASS_STEP_KG), k_low + 1), k_high - 1)
        mass, value, _ = at(k)
        if value >= 0.0:
            m_low, w_low, k_low = mass, value, k
            w_high = w_high / 2.0 if kept == 1 else w_high
            kept = 1
        else:
            m_high, w_high, k_high = mass, value, k
            w_low = w_low / 2.0 if kept == -1 else w_low
            kept = -1
    return k_low


def patient_margin(make: Callable[[float], Sequence[JointLoads]], assist: float) -> MarginOfMass:
    """Return the worst margin at a mass of the loads ``make`` gives, -inf where it refuses the patient."""

    def worst(mass: float) -> float:
        try:  # the posture rules, and the unit rise that reads them, refuse impossible patients
            return min(worst_margin(one, assist) for one in make(mass))
        except InputError:
            return -math.inf

    return worst


def worst_margin(loads: JointLoads, assist: float) -> float:
    """Return the least margin of every check of ``loads`` at its own pace, at ``assist``. [-]"""
    return least(loads.margins(np.array([loads.scenario.phase2_duration_s]), assist))


def least(margins: Mapping[str, FloatArray]) -> float:
    """Return the least of one pace's ``margins`` (:meth:`JointLoads.margins`, a batch of one). [-]"""
    return min(float(v[0]) for v in margins.values())
