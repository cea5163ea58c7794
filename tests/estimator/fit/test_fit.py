"""The fit's checks per actuator, its settings and its estimate, against the estimate's own moments."""

from __future__ import annotations

import math
from dataclasses import fields, replace

import numpy as np
import pytest

from estimator.errors import InputError
from estimator.estimate.compute import Estimate, estimate
from estimator.fit import SETTINGS_STEP_S, DeviceProfile, Fit, JointActuators, fit
from estimator.fit.fitting import parallel_motor, rated_as
from estimator.joints import JOINTS, LOADED
from estimator.sizing.duty import DutyCycle
from tests.estimator.fit.conftest import DRIVE, DUTY, EXOSKELETON, MAN, PROSTHESIS, knee_hip


@pytest.fixture(scope="module")
def answer(exoskeleton: DeviceProfile) -> Fit:
    return fit(exoskeleton, MAN, DUTY)


def _grid_peak(result: Estimate, joint: str) -> float:
    """Return the largest |moment| of ``joint`` on the analysis grid, both legs, where it is loaded. [N*m]"""
    j = JOINTS.index(joint)
    return max(float(np.max(np.abs(p.moment[:, j]))) for p in result.phases if LOADED[p.number][j])


def test_a_bilateral_exoskeleton_carries_half_the_moment_on_each_actuator(answer: Fit) -> None:
    result = answer.estimate  # the request fits, so the settings are the request
    for joint in ("knee", "hip"):
        j = answer.joints[joint]
        assert j.leg_share == 0.5
        # By hand: half the both-legs peak, x assist 1 x safety factor 1.5.
        assert j.rated_peak_torque_nm == pytest.approx(0.5 * 1.5 * result.joints[joint].peak_nm, rel=1e-12)
        # The motor's peak need is the grid's half-moment through 120 x 0.85 (no rotor).
        need = j.checks["peak_torque_nm"].need
        assert need == pytest.approx(0.5 * 1.5 * _grid_peak(result, joint) / (120.0 * 0.85), rel=1e-12)
        assert j.capacity_nm == pytest.approx(255.0)


def test_two_actuators_on_a_leg_share_its_half() -> None:
    profile = DeviceProfile(EXOSKELETON, {"knee": JointActuators(DRIVE, 2)})
    answer = fit(profile, MAN, DUTY)
    assert answer.joints["knee"].leg_share == 0.25
    assert answer.joints["knee"].rated_peak_torque_nm == pytest.approx(
        0.25 * 1.5 * answer.estimate.joints["knee"].peak_nm, rel=1e-12
    )


def test_a_prosthesis_carries_the_whole_moment_on_its_one_actuator() -> None:
    profile = DeviceProfile(PROSTHESIS, {"knee": JointActuators(DRIVE)}, safety_factor=1.2)
    answer = fit(profile, MAN, DUTY, assist_fraction=0.8)
    knee = answer.joints["knee"]
    assert knee.leg_share == 1.0
    # The contract's rule: the both-legs moment over one leg and one actuator, x 0.8 x 1.2.
    peak = estimate(profile.worn_by(MAN, 0.8)).joints["knee"].peak_nm
    assert knee.rated_peak_torque_nm == pytest.approx(peak * 0.8 * 1.2, rel=1e-12)


def test_a_joint_left_out_is_unpowered_and_not_checked(answer: Fit) -> None:
    assert set(answer.joints) == {"knee", "hip"}
    assert set(answer.settings.joint_torque_limit_nm) == {"knee", "hip"}


def test_the_speed_check_by_hand(answer: Fit) -> None:
    # The knee moves by minimum jerk: 15/8 x 105 deg / 1.3 s at the joint, x 120 / 6 rpm.
    assert answer.joints["knee"].checks["speed_rpm"].need == pytest.approx(
        15 / 8 * 105 / 1.3 * 120 / 6, rel=1e-9
    )


def test_a_motor_too_small_fails_its_peak_torque() -> None:
    small = fit(knee_hip(replace(DRIVE, peak_torque_nm=0.6)), MAN, DUTY)
    assert not small.fits
    for joint in ("knee", "hip"):
        peak = small.joints[joint].checks["peak_torque_nm"]
        assert not peak.passes
        assert peak.margin_percent < 0.0
        assert small.joints[joint].margin <= peak.margin_percent / 100.0 < 0.0
        assert not small.joints[joint].passes


def test_the_limiting_check_is_the_least_margin(answer: Fit) -> None:
    for j in answer.joints.values():
        margins = {name: c.margin_percent / 100.0 for name, c in j.checks.items()}
        assert j.limiting == min(margins, key=margins.__getitem__)
        assert j.margin == pytest.approx(min(margins.values()), rel=1e-15)
        assert j.passes == all(c.passes for c in j.checks.values())


def test_settings_keep_a_request_the_device_delivers(answer: Fit) -> None:
    s = answer.settings
    assert (s.phase1_duration_s, s.phase2_duration_s, s.assist_fraction) == (0.7, 1.3, 1.0)
    assert s.passes
    for joint, limit in s.joint_torque_limit_nm.items():
        assert limit == pytest.approx(answer.joints[joint].rated_peak_torque_nm, rel=1e-15)
        assert limit <= answer.joints[joint].capacity_nm


def test_a_request_too_fast_is_slowed_to_the_device_rounded_up(exoskeleton: DeviceProfile) -> None:
    quick = fit(exoskeleton, replace(MAN, phase2_duration_s=0.8), DUTY)
    fastest = quick.fastest_phase2_duration_s.device
    assert fastest is not None
    assert fastest > 0.8
    assert not quick.fits
    t2 = quick.settings.phase2_duration_s
    assert fastest < t2 <= fastest + SETTINGS_STEP_S
    assert round(t2 / SETTINGS_STEP_S, 6).is_integer()
    assert quick.settings.phase1_duration_s == 0.7
    assert quick.settings.passes
    assert quick.estimate.scenario.phase2_duration_s == t2
    # And it does pass there: the fit asked at the settings fits.
    assert fit(exoskeleton, replace(MAN, phase2_duration_s=t2), DUTY).fits


def test_a_continuous_torque_short_of_the_cycle_lowers_the_assist() -> None:
    profile = knee_hip(replace(DRIVE, continuous_torque_nm=0.05))
    short = fit(profile, MAN, DUTY)
    assert not short.fits
    most = short.max_assist_fraction
    assert most is not None
    assert short.settings.assist_fraction == most
    assert short.settings.phase2_duration_s == 1.3
    assert short.settings.passes
    assert short.estimate.request.rating.assist_fraction == most
    for joint, limit in short.settings.joint_torque_limit_nm.items():
        assert limit == pytest.approx(0.5 * most * 1.5 * short.estimate.joints[joint].peak_nm, rel=1e-12)


def test_the_torque_limit_is_capped_at_the_capacity() -> None:
    # Too slow for the hip's lean (15/8 x 45.4 deg / 0.7 s x 120 / 6 = 2,400 rpm) and too weak:
    # neither pace nor assist helps, the request stays, and the limit is what the actuator has.
    hopeless = fit(knee_hip(replace(DRIVE, peak_torque_nm=0.6, max_speed_rpm=2_000.0)), MAN, DUTY)
    assert hopeless.fastest_phase2_duration_s.device is None
    assert hopeless.max_assist_fraction is None
    s = hopeless.settings
    assert (s.phase2_duration_s, s.assist_fraction, s.passes) == (1.3, 1.0, False)
    for joint, limit in s.joint_torque_limit_nm.items():
        assert hopeless.joints[joint].rated_peak_torque_nm > 0.6 * 120 * 0.85
        assert limit == pytest.approx(0.6 * 120 * 0.85, rel=1e-15)


def test_the_estimate_is_the_patient_wearing_the_device_at_the_settings(answer: Fit) -> None:
    result = answer.estimate
    assert result.request.device == EXOSKELETON
    assert result.request.rating.leg_share == 0.5  # per leg worn
    assert result.request.rating.gear_ratio is None
    direct = estimate(knee_hip(DRIVE).worn_by(MAN, 1.0))
    assert result.joints == direct.joints


def test_rating_an_estimate_again_changes_no_moment() -> None:
    # The settings' estimate is computed at the request's rating and rated afterwards.
    request = knee_hip(DRIVE).worn_by(MAN, 1.0)
    rated = rated_as(estimate(request), knee_hip(DRIVE).estimate_rating(0.6))
    direct = estimate(replace(request, rating=knee_hip(DRIVE).estimate_rating(0.6)))
    for f in fields(direct):
        if f.name not in ("sensitivity", "closed_form"):
            assert getattr(rated, f.name) == getattr(direct, f.name), f.name
    assert rated.closed_form.peak_nm == direct.closed_form.peak_nm


def test_parallel_actuators_act_as_one_motor_of_their_sum() -> None:
    two = parallel_motor(JointActuators(replace(DRIVE, rotor_inertia_kg_m2=1e-5, max_power_w=200.0), 2))
    assert (two.peak_torque_nm, two.continuous_torque_nm, two.max_power_w) == (5.0, 1.2, 400.0)
    assert two.rotor_inertia_kg_m2 == 2e-5
    assert (two.max_speed_rpm, two.gear_ratio, two.gear_efficiency) == (10_000.0, 120.0, 0.85)


@pytest.mark.parametrize(
    ("duty", "assist", "field"),
    [
        (DUTY, 0.0, "assist_fraction"),
        (DUTY, 1.2, "assist_fraction"),
        (DutyCycle(rises_per_hour=200.0), 1.0, "duty_cycle.rises_per_hour"),
    ],
)
def test_a_fit_that_cannot_be_asked_is_refused(
    exoskeleton: DeviceProfile, duty: DutyCycle, assist: float, field: str
) -> None:
    with pytest.raises(InputError) as refused:
        fit(exoskeleton, MAN, duty, assist)
    assert refused.value.fields[0] == field


@pytest.mark.pinocchio
def test_the_closed_loop_stands_the_patient_up_with_these_motors(exoskeleton: DeviceProfile) -> None:
    answer = fit(exoskeleton, MAN, DUTY, closed_loop=True)
    assert answer.closed_loop is not None
    assert answer.stands
    assert answer.closed_loop.result is answer.estimate
    # The patient's own ankle carries it; the knee and hip actuators stay within their motors.
    for joint in ("knee", "hip"):
        assert answer.closed_loop.joints[joint].peak_motor_torque_nm <= DRIVE.peak_torque_nm * (1 + 1e-9)


@pytest.mark.pinocchio
def test_the_closed_loop_runs_at_the_settings() -> None:
    # A drive too weak for the whole moment: the settings lower the assist, and at that
    # assist the patient stands with each motor inside its 0.6 N*m.
    weak = fit(knee_hip(replace(DRIVE, peak_torque_nm=0.6)), MAN, DUTY, closed_loop=True)
    assert not weak.fits
    assert weak.settings.assist_fraction < 0.5
    assert weak.closed_loop is not None
    assert weak.closed_loop.result.request.rating.assist_fraction == weak.settings.assist_fraction
    assert weak.stands
    for joint in ("knee", "hip"):
        assert weak.closed_loop.joints[joint].peak_motor_torque_nm <= 0.6 * (1 + 1e-9)


def test_the_closed_loop_is_optional(answer: Fit) -> None:
    assert answer.closed_loop is None
    assert answer.stands is None


def test_the_published_device_fits_the_default_man(answer: Fit) -> None:
    # The default man of physics.md wearing a 12 kg knee-hip exoskeleton (the Indego's split)
    # with our example drive: fits at the default pace, with room for a heavier patient.
    assert answer.fits
    heaviest = answer.heaviest_patient_kg
    assert heaviest is not None
    assert 75.0 < heaviest < 200.0
    assert math.isfinite(heaviest)
    fastest = answer.fastest_phase2_duration_s.device
    assert fastest is not None
    assert 0.5 < fastest < 1.3
