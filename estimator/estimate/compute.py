"""One estimate: from a patient and a motion to every number the contract reports.

This is the one entry point every front end calls (CLI, REST API, web form). It resolves
the segments and postures (:mod:`estimator.estimate.inputs`), summarises the rise
(:mod:`estimator.estimate.cohort`), evaluates the closed-form law (:mod:`estimator.estimate.closed_form`),
the balance check, the sensitivities and the ratings, and collects the cautions
(:mod:`estimator.estimate.cautions`). Patients who share a unit rise are computed together as
arrays, one patient or ten thousand alike.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from estimator.body.anthropometry import Body, resize, table_unit
from estimator.device import WornBody, device_body, worn_patient
from estimator.errors import InputError
from estimator.estimate import cautions
from estimator.estimate.closed_form import Law, derive, law_of
from estimator.estimate.cohort import Cohort, CohortSummary, JointSummary, summarise
from estimator.estimate.device_split import device_lines
from estimator.estimate.inputs import (
    EstimateInput,
    MotionRules,
    PostureRule,
    motion_rules,
    posture_rule,
    postures_of,
    proportions,
    resolve_postures,
    resolve_worn,
)
from estimator.estimate.rating import JointRating, Rating, rate
from estimator.estimate.sensitivity import CohortSensitivity, Sensitivity, cohort_sensitivity
from estimator.joints import JOINTS
from estimator.mechanics import engine
from estimator.mechanics.balance import Balance, balanced_durations, check
from estimator.mechanics.dynamics import FloatArray
from estimator.mechanics.engine import CrossCheck
from estimator.motion.scenario import Phase, Scenario, phases
from estimator.motion.trajectory import Trajectory
from estimator.motion.unit_rise import UnitRise, unit_rise


@dataclass(frozen=True)
class ClosedForm:
    """The law's answer for this request."""

    #: Envelopes for (table, sex, posture set, trajectory); for a patient wearing a device,
    #: their own, with the device's term.
    law: Law
    #: The law's peak moment per joint, both legs. [N*m]
    peak_nm: dict[str, float]
    #: Largest |law - dynamics| / dynamics over the joints. [-]
    max_relative_error: float


@dataclass(frozen=True)
class Estimate:
    """Everything one estimate reports."""

    #: What was asked.
    request: EstimateInput
    #: Resolved body, proportions, postures and timing.
    scenario: Scenario
    #: Needs per joint, both legs.
    joints: dict[str, JointSummary]
    #: Actuator ratings per joint.
    ratings: dict[str, JointRating[float]]
    #: The closed-form law's values and its error for this request.
    closed_form: ClosedForm
    #: Centre-of-pressure extremes and verdict.
    balance: Balance
    #: How each peak changes with body size and each segment value.
    sensitivity: Sensitivity
    #: Plain-language cautions, each saying what to do.
    warnings: list[str]

    @property
    def body(self) -> Body:
        """The resolved body."""
        return self.scenario.body

    @cached_property
    def phases(self) -> tuple[Phase, Phase]:
        """Both phases on the analysis grid, at the patient's size."""
        return phases(self.scenario)

    @cached_property
    def phase2_cop_m(self) -> FloatArray:
        """Phase 2's centre of pressure every PROFILE_STRIDE-th instant, NaN where the floor pulls. [m]"""
        sc = self.scenario
        height, duration = np.array([sc.height_m]), np.array([sc.phase2_duration_s])
        return np.asarray(sc.unit.cop_track(height, height / (sc.gravity * duration**2))[0])


def estimate(request: EstimateInput) -> Estimate:
    """Return the full estimate for ``request``.

    Raises
    ------
    InputError
        For physically impossible input (:func:`estimator.estimate.inputs.resolve_worn`,
        :func:`estimator.estimate.inputs.resolve_postures`, :func:`estimator.motion.trajectory.balanced`).
    ValueError
        For an unknown table or sex.
    """
    result = estimate_many([request])[0]
    if isinstance(result, InputError):
        raise result
    return result


def estimate_many(requests: Sequence[EstimateInput]) -> list[Estimate | InputError]:
    """Return an estimate, or the reason there is none, for each request, in order.

    Patients that share a unit rise, closed-form law, motion rules and device (every table
    patient with the same table, sex, motion rules, trajectory and rating) are computed
    together as arrays (:func:`estimate_cohort`), whatever their size and pace.
    """
    out: dict[int, Estimate | InputError] = {}
    cohorts: dict[tuple[object, ...], tuple[SharedRise, list[int], list[Body | None]]] = {}
    for i, request in enumerate(requests):
        try:
            shared, body = shared_rise(request)
        except InputError as exc:
            out[i] = exc
            continue
        key = (id(shared.unit), id(shared.law), motion_rules(request), request.rating)
        _, members, bodies = cohorts.setdefault(key, (shared, [], []))
        members.append(i)
        bodies.append(body)
    for shared, members, bodies in cohorts.values():
        together = [requests[i] for i in members]
        result = estimate_cohort(
            shared,
            together[0].rating,
            np.array([r.body_mass_kg for r in together]),
            np.array([r.height_m for r in together]),
            np.array([[r.phase1_duration_s, r.phase2_duration_s] for r in together]),
        )
        for k, (i, body) in enumerate(zip(members, bodies, strict=True)):
            out[i] = result.estimate(k, requests[i], body)
    return [out[i] for i in range(len(requests))]


@dataclass(frozen=True)
class SharedRise:
    """What patients computed together share: their unit rise, closed-form law and posture rule.

    ``worn`` is the device the (one) patient wears, None for patients alone.
    """

    unit: UnitRise
    law: Law
    postures: PostureRule
    worn: WornBody | None = None


def shared_rise(request: EstimateInput) -> tuple[SharedRise, Body | None]:
    """Return what ``request``'s patient shares with others, and its body if it is their own.

    Table patients (no overrides, no device) share one cached :class:`SharedRise` per
    table, sex, motion rules and trajectory; the body is then None (the table's, scaled).
    Otherwise the body is the one the dynamics run on (with a device, the worn links). A
    patient wearing a device gets the law of their own unit rise, with the device's term
    (:func:`estimator.estimate.closed_form.law_of`); one with overrides only, the table's.

    Raises
    ------
    InputError
        For physically impossible input (see :func:`estimate`).
    """
    if not request.own_proportions:
        return _table_rise(
            request.anthropometry, request.sex, motion_rules(request), request.trajectory
        ), None
    unit, body, worn = _own_rise(request)
    rule = posture_rule(motion_rules(request))
    if worn is None:
        return SharedRise(unit, law_for(request), rule), body
    return SharedRise(unit, _worn_law(unit, worn, request.body_mass_kg, request.height_m), rule, worn), body


@lru_cache(maxsize=64)
def _worn_law(unit: UnitRise, worn: WornBody, body_mass_kg: float, height_m: float) -> Law:
    """Return the law of a patient wearing a device: their own envelope, split (cached).

    The costliest part of their estimate, and the same each time the same patient wears the
    same device (a refit, a re-estimate): ``unit`` is the cached unit rise of their worn body.
    """
    own, parts = worn_patient(worn.patient, worn.device), device_body(worn.patient, worn.device)
    return law_of(unit, device_lines(unit, own, parts, body_mass_kg, height_m))


def _own_rise(request: EstimateInput) -> tuple[UnitRise, Body, WornBody | None]:
    """Return the unit rise of a patient of proportions of their own, their body and the device worn."""
    body, worn = resolve_worn(request)
    unit_body = proportions(request, body)
    return unit_rise(unit_body, *resolve_postures(request, unit_body), request.trajectory), body, worn


def patient_summary(request: EstimateInput, durations_s: FloatArray) -> CohortSummary:
    """Return the peaks, RMS, speed, power and CoP extremes of one patient at several paces.

    ``request`` gives the patient (its pace is ignored), ``durations_s`` (u, 2) the phase 1
    and phase 2 durations of each pace [s]; every field is (u, ...) as in
    :class:`CohortSummary`. These are the figures :func:`estimate` reports for the patient
    at that pace, from the same unit rise and :func:`summarise`, without what only a full
    estimate needs: no closed-form law (for a patient wearing a device, the costliest part,
    since the law is their own), no sensitivity, balance verdict or cautions. The paces
    share the unit rise, which depends on the patient's proportions and postures only.

    Raises
    ------
    InputError
        For physically impossible input (see :func:`estimate`).
    """
    unit = _own_rise(request)[0] if request.own_proportions else shared_rise(request)[0].unit
    u = len(durations_s)
    cohort = Cohort(
        unit=unit,
        mass_kg=np.full(u, request.body_mass_kg),
        height_m=np.full(u, request.height_m),
        durations_s=durations_s,
    )
    return summarise(cohort)


@lru_cache(maxsize=256)
def _table_rise(table: str, sex: str, rules: MotionRules, trajectory: Trajectory) -> SharedRise:
    """Return the shared rise of table patients under ``rules`` (cached)."""
    unit_body = table_unit(table, sex)
    postures = postures_of(unit_body, rules)
    unit = unit_rise(unit_body, *postures, trajectory)
    return SharedRise(unit, derive(table, sex, *postures, trajectory), posture_rule(rules))


def law_for(request: EstimateInput) -> Law:
    """Return the law for the table's proportions under the request's motion rules and trajectory."""
    table = table_unit(request.anthropometry, request.sex)
    return derive(request.anthropometry, request.sex, *resolve_postures(request, table), request.trajectory)


def estimate_table_patients(
    template: EstimateInput, body_mass_kg: FloatArray, height_m: FloatArray, durations_s: FloatArray
) -> CohortEstimate:
    """Return every figure of many table patients at once, as arrays.

    ``template`` gives the table, sex, postures, trajectory and device (its size and pace
    are ignored); ``body_mass_kg`` and ``height_m`` are (p,), ``durations_s`` (p, 2)
    [kg], [m], [s]. Call :meth:`CohortEstimate.estimate` for any one patient's full
    :class:`Estimate`.

    Raises
    ------
    InputError
        For segment overrides or a seat height (both make every patient a rise of their
        own) and for postures no patient of the table can take.
    """
    if template.overrides:
        raise InputError("segments", "patients computed together take the table's segments, not overrides")
    if template.device is not None:
        raise InputError(
            "device",
            "patients computed together share the table's proportions; a device's fixed mass "
            "gives each patient their own: estimate them one by one",
        )
    if template.seat_height_m is not None:
        raise InputError(
            "motion.seat_height_m", "patients computed together take postures, not a seat height"
        )
    shared, _ = shared_rise(template)
    return estimate_cohort(shared, template.rating, body_mass_kg, height_m, durations_s)


def estimate_cohort(
    shared: SharedRise,
    rating: Rating,
    body_mass_kg: FloatArray,
    height_m: FloatArray,
    durations_s: FloatArray,
) -> CohortEstimate:
    """Return the figures of patients who share a rise and a device, as arrays over patients."""
    cohort = Cohort(unit=shared.unit, mass_kg=body_mass_kg, height_m=height_m, durations_s=durations_s)
    summary = summarise(cohort)
    law_peaks = shared.law.peaks(body_mass_kg, height_m, durations_s, cohort.gravity)
    peaks = summary.peak_nm
    # A joint the motion does not load at all (peak 0) counts against M g H instead.
    scale = np.maximum(peaks, 1e-12 * cohort.weight_height[:, None])
    return CohortEstimate(
        cohort=cohort,
        law=shared.law,
        rating=rating,
        summary=summary,
        sensitivity=cohort_sensitivity(cohort, summary, shared.postures, shared.worn),
        law_peak_nm=law_peaks,
        law_error=(np.abs(law_peaks - peaks) / scale).max(axis=1),
        worn=shared.worn,
    )


@dataclass(frozen=True, eq=False)
class CohortEstimate:
    """Every figure of patients who share a rise, law and device, as arrays."""

    #: The patients (p,) and their shared unit rise.
    cohort: Cohort
    #: Their closed-form law.
    law: Law
    #: Their device.
    rating: Rating
    #: Peaks, RMS, speed, power and centre-of-pressure extremes.
    summary: CohortSummary
    #: Derivatives of the peaks.
    sensitivity: CohortSensitivity
    #: The law's peaks; ndarray (p, 3). [N*m]
    law_peak_nm: FloatArray
    #: Largest |law - dynamics| / dynamics over the joints; ndarray (p,). [-]
    law_error: FloatArray
    #: The device the (one) patient wears; None for patients alone.
    worn: WornBody | None = None

    @cached_property
    def ratings(self) -> JointRating[FloatArray]:
        """The ratings of every patient and joint, (p, 3) each field (motor side None without a gear)."""
        return rate(self.summary, self.rating)

    def estimate(self, k: int, request: EstimateInput, body: Body | None = None) -> Estimate:
        """Return patient ``k``'s full estimate (``request`` theirs, ``body`` theirs if resolved)."""
        cohort, summary, unit = self.cohort, self.summary, self.cohort.unit
        mass, height = float(cohort.mass_kg[k]), float(cohort.height_m[k])
        t1, t2 = (float(t) for t in cohort.durations_s[k])
        scenario = Scenario(
            body=body or resize(unit.body, mass, height),  # a table patient: the table scaled
            unit_body=unit.body,
            body_mass_kg=mass,
            height_m=height,
            seated=unit.phases[0].start,
            seat_off=unit.phases[1].start,
            standing=unit.phases[1].end,
            phase1_duration_s=t1,
            phase2_duration_s=t2,
            trajectory=unit.trajectory,
            worn=self.worn,
        )
        fastest, slowest = balanced_durations(unit.balanced_lambdas, height, cohort.gravity)
        balance = check(
            scenario.body.foot,
            float(summary.cop_min_m[k]),
            float(summary.cop_max_m[k]),
            bool(summary.floor_pulls[k]),
            fastest,
            slowest,
        )
        joints = summary.joints((t1, t2), k)
        law_error = float(self.law_error[k])
        return Estimate(
            request=request,
            scenario=scenario,
            joints=joints,
            ratings={name: rate(need, self.rating) for name, need in joints.items()},
            closed_form=ClosedForm(
                law=self.law,
                peak_nm=dict(zip(JOINTS, self.law_peak_nm[k].tolist(), strict=True)),
                max_relative_error=law_error,
            ),
            balance=balance,
            sensitivity=self.sensitivity.patient(k),
            warnings=cautions.collect(request, scenario, law_error, balance),
        )


def cross_check(result: Estimate) -> CrossCheck:
    """Return Pinocchio's verdict on this estimate's moments at every analysis instant.

    Raises
    ------
    estimator.mechanics.engine.EngineUnavailableError
        When Pinocchio is not installed.
    """
    p1, p2 = result.phases

    def both(a: FloatArray, b: FloatArray) -> FloatArray:
        return np.concatenate([a, b])

    return engine.cross_check(
        result.body,
        both(p1.samples.q, p2.samples.q),
        both(p1.samples.qd, p2.samples.qd),
        both(p1.samples.qdd, p2.samples.qdd),
        both(p1.moment, p2.moment),
        worn=result.scenario.worn,
    )
