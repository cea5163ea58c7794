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

import csv
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from estimator.forces import read_forces
from estimator.inputs import EstimateInput, SegmentValues, resolve_body
from estimator.recorded import RecordedEstimate, estimate_recorded
from estimator.recording import read_mot

DATA = Path(__file__).parent / "data" / "uhlrich2023_subject2_squat"
PATIENT = EstimateInput(78.2, 1.96, "male")  # _subject.json
JOINTS = ("ankle", "knee", "hip")
#: Joint-to-joint lengths of the scaled model (final.osim, walker_knee_l and ankle_l): the knee
#: joint's tibia offset (-0.01022, -0.00448) to the ankle joint's (-0.01263, -0.50695) in the
#: tibia, and the femur's origin (the hip joint) to the knee's femur offset (-0.00541, -0.48746) [m].
MEASURED_LENGTH_M = {"shank": 0.50247, "thigh": 0.48749}


def model_ankle_centre() -> tuple[float, float]:
    """Return the model's ankle joint centre in the lab, forward and up, both sides averaged. [m]"""
    with (DATA / "tibia_markers.csv").open() as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    centres = []
    for side in ("r", "l"):
        own = [r for r in rows if r["side"] == side]
        joint = np.array([float(own[0][f"tibia_{a}_m"]) for a in "xyz"])
        tibia = np.array([[float(r[f"tibia_{a}_m"]) for a in "xyz"] for r in own[1:]])
        lab = np.array([[float(r[f"lab_{a}_m"]) for a in "xyz"] for r in own[1:]])
        # Kabsch: the rotation that best carries the tibia's markers onto the lab's.
        u, _, vt = np.linalg.svd((tibia - tibia.mean(0)).T @ (lab - lab.mean(0)))
        turn = vt.T @ np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))]) @ u.T
        fitted = (tibia - tibia.mean(0)) @ turn.T + lab.mean(0)
        assert np.sqrt(np.mean(np.sum((fitted - lab) ** 2, axis=1))) < 0.01  # a rigid fit within 1 cm
        centres.append((joint - tibia.mean(0)) @ turn.T + lab.mean(0))
    x, y, _ = np.mean(centres, axis=0)
    return float(x), float(y)


ANKLE_X_M, ANKLE_Z_M = model_ankle_centre()


def _lab() -> tuple[np.ndarray, np.ndarray]:
    lab = np.loadtxt(DATA / "squats1_id.sto", skiprows=7)
    # columns: time, hip r, knee r, ankle r, hip l, knee l, ankle l [N*m]
    moments = -np.column_stack([lab[:, 3] + lab[:, 6], lab[:, 2] + lab[:, 5], lab[:, 1] + lab[:, 4]])
    return lab[:, 0], moments


def measured_lengths() -> EstimateInput:
    """Return the patient with the scaled model's shank and thigh, centres of mass scaled alike."""
    body = resolve_body(PATIENT)
    segments = {
        name: SegmentValues(
            length_m=length, com_m=body.segment(name).com_m * length / body.segment(name).length_m
        )
        for name, length in MEASURED_LENGTH_M.items()
    }
    return replace(PATIENT, segments=segments)


def _ours(plates: bool, patient: EstimateInput = PATIENT) -> RecordedEstimate:
    motion = read_mot((DATA / "squats1_ik.mot").read_text(), "male")
    forces = read_forces((DATA / "squats1_grf.mot").read_text(), ANKLE_X_M, ANKLE_Z_M) if plates else None
    return estimate_recorded(patient, motion, chair=False, forces=forces)


Comparison = tuple[tuple[bool, bool], dict[str, float], dict[str, float]]


def compare(result: RecordedEstimate) -> tuple[dict[str, float], dict[str, float]]:
    """Return per joint the peak's relative error and the shape correlation against the lab."""
    t, lab = _lab()
    phase = result.phases[1]
    errors, shapes = {}, {}
    for j, name in enumerate(JOINTS):
        ours = np.interp(t, phase.time_s, phase.moment[:, j])
        errors[name] = result.joints[name].peak_nm / np.max(np.abs(lab[:, j])) - 1.0
        shapes[name] = float(np.corrcoef(ours, lab[:, j])[0, 1])
    return errors, shapes


@pytest.fixture(
    scope="module",
    params=[(True, False), (False, False), (True, True), (False, True)],
    ids=["plates", "kinematics", "plates-measured-lengths", "kinematics-measured-lengths"],
)
def comparison(request: pytest.FixtureRequest) -> Comparison:
    plates, measured = request.param
    errors, shapes = compare(_ours(plates, measured_lengths() if measured else PATIENT))
    return request.param, errors, shapes


#: Where the tolerance is not met (measured on this excerpt: kinematics only, the knee -35.6 %
#: on table lengths; -28.8 % on measured ones). Strict: meeting it fails, to be moved here.
MISSED = {(False, False, "knee")}


@pytest.mark.parametrize("joint", JOINTS)
def test_peaks_against_the_lab(comparison: Comparison, joint: str) -> None:
    (plates, measured), errors, shapes = comparison
    if not plates and joint == "ankle":
        pytest.skip("kinematics only: the ankle is labelled unreliable, not compared")
    tolerance = 0.30 if (joint == "hip" and not measured) or not plates else 0.15
    met = abs(errors[joint]) <= tolerance and (not plates or shapes[joint] >= 0.9)
    if (plates, measured, joint) in MISSED:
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
