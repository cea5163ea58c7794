"""The API's problem messages are the product's own words: each names its field and what it takes.

Many bad requests across every endpoint; every message, title and detail is checked against
the phrases pydantic, FastAPI and the JSON parser would otherwise put in front of a clinic's
integrator. Uploads, queries and the CLI are checked the same way in
:mod:`tests.app.api.test_upload_words`.
"""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient
from httpx2 import Response

from app.main import create_app
from app.settings import Settings

client = TestClient(create_app(Settings(access_log=False)))
PATIENT = {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}
DEFAULT = {"patient": PATIENT}
DUTY = {"rises_per_hour": 6}
MOTOR = {
    "name": "M1",
    "continuous_torque_nm": 0.5,
    "peak_torque_nm": 1.5,
    "max_speed_rpm": 6000,
    "gear_ratio": 100,
}

#: What a library says, never the product: pydantic's messages, FastAPI's, the JSON parsers'.
FORBIDDEN = (
    "Value error",
    "Input should",
    "should be a valid",
    "Field required",
    "List should have",
    "after validation",
    "Extra inputs are not permitted",
    "String should",
    "Dictionary should",
    "unable to parse",
    "JSON decode error",
    "Invalid JSON",
    "EOF while parsing",
    "Assertion failed",
    "instance of",
    "[type=",
    "input_value",
    "[key]",
    "pydantic",
    "validation error for",
    "For further information",
    "There was an error parsing the body",
)


def refusal(r: Response) -> dict[str, Any]:
    """Return the problem document of ``r``, a 422 answer."""
    assert r.status_code == 422, r.text
    assert r.headers["content-type"] == "application/problem+json"
    body: dict[str, Any] = r.json()
    return body


def _words_of(problem: dict[str, Any]) -> list[str]:
    return [problem["title"], problem["detail"], *(e["message"] for e in problem["errors"])]


def assert_own_words(problem: dict[str, Any]) -> None:
    """Assert no message, title or detail of ``problem`` speaks a library's words."""
    spoken = [(phrase, text) for text in _words_of(problem) for phrase in FORBIDDEN if phrase in text]
    assert spoken == []


def assert_refuses(problem: dict[str, Any], field: str, words: list[str]) -> None:
    """Assert ``problem`` refuses ``field`` alone, in our words, its message holding each of ``words``."""
    assert_own_words(problem)
    assert [e["field"] for e in problem["errors"]] == [field]
    message = problem["errors"][0]["message"]
    assert [w for w in words if w not in message] == [], message


def changed(base: dict[str, Any], **changes: Any) -> dict[str, Any]:
    """Return ``base`` with ``changes``."""
    return {**base, **changes}


def _patient(**changes: Any) -> dict[str, Any]:
    return {"patient": {**PATIENT, **changes}}


SWEEP = {"request": DEFAULT, "parameter": "body_mass_kg", "min": 50, "max": 100}
POPULATION = {"body_mass_kg": {"min": 50, "max": 100}, "height_m": {"min": 1.5, "max": 1.9}}
MOTOR_CHECK = {"request": DEFAULT, "duty_cycle": DUTY, "motors": [MOTOR]}
SIMULATE = {"request": DEFAULT}


def _motor(**changes: Any) -> dict[str, Any]:
    """Return the motor check of one motor, MOTOR with ``changes``."""
    return changed(MOTOR_CHECK, motors=[{**MOTOR, **changes}])


def _at(path: str, *cases: tuple[Any, str, list[str]]) -> list[tuple[str, Any, str, list[str]]]:
    """Return ``cases`` sent to ``path``: each a JSON body, the field refused and words its message holds."""
    return [(path, *case) for case in cases]


#: (path, JSON body, the field refused, words its message must hold: the field's name first).
JSON_CASES = [
    *_at(
        "/api/v1/estimate",
        (
            changed(DEFAULT, rating={"assist_fraction": 90}),
            "rating.assist_fraction",
            ["assist_fraction", "fraction", "above 0 and at most 1", "0.9"],
        ),
        (
            changed(DEFAULT, rating={"gear_efficiency": 90}),
            "rating.gear_efficiency",
            ["gear_efficiency", "fraction", "from 0.05 to 1", "0.9"],
        ),
        (changed(DEFAULT, rating={"leg_share": 0}), "rating.leg_share", ["leg_share", "fraction", "above 0"]),
        (
            changed(DEFAULT, rating={"safety_factor": 0.5}),
            "rating.safety_factor",
            ["safety_factor", "from 1 to 10"],
        ),
        (changed(DEFAULT, rating={"gear_ratio": 0}), "rating.gear_ratio", ["gear_ratio", "from 1 to 10000"]),
        (_patient(body_mass_kg=-1), "patient.body_mass_kg", ["body_mass_kg", "from 10 to 350 kg"]),
        (_patient(body_mass_kg=400), "patient.body_mass_kg", ["body_mass_kg", "from 10 to 350 kg"]),
        (_patient(height_m=175), "patient.height_m", ["height_m", "from 0.8 to 2.5 m"]),
        (_patient(height_m="1.75"), "patient.height_m", ["height_m", "a number", "from 0.8 to 2.5 m"]),
        (_patient(sex="m"), "patient.sex", ["sex", "female", "male"]),
        (
            _patient(anthropometry="dempster"),
            "patient.anthropometry",
            ["anthropometry", "de_leva_1996", "winter_2009"],
        ),
        ({"patient": {"body_mass_kg": 75, "height_m": 1.75}}, "patient.sex", ["sex", "required"]),
        ({}, "patient", ["patient", "required"]),
        (changed(DEFAULT, colour="red"), "colour", ["colour", "not a field", "patient", "rating"]),
        (_patient(age=40), "patient.age", ["age", "not a field of patient", "body_mass_kg"]),
        (
            changed(DEFAULT, motion={"seated": {"knee_flexion_deg": 200}}),
            "motion.seated.knee_flexion_deg",
            ["knee_flexion_deg", "from -10 to 160 degrees"],
        ),
        (
            changed(DEFAULT, motion={"seat_off_hip_flexion_deg": 181}),
            "motion.seat_off_hip_flexion_deg",
            ["seat_off_hip_flexion_deg", "from -30 to 180 degrees"],
        ),
        (
            changed(DEFAULT, motion={"seat_height_m": 0.1}),
            "motion.seat_height_m",
            ["seat_height_m", "from 0.2 to 1.2 m"],
        ),
        (
            changed(DEFAULT, motion={"phase2_duration_s": 100}),
            "motion.phase2_duration_s",
            ["phase2_duration_s", "from 0.1 to 60 s"],
        ),
        (
            changed(DEFAULT, motion={"trajectory": "fast"}),
            "motion.trajectory",
            ["trajectory", "balanced", "joint_minimum_jerk"],
        ),
        (changed(DEFAULT, motion=[]), "motion", ["motion", "JSON object"]),
        (
            changed(DEFAULT, segments={"shank": {"mass_kg": 0}}),
            "segments.shank.mass_kg",
            ["mass_kg", "above 0 and at most 300 kg"],
        ),
        (
            changed(DEFAULT, segments={"hat": {"inertia_kg_m2": -1}}),
            "segments.hat.inertia_kg_m2",
            ["inertia_kg_m2", "kg·m²"],
        ),
        (
            changed(DEFAULT, segments={"foot": {"heel_m": 1}}),
            "segments.foot.heel_m",
            ["heel_m", "from -0.5 to 0.5 m"],
        ),
        (changed(DEFAULT, include_profile="yes"), "include_profile", ["include_profile", "true or false"]),
        ([], "(body)", ["body", "JSON object"]),
    ),
    *_at(
        "/api/v1/export/urdf",
        (_patient(height_m=3), "patient.height_m", ["height_m", "from 0.8 to 2.5 m"]),
    ),
    *_at(
        "/api/v1/export/mot",
        (
            changed(DEFAULT, motion={"phase1_duration_s": 0}),
            "motion.phase1_duration_s",
            ["phase1_duration_s", "from 0.1 to 60 s"],
        ),
    ),
    *_at(
        "/api/v1/estimate/batch",
        ({"requests": []}, "requests", ["requests", "empty"]),
        ({"requests": "all"}, "requests", ["requests", "list"]),
        ({}, "requests", ["requests", "required"]),
    ),
    *_at(
        "/api/v1/sweep",
        (changed(SWEEP, points=2.5), "points", ["points", "whole number", "from 2 to 200"]),
        (changed(SWEEP, points=500), "points", ["points", "from 2 to 200"]),
        (changed(SWEEP, parameter="weight"), "parameter", ["parameter", "body_mass_kg", "height_m"]),
        (changed(SWEEP, min=5), "min", ["min", "from 10 to 350 kg"]),
        (changed(SWEEP, min=120), "max", ["max", "min"]),
        (changed(SWEEP, parameter="height_m", min=1.5, max=3), "max", ["max", "from 0.8 to 2.5 m"]),
        (
            changed(SWEEP, request={"patient": {**PATIENT, "sex": 1}}),
            "request.patient.sex",
            ["sex", "female"],
        ),
    ),
    *_at(
        "/api/v1/population",
        (changed(POPULATION, sexes=[]), "sexes", ["sexes", "empty"]),
        (changed(POPULATION, sexes=["other"]), "sexes[0]", ["sexes", "female", "male"]),
        (
            changed(POPULATION, body_mass_kg={"min": 100, "max": 50}),
            "body_mass_kg",
            ["body_mass_kg", "max", "min"],
        ),
        (changed(POPULATION, height_m={"min": 1.5, "max": 3}), "height_m", ["height_m", "from 0.8 to 2.5 m"]),
        (
            changed(POPULATION, coverage={"knee2": 30}),
            "coverage.knee2",
            ["coverage", "ankle", "knee", "hip", "knee2"],
        ),
        (changed(POPULATION, grid={"masses": 1}), "grid.masses", ["masses", "from 2 to 200"]),
        (changed(POPULATION, paces=[]), "paces", ["paces", "empty"]),
        (changed(POPULATION, paces=[{"phase2_duration_s": 0}] * 11), "paces", ["paces", "at most 10"]),
        (
            changed(POPULATION, rating={"assist_fraction": 50}),
            "rating.assist_fraction",
            ["assist_fraction", "fraction", "0.9"],
        ),
    ),
    *_at(
        "/api/v1/motor-check",
        (
            changed(MOTOR_CHECK, duty_cycle={"rises_per_hour": 0}),
            "duty_cycle.rises_per_hour",
            ["rises_per_hour", "from 0.01 to 600 per hour"],
        ),
        (
            changed(MOTOR_CHECK, duty_cycle={"rises_per_hour": 6, "standing_dwell_s": -1}),
            "duty_cycle.standing_dwell_s",
            ["standing_dwell_s", "from 0 to 3600 s"],
        ),
        ({"request": DEFAULT, "motors": [MOTOR]}, "duty_cycle", ["duty_cycle", "required"]),
        (changed(MOTOR_CHECK, motors=[]), "motors", ["motors", "empty"]),
        (_motor(name=""), "motors[0].name", ["name", "empty"]),
        (_motor(name="x" * 81), "motors[0].name", ["name", "at most 80 characters"]),
        (_motor(max_speed_rpm=0), "motors[0].max_speed_rpm", ["max_speed_rpm", "from 1 to 100000 rpm"]),
        (_motor(max_power_w=0), "motors[0].max_power_w", ["max_power_w", "from 0.1 to 100000 W"]),
        (_motor(continuous_torque_nm=2), "motors[0]", ["continuous_torque_nm", "peak_torque_nm"]),
        (_motor(peak_torque_nm=0), "motors[0].peak_torque_nm", ["peak_torque_nm", "from 0.0001 to 5000 N·m"]),
    ),
    *_at(
        "/api/v1/simulate",
        (changed(SIMULATE, sample_rate_hz=50), "sample_rate_hz", ["sample_rate_hz", "from 100 to 10000 Hz"]),
        (changed(SIMULATE, controller={"kind": "pid"}), "controller.kind", ["kind", "computed_torque", "pd"]),
        (
            changed(SIMULATE, controller={"bandwidth_hz": 0}),
            "controller.bandwidth_hz",
            ["bandwidth_hz", "above 0 and at most 100 Hz"],
        ),
        (
            changed(SIMULATE, motors={"knee": {**MOTOR, "gear_ratio": 0}}),
            "motors.knee.gear_ratio",
            ["gear_ratio", "from 1 to 10000"],
        ),
        (
            {"request": _patient(body_mass_kg=5)},
            "request.patient.body_mass_kg",
            ["body_mass_kg", "from 10 to 350 kg"],
        ),
    ),
]


@pytest.mark.parametrize(("path", "body", "field", "words"), JSON_CASES)
def test_a_refused_json_field_is_named_in_our_words(
    path: str, body: Any, field: str, words: list[str]
) -> None:
    problem = refusal(client.post(path, json=body))
    assert_refuses(problem, field, words)
    assert field in problem["detail"]


def test_assist_fraction_in_per_cent_is_told_it_is_a_fraction() -> None:
    problem = refusal(client.post("/api/v1/estimate", json=changed(DEFAULT, rating={"assist_fraction": 90})))
    assert problem["errors"] == [
        {
            "field": "rating.assist_fraction",
            "message": "assist_fraction is a fraction above 0 and at most 1 (90 % is 0.9)",
        }
    ]


MALFORMED = '{\n  "patient": {\n    "body_mass_kg" 75,\n    "height_m": 1.75\n  }\n}'


def test_malformed_json_says_line_and_column() -> None:
    r = client.post("/api/v1/estimate", content=MALFORMED, headers={"Content-Type": "application/json"})
    problem = refusal(r)
    assert_own_words(problem)
    assert problem["errors"] == [
        {
            "field": "(body)",
            "message": "The body is not valid JSON: line 3, column 20: Expecting ':' delimiter",
        }
    ]


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (b"", "The body is empty: send a JSON object"),
        (b'{"patient": ', "The body is not valid JSON: line 1, column 13: Expecting value"),
        (b'{"patient": {}}\n{}', "The body is not valid JSON: line 2, column 1: Extra data"),
        (b"{'patient': 1}", "The body is not valid JSON: line 1, column 2: Expecting property name enclosed"),
        (b'{"patient": {"sex": "m\xffale"}}', "The body is not UTF-8 text"),
        (b'{"patient": ' + b"[" * 100_000 + b"]" * 100_000 + b"}", "The body nests too deep"),
    ],
)
def test_a_body_that_is_not_json_is_described(body: bytes, message: str) -> None:
    r = client.post("/api/v1/estimate", content=body, headers={"Content-Type": "application/json"})
    problem = refusal(r)
    assert_own_words(problem)
    assert [e["field"] for e in problem["errors"]] == ["(body)"]
    assert problem["errors"][0]["message"].startswith(message)


def test_a_refused_batch_item_speaks_our_words() -> None:
    requests = [
        DEFAULT,
        _patient(height_m=9),
        "not an object",
        changed(DEFAULT, rating={"assist_fraction": 90}),
    ]
    r = client.post("/api/v1/estimate/batch", json={"requests": requests})
    assert r.status_code == 200
    items = r.json()["results"]
    assert [item["ok"] for item in items] == [True, False, False, False]
    problems = [item["problem"] for item in items[1:]]
    for problem in problems:
        assert_own_words(problem)
    assert [(p["errors"][0]["field"], p["errors"][0]["message"]) for p in problems] == [
        ("patient.height_m", "height_m must be from 0.8 to 2.5 m"),
        ("(body)", "The request must be a JSON object {...}"),
        ("rating.assist_fraction", "assist_fraction is a fraction above 0 and at most 1 (90 % is 0.9)"),
    ]
