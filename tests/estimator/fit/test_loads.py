"""The fit's loads over many paces, and their exact inversions (the checks' figures: test_duty)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from estimator.estimate.compute import Estimate
from estimator.estimate.inputs import scenario_of
from estimator.estimate.rating import Rating
from estimator.fit import DeviceProfile, JointActuators
from estimator.fit.intervals import affine_interval, line_interval, quadratic_interval, quadratic_onset
from estimator.fit.loads import JointLoads
from estimator.motion.scenario import Scenario
from estimator.sizing.duty import DutyCycle
from tests.estimator.fit.conftest import DRIVE_WITH_ROTOR, EXOSKELETON, MAN

#: Two actuators per leg at the knee, a rotor and a power limit: every term of the check shows.
PROFILE = DeviceProfile(
    EXOSKELETON,
    {"knee": JointActuators(DRIVE_WITH_ROTOR, 2), "hip": JointActuators(DRIVE_WITH_ROTOR)},
    safety_factor=1.3,
)
DUTY = DutyCycle(rises_per_hour=24.0, standing_dwell_s=40.0, include_sit_down=True)


def _loads(scenario: Scenario) -> list[JointLoads]:
    """Return one actuator's loads at each powered joint, rated at assist 1."""
    return [
        JointLoads(scenario, j, PROFILE.actuators[j].motor, PROFILE.rating(j, 1.0), DUTY)
        for j in PROFILE.powered
    ]


def _rated(result: Estimate, rating: Rating) -> Estimate:
    """Return ``result`` with another rating: what check_motor reads of it."""
    return replace(result, request=replace(result.request, rating=rating))


def test_the_leaders_keep_the_largest_value() -> None:
    (knee, _) = _loads(scenario_of(PROFILE.worn_by(MAN, 1.0)))
    paces = np.linspace(1.20, 1.25, 9)
    for name in ("torque_speed", "power_w"):
        few = knee.leaders(name, 1.20, 1.25, 1.0)
        assert 0 < len(few) < 200  # most of the 1025 instants can never lead over so short a range
        assert knee.pace_need(name, paces, 1.0) == pytest.approx(knee.needs(paces, 1.0)[name], rel=1e-15)


def test_the_affine_interval_by_hand() -> None:
    # |2A - 1| <= 3 gives -1 <= A <= 2; |-A| <= 1.5 gives -1.5 <= A <= 1.5; both: [-1, 1.5].
    lo, hi = affine_interval(np.array([2.0, -1.0]), np.array([1.0, 0.0]), np.array([3.0, 1.5]))
    assert (lo, hi) == (-1.0, 1.5)
    # An instant with no load per assist but more rotor torque than its limit fails at every A.
    lo, hi = affine_interval(np.array([0.0, 1.0]), np.array([2.0, 0.0]), np.array([1.0, 1.0]))
    assert lo > hi


def test_the_quadratic_interval_by_hand() -> None:
    # A^2 - 2 A - 3 <= 0 between its roots -1 and 3.
    assert quadratic_interval(1.0, 1.0, -3.0) == (-1.0, 3.0)
    assert quadratic_interval(1.0, 0.0, 1.0) is None


def test_the_line_interval_by_hand() -> None:
    # |1 + 2 L| <= 5 for L <= 2; |4 - L| <= 5 for L <= 9 (and L >= -1): so 0 <= L <= 2.
    assert line_interval(np.array([1.0, 4.0]), np.array([2.0, -1.0]), 5.0) == (0.0, 2.0)
    # |6 - L| <= 5 needs L >= 1: a pace slower than that fails.
    assert line_interval(np.array([6.0]), np.array([-1.0]), 5.0) == (1.0, 11.0)
    # Over the capacity at rest and growing: no pace passes.
    assert line_interval(np.array([6.0]), np.array([1.0]), 5.0) is None
    lo, hi = line_interval(np.array([1.0]), np.array([0.0]), 5.0) or (0.0, 0.0)
    assert (lo, math.isinf(hi)) == (0.0, True)


def test_the_quadratic_onset_by_hand() -> None:
    # u^2 - 3u + 2 > 0 outside 1 and 2: from 1.5 on, past 2; from 0.5, at once.
    one = (np.array([1.0]), np.array([-3.0]), np.array([2.0]))
    assert quadratic_onset(*one, 1.5, 10.0) == 2.0
    assert quadratic_onset(*one, 0.5, 10.0) == 0.5
    assert math.isinf(quadratic_onset(*one, 1.5, 1.9))  # not within the range
    # -u^2 + 3u - 2 > 0 between them: past 1 from below it, never from beyond 2; u - 1 > 0 past 1.
    assert quadratic_onset(np.array([-1.0]), np.array([3.0]), np.array([-2.0]), 0.5, 10.0) == 1.0
    assert math.isinf(quadratic_onset(np.array([-1.0]), np.array([3.0]), np.array([-2.0]), 2.5, 10.0))
    assert quadratic_onset(np.array([0.0]), np.array([1.0]), np.array([-1.0]), 0.5, 10.0) == 1.0
    # The least over the rows.
    rows = (np.array([1.0, 0.0]), np.array([-3.0, 1.0]), np.array([2.0, -1.8]))
    assert quadratic_onset(*rows, 1.5, 10.0) == pytest.approx(1.8, rel=1e-15)


def test_the_quadratic_onset_against_a_scan() -> None:
    # Random quadratics: the onset is where a dense scan of u first finds one positive.
    rng = np.random.default_rng(3)
    u = np.linspace(0.1, 5.0, 200_001)
    for _ in range(20):
        qa, qb, qc = rng.normal(size=(3, 6))
        onset = quadratic_onset(qa, qb, qc, 0.1, 5.0)
        positive = ((qa[:, None] * u + qb[:, None]) * u + qc[:, None] > 0.0).any(axis=0)
        scanned = u[np.argmax(positive)] if positive.any() else math.inf
        assert onset == pytest.approx(scanned, abs=3e-5) or onset == scanned


def test_the_torque_speed_onset_is_where_the_check_starts_failing() -> None:
    (knee, hip) = _loads(scenario_of(PROFILE.worn_by(MAN, 1.0)))
    for one in (knee, hip):
        onset = one.torque_speed_onset(0.8, 1 / 60.0, 20.0)
        assert math.isfinite(onset)
        slower, faster = np.array([(1 + 1e-9) / onset]), np.array([(1 - 1e-6) / onset])
        assert one.needs(slower, 0.8)["torque_speed"][0] <= 1.0
        assert one.needs(faster, 0.8)["torque_speed"][0] > 1.0
