"""How each joint's peak moment changes with body size and with each segment value.

Each derivative is a central difference with the parameter moved by +- :data:`RELATIVE_STEP`
of its value and everything the body decides solved again: the postures the motion rules
derive from it (the balanced seat-off, the knee for a seat height). By the envelope
theorem (Milgrom and Segal 2002) the derivative of a peak, max_s |M(s, p)|, is the
derivative of |M| at the peak's own instant, where the peak sits in the interior of a
phase and also where it sits at a phase's end; so the perturbed moments are read at the
unperturbed peak's instant (interpolated from the three grid instants around it) and
differenced. The difference is accurate to about (h p)^2, far below the 0.5 % asked.
Body mass is exact: with table proportions kept, every moment is linear in it.

Computed for all patients of a cohort at once: every perturbed body is shared by the cohort
because the steps are relative, and its moments at a grid instant, once computed, are kept
for the next patients of the same kind (:class:`PerturbedMoments`).

A patient wearing a device (a cohort of one): the patient's own segments are perturbed and
the device worn again on each perturbed body (:func:`estimator.device.wear`), so the
derivatives are the patient's with the device kept on. Body mass and height move the
patient's segments with the device's parts as they are (its mass fixed in kg, its parts'
centres where the request puts them); the body-mass derivative is then a central difference
too, since the device's share does not grow with M.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from functools import cached_property, lru_cache
from typing import Final

import numpy as np
from numpy.typing import NDArray

from estimator.body.anthropometry import SEGMENTS, Body, Segment, resize
from estimator.device import WornBody, wear
from estimator.errors import InputError
from estimator.estimate.cohort import Cohort, CohortSummary
from estimator.estimate.inputs import PostureRule
from estimator.joints import LOADED
from estimator.mechanics.dynamics import Chain, FloatArray, gravity_moments, joint_moments
from estimator.mechanics.peaks import parabola
from estimator.motion.scenario import Phase
from estimator.motion.trajectory import Trajectory, shape, trajectory_kind
from estimator.motion.unit_rise import GRID_POINTS, UnitRise

#: Segment values the peak is differentiated by (per leg for shank and thigh).
PARAMETERS: Final = tuple((seg, f.name) for seg in SEGMENTS for f in fields(Segment))
RELATIVE_STEP: Final = 1e-4


@dataclass(frozen=True)
class Sensitivity:
    """Derivatives of one patient's peak moments, per joint (ankle, knee, hip)."""

    #: d peak / d body mass, table proportions kept; ndarray (3,). [N*m/kg]
    body_mass_nm_per_kg: FloatArray
    #: d peak / d height, table proportions kept; ndarray (3,). [N*m/m]
    height_nm_per_m: FloatArray
    #: d peak / d segment value per joint, in the order of :data:`PARAMETERS`, others held;
    #: shank and thigh per leg, both legs changed together; ndarray (3, 12).
    #: [N*m per kg, per m, per kg*m^2]
    segment_table: FloatArray

    @cached_property
    def segments(self) -> dict[tuple[str, str], FloatArray]:
        """:attr:`segment_table` by (segment, field), each (3,): the columns, not copies."""
        return dict(zip(PARAMETERS, self.segment_table.T, strict=True))


def _perturbed(unit: Body, segment: str, name: str, factor: float) -> Body:
    parts = {"shank": unit.shank, "thigh": unit.thigh, "hat": unit.hat}
    seg = parts[segment]
    parts[segment] = replace(seg, **{name: getattr(seg, name) * factor})
    return Body(parts["shank"], parts["thigh"], parts["hat"], unit.foot)


def _size(name: str, mass: FloatArray, height: FloatArray) -> FloatArray:
    """Return what one unit of a unit-body value is worth for each patient."""
    if name == "mass_kg":
        return mass
    if name == "inertia_kg_m2":
        return np.asarray(mass * height**2)
    return height


#: Per parameter, the powers of M and H one unit-body unit of it is worth (kg, m, kg*m^2).
_MASS_POWER: Final = np.array([1.0 if n in ("mass_kg", "inertia_kg_m2") else 0.0 for _, n in PARAMETERS])
_HEIGHT_POWER: Final = np.array(
    [0.0 if n == "mass_kg" else 2.0 if n == "inertia_kg_m2" else 1.0 for _, n in PARAMETERS]
)
_JOINT: Final = np.arange(3)
_AROUND: Final = np.array([-1, 0, 1])
#: Quadratic interpolation weights of the values at -1, 0, 1 as polynomials in x: rows x^0, x^1, x^2.
_LAGRANGE_0, _LAGRANGE_1, _LAGRANGE_2 = np.array([[0.0, 1.0, 0.0], [-0.5, 0.0, 0.5], [0.5, -1.0, 0.5]])
#: Index of phase 2, which alone loads the ankle and knee.
_LOADED_PHASE2: Final = 1


@dataclass(frozen=True)
class CohortSensitivity:
    """Every patient's sensitivities as arrays; :meth:`patient` gives one :class:`Sensitivity`."""

    #: As :attr:`Sensitivity.body_mass_nm_per_kg`; ndarray (p, 3).
    body_mass_nm_per_kg: FloatArray
    #: As :attr:`Sensitivity.height_nm_per_m`; ndarray (p, 3).
    height_nm_per_m: FloatArray
    #: d peak / d segment value per joint, in the order of :data:`PARAMETERS`;
    #: ndarray (p, 3, 12).
    segments: FloatArray

    def patient(self, i: int) -> Sensitivity:
        """Return patient ``i``'s sensitivities."""
        return Sensitivity(
            body_mass_nm_per_kg=self.body_mass_nm_per_kg[i],
            height_nm_per_m=self.height_nm_per_m[i],
            segment_table=self.segments[i],
        )


def cohort_sensitivity(
    cohort: Cohort, summary: CohortSummary, postures_of: PostureRule, worn: WornBody | None = None
) -> CohortSensitivity:
    """Return every patient's sensitivities (``postures_of`` re-solves the cohort's postures).

    The perturbed moments are read at each unperturbed peak's instant, in the phase that
    sets it, by quadratic interpolation between the three grid instants around it.
    ``worn`` is the device the cohort's one patient wears (module notes), None for none.
    """
    h = RELATIVE_STEP
    if worn is None:
        perturbed = _perturbed_moments(cohort.unit, postures_of)
    else:
        perturbed = _worn_perturbed_moments(
            worn, float(cohort.mass_kg[0]), float(cohort.height_m[0]), postures_of, cohort.unit.trajectory
        )
    n = perturbed.grid
    mass, height = cohort.mass_kg, cohort.height_m
    rows = np.arange(len(mass))[:, None]
    peak = summary.phase_peak  # (p, 2, 3), signed
    # Ankle and knee are loaded in phase 2 only; the hip's larger phase sets its peak.
    governing = np.full((len(mass), 3), _LOADED_PHASE2, dtype=np.intp)
    governing[:, 2] = np.abs(peak[:, 1, 2]) > np.abs(peak[:, 0, 2])
    index = summary.phase_peak_index[rows, governing, _JOINT]  # (p, 3)
    centre = np.minimum(np.maximum(index, 1), n - 2)
    # The peak's instant in grid steps from the centre, and the interpolation weights there.
    x = summary.phase_peak_s[rows, governing, _JOINT] * (n - 1) - centre  # (p, 3), in [-1, 1]
    x = x[..., None]
    weights = _LAGRANGE_0 + x * (_LAGRANGE_1 + x * _LAGRANGE_2)  # (p, 3, 3): x(x-1)/2, 1-x^2, x(x+1)/2
    window = (governing * n + centre)[..., None] + _AROUND  # (p, 3 joints, 3 instants)
    lam = (height / cohort.gravity)[:, None] / cohort.durations_s[rows, governing] ** 2  # (p, 3)
    # The peak at +h minus the peak at -h, height first, per M g H: da + lambda db at the instant.
    both = np.einsum("pjk,pjkc->pjc", weights, perturbed.at(window))  # (p, 3, 26): da then db
    pairs = both.shape[-1] // 2
    # |M| changes as M does, times the sign of the peak.
    scale = np.sign(peak[rows, governing, _JOINT]) * (mass * cohort.gravity * height)[:, None]  # (p, 3)
    change = scale[..., None] * (both[..., :pairs] + lam[..., None] * both[..., pairs:])  # (p, 3, 13)
    # A zero value (no such part) has no derivative to report.
    value = (
        perturbed.values_or_one * mass[:, None] ** _MASS_POWER * height[:, None] ** _HEIGHT_POWER
    )  # (p, 12)
    count = len(PARAMETERS)
    segments = change[..., 1 : 1 + count] * (perturbed.given / (2.0 * h * value))[:, None, :]
    return CohortSensitivity(
        # Linear in M with the proportions kept; with a device kept on, its own pair.
        body_mass_nm_per_kg=(
            summary.peak_nm / mass[:, None]
            if worn is None
            else change[..., 1 + count] / (2.0 * h * mass[:, None])
        ),
        height_nm_per_m=change[..., 0] / (2.0 * h * height[:, None]),
        segments=segments,
    )


def _bodies(unit: Body) -> list[tuple[Body, float]]:
    """The perturbed bodies and height factors, in the order :func:`cohort_sensitivity` reads them."""
    h = RELATIVE_STEP
    bodies: list[tuple[Body, float]] = [(unit, 1.0 + h), (unit, 1.0 - h)]
    for segment, name in PARAMETERS:
        bodies += [(_perturbed(unit, segment, name, 1.0 + sign * h), 1.0) for sign in (1.0, -1.0)]
    return bodies


@lru_cache(maxsize=64)
def _perturbed_moments(unit: UnitRise, postures_of: PostureRule) -> PerturbedMoments:
    """Return the perturbed moments of a unit rise's proportions under a posture rule (both by identity)."""
    bodies = [(body, 1.0, factor) for body, factor in _bodies(unit.body)]
    return PerturbedMoments(bodies, unit.body, postures_of, unit.trajectory)


def _worn_perturbed_moments(
    worn: WornBody, mass_kg: float, height_m: float, postures_of: PostureRule, trajectory: Trajectory
) -> PerturbedMoments:
    """Return the perturbed moments of a patient of ``mass_kg``, ``height_m`` with ``worn``'s device kept on.

    The patient's own proportions are perturbed as :func:`_bodies` does, each perturbed
    patient wears the device again at full size, and its worn proportions are taken at the
    size it has: the height pair at H (1 +- h), the body-mass pair (last) at M (1 +- h).
    """
    h = RELATIVE_STEP
    patient = resize(worn.patient, 1.0 / mass_kg, 1.0 / height_m)

    def worn_unit(body: Body, mass_factor: float, height_factor: float) -> Body:
        mass, height = mass_kg * mass_factor, height_m * height_factor
        try:
            on = wear(resize(body, mass, height), worn.device).body
        except InputError:  # a part's centre just off a shortened segment: no derivative
            on = resize(body, math.nan, math.nan)
        return resize(on, 1.0 / mass, 1.0 / height)

    bodies = [(worn_unit(body, 1.0, factor), 1.0, factor) for body, factor in _bodies(patient)]
    bodies += [(worn_unit(patient, 1.0 + sign * h, 1.0), 1.0 + sign * h, 1.0) for sign in (1.0, -1.0)]
    return PerturbedMoments(bodies, patient, postures_of, trajectory)


class PerturbedMoments:
    """The perturbed bodies' unit moment differences at grid instants, each computed on first use.

    For every parameter, the moment at +h minus the moment at -h, split like the moments
    into a gravity part da and an inertial part db (per M g H, db times lambda): for the
    height the patient's own size moves too, so da = f+ a+ - f- a- and db = f+^2 b+ - f-^2 b-
    with f = 1 +- h. Table patients of one kind share every perturbed body (the steps are
    relative), so after the first requests their sensitivities cost a few array look-ups.
    The tables are allocated whole but filled only where asked (untouched pages cost no
    memory). Each perturbed body moves through its own rise: its postures solved again and its
    own phase-2 path (for the balanced trajectory, its own trunk path).
    """

    def __init__(
        self,
        bodies: list[tuple[Body, float, float]],
        unit: Body,
        postures_of: PostureRule,
        trajectory: Trajectory,
    ) -> None:
        """Hold ``bodies`` (proportions, mass factor, height factor), in pairs +h then -h.

        ``unit`` is the body whose segment values are stepped (the patient's own).
        """
        chains, poses = [], []
        for body, _, factor in bodies:
            try:
                poses.append(np.stack([p.q for p in postures_of(body, factor)]))
            except (InputError, ValueError):
                poses.append(np.full((3, 3), np.nan))
            chains.append(Chain.from_body(body))
        self.chain = Chain.stack(chains)
        q = np.stack(poses)  # (K, 3 postures, 3)
        self.postures = q
        self.path = trajectory_kind(trajectory).rows  # phase 2; phase 1 is always minimum jerk
        self.start, self.delta = q[:, :2], q[:, 1:] - q[:, :2]  # (K, 2 phases, 3)
        self.factors = np.array([factor for _, _, factor in bodies])
        self.mass_factors = np.array([factor for _, factor, _ in bodies])
        values = np.array([getattr(unit.segment(segment), name) for segment, name in PARAMETERS])
        self.given = (values > 0).astype(float)
        self.values_or_one = np.where(values > 0, values, 1.0)
        self.grid = GRID_POINTS
        # (key, joint, da of each parameter then db of each): parameters contiguous to gather
        self.table = np.empty((2 * self.grid, 3, len(bodies)))
        self.known = np.zeros(2 * self.grid, dtype=bool)

    def at(self, keys: NDArray[np.intp]) -> FloatArray:
        """Return da then db at ``keys`` = phase * n + instant (p, 3, 3): (p, 3, 3, 26).

        Along the second axis joint j: its own moment's differences at its keys.
        """
        if not self.known[keys].all():
            self._compute(np.unique(keys[~self.known[keys]]))
        return np.asarray(self.table[keys, _JOINT[:, None]])

    def _compute(self, keys: NDArray[np.intp]) -> None:
        phase, instant = np.divmod(keys, self.grid)
        s = instant / (self.grid - 1.0)
        f, fd, fdd = shape(s)  # (m,)
        start, delta = self.start[:, phase], self.delta[:, phase]  # (K, m, 3)
        q = start + f[None, :, None] * delta
        qd, qdd = fd[None, :, None] * delta, fdd[None, :, None] * delta
        rising = phase == 1
        if rising.any():
            solved = self.path(self.chain, self.postures[:, 1], self.postures[:, 2], 1.0, s[rising])
            q[:, rising], qd[:, rising], qdd[:, rising] = solved.q, solved.qd, solved.qdd
        a = gravity_moments(self.chain, q, gravity=1.0)  # (K, m, 3)
        b = joint_moments(self.chain, q, qd, qdd, gravity=0.0)
        factor, mass = self.factors[:, None, None], self.mass_factors[:, None, None]
        # The patient's own size moves with the height pair (and, with a device, the mass pair).
        a, b = mass * factor * a, mass * factor**2 * b
        self.table[keys] = np.moveaxis(np.concatenate([a[0::2] - a[1::2], b[0::2] - b[1::2]]), 0, -1)
        self.known[keys] = True


def fixed_motion_sensitivity(
    unit: Body,
    mass_kg: float,
    height_m: float,
    phases: tuple[Phase, Phase],
    summary: CohortSummary,
    worn: WornBody | None = None,
) -> Sensitivity:
    """Return the sensitivities of peaks over a given (recorded) motion, which stays as it is.

    Same central differences as :func:`cohort_sensitivity`, with the angles fixed at every
    instant; the peak is the vertex of the parabola through its three grid points. With a
    device worn (``worn``), the patient's own segments are stepped and the device worn again,
    its mass fixed (module notes); ``unit`` is then the worn proportions and is not used.
    """
    h = RELATIVE_STEP
    if worn is not None:
        unit = resize(worn.patient, 1.0 / mass_kg, 1.0 / height_m)
    chain = _fixed_motion_chain(unit, mass_kg, height_m, worn)
    k = chain.mass.shape[0]
    q, qd, qdd = (np.broadcast_to(x[None], (k, 9, 3)) for x in _around_peaks(phases, summary))
    moments = joint_moments(chain, q, qd, qdd)  # (K, 9, 3)
    y = np.abs(np.stack([moments[:, 3 * j : 3 * j + 3, j] for j in range(3)], axis=1))  # (K, 3, 3)
    _, peaks = parabola(y[..., 0], y[..., 1], y[..., 2])
    derivative: dict[tuple[str, str], FloatArray] = {}
    for p, (segment, name) in enumerate(PARAMETERS):
        value = getattr(unit.segment(segment), name) * float(
            _size(name, np.array(mass_kg), np.array(height_m))
        )
        derivative[(segment, name)] = (
            (peaks[2 + 2 * p] - peaks[3 + 2 * p]) / (2.0 * h * value) if value > 0 else np.zeros(3)
        )
    mass_pair = 2 + 2 * len(PARAMETERS)
    return Sensitivity(
        body_mass_nm_per_kg=(
            summary.peak_nm[0] / mass_kg
            if worn is None
            else (peaks[mass_pair] - peaks[mass_pair + 1]) / (2.0 * h * mass_kg)
        ),
        height_nm_per_m=(peaks[0] - peaks[1]) / (2.0 * h * height_m),
        segment_table=np.stack(list(derivative.values()), axis=1),
    )


def _fixed_motion_chain(unit: Body, mass_kg: float, height_m: float, worn: WornBody | None) -> Chain:
    """Return the perturbed bodies at full size, stacked: :func:`_bodies`' order, then the mass pair.

    With a device, each perturbed patient wears it again (a part off a shortened segment
    leaves a body of NaN: no derivative) and a body-mass pair follows the others.
    """
    h = RELATIVE_STEP
    sizes = [(body, mass_kg, height_m * factor) for body, factor in _bodies(unit)]
    if worn is not None:
        sizes += [(unit, mass_kg * (1.0 + sign * h), height_m) for sign in (1.0, -1.0)]

    def full(body: Body, mass: float, height: float) -> Body:
        resized = resize(body, mass, height)
        if worn is None:
            return resized
        try:
            return wear(resized, worn.device).body
        except InputError:
            return resize(body, math.nan, math.nan)

    return Chain.stack([Chain.from_body(full(*size)) for size in sizes])


def _around_peaks(phases: tuple[Phase, Phase], summary: CohortSummary) -> tuple[FloatArray, ...]:
    """Return angles, velocities and accelerations at the three grid instants around each peak. (9, 3)

    Rows 3 j to 3 j + 2 are joint j's, in the phase that sets its peak.
    """
    loaded = np.array([LOADED[1], LOADED[2]])
    governing = np.argmax(np.where(loaded, np.abs(summary.phase_peak[0]), -1.0), axis=0)  # (3,)
    n = len(phases[0].time_s)
    q, qd, qdd = [], [], []
    for j in range(3):
        phase = phases[governing[j]]
        s_peak = summary.phase_peak_s[0, governing[j], j]
        i = int(np.clip(np.rint(s_peak * (n - 1)), 1, n - 2))
        rows = slice(i - 1, i + 2)
        q.append(phase.samples.q[rows])
        qd.append(phase.samples.qd[rows])
        qdd.append(phase.samples.qdd[rows])
    return np.concatenate(q), np.concatenate(qd), np.concatenate(qdd)
