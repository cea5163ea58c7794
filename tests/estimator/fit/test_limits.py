"""The device's limits, each checked where it says: the estimate and the motor check at and beside it."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from estimator.estimate.compute import estimate
from estimator.fit import MASS_STEP_KG, PACE_TOLERANCE_S, DeviceProfile, Fit, fit
from estimator.joints import JOINTS
from estimator.mechanics.dynamics import STANDARD_GRAVITY
from estimator.sizing.duty import Motor
from tests.estimator.fit.conftest import DRIVE, DRIVE_WITH_ROTOR, DUTY, MAN, knee_hip

#: Just beside a limit: a thousandth of the pace or of the assist either side. [-]
BESIDE = 1e-3


@pytest.fixture(scope="module")
def answer(exoskeleton: DeviceProfile) -> Fit:
    return fit(exoskeleton, MAN, DUTY)


def _at(profile: DeviceProfile, phase2_s: float, assist: float = 1.0, mass_kg: float = 75.0) -> Fit:
    """Return the fit of the default man (of ``mass_kg``) asking for this phase 2 and assist."""
    return fit(profile, replace(MAN, phase2_duration_s=phase2_s, body_mass_kg=mass_kg), DUTY, assist)


def _passes(result: Fit, check: str) -> bool:
    return all(j.checks[check].passes for j in result.joints.values())


def test_at_the_torque_limited_pace_the_peak_per_actuator_is_the_capacity(
    exoskeleton: DeviceProfile, answer: Fit
) -> None:
    t = answer.fastest_phase2_duration_s.torque
    assert t is not None
    result = estimate(exoskeleton.worn_by(MAN, 1.0, t))
    # Per actuator by hand: half the both-legs peak (one per leg), x assist 1 x safety factor
    # 1.5, against 2.5 N*m x 120 x 0.85 = 255 N*m; the limiting joint meets it.
    per_actuator = max(result.joints[j].peak_nm * 0.5 * 1.5 for j in ("knee", "hip"))
    assert per_actuator == pytest.approx(255.0, rel=1e-9)
    assert _passes(_at(exoskeleton, t * (1 + BESIDE)), "peak_torque_nm")
    assert not _passes(_at(exoskeleton, t * (1 - BESIDE)), "peak_torque_nm")


def test_the_torque_limited_pace_follows_from_the_laws_printed_lines(
    exoskeleton: DeviceProfile, answer: Fit
) -> None:
    # physics.md, Fastest pace: lambda_max = min over rising lines of (cap / (k g H) - A_i) / B_i,
    # from the law printed with the estimate (the worn patient's lines, patient and device terms).
    law = answer.estimate.closed_form.law
    g, h, m = STANDARD_GRAVITY, 1.75, 75.0
    fastest = []
    for joint in ("knee", "hip"):
        lines = law.coefficients(joint)["phase2"]
        a = [
            m * ai + law.device_mass_kg * ci
            for ai, ci in zip(lines["intercepts"], lines["device_intercepts"], strict=True)
        ]
        b = [
            m * bi + law.device_mass_kg * ei
            for bi, ei in zip(lines["slopes"], lines["device_slopes"], strict=True)
        ]
        lam = min((255.0 / (0.75 * g * h) - ai) / bi for ai, bi in zip(a, b, strict=True) if bi > 0)
        fastest.append(math.sqrt(h / (g * lam)))
    # The law keeps some instants' lines, rounded, within 0.1 % of the dynamics (0.01 % here).
    assert max(fastest) == pytest.approx(answer.fastest_phase2_duration_s.torque, rel=1e-3)


def test_at_the_speed_limited_pace_the_motor_runs_at_its_top_speed(
    exoskeleton: DeviceProfile, answer: Fit
) -> None:
    t = answer.fastest_phase2_duration_s.speed
    assert t is not None
    result = estimate(exoskeleton.worn_by(MAN, 1.0, t))
    # Joint speed x ratio 120, 6 deg/s per rpm, against the 10,000 rpm no-load speed.
    assert max(result.joints[j].peak_speed_deg_s for j in ("knee", "hip")) * 120.0 / 6.0 == pytest.approx(
        10_000.0, rel=1e-9
    )
    assert _passes(_at(exoskeleton, t * (1 + BESIDE)), "speed_rpm")
    assert not _passes(_at(exoskeleton, t * (1 - BESIDE)), "speed_rpm")


def test_the_torque_speed_limited_pace_is_where_the_line_is_met(
    exoskeleton: DeviceProfile, answer: Fit
) -> None:
    t = answer.fastest_phase2_duration_s.torque_speed
    assert t is not None
    assert _passes(_at(exoskeleton, t), "torque_speed")
    assert not _passes(_at(exoskeleton, t - PACE_TOLERANCE_S), "torque_speed")
    assert not _passes(_at(exoskeleton, t * (1 - BESIDE)), "torque_speed")


def test_the_power_limited_pace_is_where_the_limit_is_met() -> None:
    profile = knee_hip(replace(DRIVE_WITH_ROTOR, max_power_w=300.0))
    t = fit(profile, MAN, DUTY).fastest_phase2_duration_s.power
    assert t is not None
    assert _passes(_at(profile, t), "power_w")
    assert not _passes(_at(profile, t * (1 - BESIDE)), "power_w")


def test_the_device_delivers_the_slowest_of_its_limits(answer: Fit) -> None:
    pace = answer.fastest_phase2_duration_s
    assert pace.power == 0.0  # no power limit on these motors
    limits = [pace.torque, pace.speed, pace.power, pace.torque_speed, pace.balance]
    assert pace.device == max(t for t in limits if t is not None)
    assert pace.balance == answer.estimate.balance.fastest_balanced_phase2_duration_s


def test_a_limit_no_pace_meets_is_none() -> None:
    # A motor too weak to hold even the still postures: no phase 2 helps.
    pace = fit(knee_hip(replace(DRIVE, peak_torque_nm=0.2)), MAN, DUTY).fastest_phase2_duration_s
    assert pace.torque is None
    assert pace.torque_speed is None
    assert pace.device is None


@pytest.mark.parametrize("continuous_nm", [0.6, 0.05])
def test_at_the_largest_assist_the_limiting_check_has_no_margin_left(continuous_nm: float) -> None:
    # A drive a third weaker, slowed: torque limits the assist; then a small continuous torque.
    profile = knee_hip(replace(DRIVE, peak_torque_nm=1.6, continuous_torque_nm=continuous_nm))
    most = fit(profile, MAN, DUTY).max_assist_fraction
    assert most is not None
    assert 0.0 < most < 1.0
    at = _at(profile, 1.3, most)
    assert min(j.margin for j in at.joints.values()) == pytest.approx(0.0, abs=1e-9)
    assert at.fits or min(j.margin for j in at.joints.values()) > -1e-12
    assert not _at(profile, 1.3, most * (1 + BESIDE)).fits
    limiting = min(at.joints.values(), key=lambda j: j.margin).limiting
    assert limiting == ("cycle_rms_torque_nm" if continuous_nm < 0.1 else "torque_speed")


def test_the_needs_are_linear_in_the_assist(exoskeleton: DeviceProfile) -> None:
    half, whole = _at(exoskeleton, 1.3, 0.5), _at(exoskeleton, 1.3, 1.0)
    for joint in ("knee", "hip"):
        for check in ("peak_torque_nm", "cycle_rms_torque_nm", "power_w"):
            if check in whole.joints[joint].checks:
                assert half.joints[joint].checks[check].need == pytest.approx(
                    0.5 * whole.joints[joint].checks[check].need, rel=1e-12
                )
        # The speed does not depend on it.
        assert half.joints[joint].checks["speed_rpm"].need == whole.joints[joint].checks["speed_rpm"].need


def test_the_largest_assist_is_capped_at_one(answer: Fit) -> None:
    assert answer.fits
    assert answer.max_assist_fraction == 1.0


@pytest.mark.parametrize("peak_nm", [2.5, 1.9])
def test_the_heaviest_patient_passes_and_the_next_ones_fail(peak_nm: float) -> None:
    # A drive the default man passes on (the search climbs), and one he fails on (it descends).
    profile = knee_hip(replace(DRIVE, peak_torque_nm=peak_nm))
    first = fit(profile, MAN, DUTY)
    heaviest = first.heaviest_patient_kg
    assert heaviest is not None
    assert math.isfinite(heaviest)
    assert (heaviest > 75.0) == first.fits
    assert round(heaviest / MASS_STEP_KG, 6).is_integer()
    assert _at(profile, 1.3, mass_kg=heaviest).fits
    assert not _at(profile, 1.3, mass_kg=heaviest + MASS_STEP_KG).fits
    assert not _at(profile, 1.3, mass_kg=heaviest + 2 * MASS_STEP_KG).fits


def test_a_device_that_covers_everyone_or_no_one() -> None:
    strong = knee_hip(Motor("strong", 20.0, 60.0, 20_000.0, 120.0, 0.85))
    assert fit(strong, MAN, DUTY).heaviest_patient_kg == math.inf
    weak = knee_hip(replace(DRIVE, peak_torque_nm=0.2))
    assert fit(weak, MAN, DUTY).heaviest_patient_kg is None


def test_an_unpowered_joint_bounds_nothing(answer: Fit) -> None:
    assert set(answer.joints) == {"knee", "hip"}
    assert "ankle" in JOINTS


def test_a_phase_1_over_a_limit_leaves_no_phase_2() -> None:
    # 150 W is less than the hip's lean in phase 1 takes at 0.7 s: no phase 2 can help.
    profile = knee_hip(replace(DRIVE_WITH_ROTOR, max_power_w=150.0))
    assert fit(profile, MAN, DUTY).fastest_phase2_duration_s.power is None
    assert fit(profile, replace(MAN, phase1_duration_s=2.0), DUTY).fastest_phase2_duration_s.power is not None
