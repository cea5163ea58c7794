"""Several rises in one recording: the five-times sit-to-stand, each rise found and analysed.

The file is built from the estimator's own modelled rise (the joint-space rise, whose
quintics the recording's spline reproduces): five rises, each sit-down between them the
rise played backwards, seated pauses of different lengths before each rise and a standing
pause after. Its truth is known: each rise's seat-off, and each rise's peaks, the modelled
rise's own.
"""

from __future__ import annotations

import json
from collections.abc import Callable

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.main import app
from estimator.errors import InputError
from estimator.estimate.compute import Estimate, estimate
from estimator.estimate.inputs import EstimateInput
from estimator.joints import JOINTS
from estimator.recorded.analysis import RecordedEstimate, estimate_recorded
from estimator.recorded.recording import Recording
from estimator.recorded.rises import detect_seat_off, find_rises
from estimator.recorded.smoothing import smooth

PATIENT = EstimateInput(75.0, 1.75, "male", trajectory="joint_minimum_jerk")
#: Seated pauses before each rise (the first at the file's start) [s]; standing pauses last 0.5 s.
PAUSES_S = (0.5, 0.6, 0.4, 0.7, 0.5)
STANDING_PAUSE_S = 0.5
#: Each rise's peaks against the modelled rise's: measured +0.05 % ankle, +0.06 % knee, +0.26 %
#: hip on every rise at 100 Hz (the 4 Hz filter's rounding of the rise's start and end).
PEAK_TOLERANCE = 5e-3
HEADER = "time_s,ankle_dorsiflexion_deg,knee_flexion_deg,hip_flexion_deg"

client = TestClient(app)


@pytest.fixture(scope="module")
def modelled() -> Estimate:
    return estimate(PATIENT)


def five_rises(
    modelled: Estimate, rate_hz: float = 100.0, rises: int = 5, noise_deg: float = 0.0
) -> tuple[Recording, list[float]]:
    """Return the recording of ``rises`` modelled rises, sit-downs between, and each rise's seat-off. [s]"""
    sc = modelled.scenario
    duration = sc.duration_s

    def angles(u: np.ndarray) -> np.ndarray:
        return np.asarray(sc.motion_at(np.clip(u, 0.0, duration)).q)

    pieces = []
    seat_offs, t0 = [], 0.0
    for k in range(rises):
        seat_offs.append(t0 + PAUSES_S[k] + sc.phase1_duration_s)
        parts: list[tuple[float, Callable[[np.ndarray], np.ndarray]]] = [
            (PAUSES_S[k], lambda u: angles(0.0 * u)),
            (duration, angles),
            (STANDING_PAUSE_S, lambda u: angles(0.0 * u + duration)),
        ]
        if k < rises - 1:
            parts.append((duration, lambda u: angles(duration - u)))  # the sit-down: the rise backwards
        for length, of in parts:
            u = np.arange(0.0, length - 1e-9, 1.0 / rate_hz)
            pieces.append((t0 + u, of(u)))
            t0 += length
    t = np.concatenate([p[0] for p in pieces] + [np.array([t0])])
    q = np.concatenate([p[1] for p in pieces] + [angles(np.array([duration]))])
    q = q + np.radians(noise_deg) * np.random.default_rng(0).standard_normal(q.shape)
    return Recording(time_s=t, angles=q, lines=np.arange(len(t)) + 2), seat_offs


def _csv(recording: Recording) -> str:
    rows = (
        f"{x:.4f},{a:.6f},{k:.6f},{h:.6f}"
        for x, (a, k, h) in zip(recording.time_s, np.degrees(recording.angles), strict=True)
    )
    return "\n".join([HEADER, *rows])


@pytest.fixture(scope="module")
def five(modelled: Estimate) -> tuple[RecordedEstimate, list[float], float]:
    """The five-rise estimate, each rise's true seat-off, and the onset rule's lag on one rise. [s]"""
    recording, seat_offs = five_rises(modelled)
    one, _ = five_rises(modelled, rises=1)
    lag = detect_seat_off(smooth(one)) - seat_offs[0]
    return estimate_recorded(PATIENT, recording), seat_offs, lag


def test_five_rises_are_found_each_seat_off_where_the_rule_puts_it(
    five: tuple[RecordedEstimate, list[float], float],
) -> None:
    result, seat_offs, lag = five
    assert len(result.rises) == 5
    for rise, truth in zip(result.rises, seat_offs, strict=True):
        assert rise.seat_off_detected
        # The onset rule (5 % of the peak extension speed) lags the model's seat-off by the
        # same 0.077 s on one rise alone; within the file it falls within a sample of that.
        assert rise.seat_off_s - (truth + lag) == pytest.approx(0.0, abs=0.01)
        assert rise.motion.start_s < rise.seat_off_s < rise.standing_s <= rise.motion.end_s
    starts = [rise.motion.start_s for rise in result.rises]
    ends = [rise.motion.end_s for rise in result.rises]
    assert starts[0] == result.part_s[0]
    assert ends[-1] == result.part_s[1]
    assert all(end < start for end, start in zip(ends, starts[1:], strict=False))  # sit-downs left out


def test_each_rise_peaks_as_the_modelled_rise(
    five: tuple[RecordedEstimate, list[float], float], modelled: Estimate
) -> None:
    result, _, _ = five
    for rise in result.rises:
        for j, name in enumerate(JOINTS):
            assert rise.summary.peak_nm[0][j] == pytest.approx(
                modelled.joints[name].peak_nm, rel=PEAK_TOLERANCE
            )
    for j, name in enumerate(JOINTS):
        largest = max(rise.summary.peak_nm[0][j] for rise in result.rises)
        assert result.joints[name].peak_nm == largest
        assert result.ratings[name].rated_peak_torque_nm > 0
    assert "5 rises found" in result.warnings[0]


def test_noisy_five_rises_at_200_hz_are_all_found(modelled: Estimate) -> None:
    recording, seat_offs = five_rises(modelled, rate_hz=200.0, noise_deg=0.1)
    spans = find_rises(smooth(recording))
    assert len(spans) == 5
    for span, seat_off in zip(spans, seat_offs, strict=True):
        assert span.start_s < seat_off < span.end_s


def test_a_file_of_one_rise_is_a_list_of_one_analysed_as_before(modelled: Estimate) -> None:
    recording, _ = five_rises(modelled, rises=1)
    result = estimate_recorded(PATIENT, recording)
    assert len(result.rises) == 1
    assert result.rises[0] is result.recorded
    assert (result.recorded.motion.start_s, result.recorded.motion.end_s) == result.part_s


def test_a_given_seat_off_applies_to_its_rise_only(
    five: tuple[RecordedEstimate, list[float], float], modelled: Estimate
) -> None:
    detected, seat_offs, _ = five
    recording, _ = five_rises(modelled)
    given = estimate_recorded(PATIENT, recording, seat_off_time_s=seat_offs[1])
    assert given.rises[1].seat_off_s == seat_offs[1]
    assert not given.rises[1].seat_off_detected
    for k in (0, 2, 3, 4):
        assert given.rises[k].seat_off_s == detected.rises[k].seat_off_s
        assert given.rises[k].seat_off_detected
    in_a_sit_down = detected.rises[0].motion.end_s + 0.5
    with pytest.raises(InputError) as refused:
        estimate_recorded(PATIENT, recording, seat_off_time_s=in_a_sit_down)
    assert refused.value.field == "seat_off_time_s"
    assert "none of the 5 rises" in refused.value.message


def test_a_file_starting_standing_leaves_its_first_sit_down_out(modelled: Estimate) -> None:
    recording, _ = five_rises(modelled, rises=2)
    second = recording.time_s >= 2.6  # standing after the first rise, before its sit-down
    cut = Recording(recording.time_s[second], recording.angles[second], recording.lines[second])
    spans = find_rises(smooth(cut))
    assert len(spans) == 1
    assert spans[0].start_s > 4.0  # after the sit-down, 3.0-5.0 s, its knee flexing until 4.3 s
    assert spans[0].end_s == cut.time_s[-1]


def test_api_lists_the_rises_and_the_page_marks_the_largest(modelled: Estimate) -> None:
    recording, _ = five_rises(modelled)
    body = {"patient": {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}}
    r = client.post(
        "/api/v1/estimate/recorded",
        data={"request": json.dumps(body)},
        files={"file": ("five.csv", _csv(recording), "text/csv")},
    )
    assert r.status_code == 200
    answer = r.json()
    rises = answer["recording"]["rises"]
    assert len(rises) == 5
    assert set(rises[0]) == {
        "start_time_s",
        "seat_off_time_s",
        "standing_time_s",
        "end_time_s",
        "peak_moment_nm",
    }
    for name in JOINTS:
        assert answer["joints"][name]["peak_moment_nm"] == max(rise["peak_moment_nm"][name] for rise in rises)
    assert answer["recording"]["start_time_s"] == rises[0]["start_time_s"] == 0.0
    page = client.post(
        "/recorded?mass=75&height=175&sex=male",
        data={"cutoff": "4"},
        files={"file": ("five.csv", _csv(recording), "text/csv")},
    )
    assert page.status_code == 200
    assert 'id="rises-title"' in page.text
    assert page.text.count("<tr data-rise=") == 5
    assert page.text.count('class="largest">largest<') == 3  # one per joint
    refused = client.post(
        "/api/v1/estimate/recorded",
        data={"request": json.dumps(body), "seat_off_time_s": "3.6"},
        files={"file": ("five.csv", _csv(recording), "text/csv")},
    )
    assert refused.status_code == 422
    assert refused.json()["errors"][0]["field"] == "seat_off_time_s"
