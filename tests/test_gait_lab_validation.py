"""A lab's squat against the lab's own inverse dynamics (OpenCap lab data, subject 2).

Data: tests/data/uhlrich2023_subject2_squat (README there: source, licence, cut). The lab's
moments are OpenSim's Inverse Dynamics with the plates on the Rajagopal model; both legs
added, signs turned to ours (OpenSim's flexion and dorsiflexion moments are positive). The
ankle joint centre is the lateral malleolus markers' mean at the start of the trial
(MarkerData/squats1.trc: r_ankle x -0.2929, y 0.1059; L_ankle x -0.3054, y 0.1178 [m]).
Tolerances are the issue's (20): with plates, ankle and knee peaks within 15 %, hip within
30 %, shape correlation at least 0.9; kinematics only, knee and hip within 30 %. Where a
tolerance is not met the test is an expected failure carrying the measured figure.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from estimator.forces import read_forces
from estimator.inputs import EstimateInput
from estimator.recorded import RecordedEstimate, estimate_recorded
from estimator.recording import read_mot

DATA = Path(__file__).parent / "data" / "uhlrich2023_subject2_squat"
PATIENT = EstimateInput(78.2, 1.96, "male")  # _subject.json
ANKLE_X_M, ANKLE_Z_M = (-0.2929 - 0.3054) / 2, (0.1059 + 0.1178) / 2
JOINTS = ("ankle", "knee", "hip")


def _lab() -> tuple[np.ndarray, np.ndarray]:
    lab = np.loadtxt(DATA / "squats1_id.sto", skiprows=7)
    # columns: time, hip r, knee r, ankle r, hip l, knee l, ankle l [N*m]
    moments = -np.column_stack([lab[:, 3] + lab[:, 6], lab[:, 2] + lab[:, 5], lab[:, 1] + lab[:, 4]])
    return lab[:, 0], moments


def _ours(plates: bool) -> RecordedEstimate:
    motion = read_mot((DATA / "squats1_ik.mot").read_text(), "male")
    forces = read_forces((DATA / "squats1_grf.mot").read_text(), ANKLE_X_M, ANKLE_Z_M) if plates else None
    return estimate_recorded(PATIENT, motion, chair=False, forces=forces)


Comparison = tuple[bool, dict[str, float], dict[str, float]]


@pytest.fixture(scope="module", params=[True, False], ids=["plates", "kinematics"])
def comparison(request: pytest.FixtureRequest) -> Comparison:
    t, lab = _lab()
    result = _ours(request.param)
    phase = result.phases[1]
    errors, shapes = {}, {}
    for j, name in enumerate(JOINTS):
        ours = np.interp(t, phase.time_s, phase.moment[:, j])
        errors[name] = result.joints[name].peak_nm / np.max(np.abs(lab[:, j])) - 1.0
        shapes[name] = float(np.corrcoef(ours, lab[:, j])[0, 1])
    return request.param, errors, shapes


#: Where the tolerance is not met (measured on this excerpt: with plates ankle +30.1 %,
#: knee -19.4 %; kinematics only knee -35.6 %). Strict: meeting it fails, to be moved here.
MISSED = {(True, "ankle"), (True, "knee"), (False, "knee")}


@pytest.mark.parametrize("joint", JOINTS)
def test_peaks_against_the_lab(comparison: Comparison, joint: str) -> None:
    plates, errors, shapes = comparison
    if not plates and joint == "ankle":
        pytest.skip("kinematics only: the ankle is labelled unreliable, not compared")
    tolerance = 0.30 if joint == "hip" or not plates else 0.15
    met = abs(errors[joint]) <= tolerance and (not plates or shapes[joint] >= 0.9)
    if (plates, joint) in MISSED:
        assert not met, "now within issue 20's tolerance: take it out of MISSED"
        pytest.xfail(f"measured {errors[joint]:+.1%}, shape r {shapes[joint]:.3f}; tolerance {tolerance:.0%}")
    assert abs(errors[joint]) <= tolerance
    if plates:
        assert shapes[joint] >= 0.9


def test_plates_report_the_kinematics_beside_and_the_residual() -> None:
    result = _ours(True)
    figures = result.recorded.plates
    assert figures is not None
    alone = _ours(False)
    for j, name in enumerate(JOINTS):
        assert figures.top_down_peak_nm[j] == pytest.approx(alone.joints[name].phase2_peak_nm, rel=1e-9)
    assert figures.residual_force_peak_n > 0.0
    assert not any("No force plates" in w for w in result.warnings)
    assert any("No force plates" in w for w in alone.warnings)
