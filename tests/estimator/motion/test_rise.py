"""The sampled rise: peaks to 0.01 %, RMS, speed and power against a 200,001-point grid."""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest

from estimator.estimate.cohort import CHUNK, Cohort, summarise
from estimator.estimate.compute import Estimate, estimate, estimate_table_patients, shared_rise
from estimator.estimate.inputs import EstimateInput, scenario_of
from estimator.mechanics.dynamics import joint_moments
from estimator.mechanics.peaks import LineFamilies, upper_envelope
from estimator.motion.scenario import Scenario
from estimator.motion.trajectory import Trajectory


def _brute(scenario: Scenario, phase: int, n: int = 200_001) -> tuple[np.ndarray, np.ndarray]:
    s = np.linspace(0.0, 1.0, n)
    m = scenario.samples(phase, s)
    moment = joint_moments(scenario.chain, m.q, m.qd, m.qdd, scenario.gravity)
    return s, moment


@pytest.mark.parametrize(
    "request_",
    [
        EstimateInput(75.0, 1.75, "male"),
        EstimateInput(52.0, 1.58, "female", phase1_duration_s=0.4, phase2_duration_s=0.6),
        EstimateInput(130.0, 1.92, "male", anthropometry="winter_2009", phase2_duration_s=3.5),
    ],
)
def test_peaks_match_a_dense_grid(request_: EstimateInput) -> None:
    result = estimate(request_)
    sc = result.scenario
    for phase, key in ((1, "phase1_peak_nm"), (2, "phase2_peak_nm")):
        _s, moment = _brute(sc, phase)
        truth = np.abs(moment).max(axis=0)
        for j, name in enumerate(("ankle", "knee", "hip")):
            got = getattr(result.joints[name], key)
            if got is None:
                assert phase == 1
                assert name != "hip"
                continue
            # docs/design/physics.md asks for 0.01 %; the refined peak is far closer.
            assert got == pytest.approx(truth[j], rel=1e-7)


def test_peak_time_and_sign(default_estimate: Estimate) -> None:
    sc = default_estimate.scenario
    knee = default_estimate.joints["knee"]
    s, moment = _brute(sc, 2)
    i = int(np.argmax(np.abs(moment[:, 1])))
    assert knee.peak_time_s == pytest.approx(sc.phase1_duration_s + s[i] * sc.phase2_duration_s, abs=1e-4)
    assert knee.peak_signed_nm == pytest.approx(moment[i, 1], rel=1e-6)


def test_rms_and_power_match_brute_force(default_estimate: Estimate) -> None:
    sc = default_estimate.scenario
    s1, m1 = _brute(sc, 1)
    s2, m2 = _brute(sc, 2)
    t1, t2 = sc.phase1_duration_s, sc.phase2_duration_s
    hip_rms = np.sqrt(
        (np.trapezoid(m1[:, 2] ** 2, s1 * t1) + np.trapezoid(m2[:, 2] ** 2, s2 * t2)) / (t1 + t2)
    )
    knee_rms = np.sqrt(np.trapezoid(m2[:, 1] ** 2, s2 * t2) / t2)
    assert default_estimate.joints["hip"].rms_nm == pytest.approx(hip_rms, rel=1e-8)
    assert default_estimate.joints["knee"].rms_nm == pytest.approx(knee_rms, rel=1e-8)
    qd = sc.samples(2, s2).qd
    power = np.abs(m2 * qd).max(axis=0)
    assert default_estimate.joints["knee"].peak_power_w == pytest.approx(power[1], rel=1e-7)
    # During the rise the knee extensors shorten: positive work.
    assert np.max(-m2[:, 1] * qd[:, 1]) == pytest.approx(power[1], rel=1e-9)


def test_peak_speed_is_the_minimum_jerk_midpoint(default_estimate: Estimate) -> None:
    # Knee 105 -> 0 deg in 1.3 s: 15/8 * 105 / 1.3 deg/s.
    assert default_estimate.joints["knee"].peak_speed_deg_s == pytest.approx(15 / 8 * 105 / 1.3)


@pytest.mark.parametrize("trajectory", ["balanced", "joint_minimum_jerk"])
def test_peak_speeds_match_a_dense_grid(trajectory: Trajectory) -> None:
    # The balanced rise's hip is solved, not a quintic: its peak speed is read from the grid
    # and refined, against 200,001 instants of the same closed form.
    result = estimate(EstimateInput(68.0, 1.66, "female", phase2_duration_s=1.7, trajectory=trajectory))
    sc = result.scenario
    s = np.linspace(0.0, 1.0, 200_001)
    fastest = np.max([np.abs(sc.samples(p, s).qd).max(axis=0) for p in (1, 2)], axis=0)
    for j, name in enumerate(("ankle", "knee", "hip")):
        assert result.joints[name].peak_speed_deg_s == pytest.approx(np.degrees(fastest[j]), rel=1e-8)


def test_only_the_hip_is_loaded_in_phase_1(default_estimate: Estimate) -> None:
    assert default_estimate.joints["ankle"].phase1_peak_nm is None
    assert default_estimate.joints["knee"].phase1_peak_nm is None
    assert default_estimate.joints["hip"].phase1_peak_nm is not None


def test_upper_envelope_is_the_largest_line_everywhere() -> None:
    rng = np.random.default_rng(3)
    for trial in range(200):
        n = int(rng.integers(1, 60))
        a, b = rng.normal(size=n), rng.normal(size=n)
        if trial % 3 == 0:  # ties in slope and intercept
            a, b = np.round(a, 1), np.round(b, 1)
        if trial % 7 == 0:  # all slopes equal
            b = np.zeros(n)
        lines, breaks = upper_envelope(a, b)
        assert np.all(np.diff(breaks) >= 0.0)
        assert len(breaks) == 0 or breaks[0] >= 0.0
        lam = np.concatenate([[0.0], rng.exponential(2.0, size=300)])
        k = lines[np.searchsorted(breaks, lam, side="right")]
        np.testing.assert_allclose(
            a[k] + lam * b[k], np.max(a[None] + lam[:, None] * b[None], axis=1), atol=1e-12
        )


@pytest.mark.parametrize("trajectory", ["balanced", "joint_minimum_jerk"])
def test_envelope_look_up_finds_the_grid_maximum(trajectory: Trajectory) -> None:
    # Every signal's O(log n) look-up against a scan of its whole grid, over a lambda range
    # far wider than the closed-form envelope.
    unit = scenario_of(EstimateInput(75.0, 1.75, "female", trajectory=trajectory)).unit
    lam = np.exp(np.random.default_rng(5).uniform(np.log(1e-4), np.log(100.0), size=3000))
    family = unit.signals
    # Each phase its own lambda: phase 2's run backwards over the same range.
    both = np.stack([lam, lam[::-1]], axis=1)
    per_column = np.repeat(both, family.a.shape[1] // 2, axis=1)  # (lambdas, columns)
    scan = np.abs(family.a[None] + per_column[:, None] * family.b[None])  # (lambdas, n, columns)
    got = family.largest(both)
    columns = np.arange(family.a.shape[1])
    # Equal values (the phase-1 ankle and knee power is zero everywhere) may pick any instant.
    np.testing.assert_array_equal(scan[np.arange(len(lam))[:, None], got, columns], scan.max(axis=1))


@pytest.mark.parametrize("trajectory", ["balanced", "joint_minimum_jerk"])
def test_envelopes_of_narrow_ranges_find_the_grid_maximum(trajectory: Trajectory) -> None:
    # A family asked about one lambda, then ranges near it and beyond it, builds the
    # envelopes of the lines leading there only, then again over the union: each answer
    # against a scan of the whole grid, and the same index as a family built over all lambdas.
    unit = scenario_of(EstimateInput(75.0, 1.75, "female", trajectory=trajectory)).unit
    family = LineFamilies(unit.signals.a, unit.signals.b, blocks=2)
    everything = LineFamilies(unit.signals.a, unit.signals.b, blocks=2)
    rng = np.random.default_rng(17)
    columns = np.arange(family.a.shape[1])
    for low, high, p in [(0.1, 0.1, 1), (0.09, 0.12, 7), (0.13, 0.15, 5), (0.02, 0.03, 40), (1e-3, 5.0, 50)]:
        lam = np.stack([rng.uniform(low, high, p), rng.uniform(low, high, p)[::-1]], axis=1)
        per_column = np.repeat(lam, family.a.shape[1] // 2, axis=1)
        scan = np.abs(family.a[None] + per_column[:, None] * family.b[None])
        got = family.largest(lam)
        # Equal values (the phase-1 ankle and knee power is zero everywhere) may pick any instant.
        np.testing.assert_array_equal(scan[np.arange(p)[:, None], got, columns], scan.max(axis=1))
        np.testing.assert_array_equal(
            got, everything.largest(np.concatenate([[[1e-4, 1e-4]], lam, [[9.0, 9.0]]]))[1:-1]
        )


def test_many_patients_together_equal_each_alone() -> None:
    rng = np.random.default_rng(11)
    p = 300  # beyond the scan, through the envelopes
    mass, height = rng.uniform(30.0, 250.0, p), rng.uniform(1.2, 2.1, p)
    durations = rng.uniform(0.3, 5.0, (p, 2))
    together = estimate_table_patients(EstimateInput(75.0, 1.75, "female"), mass, height, durations)
    for k in range(0, p, 37):
        alone = estimate(
            EstimateInput(
                float(mass[k]),
                float(height[k]),
                "female",
                phase1_duration_s=float(durations[k, 0]),
                phase2_duration_s=float(durations[k, 1]),
            )
        )
        got = together.estimate(k, alone.request)
        for name, need in alone.joints.items():
            for key, value in vars(need).items():
                expected = value if value is None else pytest.approx(value, rel=1e-12)
                assert getattr(got.joints[name], key) == expected, (name, key)
        assert got.balance.cop_min_m == pytest.approx(alone.balance.cop_min_m, rel=1e-12)
        assert got.balance.cop_max_m == pytest.approx(alone.balance.cop_max_m, rel=1e-12)
        assert got.closed_form.peak_nm == pytest.approx(alone.closed_form.peak_nm, rel=1e-12)
        for part, derivative in alone.sensitivity.segments.items():
            np.testing.assert_allclose(got.sensitivity.segments[part], derivative, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("duration", [0.3, 0.6, 0.8, 1.3, 4.0])
def test_centre_of_pressure_extremes_match_the_whole_grid(duration: float) -> None:
    # The extremes come from every 8th instant refined by a parabola; the whole 1025-point
    # grid of the same scaled dynamics is the reference; the refined extremes lie at or
    # beyond the grid's own. Whether the floor must pull is decided exactly.
    result = estimate(EstimateInput(75.0, 1.75, "male", phase2_duration_s=duration))
    phase = result.phases[1]
    fx, fz = phase.floor[:, 0], phase.floor[:, 1]
    assert result.balance.floor_pulls == bool(np.any(fz <= 0.0))
    if result.balance.floor_pulls:
        assert duration <= 0.6
        return
    cop = (phase.moment[:, 0] - result.body.foot.ankle_height_m * fx) / fz
    assert result.balance.cop_min_m == pytest.approx(cop.min(), rel=1e-4, abs=2e-6)
    assert result.balance.cop_max_m == pytest.approx(cop.max(), rel=1e-4, abs=2e-6)
    assert result.balance.cop_min_m <= cop.min() + 1e-12
    assert result.balance.cop_max_m >= cop.max() - 1e-12


def _cohort(p: int) -> Cohort:
    rng = np.random.default_rng(21)
    shared, _ = shared_rise(EstimateInput(75.0, 1.75, "female"))
    return Cohort(
        unit=shared.unit,
        mass_kg=rng.uniform(30.0, 250.0, p),
        height_m=rng.uniform(1.2, 2.1, p),
        durations_s=rng.uniform(0.3, 5.0, (p, 2)),  # short rises pull on the floor: both kinds
    )


def test_summary_does_not_depend_on_chunks_or_company() -> None:
    # Beyond one chunk the cohort is taken a chunk at a time, and patients with equal lambdas
    # share one look-up; every patient's figures must be those of that patient alone, bit
    # for bit.
    cohort = _cohort(CHUNK * 2 + 777)
    together = summarise(cohort)
    assert bool(together.floor_pulls.any())
    assert not bool(together.floor_pulls.all())
    for i in range(0, len(cohort.mass_kg), 613):
        alone = summarise(
            Cohort(
                cohort.unit,
                cohort.mass_kg[i : i + 1],
                cohort.height_m[i : i + 1],
                cohort.durations_s[i : i + 1],
            )
        )
        for f in fields(together):
            np.testing.assert_array_equal(getattr(together, f.name)[i], getattr(alone, f.name)[0], f.name)
