"""Recorded motion: synthetic recordings give the model back; bad files are refused by line."""

from __future__ import annotations

import json

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.main import app
from estimator.errors import InputError
from estimator.estimate.compute import Estimate, estimate
from estimator.estimate.inputs import Angles, EstimateInput
from estimator.estimate.profile import posture_geometry
from estimator.estimate.simple_models import compare, single_pendulum, tip
from estimator.export.formats import to_mot
from estimator.joints import JOINTS
from estimator.mechanics.dynamics import Chain, floor_force, joint_moments
from estimator.motion.scenario import Phase
from estimator.motion.trajectory import Samples
from estimator.recorded.analysis import estimate_recorded
from estimator.recorded.recording import Recording, read_csv, read_mot
from estimator.recorded.rises import detect_seat_off
from estimator.recorded.smoothing import smooth
from tests.reference import body_links, posture_points

PATIENT = EstimateInput(75.0, 1.75, "male")
#: The same patient under the joint-space rise, whose law a joint-space recording follows.
JOINT_SPACE = EstimateInput(75.0, 1.75, "male", trajectory="joint_minimum_jerk")
HEADER = "time_s,ankle_dorsiflexion_deg,knee_flexion_deg,hip_flexion_deg"


@pytest.fixture(scope="module")
def modelled() -> Estimate:
    # Recordings synthesised from the joint-space rise: every joint a quintic, which the
    # recording's quintic spline reproduces but for sampling, so what these tests measure is
    # the processing alone (README's figures). The balanced rise has a test of its own.
    return estimate(JOINT_SPACE)


@pytest.fixture(scope="module")
def balanced() -> Estimate:
    return estimate(PATIENT)


def _csv(result: Estimate, rate: float = 100.0, noise_deg: float = 0.0, seed: int = 0) -> str:
    sc = result.scenario
    t = np.arange(0.0, sc.duration_s + 1e-9, 1.0 / rate)
    angles = np.degrees(sc.motion_at(t).q) + np.random.default_rng(seed).normal(0.0, noise_deg, (len(t), 3))
    return "\n".join(
        [HEADER] + [f"{a:.4f},{b:.6f},{c:.6f},{d:.6f}" for a, (b, c, d) in zip(t, angles, strict=True)]
    )


def _errors(recorded: Estimate, modelled: Estimate) -> dict[str, float]:
    return {j: abs(recorded.joints[j].peak_nm / modelled.joints[j].peak_nm - 1.0) for j in JOINTS}


def test_clean_recording_gives_the_model_back(modelled: Estimate) -> None:
    recording = read_csv(_csv(modelled))
    unfiltered = estimate_recorded(PATIENT, recording, seat_off_time_s=0.7, cutoff_hz=0.0)
    assert max(_errors(unfiltered, modelled).values()) < 5e-4  # spline of a quintic: exact but for sampling
    filtered = estimate_recorded(JOINT_SPACE, recording, seat_off_time_s=0.7)  # default 4 Hz
    assert max(_errors(filtered, modelled).values()) < 5e-3


def test_clean_recording_of_the_balanced_rise(balanced: Estimate) -> None:
    # The balanced rise's hip is no quintic, so a 100 Hz spline of it is not exact; measured:
    # ankle 0.077 %, knee and hip under 0.02 % unfiltered; the ankle, the smallest moment
    # here (0.13 N*m/kg per leg), is the one the hip's acceleration errors reach.
    recording = read_csv(_csv(balanced))
    unfiltered = estimate_recorded(PATIENT, recording, seat_off_time_s=0.7, cutoff_hz=0.0)
    errors = _errors(unfiltered, balanced)
    assert errors["ankle"] < 2e-3
    assert max(errors["knee"], errors["hip"]) < 5e-4
    filtered = estimate_recorded(PATIENT, recording, seat_off_time_s=0.7)
    assert max(_errors(filtered, balanced).values()) < 2e-2
    assert filtered.balance.within_support


@pytest.mark.parametrize(
    ("noise_deg", "tolerance"),
    [
        # White noise at 100 Hz, default 4 Hz filter, worst of 10 seeds measured at 15 %, 3.4 %,
        # 1.3 % (0.05 deg, encoder-grade) and 31 %, 6.9 %, 2.5 % (0.1 deg, optical capture).
        # The ankle carries the whole body's angular momentum, so noise in the angles' second
        # derivatives reaches it most: kinematics alone estimate it poorly at these levels.
        (0.05, {"ankle": 0.20, "knee": 0.05, "hip": 0.02}),
        (0.1, {"ankle": 0.40, "knee": 0.10, "hip": 0.04}),
    ],
)
def test_noisy_recording_within_stated_tolerance(
    modelled: Estimate, noise_deg: float, tolerance: dict[str, float]
) -> None:
    for seed in range(10):
        recording = read_csv(_csv(modelled, noise_deg=noise_deg, seed=seed))
        errors = _errors(estimate_recorded(PATIENT, recording, seat_off_time_s=0.7), modelled)
        for joint, limit in tolerance.items():
            assert errors[joint] < limit, (seed, joint, errors[joint])


def test_tilts_and_opensim_motion_read_the_same(modelled: Estimate) -> None:
    sc = modelled.scenario
    t = np.arange(0.0, sc.duration_s + 1e-9, 0.01)
    q = np.degrees(sc.motion_at(t).q)
    tilts = np.stack([q[:, 0], q[:, 0] - q[:, 1], q[:, 0] - q[:, 1] + q[:, 2]], axis=1)
    text = "\n".join(
        ["time_s,shank_tilt_deg,thigh_tilt_deg,hat_tilt_deg"]
        + [f"{a},{b},{c},{d}" for a, (b, c, d) in zip(t, tilts, strict=True)]
    )
    np.testing.assert_allclose(read_csv(text).angles, np.radians(q), atol=1e-12)
    mot = read_mot(to_mot(modelled))  # our own export, read back
    from_mot = estimate_recorded(PATIENT, mot, seat_off_time_s=0.7)
    assert max(_errors(from_mot, modelled).values()) < 5e-3


def test_posture_geometry_of_a_recording_is_its_own_postures(modelled: Estimate) -> None:
    # A recording has no unit rise: its postures are drawn from the patient's chain directly.
    recorded = estimate_recorded(PATIENT, read_csv(_csv(modelled)), seat_off_time_s=0.7)
    sc = recorded.scenario
    lengths, masses, from_lower, lift = body_links(recorded.body)
    for name, posture in posture_geometry(recorded).items():
        points, com = posture_points(lengths, masses, from_lower, lift, getattr(sc, name).q)
        np.testing.assert_allclose(posture.points, points, rtol=0, atol=1e-12)
        np.testing.assert_allclose(posture.com, com, atol=1e-12)
    assert recorded.scenario.__dict__.get("unit") is None  # and none was built for the drawing


def test_filter_and_derivatives_on_a_known_signal() -> None:
    t = np.arange(0.0, 3.0, 0.005)
    f = 0.5
    angles = np.stack([0.3 * np.sin(2 * np.pi * f * t) + 0.5] * 3, axis=1)
    motion = smooth(Recording(t, angles, np.arange(len(t)) + 2), cutoff_hz=6.0)
    mid = np.linspace(0.5, 2.5, 101)
    s = motion.at(mid)
    w = 2 * np.pi * f
    np.testing.assert_allclose(s.q[:, 0], 0.3 * np.sin(w * mid) + 0.5, atol=2e-4)
    np.testing.assert_allclose(s.qd[:, 0], 0.3 * w * np.cos(w * mid), atol=2e-3 * 0.3 * w)
    np.testing.assert_allclose(s.qdd[:, 0], -0.3 * w**2 * np.sin(w * mid), atol=5e-3 * 0.3 * w**2)


def test_seat_off_is_detected_near_knee_extension_onset(modelled: Estimate) -> None:
    motion = smooth(read_csv(_csv(modelled)))
    assert 0.7 <= detect_seat_off(motion) <= 0.8  # onset threshold 5 % of peak extension speed
    detected = estimate_recorded(PATIENT, read_csv(_csv(modelled)))
    assert detected.recorded.seat_off_detected
    assert any("seat-off" in w and "detected" in w for w in detected.warnings)


BAD = [
    (
        "time_s,knee\n" + "\n".join(f"{i / 100},1" for i in range(50)),
        "file.line_1",
        "needs time_s and either",
    ),
    (
        HEADER + "\n0,10,90,80\n0.01,10,abc,80\n" + "\n".join(f"{i / 100},10,90,80" for i in range(2, 60)),
        "file.line_3.knee_flexion_deg",
        "not a number",
    ),
    (
        HEADER + "\n" + "\n".join(f"{(i if i != 30 else 29) / 100},10,90,80" for i in range(60)),
        "file.line_32.time_s",
        "increase",
    ),
    (
        HEADER + "\n" + "\n".join(f"{(i if i < 30 else i + 20) / 100},10,90,80" for i in range(60)),
        "file.line_32.time_s",
        "gap",
    ),
    (
        HEADER + "\n" + "\n".join(f"{i / 100},10,{190 if i == 40 else 90},80" for i in range(60)),
        "file.line_42.knee_flexion_deg",
        "outside the range",
    ),
    (HEADER + "\n" + "\n".join(f"{i / 100},10,90,80" for i in range(10)), "file", "at least 20"),
    (HEADER + "\n" + "\n".join(f"{i / 100},10,90,80" for i in range(30)), "file", "at least 0.5 s"),
    ("", "file", "empty"),
]


@pytest.mark.parametrize(("text", "field", "message"), BAD)
def test_bad_files_are_refused_with_their_line(text: str, field: str, message: str) -> None:
    with pytest.raises(InputError) as info:
        read_csv(text)
    assert info.value.field == field
    assert message in info.value.message


def test_too_coarse_a_rate_for_the_cut_off(modelled: Estimate) -> None:
    with pytest.raises(InputError) as info:
        estimate_recorded(PATIENT, read_csv(_csv(modelled, rate=20.0)), cutoff_hz=6.0)
    assert info.value.field == "cutoff_hz"
    assert "too coarse" in info.value.message
    with pytest.raises(InputError):
        read_mot("time\tankle_dorsiflexion\n0\t1\n")  # no endheader: not a motion file


def _phase(chain: Chain, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, t: np.ndarray) -> Phase:
    moment = joint_moments(chain, q, qd, qdd)
    return Phase(2, t, Samples(t, q, qd, qdd), moment, -moment * qd, floor_force(chain, q, qd, qdd))


def test_tip_and_pendulum_against_hand_computed_cases() -> None:
    # All mass in a point on top of a rigid shank: the three-link model, the telescopic
    # pendulum and the single pendulum are the same pendulum, M = m g l sin(a) - m l^2 a''.
    m, length = 70.0, 0.9
    chain = Chain(
        mass=np.array([m, 1e-12, 1e-12]),
        length=np.array([length, 0.4, 0.8]),
        com=np.array([length, 0.2, 0.3]),
        inertia=np.array([0.0, 0.0, 0.0]),
    )
    t = np.linspace(0.0, 1.0, 2001)
    a = 0.3 * np.sin(2 * np.pi * t)
    ad = 0.3 * 2 * np.pi * np.cos(2 * np.pi * t)
    add = -0.3 * (2 * np.pi) ** 2 * np.sin(2 * np.pi * t)
    zeros = np.zeros_like(t)
    q, qd, qdd = (np.stack([x, zeros, zeros], axis=1) for x in (a, ad, add))
    phase = _phase(chain, q, qd, qdd, t)
    by_hand = m * 9.80665 * length * np.sin(a) - m * length**2 * add
    tip_moment, leg = tip(chain, phase)
    np.testing.assert_allclose(tip_moment, by_hand, rtol=1e-9, atol=1e-7)
    np.testing.assert_allclose(phase.moment[:, 0], by_hand, rtol=1e-9, atol=1e-7)
    np.testing.assert_allclose(single_pendulum(chain, phase)[5:-5], by_hand[5:-5], rtol=1e-4, atol=1e-2)
    # The leg force of a rigid pendulum: m (g cos(a) - l a'^2), along the leg.
    np.testing.assert_allclose(leg, m * (9.80665 * np.cos(a) - length * ad**2), rtol=1e-9, atol=1e-7)
    summary = compare(chain, phase)
    assert abs(summary.tip_difference_percent) < 1e-6


def test_simpler_models_beside_the_joint_space_rise(modelled: Estimate) -> None:
    models = compare(modelled.scenario.chain, modelled.phases[1])
    assert models.three_link_ankle_nm == pytest.approx(modelled.joints["ankle"].phase2_peak_nm, rel=1e-3)
    # The point-mass models leave out the segments' own rotation: a few per cent apart here.
    assert 0.5 < abs(models.tip_difference_percent) < 20.0
    assert models.tip_leg_force_n > 9.80665 * 70.0


def test_simpler_models_beside_the_balanced_rise(balanced: Estimate) -> None:
    # A balanced rise that ends upright holds the centre of mass over the ankle (x = 0,
    # x'' = 0), so the point mass needs no ankle moment at all: m g x + m (x z'' - z x'') = 0.
    # What the three-link ankle carries is the segments' own rotation, which the pendulums
    # leave out.
    upright = estimate(EstimateInput(75.0, 1.75, "male", standing=Angles(0.0, 0.0, 0.0)))
    models = compare(upright.scenario.chain, upright.phases[1])
    weight_height = 75.0 * 9.80665 * 1.75
    assert models.tip_ankle_nm < 1e-12 * weight_height
    assert models.sip_ankle_nm < 1e-9 * weight_height
    assert models.three_link_ankle_nm == pytest.approx(upright.joints["ankle"].phase2_peak_nm, rel=1e-3)
    assert models.three_link_ankle_nm > 0.05 * 75.0
    # The default rise ends as people stand, the centre of mass 0.029 H in front of the ankle:
    # at rest there the point mass needs its weight times that lever.
    chain = balanced.scenario.chain
    models = compare(chain, balanced.phases[1])
    at_rest = float(chain.total_mass) * 9.80665 * 0.029 * 1.75
    assert models.tip_ankle_nm >= at_rest * (1.0 - 1e-9)
    assert models.three_link_ankle_nm == pytest.approx(balanced.joints["ankle"].phase2_peak_nm, rel=1e-3)


client = TestClient(app)


def test_api_and_page_upload(modelled: Estimate) -> None:
    body = {"patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}}
    r = client.post(
        "/api/v1/estimate/recorded",
        data={"request": json.dumps(body), "seat_off_time_s": "0.7"},
        files={"file": ("rise.csv", _csv(modelled), "text/csv")},
    )
    assert r.status_code == 200
    answer = r.json()
    assert answer["recording"]["seat_off_time_s"] == 0.7
    assert answer["simpler_models"]["tip_ankle_peak_nm"] > 0
    assert answer["joints"]["knee"]["peak_moment_nm"] == pytest.approx(
        modelled.joints["knee"].peak_nm, rel=5e-3
    )
    mot = client.post(
        "/api/v1/estimate/recorded",
        data={"request": json.dumps(body), "seat_off_time_s": "0.7"},
        files={"file": ("rise.mot", to_mot(modelled), "text/plain")},
    )
    assert mot.json()["joints"]["knee"]["peak_moment_nm"] == pytest.approx(
        answer["joints"]["knee"]["peak_moment_nm"], rel=1e-3
    )
    bad = client.post(
        "/api/v1/estimate/recorded",
        data={"request": json.dumps(body)},
        files={"file": ("r.csv", BAD[2][0], "text/csv")},
    )
    assert bad.status_code == 422
    assert bad.json()["errors"][0]["field"] == "file.line_32.time_s"
    page = client.post(
        "/recorded?mass=75&height=175&sex=male",
        data={"seat_off": "0.7", "cutoff": "4"},
        files={"file": ("rise.csv", _csv(modelled), "text/csv")},
    )
    assert page.status_code == 200
    assert 'id="angles-title"' in page.text
    assert 'id="simpler-models"' in page.text


def test_a_recording_of_a_patient_wearing_a_device_gets_the_combined_chain() -> None:
    from dataclasses import replace

    from estimator.device import Device, DevicePart

    exo = Device(
        kind="exoskeleton",
        parts=(
            DevicePart("thigh", 3.0, 0.2, 0.03),
            DevicePart("hat", 6.0, 0.1, 0.05),
            DevicePart("foot", 1.0, 0.1),
        ),
    )
    wearing = replace(JOINT_SPACE, device=exo)
    model = estimate(wearing)
    recorded = estimate_recorded(wearing, read_csv(_csv(model)), seat_off_time_s=0.7, cutoff_hz=0.0)
    assert max(_errors(recorded, model).values()) < 5e-4
    assert recorded.scenario.worn is not None
    alone = estimate_recorded(JOINT_SPACE, read_csv(_csv(model)), seat_off_time_s=0.7, cutoff_hz=0.0)
    assert recorded.joints["hip"].peak_nm > 1.02 * alone.joints["hip"].peak_nm
    # The feet parts move the recorded centre of pressure as they move the model's.
    np.testing.assert_allclose(recorded.balance.cop_max_m, model.balance.cop_max_m, rtol=2e-3)
    # Sensitivities with the device kept on, against finite differences of full estimates
    # over the same recording: the body-mass one leaves the device's own mass out.
    hip, step = 2, 1e-4

    def peaks(mass: float) -> np.ndarray:
        moved = estimate_recorded(
            replace(wearing, body_mass_kg=mass), read_csv(_csv(model)), seat_off_time_s=0.7, cutoff_hz=0.0
        )
        return np.array([moved.joints[j].peak_nm for j in JOINTS])

    fd = (peaks(75.0 * (1 + step)) - peaks(75.0 * (1 - step))) / (2 * step * 75.0)
    np.testing.assert_allclose(recorded.sensitivity.body_mass_nm_per_kg, fd, rtol=5e-3)
    assert recorded.sensitivity.body_mass_nm_per_kg[hip] < recorded.joints["hip"].peak_nm / 75.0
