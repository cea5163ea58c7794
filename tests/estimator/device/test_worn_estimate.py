"""An estimate of a patient wearing a device: the combined chain, its balance and its law.

The reference is tests/reference.py's Newton-Euler, fed links lumped here by hand (mass sum,
mass-weighted centre, parallel-axis inertia), not by :func:`estimator.device.wear`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from estimator.body.anthropometry import Body, Segment, table_body
from estimator.device import Device, DevicePart
from estimator.estimate.closed_form import Governing
from estimator.estimate.compute import Estimate, estimate, estimate_cohort, shared_rise
from estimator.estimate.inputs import EstimateInput
from estimator.joints import JOINTS
from estimator.mechanics.dynamics import STANDARD_GRAVITY
from estimator.motion.unit_rise import PROFILE_STRIDE
from tests.reference import newton_euler

G = STANDARD_GRAVITY
PATIENT = EstimateInput(75.0, 1.75, "male")
#: The contract's example parts (docs/design/contract.md, "Device").
THIGH_CUFF = DevicePart("thigh", 2.0, 0.20, 0.02)
SHANK_CUFF = DevicePart("shank", 1.5, 0.15, 0.01)
BACK_PACK = DevicePart("hat", 3.0, 0.10, 0.03)
FOOT_PLATE = DevicePart("foot", 0.5, 0.05, 0.0)
EXO_BOTH = Device(kind="exoskeleton", parts=(THIGH_CUFF, SHANK_CUFF, BACK_PACK, FOOT_PLATE))
EXO_ONE = Device(kind="exoskeleton", legs="one", parts=(THIGH_CUFF, SHANK_CUFF, BACK_PACK))
#: A knee-ankle prosthesis after a knee disarticulation: the whole thigh stays.
KNEE_ANKLE = Device(
    kind="prosthesis",
    replaces=("shank", "foot"),
    parts=(
        DevicePart("shank", 2.8, 0.20, 0.03),
        DevicePart("thigh", 0.5, 0.35, 0.002),
        DevicePart("foot", 0.7),
    ),
)

Link = tuple[float, float, float]  # (mass [kg], centre from the link's LOWER joint [m], inertia [kg*m^2])


def _lumped(*bodies: Link) -> Link:
    mass = sum(m for m, _, _ in bodies)
    if mass == 0.0:
        return 0.0, 0.0, 0.0
    centre = sum(m * r for m, r, _ in bodies) / mass
    return mass, centre, sum(j + m * (r - centre) ** 2 for m, r, j in bodies)


def _by_hand(body: Body, device: Device) -> tuple[np.ndarray, ...]:
    """Return (mass, length, com from the lower joint, inertia) of the worn chain, lumped here."""
    s, t, h = body.shank, body.thigh, body.hat
    legs = device.leg_count
    replaced = set(device.replaces or ())
    shank_legs = 1 if "shank" in replaced else 2
    # Shank centres from the ankle (the Body and parts measure down from the knee).
    shank: list[Link] = [(shank_legs * s.mass_kg, s.length_m - s.com_m, shank_legs * s.inertia_kg_m2)]
    thigh: list[Link] = [(2 * t.mass_kg, t.length_m - t.com_m, 2 * t.inertia_kg_m2)]
    hat: list[Link] = [(h.mass_kg, h.com_m, h.inertia_kg_m2)]
    for p in device.parts:
        n = 1 if p.segment == "hat" else legs
        c = p.com_from_joint_m
        inertia = n * (p.inertia_kg_m2 or 0.0)
        if p.segment == "shank":
            shank.append((n * p.mass_kg, s.length_m - (0.5 * s.length_m if c is None else c), inertia))
        elif p.segment == "thigh":
            thigh.append((n * p.mass_kg, t.length_m - (0.5 * t.length_m if c is None else c), inertia))
        elif p.segment == "hat":
            hat.append((p.mass_kg, 0.5 * h.length_m if c is None else c, inertia))
    links = [_lumped(*shank), _lumped(*thigh), _lumped(*hat)]
    return (
        np.array([m for m, _, _ in links]),
        np.array([s.length_m, t.length_m, h.length_m]),
        np.array([c for _, c, _ in links]),
        np.array([j for _, _, j in links]),
    )


@pytest.mark.parametrize("device", [EXO_BOTH, EXO_ONE, KNEE_ANKLE], ids=["exo both", "exo one", "knee-ankle"])
def test_a_device_request_gives_the_combined_chains_moments(device: Device) -> None:
    result = estimate(replace(PATIENT, device=device))
    patient = table_body("de_leva_1996", 75.0, 1.75, "male")
    mass, length, com, inertia = _by_hand(patient, device)
    for phase in result.phases:
        m = phase.samples
        reference = newton_euler(mass, length, com, inertia, m.q, m.qd, m.qdd, G)
        np.testing.assert_allclose(phase.moment, reference, rtol=1e-9, atol=1e-9 * np.abs(reference).max())
    # And the device reached the answer: the patient alone differs.
    alone = estimate(PATIENT)
    assert np.abs(result.phases[1].moment - alone.phases[1].moment).max() > 0.1
    assert result.scenario.worn is not None
    assert result.scenario.worn.patient == patient


def test_a_device_of_no_mass_answers_as_none() -> None:
    weightless = Device(kind="exoskeleton", parts=(replace(THIGH_CUFF, mass_kg=0.0, inertia_kg_m2=0.0),))
    ours, none = estimate(replace(PATIENT, device=weightless)), estimate(PATIENT)
    for j in JOINTS:
        a, b = ours.joints[j], none.joints[j]
        assert a.peak_nm == pytest.approx(b.peak_nm, rel=1e-12)
        assert a.rms_nm == pytest.approx(b.rms_nm, rel=1e-12)
        assert ours.ratings[j].rated_peak_torque_nm == pytest.approx(
            none.ratings[j].rated_peak_torque_nm, rel=1e-12
        )
        assert ours.closed_form.peak_nm[j] == pytest.approx(none.closed_form.peak_nm[j], rel=1e-12)
    np.testing.assert_allclose(ours.phase2_cop_m, none.phase2_cop_m, rtol=1e-12, atol=1e-15)
    assert ours.balance.fastest_balanced_phase2_duration_s == pytest.approx(
        none.balance.fastest_balanced_phase2_duration_s, rel=1e-12
    )
    assert ours.warnings == none.warnings


def _exo(scale: float) -> Device:
    return Device(
        kind="exoskeleton", parts=tuple(replace(p, mass_kg=scale * p.mass_kg) for p in EXO_BOTH.parts)
    )


def test_a_heavier_exoskeleton_raises_every_rating() -> None:
    light, heavy = estimate(replace(PATIENT, device=_exo(1.0))), estimate(replace(PATIENT, device=_exo(2.0)))
    none = estimate(PATIENT)
    for j in JOINTS:
        for field in ("rated_peak_torque_nm", "rated_rms_torque_nm", "rated_peak_power_w"):
            values = [getattr(r.ratings[j], field) for r in (none, light, heavy)]
            assert values[0] < values[1] < values[2], (j, field, values)


def test_the_centre_of_pressure_at_rest_is_the_mass_weighted_mean() -> None:
    result = estimate(replace(PATIENT, device=EXO_BOTH))
    sc = result.scenario
    assert sc.worn is not None
    mass, length, com, inertia = _by_hand(sc.worn.patient, EXO_BOTH)
    # At rest (L = 0) at the track's postures: the links' centre from the still ankle moment.
    q = result.phases[1].samples.q[::PROFILE_STRIDE]
    still = newton_euler(mass, length, com, inertia, q, 0 * q, 0 * q, G)[:, 0]
    links_x = still / (G * mass.sum())
    feet_mass, feet_x = 2 * FOOT_PLATE.mass_kg, 0.05  # FOOT_PLATE's centre
    expected = (mass.sum() * links_x + feet_mass * feet_x) / (mass.sum() + feet_mass)
    at_rest = sc.unit.cop_track(np.array([sc.height_m]), np.array([0.0]))[0]
    np.testing.assert_allclose(at_rest, expected, rtol=1e-12)
    # The plate pulls the centre of pressure off the links' mean toward its own centre: the
    # CoP lies between the two (the standing links' mean is just past the plate's 5 cm).
    assert np.all((at_rest - links_x) * (feet_x - links_x) >= 0.0)
    assert np.all(np.abs(at_rest - links_x) <= np.abs(feet_x - links_x))
    assert np.any(np.abs(at_rest - links_x) > 1e-4)


def test_feet_parts_move_the_estimates_centre_of_pressure_not_its_moments() -> None:
    plate = Device(kind="exoskeleton", parts=(replace(FOOT_PLATE, mass_kg=3.0, com_from_joint_m=0.15),))
    ours, none = estimate(replace(PATIENT, device=plate)), estimate(PATIENT)
    for j in JOINTS:
        assert ours.joints[j].peak_nm == pytest.approx(none.joints[j].peak_nm, rel=1e-12)
    x = none.phase2_cop_m
    expected_shift = ours.phase2_cop_m - x
    assert np.all(expected_shift > 0.0)  # the plate's centre lies ahead of every CoP
    assert ours.balance.cop_max_m > none.balance.cop_max_m
    assert ours.scenario.body.foot.device_mass_kg == pytest.approx(6.0)


def test_a_device_estimate_passes_the_cross_check() -> None:
    pytest.importorskip("pinocchio")
    from estimator.estimate.compute import cross_check

    for device in (EXO_BOTH, EXO_ONE, KNEE_ANKLE):
        check = cross_check(estimate(replace(PATIENT, device=device)))
        assert check.agrees
        assert check.max_abs_difference_nm < 1e-9


def _governing_value(g: Governing, mass: float, height: float) -> float:
    return (
        G
        * height
        * (
            mass * (g.intercept + g.slope * g.lam)
            + g.device_mass_kg * (g.device_intercept + g.device_slope * g.lam)
        )
    )


#: Devices for the law's grid: exoskeletons of 12 and 23 kg, a 4 kg knee-ankle prosthesis.
LAW_DEVICES = {
    "12 kg exoskeleton": Device(
        kind="exoskeleton",
        parts=(
            DevicePart("thigh", 2.5, 0.18, 0.02),
            DevicePart("shank", 1.5, 0.15, 0.01),
            DevicePart("hat", 4.0),
        ),
    ),
    "23 kg exoskeleton": Device(
        kind="exoskeleton",
        parts=(
            DevicePart("thigh", 4.5, 0.2, 0.04),
            DevicePart("shank", 3.0, 0.12, 0.02),
            DevicePart("hat", 6.0, 0.15, 0.08),
            DevicePart("foot", 1.0),
        ),
    ),
    "4 kg knee-ankle prosthesis": Device(
        kind="prosthesis",
        replaces=("shank", "foot"),
        parts=(DevicePart("shank", 2.8, 0.2, 0.03), DevicePart("thigh", 0.5), DevicePart("foot", 0.7)),
    ),
}
TOTAL_S = np.array([0.8, 1.6, 2.5, 4.0])  # whole rises, split as the default 0.7 s + 1.3 s


@pytest.mark.parametrize("device", LAW_DEVICES, ids=list(LAW_DEVICES))
@pytest.mark.parametrize("table", ["de_leva_1996", "winter_2009"])
def test_the_law_of_a_device_patient_is_within_a_tenth_of_a_percent(table: str, device: str) -> None:
    worst = 0.0
    for sex in ("female", "male"):
        for mass in (40.0, 95.0, 150.0):
            for height in (1.5, 2.0):
                request = EstimateInput(mass, height, sex, table, device=LAW_DEVICES[device])
                shared, _ = shared_rise(request)
                durations = np.stack([TOTAL_S * 0.35, TOTAL_S * 0.65], axis=1)
                many = estimate_cohort(
                    shared,
                    request.rating,
                    np.full(len(TOTAL_S), mass),
                    np.full(len(TOTAL_S), height),
                    durations,
                )
                worst = max(worst, float(many.law_error.max()))
                assert shared.law.has_device
    assert worst <= 1e-3


@pytest.mark.parametrize("device", [EXO_BOTH, EXO_ONE, KNEE_ANKLE], ids=["exo both", "exo one", "knee-ankle"])
def test_the_law_splits_into_the_patients_term_and_the_devices(device: Device) -> None:
    request = replace(PATIENT, device=device)
    result = estimate(request)
    sc = result.scenario
    assert sc.worn is not None
    law = result.closed_form.law
    m_d = sc.worn.moving_mass_kg
    assert law.device_mass_kg == pytest.approx(m_d, rel=1e-12)
    assert result.closed_form.max_relative_error < 1e-3
    assert not any("differs from the inverse dynamics" in w for w in result.warnings)
    mass, height = sc.body_mass_kg, sc.height_m
    # Every envelope line, unrounded, at its instant: M (a + L b) + m_d (c + L e) is the
    # combined line, and m_d (c + L e) the moments of a chain of the device's parts alone.
    patient = sc.worn.patient
    dev_mass, length, dev_com, dev_inertia = _by_hand(_massless(patient), device)
    for j, joint in enumerate(JOINTS):
        for p, env in law.envelopes[joint].items():
            ph = sc.unit.phase(p)
            index = np.rint(np.array(env.instants) * (len(ph.s) - 1)).astype(int)
            motion = ph.motion
            q, qd, qdd = motion.q[index], motion.qd[index], motion.qdd[index]
            # The device alone at full size on the unit motion (unit time): per m_d g H and m_d H^2.
            gravity = newton_euler(dev_mass, length, dev_com, dev_inertia, q, 0 * qd, 0 * qdd, G)[:, j]
            inertial = newton_euler(dev_mass, length, dev_com, dev_inertia, q, qd, qdd, 0.0)[:, j]
            c, e = gravity / (m_d * G * height), inertial / (m_d * height**2)
            ratio = m_d / mass
            a, b, dc, de = (
                np.array(x) for x in (env.intercepts, env.slopes, env.device_intercepts, env.device_slopes)
            )
            # Each line is the moment's magnitude at its instant: the sign of the moment there.
            sign = np.sign(
                (a + ratio * dc + 0.1 * (b + ratio * de))
                * (ph.gravity[index, j] + 0.1 * ph.inertial[index, j])
            )
            np.testing.assert_allclose(dc, sign * c, rtol=1e-4, atol=1e-9)
            np.testing.assert_allclose(de, sign * e, rtol=1e-4, atol=1e-9)
            # The split's rounded coefficients add up to the combined line.
            combined_a = ph.gravity[index, j] * sign
            combined_b = ph.inertial[index, j] * sign
            np.testing.assert_allclose(
                np.array(env.intercepts) + ratio * np.array(env.device_intercepts),
                combined_a,
                rtol=2e-4,
                atol=1e-6,
            )
            np.testing.assert_allclose(
                np.array(env.slopes) + ratio * np.array(env.device_slopes), combined_b, rtol=2e-4, atol=1e-6
            )
        g = law.governing(joint, mass, height, sc.phase1_duration_s, sc.phase2_duration_s)
        assert g.device_mass_kg == pytest.approx(m_d)
        assert g.peak_nm == pytest.approx(_governing_value(g, mass, height), rel=1e-12)
        assert g.peak_nm == pytest.approx(result.joints[joint].peak_nm, rel=1e-3)
        assert g.peak_nm == pytest.approx(result.closed_form.peak_nm[joint], rel=1e-12)
        text = law.equation(joint)
        assert "m_d*(" in text
        assert f"m_d = {m_d:.1f} kg" in text


def test_the_unrounded_split_is_the_combined_line_to_1e9() -> None:
    from estimator.device import device_body, worn_patient
    from estimator.estimate.device_split import device_lines

    for device in (EXO_BOTH, EXO_ONE, KNEE_ANKLE):
        result = estimate(replace(PATIENT, device=device))
        sc = result.scenario
        assert sc.worn is not None
        own, parts = worn_patient(sc.worn.patient, device), device_body(sc.worn.patient, device)
        lines = device_lines(sc.unit, own, parts, sc.body_mass_kg, sc.height_m)
        assert lines is not None
        for ph in sc.unit.phases:
            a, b, c, e = lines.at(ph.number, np.arange(len(ph.s)))
            for split, combined in ((a + lines.ratio * c, ph.gravity), (b + lines.ratio * e, ph.inertial)):
                np.testing.assert_allclose(split, combined, rtol=1e-9, atol=1e-9 * np.abs(combined).max())


def _massless(body: Body) -> Body:
    """The patient's links of no mass: the chain then holds the device's parts alone."""

    def none(s: Segment) -> Segment:
        return replace(s, mass_kg=0.0, inertia_kg_m2=0.0)

    return Body(none(body.shank), none(body.thigh), none(body.hat), body.foot)


def test_without_a_device_the_law_prints_as_before() -> None:
    result: Estimate = estimate(PATIENT)
    law = result.closed_form.law
    assert not law.has_device
    assert "m_d" not in law.equation("knee")
    g = law.governing("knee", 75.0, 1.75, 0.7, 1.3)
    assert (g.device_mass_kg, g.device_intercept, g.device_slope) == (0.0, 0.0, 0.0)
