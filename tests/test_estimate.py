"""One estimate and many: the scaled unit rise against the dynamics at full size."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from estimator.dynamics import joint_moments
from estimator.errors import InputError
from estimator.estimate import (
    Estimate,
    Request,
    SegmentValues,
    estimate,
    estimate_many,
    posture_geometry,
    profile,
)
from estimator.rise import PROFILE_STRIDE
from tests.reference import body_links, newton_euler, posture_points


@pytest.mark.parametrize(
    "request_",
    [
        Request(75.0, 1.75, "male"),
        Request(61.0, 1.59, "female", segments={"thigh": SegmentValues(mass_kg=7.5, length_m=0.41)}),
        Request(101.0, 1.88, "male", "winter_2009", seat_height_m=0.42, phase2_duration_s=0.9),
    ],
)
def test_scaled_moments_equal_the_dynamics_at_full_size(request_: Request) -> None:
    result = estimate(request_)
    chain = result.scenario.chain
    for phase in result.phases:
        m = phase.samples
        direct = joint_moments(chain, m.q, m.qd, m.qdd)
        ref = newton_euler(chain.mass, chain.length, chain.com, chain.inertia, m.q, m.qd, m.qdd, 9.80665)
        scale = np.abs(direct).max()
        np.testing.assert_allclose(phase.moment, direct, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(phase.moment, ref, rtol=0, atol=1e-12 * scale)


def test_many_equals_one_at_a_time() -> None:
    requests = [
        Request(75.0, 1.75, "male"),
        Request(40.0, 1.30, "male", phase2_duration_s=2.2),
        Request(75.0, 1.75, "female", seat_height_m=1.1),  # higher than the legs reach
        Request(58.0, 1.62, "female"),
        Request(140.0, 2.02, "male", phase1_duration_s=0.5),
        Request(75.0, 1.75, "male", segments={"hat": SegmentValues(mass_kg=80.0)}),
    ]
    many = estimate_many(requests)
    assert len(many) == len(requests)
    for request, got in zip(requests, many, strict=True):
        try:
            alone: Estimate | InputError = estimate(request)
        except InputError as exc:
            alone = exc
        if isinstance(alone, InputError):
            assert isinstance(got, InputError)
            assert (got.field, got.message) == (alone.field, alone.message)
            continue
        assert isinstance(got, Estimate)
        for name, need in alone.joints.items():
            for key, value in vars(need).items():
                expected = value if value is None else pytest.approx(value, rel=1e-12)
                assert getattr(got.joints[name], key) == expected, (name, key)
        assert got.balance.cop_min_m == pytest.approx(alone.balance.cop_min_m, rel=1e-12)
        assert got.warnings == alone.warnings


@pytest.mark.parametrize(
    "patient",
    [
        {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"},
        {"body_mass_kg": 118.0, "height_m": 1.52, "sex": "female", "phase2_duration_s": 2.7},
    ],
)
def test_profile_read_from_the_unit_rise_equals_the_phases_sampled(patient: dict[str, Any]) -> None:
    # The profile scales the unit rise at its instants only; the phases scale the whole grid.
    result = estimate(Request(**patient))
    p = profile(result)
    one, two = result.phases
    k1, k2 = slice(0, len(one.time_s) - 1, PROFILE_STRIDE), slice(0, len(two.time_s), PROFILE_STRIDE)
    np.testing.assert_array_equal(p.time_s, np.concatenate([one.time_s[k1], two.time_s[k2]]))
    np.testing.assert_array_equal(
        p.angles_deg, np.degrees(np.concatenate([one.samples.q[k1], two.samples.q[k2]]))
    )
    np.testing.assert_array_equal(p.moment_nm[len(one.time_s[k1]) :], two.moment[k2])
    np.testing.assert_array_equal(p.moment_nm[: len(one.time_s[k1]), 2], one.moment[k1, 2])
    assert np.isnan(p.moment_nm[: len(one.time_s[k1]), :2]).all()  # ankle and knee unloaded while seated


def test_profiles_of_one_kind_share_only_read_only_arrays() -> None:
    # Angles and phases are the unit rise's, read once per kind: no patient may change them.
    one, other = (profile(estimate(Request(m, 1.75, "male"))) for m in (75.0, 96.0))
    assert one.angles_deg is other.angles_deg
    assert one.phase is other.phase
    for shared in (one.angles_deg, one.phase):
        with pytest.raises(ValueError, match="read-only"):
            shared[0] = 0.0
    assert not np.shares_memory(one.moment_nm, other.moment_nm)
    assert one.moment_nm.flags.writeable
    assert one.time_s.flags.writeable


@pytest.mark.parametrize(
    "request_",
    [
        Request(75.0, 1.75, "male"),
        Request(118.0, 1.52, "female", segments={"hat": SegmentValues(mass_kg=60.0, com_m=0.3)}),
    ],
)
def test_posture_geometry_is_the_patients_own_body(request_: Request) -> None:
    # Drawn from the unit rise's postures scaled by H; the reference sums the patient's own
    # segment lengths by hand and takes the mass-weighted mean for the CoM.
    result = estimate(request_)
    body, sc = result.body, result.scenario
    lengths, masses, from_lower, lift = body_links(body)
    for name, posture in posture_geometry(result).items():
        points, com = posture_points(lengths, masses, from_lower, lift, getattr(sc, name).q)
        np.testing.assert_allclose(posture.points, points, rtol=0, atol=1e-12)
        np.testing.assert_allclose(posture.com, com, atol=1e-12)
    standing = posture_geometry(result)["standing"]
    assert standing.points[:, 0] == pytest.approx(0.0, abs=1e-12)  # upright: all above the ankle
    assert standing.points[3, 1] == pytest.approx(lift + sum(lengths), rel=1e-12)
