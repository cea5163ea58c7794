"""The balanced rise (docs/design/physics.md, Motion and Balance): its motion, dynamics, balance."""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.main import app
from estimator.body.anthropometry import table_body
from estimator.estimate.compute import estimate
from estimator.estimate.inputs import Angles, EstimateInput, FootValues, SegmentValues
from estimator.estimate.profile import profile
from estimator.mechanics.dynamics import Chain
from estimator.motion.posture import STANDING_COM_FORWARD_PER_H
from estimator.motion.trajectory import balanced
from tests.reference import body_links, newton_euler, posture_points

G = 9.80665
client = TestClient(app)

PATIENTS = [
    EstimateInput(75.0, 1.75, "male"),
    EstimateInput(75.0, 1.75, "female"),
    EstimateInput(75.0, 1.75, "male", anthropometry="winter_2009"),
    EstimateInput(52.0, 1.58, "female", phase1_duration_s=0.5, phase2_duration_s=1.0),
    EstimateInput(131.0, 1.93, "male", phase2_duration_s=2.4, seat_off_hip_flexion_deg=135.0),
    EstimateInput(
        80.0,
        1.80,
        "male",
        segments={"hat": SegmentValues(mass_kg=50.0, com_m=0.40)},
        seated=Angles(20.0, 100.0, None),
        standing=Angles(None, None, 5.0),
    ),
]
TABLE_PATIENTS = [
    EstimateInput(75.0, 1.75, sex, anthropometry=table)
    for table, sex in itertools.product(("de_leva_1996", "winter_2009"), ("female", "male"))
]


def _min_jerk(s: np.ndarray) -> np.ndarray:
    return np.asarray(10 * s**3 - 15 * s**4 + 6 * s**5)  # Flash & Hogan 1985, written out again


def _ids(r: EstimateInput) -> str:
    return f"{r.anthropometry}-{r.sex}-{r.body_mass_kg:g}kg-{r.height_m:g}m"


@pytest.mark.parametrize("request_", PATIENTS, ids=_ids)
def test_phase2_against_an_independent_newton_euler(request_: EstimateInput) -> None:
    # The product's moments over its balanced phase 2, against the free-body recursion of
    # tests/reference.py on the same samples, both legs lumped by hand from the segments.
    result = estimate(request_)
    phase = result.phases[1]
    body = result.body
    lengths, masses, coms, _ = body_links(body)
    inertia = [2 * body.shank.inertia_kg_m2, 2 * body.thigh.inertia_kg_m2, body.hat.inertia_kg_m2]
    m = phase.samples
    ne = newton_euler(
        np.array(masses), np.array(lengths), np.array(coms), np.array(inertia), m.q, m.qd, m.qdd, G
    )
    scale = np.abs(ne).max(axis=0)
    np.testing.assert_allclose(phase.moment, ne, rtol=1e-6, atol=1e-6 * scale.max())


@pytest.mark.parametrize("request_", PATIENTS, ids=_ids)
def test_the_centre_of_mass_follows_its_minimum_jerk_path(request_: EstimateInput) -> None:
    # Summed by hand at every grid instant: x(s) = X0 + (X1 - X0) f(s) to 1e-9 m, ankle and
    # knee themselves minimum jerk, and the path's ends the seat-off and standing postures.
    result = estimate(request_)
    sc, phase = result.scenario, result.phases[1]
    lengths, masses, coms, lift = body_links(result.body)

    def com_x(q: np.ndarray) -> float:
        return posture_points(lengths, masses, coms, lift, q)[1][0]

    x0, x1 = com_x(sc.seat_off.q), com_x(sc.standing.q)
    s = phase.samples.s
    x = np.array([com_x(q) for q in phase.samples.q])
    np.testing.assert_allclose(x, x0 + (x1 - x0) * _min_jerk(s), rtol=0, atol=1e-9)
    for j in (0, 1):
        expected = sc.seat_off.q[j] + (sc.standing.q[j] - sc.seat_off.q[j]) * _min_jerk(s)
        np.testing.assert_allclose(phase.samples.q[:, j], expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(phase.samples.q[0], sc.seat_off.q, atol=1e-12)
    np.testing.assert_allclose(phase.samples.q[-1], sc.standing.q, atol=1e-12)
    np.testing.assert_allclose(phase.samples.qd[[0, -1]], 0.0, atol=1e-12)  # rest to rest


def test_trunk_derivatives_match_finite_differences_of_the_closed_form() -> None:
    chain = Chain.from_body(table_body("de_leva_1996", 80.0, 1.8, "female"))
    start, end, duration = np.radians([22.0, 98.0, 128.0]), np.radians([2.0, 4.0, 6.0]), 1.4
    s, h = np.linspace(0.02, 0.98, 49), 1e-6
    m = balanced(chain, start, end, duration, s)
    up, down = balanced(chain, start, end, duration, s + h), balanced(chain, start, end, duration, s - h)
    np.testing.assert_allclose(m.qd, (up.q - down.q) / (2 * h * duration), rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(m.qdd, (up.qd - down.qd) / (2 * h * duration), rtol=1e-6, atol=1e-6)
    # Many bodies at once (rows) give each body's own path.
    two = Chain(
        *(
            np.stack([getattr(chain, f), getattr(chain, f) * k])
            for f, k in (("mass", 1.3), ("length", 1.0), ("com", 1.0), ("inertia", 1.3))
        )
    )
    rows = balanced(two, np.stack([start, start]), np.stack([end, end]), duration, s)
    np.testing.assert_allclose(rows.q[0], m.q, rtol=1e-14)
    np.testing.assert_allclose(rows.q[1], m.q, rtol=1e-12)  # masses alone do not move it


@pytest.mark.parametrize("request_", TABLE_PATIENTS, ids=_ids)
def test_default_patients_stand_inside_the_foot_with_a_centimetre_to_spare(request_: EstimateInput) -> None:
    result = estimate(request_)
    b = result.balance
    assert b.within_support
    assert b.cop_min_m - b.heel_m >= 0.01
    assert b.toe_m - b.cop_max_m >= 0.01
    assert not any(w.startswith("Balance:") for w in result.warnings)
    # At seat-off and standing (both at rest) the CoP is under the centre of mass: over the
    # ankle at seat-off, quiet standing's distance in front of it when standing.
    cop = profile(result).cop_m
    assert cop[np.isfinite(cop)][0] == pytest.approx(0.0, abs=1e-12)
    assert cop[-1] == pytest.approx(STANDING_COM_FORWARD_PER_H * request_.height_m, rel=1e-12)
    # The ankle moment is small and mostly plantarflexor (docs/design/physics.md, Published reference values).
    ankle = result.phases[1].moment[:, 0] / (2 * request_.body_mass_kg)
    assert ankle.max() > -ankle.min()
    assert -ankle.min() <= 0.11


@pytest.mark.parametrize(
    ("table", "sex", "height"),
    list(itertools.product(("de_leva_1996", "winter_2009"), ("female", "male"), (0.8, 1.2, 1.6, 2.1, 2.5))),
)
def test_no_table_patient_is_warned_about_balance_at_the_default_pace(
    table: str, sex: str, height: float
) -> None:
    # The verdict depends on H / (g T2^2) only: the tallest patients at the default pace are
    # the fastest in those units; every mass gives the same verdict.
    for mass in (30.0, 250.0):
        result = estimate(EstimateInput(mass, height, sex, anthropometry=table))
        assert result.balance.within_support
        assert not any(w.startswith("Balance:") for w in result.warnings)


def _within(request_: EstimateInput, t2: float) -> bool:
    return estimate(EstimateInput(**{**vars(request_), "phase2_duration_s": t2})).balance.within_support


@pytest.mark.parametrize("request_", [*TABLE_PATIENTS[:2], PATIENTS[4], PATIENTS[5]], ids=_ids)
def test_fastest_balanced_duration_against_a_bisection_on_the_dynamics(request_: EstimateInput) -> None:
    fastest = estimate(request_).balance.fastest_balanced_phase2_duration_s
    assert fastest is not None
    low, high = 0.2, 5.0  # unbalanced, balanced
    assert not _within(request_, low)
    assert _within(request_, high)
    for _ in range(40):
        middle = 0.5 * (low + high)
        low, high = (low, middle) if _within(request_, middle) else (middle, high)
    assert fastest == pytest.approx(high, rel=2e-5)
    # The verdict flips 10 % faster, and every rise slower than the fastest is balanced.
    faster = estimate(EstimateInput(**{**vars(request_), "phase2_duration_s": 0.9 * fastest}))
    assert not faster.balance.within_support
    assert faster.balance.fastest_balanced_phase2_duration_s == pytest.approx(fastest, rel=1e-12)
    # Just faster, the warning names the pace (much faster, the floor-pull warning takes over).
    just_faster = estimate(EstimateInput(**{**vars(request_), "phase2_duration_s": 0.99 * fastest}))
    assert not just_faster.balance.floor_pulls
    assert any(f"{fastest:.2f} s or longer" in w for w in just_faster.warnings if w.startswith("Balance:"))
    for factor in (1.1, 1.5, 3.0):
        assert _within(request_, factor * fastest)


def test_the_fastest_duration_scales_with_the_square_root_of_height() -> None:
    short, tall = (estimate(EstimateInput(70.0, h, "female")).balance for h in (1.5, 2.0))
    assert short.fastest_balanced_phase2_duration_s is not None
    assert tall.fastest_balanced_phase2_duration_s is not None
    ratio = tall.fastest_balanced_phase2_duration_s / short.fastest_balanced_phase2_duration_s
    assert ratio == pytest.approx(math.sqrt(2.0 / 1.5), rel=1e-12)


def test_the_joint_space_rise_leaves_the_support_and_says_so(default_request: EstimateInput) -> None:
    # The earlier phase 2: all three joints together in joint space. The hips travel back
    # faster than the trunk comes forward; the CoP passes behind the heel mid-rise.
    result = estimate(EstimateInput(75.0, 1.75, "male", trajectory="joint_minimum_jerk"))
    b = result.balance
    assert b.cop_min_m < b.heel_m < 0.0 < b.cop_max_m < b.toe_m
    assert not b.within_support
    assert b.fastest_balanced_phase2_duration_s is not None
    assert b.fastest_balanced_phase2_duration_s > 2.3  # slower than any unaided rise, lean included
    assert any(w.startswith("Balance:") and "behind the heel" in w for w in result.warnings)
    assert result.joints["ankle"].peak_signed_nm < 0.0  # a dorsiflexor peak
    assert estimate(default_request).joints["ankle"].peak_signed_nm > 0.0


def test_a_heel_in_front_of_the_centre_of_mass_path_is_unbalanced() -> None:
    # The balanced rise keeps the CoM over the ankle: a base of support that starts 3 cm in
    # front of it can hold no pace of this rise.
    result = estimate(EstimateInput(75.0, 1.75, "male", foot=FootValues(heel_m=0.03)))
    b = result.balance
    assert b.heel_m == 0.03
    assert not b.within_support
    assert b.fastest_balanced_phase2_duration_s is None
    assert any("No pace of this motion keeps it on the feet" in w for w in result.warnings)
    slow = estimate(EstimateInput(75.0, 1.75, "male", foot=FootValues(heel_m=0.03), phase2_duration_s=5.0))
    assert not slow.balance.within_support


def test_a_shorter_foot_needs_a_slower_rise() -> None:
    base = estimate(EstimateInput(75.0, 1.75, "male")).balance.fastest_balanced_phase2_duration_s
    short = estimate(EstimateInput(75.0, 1.75, "male", foot=FootValues(heel_m=-0.03))).balance
    assert base is not None
    assert short.fastest_balanced_phase2_duration_s is not None
    assert short.fastest_balanced_phase2_duration_s > base


def _api(body: dict[str, Any]) -> Any:
    return client.post("/api/v1/estimate", json=body)


def test_model_segments_go_back_unchanged() -> None:
    # A response's model.segments, foot included, sent back as overrides: the same answer.
    patient = {"body_mass_kg": 68.0, "height_m": 1.66, "sex": "female"}
    first = _api({"patient": patient}).json()
    again = _api({"patient": patient, "segments": first["model"]["segments"]}).json()
    for name, values in first["model"]["segments"].items():
        assert again["model"]["segments"][name] == pytest.approx(values, rel=1e-12), name
    for joint in ("ankle", "knee", "hip"):
        assert again["joints"][joint]["peak_moment_nm"] == pytest.approx(
            first["joints"][joint]["peak_moment_nm"], rel=1e-9
        )
    for key, value in first["balance"].items():
        assert again["balance"][key] == (value if value is None else pytest.approx(value, rel=1e-9)), key
    assert again["model"]["trajectory"] == first["model"]["trajectory"] == "balanced"


def test_foot_fields_place_each_other() -> None:
    patient = {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}
    table = _api({"patient": patient}).json()["model"]["segments"]["foot"]
    shoe = _api({"patient": patient, "segments": {"foot": {"heel_m": -0.07, "length_m": 0.30}}}).json()
    foot = shoe["model"]["segments"]["foot"]
    assert (foot["heel_m"], foot["toe_m"], foot["length_m"]) == pytest.approx((-0.07, 0.23, 0.30))
    assert shoe["balance"]["heel_m"] == -0.07
    toe_only = _api({"patient": patient, "segments": {"foot": {"toe_m": 0.15}}}).json()["model"]["segments"]
    assert toe_only["foot"]["heel_m"] == table["heel_m"]
    assert toe_only["foot"]["length_m"] == pytest.approx(0.15 - table["heel_m"])
    length_only = _api({"patient": patient, "segments": {"foot": {"length_m": 0.20}}}).json()
    assert length_only["model"]["segments"]["foot"]["heel_m"] == pytest.approx(-0.04)  # 20 % behind


def _refused(body: dict[str, Any], field: str) -> dict[str, Any]:
    r = _api(body)
    assert r.status_code == 422
    assert r.headers["content-type"] == "application/problem+json"
    problem = r.json()
    assert field in [e["field"] for e in problem["errors"]]
    assert "joints" not in problem
    assert not any(ch.isdigit() for ch in problem["detail"].replace("9457", ""))
    return dict(problem)


def test_bad_motion_and_foot_are_refused_by_field() -> None:
    patient = {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}
    # A CoM path no trunk tilt can follow: a low trunk at seat-off, one leaning 80 degrees standing.
    unreachable = {
        "seated": {"ankle_dorsiflexion_deg": 5.0, "knee_flexion_deg": 105.0},
        "seat_off_hip_flexion_deg": 120.0,
        "standing": {"hip_flexion_deg": 80.0},
    }
    problem = _refused({"patient": patient, "motion": unreachable}, "motion.seat_off_hip_flexion_deg")
    fields = {e["field"] for e in problem["errors"]}
    assert fields == {"motion.seat_off_hip_flexion_deg", "motion.seated", "motion.standing"}
    assert "joint_minimum_jerk" in problem["errors"][0]["message"]
    # The same postures in joint space are a motion (unbalanced, but computed).
    assert (
        _api({"patient": patient, "motion": {**unreachable, "trajectory": "joint_minimum_jerk"}}).status_code
        == 200
    )
    # A trunk past the horizontal at seat-off is off the solution's branch.
    _refused(
        {"patient": patient, "motion": {"seat_off_hip_flexion_deg": 175.0}}, "motion.seat_off_hip_flexion_deg"
    )
    problem = _refused({"patient": patient, "motion": {"trajectory": "sideways"}}, "motion.trajectory")
    assert "balanced" in problem["errors"][0]["message"]
    problem = _refused(
        {"patient": patient, "segments": {"foot": {"heel_m": 0.10, "toe_m": 0.05}}}, "segments.foot.heel_m"
    )
    assert "behind the toe" in problem["errors"][0]["message"]
    _refused(
        {"patient": patient, "segments": {"foot": {"heel_m": -0.05, "toe_m": 0.2, "length_m": 0.3}}},
        "segments.foot.length_m",
    )
    _refused(
        {"patient": patient, "segments": {"foot": {"ankle_height_m": 0.0}}}, "segments.foot.ankle_height_m"
    )


def test_the_page_says_how_fast_the_patient_can_rise_unaided() -> None:
    from bs4 import BeautifulSoup

    page = client.get("/", params={"mass": "75", "height": "175", "sex": "male"})
    verdict = BeautifulSoup(page.text, "html.parser").select_one("#balance-verdict")
    assert verdict is not None
    fastest = estimate(EstimateInput(75.0, 1.75, "male")).balance.fastest_balanced_phase2_duration_s
    assert fastest is not None
    text = " ".join(verdict.get_text().split())
    assert f"the feet stay flat for a phase 2 (seat-off to standing) of {fastest:.2f} s or longer" in text
    assert "keeps the centre of pressure on the feet" in text
    brisk = client.get(
        "/", params={"mass": "75", "height": "175", "sex": "male", "pace": "custom", "t1": "0.5", "t2": "0.7"}
    )
    soup = BeautifulSoup(brisk.text, "html.parser")
    words = " ".join(soup.select_one("#balance-verdict").get_text().split())  # type: ignore[union-attr]
    assert "would need support" in words
    assert soup.select_one(".warnings") is not None
    shoe = client.get(
        "/", params={"mass": "75", "height": "175", "sex": "male", "foot_heel": "-0.07", "foot_toe": "0.25"}
    )
    assert shoe.status_code == 200
    assert "-7.0 to 25.0 cm" in " ".join(BeautifulSoup(shoe.text, "html.parser").get_text().split())
    bad = client.get(
        "/", params={"mass": "75", "height": "175", "sex": "male", "foot_heel": "0.1", "foot_toe": "0.05"}
    )
    assert bad.status_code == 422
    assert BeautifulSoup(bad.text, "html.parser").select_one("#foot_heel-error") is not None
