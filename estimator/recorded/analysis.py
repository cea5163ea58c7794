"""Moments from a patient's own recorded rise, processed as a gait lab's inverse dynamics.

The recording (:mod:`estimator.recorded.recording`) is processed as OpenSim's Inverse Dynamics Tool
does (``lowpass_cutoff_frequency_for_coordinates``; a negative cut-off turns filtering off):

1.-3. resample, low-pass and spline the angles (:mod:`estimator.recorded.smoothing`);
4. find the rises in the part analysed, the sit-downs between them left out
   (:mod:`estimator.recorded.rises`);
5. split each at seat-off (given, or detected as the onset of knee extension: the last instant
   before the fastest knee extension at which extension ran slower than
   :data:`estimator.recorded.rises.SEAT_OFF_FRACTION` of that peak) and run the same inverse
   dynamics, peaks, balance check, ratings and closed-form comparison as for the modelled
   motion; of several rises, each joint takes its largest peak of any
   (:mod:`estimator.recorded.several`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from scipy.integrate import simpson
from scipy.interpolate import BSpline

from estimator.body.anthropometry import Body
from estimator.device import WornBody
from estimator.errors import InputError
from estimator.estimate import cautions
from estimator.estimate.cohort import CohortSummary
from estimator.estimate.compute import ClosedForm, Estimate, law_for
from estimator.estimate.inputs import EstimateInput, proportions, resolve_worn
from estimator.estimate.rating import rate
from estimator.joints import JOINTS, LOADED
from estimator.mechanics.balance import Balance, foot_centre_of_pressure
from estimator.mechanics.dynamics import FloatArray, floor_force, joint_moments
from estimator.mechanics.forces import FloorWrench, check_against, plated_moments
from estimator.mechanics.peaks import grid_peaks
from estimator.motion.posture import Posture
from estimator.motion.scenario import Phase, Scenario
from estimator.motion.trajectory import Samples
from estimator.motion.unit_rise import GRID_POINTS, PROFILE_STRIDE
from estimator.recorded.edges import cut_caution, cut_in_motion
from estimator.recorded.recording import Recording
from estimator.recorded.rises import (
    SEAT_OFF_MARGIN_S,
    RiseSpan,
    detect_seat_off,
    find_rises,
    standing_time,
)
from estimator.recorded.several import (
    balance_over,
    given_rise,
    joints_over,
    seat_off_words,
    sensitivity_over,
    shown,
)
from estimator.recorded.smoothing import (
    DEFAULT_CUTOFF_HZ,
    SmoothMotion,
    smooth,
    smooth_wrench,
)
from estimator.recorded.uncertainty import PeakBand, peak_band


@dataclass(frozen=True)
class PlateFigures:
    """What the force plates changed: kinematics-only peaks beside, and the residual."""

    #: Phase-2 peaks of the kinematics-only moments, ankle, knee, hip; ndarray (3,). [N*m]
    top_down_peak_nm: FloatArray
    #: Largest magnitude of measured minus implied floor force over phase 2. [N]
    residual_force_peak_n: float
    #: RMS magnitude of measured minus implied floor force over phase 2. [N]
    residual_force_rms_n: float
    #: Largest |measured minus implied floor moment about the ankle|. [N*m]
    residual_moment_peak_nm: float


@dataclass(frozen=True)
class RecordedRise:
    """The recorded rise on the analysis grid of each phase, at the patient's size."""

    phases: tuple[Phase, Phase]
    summary: CohortSummary
    seat_off_s: float
    seat_off_detected: bool
    motion: SmoothMotion
    cop_m: FloatArray
    chair: bool = True
    plates: PlateFigures | None = None
    band: PeakBand | None = None
    #: When the rise reaches standing (:func:`estimator.recorded.rises.standing_time`), on the
    #: file's own time. [s]
    standing_s: float = math.nan


Bounds = tuple[tuple[float, float], tuple[float, float]]


def phase_bounds(motion: SmoothMotion, seat_off_s: float) -> Bounds:
    """Return phase 1 and phase 2 as (start, end) on the file's own time. [s]"""
    return (motion.start_s, seat_off_s), (seat_off_s, motion.end_s)


def _plate_figures(
    s: FloatArray, top_down: FloatArray, d_force: FloatArray, d_moment: FloatArray
) -> PlateFigures:
    """Return the kinematics-only peaks and the residual between measured and implied floor wrench."""
    magnitude = np.hypot(d_force[:, 0], d_force[:, 1])
    return PlateFigures(
        top_down_peak_nm=np.abs(grid_peaks(s, top_down)[1]),
        residual_force_peak_n=float(np.max(magnitude)),
        residual_force_rms_n=float(np.sqrt(np.mean(magnitude**2))),
        residual_moment_peak_nm=float(np.max(np.abs(d_moment))),
    )


def _phase(
    scenario_body: Scenario,
    motion: SmoothMotion,
    number: int,
    bound: tuple[float, float],
    s: FloatArray,
    wrench: BSpline | None,
) -> tuple[Phase, PlateFigures | None]:
    """Return phase ``number`` of ``motion`` over ``bound`` at fractions ``s``, and plated figures."""
    chain, g = scenario_body.chain, scenario_body.gravity
    a, b = bound
    t = a + s * (b - a)
    m = motion.at(t)
    moment = joint_moments(chain, m.q, m.qd, m.qdd, g)
    plates = None
    if number == 2 and wrench is not None:
        top_down = moment
        moment, d_force, d_moment = plated_moments(chain, m.q, m.qd, m.qdd, g, top_down, wrench(t))
        plates = _plate_figures(s, top_down, d_force, d_moment)
    phase = Phase(
        number,
        t,
        Samples(s, m.q, m.qd, m.qdd),
        moment,
        -moment * m.qd,
        floor_force(chain, m.q, m.qd, m.qdd, g),
    )
    return phase, plates


def _summarise(phases: tuple[Phase, Phase], bounds: Bounds, cop: FloatArray) -> CohortSummary:
    """Return the per-joint figures of the two phases as a one-patient cohort summary."""
    peaks, peak_s, powers, squares, speeds = [], [], [], [], []
    for phase, (a, b) in zip(phases, bounds, strict=True):
        s, moment = phase.samples.s, phase.moment
        ps, pk, _ = grid_peaks(s, moment)
        if b == a:  # no phase 1: nothing was held on a seat
            ps, pk = np.zeros_like(ps), np.zeros_like(pk)
        _, pw, _ = grid_peaks(s, phase.power)
        _, sp, _ = grid_peaks(s, phase.samples.qd)
        peaks.append(pk)
        peak_s.append(ps)
        powers.append(np.abs(pw))
        speeds.append(np.degrees(np.abs(sp)))
        squares.append(simpson(moment**2, x=phase.time_s, axis=0))
    mask = [np.array(LOADED[1], dtype=float), np.array(LOADED[2], dtype=float)]
    durations = np.array([b - a for a, b in bounds])
    loaded_time = durations[0] * mask[0] + durations[1] * mask[1]
    rms = np.sqrt((squares[0] * mask[0] + squares[1] * mask[1]) / loaded_time)
    pushing = ~np.isnan(cop)
    return CohortSummary(
        phase_peak=np.stack(peaks)[None],
        phase_peak_s=np.stack(peak_s)[None],
        phase_peak_index=np.rint(np.stack(peak_s)[None] * (GRID_POINTS - 1)).astype(np.intp),
        rms_nm=rms[None],
        peak_speed_deg_s=np.where(mask[0] > 0, np.maximum(speeds[0], speeds[1]), speeds[1])[None],
        peak_power_w=np.where(mask[0] > 0, np.maximum(powers[0], powers[1]), powers[1])[None],
        cop_min_m=np.array([np.min(cop[pushing]) if pushing.any() else np.nan]),
        cop_max_m=np.array([np.max(cop[pushing]) if pushing.any() else np.nan]),
        floor_pulls=np.array([not pushing.all()]),
    )


def analyse(
    scenario_body: Scenario,
    motion: SmoothMotion,
    seat_off_s: float,
    detected: bool,
    chair: bool = True,
    wrench: BSpline | None = None,
) -> RecordedRise:
    """Return phases and per-joint figures of ``motion`` for the body of ``scenario_body``.

    Without a ``chair`` phase 1 lasts no time and every phase-1 figure is zero. With a
    measured floor ``wrench`` (:func:`smooth_wrench`), phase 2's moments are bottom-up
    (:func:`estimator.mechanics.forces.plated_moments`); phase 1's stay top-down, the seat's share unmeasured.
    """
    bounds = phase_bounds(motion, seat_off_s)
    s = np.linspace(0.0, 1.0, GRID_POINTS)
    first, _ = _phase(scenario_body, motion, 1, bounds[0], s, wrench)
    second, plates = _phase(scenario_body, motion, 2, bounds[1], s, wrench)
    cop = foot_centre_of_pressure(
        second.moment[:, 0], second.floor, scenario_body.body.foot, scenario_body.gravity
    )
    summary = _summarise((first, second), bounds, cop)
    standing = standing_time(motion, seat_off_s)
    return RecordedRise(
        (first, second), summary, seat_off_s, detected, motion, cop, chair, plates, standing_s=standing
    )


def postures(motion: SmoothMotion, seat_off_s: float) -> tuple[Posture, Posture, Posture]:
    """Return the recorded seated, seat-off and standing postures."""
    q = motion.at(np.array([motion.start_s, seat_off_s, motion.end_s])).q
    return Posture(*q[0]), Posture(*q[1]), Posture(*q[2])


@dataclass(frozen=True)
class RecordedEstimate(Estimate):
    """An estimate over a recorded motion instead of the modelled one."""

    #: The rise shown (its phases, seat-off and spline): of several, the largest knee moment's
    #: (:func:`estimator.recorded.several.shown`).
    recorded: RecordedRise
    #: Every rise found in the part analysed, earliest first; the one of :attr:`recorded` among them.
    rises: tuple[RecordedRise, ...] = ()
    #: The part analysed, on the file's own time. [s]
    part_s: tuple[float, float] = (math.nan, math.nan)

    @property
    def phases(self) -> tuple[Phase, Phase]:
        """The recorded phases on the analysis grid."""
        return self.recorded.phases

    @property
    def phase2_cop_m(self) -> FloatArray:
        """The recording's phase-2 centre of pressure every PROFILE_STRIDE-th grid instant. [m]"""
        return self.recorded.cop_m[::PROFILE_STRIDE]


def _seat_off(
    motion: SmoothMotion, seat_off_time_s: float | None, chair: bool, part: str = "the part analysed"
) -> tuple[float, bool]:
    """Return seat-off on the file's time [s] and whether it was detected rather than given.

    ``motion`` runs over one rise, called ``part`` in a refusal.

    Raises
    ------
    InputError
        For a seat-off that leaves no trunk lean or no rise inside the rise.
    """
    detected = seat_off_time_s is None and chair
    if not chair:
        seat_off = motion.start_s
    elif seat_off_time_s is None:
        seat_off = detect_seat_off(motion)
    else:
        seat_off = float(seat_off_time_s)
    margin = SEAT_OFF_MARGIN_S
    if chair and not motion.start_s + margin <= seat_off <= motion.end_s - margin:
        field = "file" if detected else "seat_off_time_s"
        raise InputError(
            field,
            f"seat-off at {seat_off:.2f} s leaves no trunk lean or no rise inside {part} "
            f"({motion.start_s:.2f}-{motion.end_s:.2f} s, the file's own time)"
            + ("; give seat_off_time_s, or say the rise has no chair" if detected else ""),
        )
    return seat_off, detected


def _scenario(
    request: EstimateInput,
    body: Body,
    unit: Body,
    motion: SmoothMotion,
    seat_off: float,
    worn: WornBody | None = None,
) -> Scenario:
    """Return the scenario of ``body`` (proportions ``unit``) in the recorded postures and durations."""
    seated, at_seat_off, standing = postures(motion, seat_off)
    return Scenario(
        worn=worn,
        body=body,
        unit_body=unit,
        body_mass_kg=request.body_mass_kg,
        height_m=request.height_m,
        seated=seated,
        seat_off=at_seat_off,
        standing=standing,
        phase1_duration_s=seat_off - motion.start_s,
        phase2_duration_s=motion.end_s - seat_off,
    )


def _plated(forces: FloorWrench, motion: SmoothMotion, body: Body, gravity: float) -> BSpline:
    """Return the spline of the wrench the feet pass to the links, once the measured one is checked.

    The plates weigh a device's feet parts too (``body.foot``): their weight, m_f g down at
    x_f ahead of the ankle, is taken off the measured force and its moment about the ankle
    before the links' bottom-up moments (docs/design/device.md, "Feet parts and balance").
    """
    foot = body.foot
    check_against(forces, motion.start_s, motion.end_s, foot.length_m)
    if foot.device_mass_kg > 0.0:
        weight = foot.device_mass_kg * gravity
        forces = replace(
            forces,
            force_n=forces.force_n - np.array([0.0, weight]),
            ankle_moment_nm=forces.ankle_moment_nm - weight * foot.device_com_x_m,
        )
    return smooth_wrench(forces, motion)


def _warnings(
    request: EstimateInput,
    scenario: Scenario,
    balance: Balance,
    rises: Sequence[RecordedRise],
    recording: Recording,
    wrench: BSpline | None,
) -> list[str]:
    """Return the cautions of a recorded estimate: how it was processed first, then the model's.

    ``scenario`` is the rise shown's (:func:`estimator.recorded.several.shown`).
    """
    rise = rises[0]
    motion = rise.motion
    warnings = cautions.collect(
        replace(
            request,
            phase1_duration_s=scenario.phase1_duration_s,
            phase2_duration_s=scenario.phase2_duration_s,
        ),
        scenario,
        None,  # the law describes the modelled rise, not a measured one: no caution about it
        balance,
    )
    phases = [phase for each in rises for phase in each.phases]
    for end, moved in reversed(cut_in_motion(phases, motion, scenario, recording, wrench).items()):
        warnings.insert(0, cut_caution(end, moved, motion))
    cut = "no filter" if motion.cutoff_hz is None else f"a {motion.cutoff_hz:g} Hz zero-lag low-pass filter"
    how = "detected at the onset of knee extension" if rise.seat_off_detected else "as given"
    if wrench is None:
        warnings.insert(
            0,
            "No force plates: the ankle's moment carries the whole body's momentum through "
            "differentiated angles and is unreliable; upload the plates (forces) for a lab-grade ankle.",
        )
    if len(rises) > 1:
        warnings.insert(0, seat_off_words(rises, cut))
    elif rise.chair:
        warnings.insert(
            0, f"Recorded motion ({cut}); seat-off at {rise.seat_off_s:.2f} s (the file's time), {how}."
        )
    else:
        warnings.insert(0, f"Recorded motion ({cut}); no chair: the whole recording is the rise.")
    return warnings


def _unvalued_law(request: EstimateInput) -> ClosedForm:
    """Return ``request``'s closed-form law with its equations alone, every value NaN.

    The law describes a modelled rise; a recording can lie any distance from it (over 1000 %
    off for a squat), so it is kept for its equations and valued nowhere.
    """
    return ClosedForm(
        law=law_for(request), peak_nm=dict.fromkeys(JOINTS, math.nan), max_relative_error=math.nan
    )


def _each_rise(
    request: EstimateInput,
    bodies: tuple[Body, Body, WornBody | None],
    motion: SmoothMotion,
    spans: Sequence[RiseSpan],
    seat_off_time_s: float | None,
    chair: bool,
    forces: FloorWrench | None,
) -> tuple[list[RecordedRise], list[Scenario], BSpline | None]:
    """Return each rise of ``spans`` analysed, its scenario, and the measured wrench's spline.

    ``bodies`` are the body, its proportions and what it wears; a given seat-off is the
    rise's it lies in (:func:`estimator.recorded.several.given_rise`), the others detected.
    """
    body, unit, worn = bodies
    given = given_rise(spans, seat_off_time_s)
    rises: list[RecordedRise] = []
    scenarios: list[Scenario] = []
    wrench: BSpline | None = None
    for k, span in enumerate(spans):
        part = replace(motion, start_s=span.start_s, end_s=span.end_s)
        noun = "the part analysed" if len(spans) == 1 else f"rise {k + 1}"
        seat_off, detected = _seat_off(part, seat_off_time_s if k == given else None, chair, noun)
        scenarios.append(_scenario(request, body, unit, part, seat_off, worn))
        if k == 0 and forces is not None:
            wrench = _plated(forces, motion, body, scenarios[0].gravity)
        rises.append(analyse(scenarios[k], part, seat_off, detected, chair, wrench))
    return rises, scenarios, wrench


def estimate_recorded(
    request: EstimateInput,
    recording: Recording,
    seat_off_time_s: float | None = None,
    cutoff_hz: float = DEFAULT_CUTOFF_HZ,
    chair: bool = True,
    forces: FloorWrench | None = None,
    start_time_s: float | None = None,
    end_time_s: float | None = None,
) -> RecordedEstimate:
    """Return the estimate of ``request``'s patient and device over ``recording``.

    The request's motion fields are not used: the recording is the motion, from
    ``start_time_s`` to ``end_time_s`` on the file's own time (None: the file's first or last
    instant), filtered over the whole file (:meth:`SmoothMotion.within`). Without a
    ``chair`` (a squat, or a recording that starts standing) there is no seat-off and no
    phase 1: the whole recording is phase 2, every joint loaded. With a chair each rise in
    the part is found (:func:`estimator.recorded.rises.find_rises`) and analysed, and each
    joint reports its largest peak of any (:mod:`estimator.recorded.several`). The closed-form law is
    computed for the page's record but reported nowhere: it describes a modelled rise, and
    a recorded one can lie any distance from it.

    Raises
    ------
    InputError
        For an impossible patient, a cut-off the recording's rate cannot carry, a part to
        analyse outside the recording, or a seat-off outside the part analysed or in none of
        its rises.
    """
    body, worn = resolve_worn(request)
    unit = proportions(request, body)
    motion = smooth(recording, cutoff_hz).within(start_time_s, end_time_s)
    spans = find_rises(motion) if chair else (RiseSpan(motion.start_s, motion.end_s),)
    rises, scenarios, wrench = _each_rise(
        request, (body, unit, worn), motion, spans, seat_off_time_s, chair, forces
    )
    bounds = [phase_bounds(rise.motion, rise.seat_off_s) for rise in rises]
    band = peak_band(scenarios[0], recording, bounds, cutoff_hz, wrench)
    k = shown(rises)
    rises[k] = replace(rises[k], band=band)
    rise, scenario = rises[k], scenarios[k]
    joints = joints_over(rises, scenarios, motion.start_s)
    balance = balance_over(rises, body)
    return RecordedEstimate(
        request=request,
        scenario=scenario,
        joints=joints,
        ratings={j: rate(joints[j], request.rating) for j in JOINTS},
        closed_form=_unvalued_law(request),
        balance=balance,
        sensitivity=sensitivity_over(rises, unit, request.body_mass_kg, request.height_m, worn),
        warnings=_warnings(request, scenario, balance, rises, recording, wrench),
        recorded=rise,
        rises=tuple(rises),
        part_s=(motion.start_s, motion.end_s),
    )
