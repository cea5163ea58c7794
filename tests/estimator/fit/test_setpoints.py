"""The planned rise at the controller's rate: the estimate's motion, each actuator's share of its moment."""

from __future__ import annotations

import math

import numpy as np
import pytest

from estimator.errors import InputError
from estimator.estimate.compute import estimate
from estimator.estimate.inputs import EstimateInput
from estimator.estimate.rating import Rating
from estimator.fit import DeviceProfile, Fit, fit, setpoints
from tests.estimator.fit.conftest import DUTY, MAN


@pytest.fixture(scope="module")
def answer(exoskeleton: DeviceProfile) -> Fit:
    return fit(exoskeleton, MAN, DUTY, assist_fraction=0.8)


def test_samples_fall_every_period_from_sitting_to_standing(answer: Fit) -> None:
    plan = setpoints(answer, 500.0)
    # 0.7 s + 1.3 s at 500 Hz: 1001 samples, 2 ms apart, standing last.
    assert len(plan.time_s) == 1001
    assert np.allclose(np.diff(plan.time_s), 0.002, rtol=0, atol=1e-12)
    assert plan.time_s[-1] == pytest.approx(2.0, abs=1e-12)
    assert set(plan.phase[plan.time_s < 0.7]) == {1}
    assert set(plan.phase[plan.time_s >= 0.7]) == {2}
    # A rate that does not divide the rise still ends standing.
    odd = setpoints(answer, 333.3)
    assert odd.time_s[-1] == pytest.approx(2.0, abs=1e-12)
    assert odd.time_s[-2] == pytest.approx(666 / 333.3, abs=1e-12)
    assert len(odd.time_s) == 668


def test_the_angles_run_from_the_seated_to_the_standing_posture(answer: Fit) -> None:
    plan = setpoints(answer, 1000.0)
    sc = answer.estimate.scenario
    assert set(plan.angle_deg) == {"knee", "hip"}  # the powered joints only
    for joint, k in (("knee", 1), ("hip", 2)):
        assert plan.angle_deg[joint][0] == pytest.approx(math.degrees(sc.seated.q[k]), abs=1e-9)
        assert plan.angle_deg[joint][-1] == pytest.approx(math.degrees(sc.standing.q[k]), abs=1e-9)
        assert plan.speed_deg_s[joint][0] == pytest.approx(0.0, abs=1e-9)
        assert plan.speed_deg_s[joint][-1] == pytest.approx(0.0, abs=1e-6)
        # The speed is the angle's rate: a central difference of the samples.
        middle = np.gradient(plan.angle_deg[joint], plan.time_s)[700:1900]
        assert np.allclose(middle, plan.speed_deg_s[joint][700:1900], rtol=0, atol=0.05)
    # The knee's peak speed by minimum jerk: 15/8 x 105 deg / 1.3 s.
    assert float(np.max(np.abs(plan.speed_deg_s["knee"]))) == pytest.approx(15 / 8 * 105 / 1.3, rel=1e-6)


def test_the_feedforward_is_each_actuators_share_without_the_safety_factor(answer: Fit) -> None:
    plan = setpoints(answer, 2000.0)
    for joint in ("knee", "hip"):
        need = answer.estimate.joints[joint]
        # Half the both-legs moment (one actuator a leg) x assist 0.8; no safety factor.
        peak = float(np.max(np.abs(plan.feedforward_nm[joint])))
        assert peak == pytest.approx(0.5 * 0.8 * need.peak_nm, rel=1e-5)
        assert answer.settings.joint_torque_limit_nm[joint] == pytest.approx(1.5 * 0.5 * 0.8 * need.peak_nm)
    # The seat carries the knee in phase 1: the device gives it nothing there.
    assert np.all(plan.feedforward_nm["knee"][plan.phase == 1] == 0.0)
    assert np.any(plan.feedforward_nm["hip"][plan.phase == 1] != 0.0)


def test_an_estimate_gives_every_joint_at_its_own_rating() -> None:
    result = estimate(EstimateInput(75.0, 1.75, "male", rating=Rating(leg_share=0.5, assist_fraction=0.6)))
    plan = setpoints(result, 1000.0)
    assert set(plan.feedforward_nm) == {"ankle", "knee", "hip"}
    peak = float(np.max(np.abs(plan.feedforward_nm["ankle"])))
    assert peak == pytest.approx(0.5 * 0.6 * result.joints["ankle"].peak_nm, rel=1e-5)


@pytest.mark.parametrize("rate_hz", [0.0, 50.0, 20_000.0])
def test_a_rate_outside_the_controllers_is_refused(answer: Fit, rate_hz: float) -> None:
    with pytest.raises(InputError) as refused:
        setpoints(answer, rate_hz)
    assert refused.value.fields == ("control_rate_hz",)
