"""One device for many patients: the rating that covers a whole range of patients.

The scaling law makes this exact where it holds. For table proportions and a posture set
that depends on proportions only (no seat height), every moment is M g H (a(s) + lambda
b(s)) with lambda = H / (g T^2):

- it is linear in the body mass M, so the largest mass governs, exactly;
- for each height the peak is M g H F(lambda) with F the upper envelope of the instants'
  lines, convex in lambda. Where F is non-decreasing over the range (its slope at the
  governing instant, b(s*), is >= 0 at every grid height), M g H F(H / (g T^2)) increases
  with H and with 1 / T^2, so the tallest patient at the fastest pace governs. The grid
  of heights checks that condition; where it fails, the grid's worst is reported and the
  method says so.

So a population needs one vectorised batch of estimates per sex and pace, at the largest
mass and each grid height; the mass axis of the chart is that batch scaled.

Not with a device worn: its mass is fixed in kg, so patients no longer share proportions,
the moments are no longer proportional to M (the device's share stays), and the postures
the motion rules solve move with M. Neither shortcut above holds, so every grid patient
(each mass and height, per sex) is computed with the device on, each with their own unit
rise, its paces together (:func:`estimator.estimate.compute.patient_summary`: the peaks
an estimate reports, without its closed-form law, sensitivity or cautions). The answer is
the worst grid patient: exact on the grid, with no proof that a corner governs between
its points. That costs a unit rise and a summary per grid patient, some 10-20 ms on one
core, so a population wearing a device takes a coarser grid (:data:`DEVICE_GRID` per
axis by default, at most :data:`DEVICE_GRID_MAX` patients per sex): the default, both
sexes and one pace, 242 patients, takes about 2.5 s on one core. Coverage reads the
computed grid (:func:`coverage`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Final

import numpy as np

from estimator.body.anthropometry import DEFAULT_TABLE
from estimator.errors import InputError
from estimator.estimate.compute import Estimate, estimate_many, estimate_table_patients, patient_summary
from estimator.estimate.inputs import EstimateInput
from estimator.estimate.rating import Rating
from estimator.joints import JOINTS
from estimator.mechanics.dynamics import FloatArray

GRID_HEIGHTS: Final = 50
GRID_MASSES: Final = 50
#: Grid masses and heights of a population wearing a device, unless asked otherwise.
DEVICE_GRID: Final = 11
#: Most grid patients (masses x heights) per sex a population wearing a device is computed for.
DEVICE_GRID_MAX: Final = 441


@dataclass(frozen=True)
class Population:
    """Who the device must serve."""

    #: Inclusive range of body mass. [kg]
    mass_range_kg: tuple[float, float]
    #: Inclusive range of height. [m]
    height_range_m: tuple[float, float]
    #: "female" and/or "male".
    sexes: tuple[str, ...] = ("female", "male")
    #: Segment table.
    anthropometry: str = DEFAULT_TABLE
    #: Phase 1 and phase 2 durations of each pace to cover (e.g. the slowest and the fastest
    #: rise). [s]
    paces: tuple[tuple[float, float], ...] = ((0.7, 1.3),)
    #: Device settings.
    rating: Rating = field(default_factory=Rating)
    #: Postures, other motion rules and the device every patient shares (its size, sex, table,
    #: segments and rating are ignored). A device worn makes every grid patient computed (module
    #: notes).
    template: EstimateInput | None = None


@dataclass(frozen=True)
class Governing:
    """The patient who sets a joint's rating."""

    body_mass_kg: float
    height_m: float
    sex: str
    phase1_duration_s: float
    phase2_duration_s: float


@dataclass(frozen=True)
class PopulationAnswer:
    """The rating that covers everyone, who sets it, and the grid behind it."""

    #: Per joint, the largest need (both legs). [N*m]
    peak_nm: dict[str, float]
    #: Per joint, that need's actuator rating. [N*m]
    rated_peak_torque_nm: dict[str, float]
    #: Per joint, whose need it is.
    governing: dict[str, Governing]
    #: How the worst case was found.
    method: str
    #: The grid's masses; ndarray (n_m,). [kg]
    masses_kg: FloatArray
    #: The grid's heights; ndarray (n_h,). [m]
    heights_m: FloatArray
    #: Per joint, the rating each grid patient needs (worst of sexes and paces), dict of str to
    #: ndarray (n_m, n_h). [N*m]
    rated_nm: dict[str, FloatArray]
    #: Per joint and grid height, the rating per kg of body mass (worst of sexes and paces),
    #: dict of str to ndarray (n_h,); a patient of mass M needs M times it. None with a device
    #: worn, whose need is not proportional to M. [N*m/kg]
    rated_per_kg_nm: dict[str, FloatArray] | None
    #: True when the worst case is proven for every patient in the ranges (the scaling-law
    #: argument held for every sex and pace). False with a device worn: every grid patient is
    #: computed, but between grid points nothing is proven.
    exact: bool


def _base(population: Population, sex: str) -> EstimateInput:
    """Return what every patient of ``sex`` shares: the template's motion, the table and device.

    Raises
    ------
    InputError
        For a seat height (it would give every patient postures of their own).
    """
    base = replace(
        population.template or EstimateInput(body_mass_kg=1.0, height_m=1.0, sex=sex),
        sex=sex,
        anthropometry=population.anthropometry,
        segments={},
        rating=population.rating,
    )
    if base.seat_height_m is not None:
        raise InputError("motion.seat_height_m", "population sizing takes postures, not a seat height")
    return base


def _wears_device(population: Population) -> bool:
    return population.template is not None and population.template.device is not None


def _estimates(
    population: Population, sex: str, pace: tuple[float, float], heights: FloatArray
) -> list[Estimate]:
    base = _base(population, sex)
    requests = [
        replace(
            base,
            body_mass_kg=population.mass_range_kg[1],
            height_m=float(h),
            phase1_duration_s=pace[0],
            phase2_duration_s=pace[1],
        )
        for h in heights
    ]
    out = []
    for result in estimate_many(requests):
        if isinstance(result, InputError):
            raise result
        out.append(result)
    return out


def _grid(population: Population, heights: int, masses: int) -> tuple[FloatArray, FloatArray]:
    """Return the grid over the population's ranges: ``masses`` body masses [kg], ``heights`` heights [m]."""
    return np.linspace(*population.mass_range_kg, masses), np.linspace(*population.height_range_m, heights)


def _answer(
    population: Population,
    worst: dict[str, tuple[float, Governing]],
    grid: tuple[FloatArray, FloatArray],
    rated_nm: dict[str, FloatArray],
    method: str,
    *,
    per_kg: dict[str, FloatArray] | None,
    exact: bool,
) -> PopulationAnswer:
    """Return the answer on ``grid`` (masses, heights) whose worst (need, who) per joint is ``worst``.

    The need's rating takes ``population``'s device factors; ``rated_nm``, ``per_kg`` and
    ``exact`` are :class:`PopulationAnswer`'s ``rated_nm``, ``rated_per_kg_nm`` and ``exact``.
    """
    factor = population.rating.factor
    return PopulationAnswer(
        peak_nm={n: worst[n][0] for n in JOINTS},
        rated_peak_torque_nm={n: worst[n][0] * factor for n in JOINTS},
        governing={n: worst[n][1] for n in JOINTS},
        method=method,
        masses_kg=grid[0],
        heights_m=grid[1],
        rated_nm=rated_nm,
        rated_per_kg_nm=per_kg,
        exact=exact,
    )


def size(population: Population, heights: int | None = None, masses: int | None = None) -> PopulationAnswer:
    """Return the rating that covers every patient of ``population``.

    ``heights`` and ``masses`` are the grid's (None: :data:`GRID_HEIGHTS` and
    :data:`GRID_MASSES`, or :data:`DEVICE_GRID` each with a device worn).

    Raises
    ------
    InputError
        For a seat height (``motion.seat_height_m``), patients the estimate refuses, and,
        with a device worn, a grid over :data:`DEVICE_GRID_MAX` patients (``grid``).
    """
    if _wears_device(population):
        return _size_worn(population, heights or DEVICE_GRID, masses or DEVICE_GRID)
    heights, masses = heights or GRID_HEIGHTS, masses or GRID_MASSES
    m_grid, h_grid = _grid(population, heights, masses)
    m_max = population.mass_range_kg[1]
    rated_per_kg = {j: np.zeros(heights) for j in JOINTS}
    worst: dict[str, tuple[float, Governing]] = {}
    exact = True
    for sex in population.sexes:
        for pace in population.paces:
            results = _estimates(population, sex, pace, h_grid)
            for name in JOINTS:
                peaks = np.array([r.joints[name].peak_nm for r in results])
                rated = np.array([r.ratings[name].rated_peak_torque_nm for r in results])
                rated_per_kg[name] = np.maximum(rated_per_kg[name], rated / m_max)
                # The scaling-law condition: the peak grows with height along the grid.
                exact &= bool(np.all(np.diff(peaks) >= -1e-9 * peaks[1:]))
                k = int(np.argmax(peaks))
                if name not in worst or peaks[k] > worst[name][0]:
                    worst[name] = (float(peaks[k]), Governing(m_max, float(h_grid[k]), sex, *pace))
    mass_part = "moments are linear in body mass, so the largest mass governs"
    if exact:
        height_part = (
            f"the peak grows with height at each of {heights} grid heights per sex and pace, so the "
            "tallest patient governs (scaling law M g H F(H / (g T^2)) with F non-decreasing)"
        )
    else:
        height_part = (
            f"the peak does not grow with height everywhere, so the worst of {heights} grid heights per "
            "sex and pace is reported (grid search)"
        )
    method = f"{mass_part}; {height_part}; every sex and pace given is evaluated"
    rated_nm = {n: m_grid[:, None] * rated_per_kg[n][None, :] for n in JOINTS}
    return _answer(population, worst, (m_grid, h_grid), rated_nm, method, per_kg=rated_per_kg, exact=exact)


def _size_worn(population: Population, heights: int, masses: int) -> PopulationAnswer:
    """Return the worst of every grid patient computed with the device worn (module notes)."""
    if heights * masses > DEVICE_GRID_MAX:
        raise InputError(
            "grid",
            f"a population wearing a device computes every grid patient, at most {DEVICE_GRID_MAX} "
            f"masses x heights per sex ({heights * masses} asked): take a coarser grid, e.g. "
            f"{DEVICE_GRID} x {DEVICE_GRID}",
        )
    m_grid, h_grid = _grid(population, heights, masses)
    durations = np.array(population.paces, dtype=float).reshape(-1, 2)
    peaks = np.zeros((masses, heights, len(JOINTS)))  # worst of sexes and paces
    worst: dict[str, tuple[float, Governing]] = {}
    for sex in population.sexes:
        base = _base(population, sex)
        for i, m in enumerate(m_grid.tolist()):
            for k, h in enumerate(h_grid.tolist()):
                patient = replace(base, body_mass_kg=m, height_m=h)
                peak = patient_summary(patient, durations).peak_nm  # (paces, 3)
                peaks[i, k] = np.maximum(peaks[i, k], peak.max(axis=0))
                for j, name in enumerate(JOINTS):
                    u = int(np.argmax(peak[:, j]))
                    if name not in worst or peak[u, j] > worst[name][0]:
                        worst[name] = (float(peak[u, j]), Governing(m, h, sex, *population.paces[u]))
    factor = population.rating.factor
    method = (
        f"every grid patient ({masses} masses x {heights} heights per sex, every pace given) "
        "computed with the device worn: its fixed mass breaks the scaling law (moments are not "
        "proportional to body mass, and the postures move with it), so the worst grid patient "
        "is reported; exact on the grid, with no proof that a corner governs between its points"
    )
    rated_nm = {n: peaks[:, :, j] * factor for j, n in enumerate(JOINTS)}
    return _answer(population, worst, (m_grid, h_grid), rated_nm, method, per_kg=None, exact=False)


@dataclass(frozen=True)
class Exhaustive:
    """Every patient of a population grid estimated, worst case per joint."""

    #: How many were estimated (masses x heights x sexes x paces).
    patients: int
    #: Per joint, the largest need (both legs). [N*m]
    peak_nm: dict[str, float]
    #: Per joint, that need's actuator rating. [N*m]
    rated_peak_torque_nm: dict[str, float]
    #: Per joint, whose need it is.
    governing: dict[str, Governing]


#: Patients estimated together by :func:`exhaustive`: bounds memory whatever the grid.
EXHAUSTIVE_CHUNK: Final = 16_384


def exhaustive(population: Population, heights: int, masses: int) -> Exhaustive:
    """Return the worst case of every patient on a ``masses`` x ``heights`` grid, by brute force.

    The check on :func:`size`'s scaling-law shortcut: each patient's full estimate (peaks,
    ratings, balance, sensitivities), :data:`EXHAUSTIVE_CHUNK` patients at a time, so
    memory stays bounded for a million patients or more. With a device worn, each patient
    is a full :func:`~estimator.estimate.compute.estimate_many` estimate of their own (its
    closed-form law included), some 0.1 s each: the check on :func:`size`'s summaries.
    """
    m_grid, h_grid = _grid(population, heights, masses)
    mass, height = (a.reshape(-1) for a in np.meshgrid(m_grid, h_grid, indexing="ij"))
    worst: dict[str, tuple[float, float, Governing]] = {}
    count = 0
    for sex in population.sexes:
        base = _base(population, sex)
        for pace in population.paces:
            for lo in range(0, len(mass), EXHAUSTIVE_CHUNK):
                m, h = mass[lo : lo + EXHAUSTIVE_CHUNK], height[lo : lo + EXHAUSTIVE_CHUNK]
                peaks, rated = _chunk_needs(base, m, h, pace)
                count += len(m)
                for j, name in enumerate(JOINTS):
                    k = int(np.argmax(peaks[:, j]))
                    if name not in worst or peaks[k, j] > worst[name][0]:
                        who = Governing(float(m[k]), float(h[k]), sex, *pace)
                        worst[name] = (float(peaks[k, j]), float(rated[k, j]), who)
    return Exhaustive(
        patients=count,
        peak_nm={n: worst[n][0] for n in JOINTS},
        rated_peak_torque_nm={n: worst[n][1] for n in JOINTS},
        governing={n: worst[n][2] for n in JOINTS},
    )


def _chunk_needs(
    base: EstimateInput, mass: FloatArray, height: FloatArray, pace: tuple[float, float]
) -> tuple[FloatArray, FloatArray]:
    """Return the peaks and rated peak torques (p, 3) of patients (p,) of ``base`` at ``pace``. [N*m]"""
    if base.device is None:
        durations = np.broadcast_to(np.asarray(pace, dtype=float), (len(mass), 2))
        result = estimate_table_patients(base, mass, height, np.ascontiguousarray(durations))
        return result.summary.peak_nm, result.ratings.rated_peak_torque_nm
    requests = [
        replace(base, body_mass_kg=m, height_m=h, phase1_duration_s=pace[0], phase2_duration_s=pace[1])
        for m, h in zip(mass.tolist(), height.tolist(), strict=True)
    ]
    estimates = []
    for each in estimate_many(requests):
        if isinstance(each, InputError):
            raise each
        estimates.append(each)
    peaks = np.array([[e.joints[j].peak_nm for j in JOINTS] for e in estimates])
    rated = np.array([[e.ratings[j].rated_peak_torque_nm for j in JOINTS] for e in estimates])
    return peaks, rated


def coverage(answer: PopulationAnswer, capacity_nm: dict[str, float]) -> FloatArray:
    """Return, per grid height, the largest body mass a motor of ``capacity_nm`` covers. [kg], (n_h,)

    ``capacity_nm`` is the rated peak torque one actuator can give, per joint (joints
    missing are unlimited). NaN where it covers none of the range, the range's top where it
    covers all of it. Without a device every need is linear in mass, so at each height the
    motor covers masses up to capacity / need-per-kg, exactly. With a device the need is
    not proportional to mass and is known on the grid only: the answer is the heaviest grid
    mass up to which every grid patient of that height is covered.
    """
    if answer.rated_per_kg_nm is None:
        return _grid_coverage(answer, capacity_nm)
    lo, hi = float(answer.masses_kg[0]), float(answer.masses_kg[-1])
    limit = np.full(len(answer.heights_m), np.inf)
    for joint, cap in capacity_nm.items():
        per_kg = answer.rated_per_kg_nm[joint]
        safe = np.where(per_kg > 0, per_kg, 1.0)
        limit = np.minimum(limit, np.where(per_kg > 0, cap / safe, np.inf))
    return np.asarray(np.where(limit >= lo, np.minimum(limit, hi), np.nan))


def _grid_coverage(answer: PopulationAnswer, capacity_nm: dict[str, float]) -> FloatArray:
    """Return, per grid height, the heaviest grid mass covered with every lighter one. [kg], (n_h,)"""
    fits = np.ones((len(answer.masses_kg), len(answer.heights_m)), dtype=bool)
    for joint, cap in capacity_nm.items():
        fits &= answer.rated_nm[joint] <= cap
    covered = np.logical_and.accumulate(fits, axis=0).sum(axis=0)  # lightest first, per height
    return np.asarray(np.where(covered > 0, answer.masses_kg[np.maximum(covered - 1, 0)], np.nan))
