"""The API's problem messages are the product's own words: each names its field and what it takes.

Many bad requests across every endpoint; every message, title and detail is checked against
the phrases pydantic, FastAPI and the JSON parser would otherwise put in front of a clinic's
integrator.
"""

from __future__ import annotations

import enum
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from httpx2 import Response
from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.contract.problems import ProblemError, validated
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
CSV_HEADER = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio\n"
RECORDING = "time_s,ankle_dorsiflexion_deg,knee_flexion_deg,hip_flexion_deg\n0,20,100,40\n"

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


def _problem(r: Response) -> dict[str, Any]:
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


def _with(base: dict[str, Any], **changes: Any) -> dict[str, Any]:
    return {**base, **changes}


def _patient(**changes: Any) -> dict[str, Any]:
    return {"patient": {**PATIENT, **changes}}


SWEEP = {"request": DEFAULT, "parameter": "body_mass_kg", "min": 50, "max": 100}
POPULATION = {"body_mass_kg": {"min": 50, "max": 100}, "height_m": {"min": 1.5, "max": 1.9}}
MOTOR_CHECK = {"request": DEFAULT, "duty_cycle": DUTY, "motors": [MOTOR]}
SIMULATE = {"request": DEFAULT}


def _motor(**changes: Any) -> dict[str, Any]:
    """Return the motor check of one motor, MOTOR with ``changes``."""
    return _with(MOTOR_CHECK, motors=[{**MOTOR, **changes}])


def _at(path: str, *cases: tuple[Any, str, list[str]]) -> list[tuple[str, Any, str, list[str]]]:
    """Return ``cases`` sent to ``path``: each a JSON body, the field refused and words its message holds."""
    return [(path, *case) for case in cases]


#: (path, JSON body, the field refused, words its message must hold: the field's name first).
JSON_CASES = [
    *_at(
        "/api/v1/estimate",
        (
            _with(DEFAULT, rating={"assist_fraction": 90}),
            "rating.assist_fraction",
            ["assist_fraction", "fraction", "above 0 and at most 1", "0.9"],
        ),
        (
            _with(DEFAULT, rating={"gear_efficiency": 90}),
            "rating.gear_efficiency",
            ["gear_efficiency", "fraction", "from 0.05 to 1", "0.9"],
        ),
        (_with(DEFAULT, rating={"leg_share": 0}), "rating.leg_share", ["leg_share", "fraction", "above 0"]),
        (
            _with(DEFAULT, rating={"safety_factor": 0.5}),
            "rating.safety_factor",
            ["safety_factor", "from 1 to 10"],
        ),
        (_with(DEFAULT, rating={"gear_ratio": 0}), "rating.gear_ratio", ["gear_ratio", "from 1 to 10000"]),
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
        (_with(DEFAULT, colour="red"), "colour", ["colour", "not a field", "patient", "rating"]),
        (_patient(age=40), "patient.age", ["age", "not a field of patient", "body_mass_kg"]),
        (
            _with(DEFAULT, motion={"seated": {"knee_flexion_deg": 200}}),
            "motion.seated.knee_flexion_deg",
            ["knee_flexion_deg", "from -10 to 160 degrees"],
        ),
        (
            _with(DEFAULT, motion={"seat_off_hip_flexion_deg": 181}),
            "motion.seat_off_hip_flexion_deg",
            ["seat_off_hip_flexion_deg", "from -30 to 180 degrees"],
        ),
        (
            _with(DEFAULT, motion={"seat_height_m": 0.1}),
            "motion.seat_height_m",
            ["seat_height_m", "from 0.2 to 1.2 m"],
        ),
        (
            _with(DEFAULT, motion={"phase2_duration_s": 100}),
            "motion.phase2_duration_s",
            ["phase2_duration_s", "from 0.1 to 60 s"],
        ),
        (
            _with(DEFAULT, motion={"trajectory": "fast"}),
            "motion.trajectory",
            ["trajectory", "balanced", "joint_minimum_jerk"],
        ),
        (_with(DEFAULT, motion=[]), "motion", ["motion", "JSON object"]),
        (
            _with(DEFAULT, segments={"shank": {"mass_kg": 0}}),
            "segments.shank.mass_kg",
            ["mass_kg", "above 0 and at most 300 kg"],
        ),
        (
            _with(DEFAULT, segments={"hat": {"inertia_kg_m2": -1}}),
            "segments.hat.inertia_kg_m2",
            ["inertia_kg_m2", "kg·m²"],
        ),
        (
            _with(DEFAULT, segments={"foot": {"heel_m": 1}}),
            "segments.foot.heel_m",
            ["heel_m", "from -0.5 to 0.5 m"],
        ),
        (_with(DEFAULT, include_profile="yes"), "include_profile", ["include_profile", "true or false"]),
        ([], "(body)", ["body", "JSON object"]),
    ),
    *_at(
        "/api/v1/export/urdf",
        (_patient(height_m=3), "patient.height_m", ["height_m", "from 0.8 to 2.5 m"]),
    ),
    *_at(
        "/api/v1/export/mot",
        (
            _with(DEFAULT, motion={"phase1_duration_s": 0}),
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
        (_with(SWEEP, points=2.5), "points", ["points", "whole number", "from 2 to 200"]),
        (_with(SWEEP, points=500), "points", ["points", "from 2 to 200"]),
        (_with(SWEEP, parameter="weight"), "parameter", ["parameter", "body_mass_kg", "height_m"]),
        (_with(SWEEP, min=5), "min", ["min", "from 10 to 350 kg"]),
        (_with(SWEEP, min=120), "max", ["max", "min"]),
        (_with(SWEEP, parameter="height_m", min=1.5, max=3), "max", ["max", "from 0.8 to 2.5 m"]),
        (_with(SWEEP, request={"patient": {**PATIENT, "sex": 1}}), "request.patient.sex", ["sex", "female"]),
    ),
    *_at(
        "/api/v1/population",
        (_with(POPULATION, sexes=[]), "sexes", ["sexes", "empty"]),
        (_with(POPULATION, sexes=["other"]), "sexes[0]", ["sexes", "female", "male"]),
        (
            _with(POPULATION, body_mass_kg={"min": 100, "max": 50}),
            "body_mass_kg",
            ["body_mass_kg", "max", "min"],
        ),
        (_with(POPULATION, height_m={"min": 1.5, "max": 3}), "height_m", ["height_m", "from 0.8 to 2.5 m"]),
        (
            _with(POPULATION, coverage={"knee2": 30}),
            "coverage.knee2",
            ["coverage", "ankle", "knee", "hip", "knee2"],
        ),
        (_with(POPULATION, grid={"masses": 1}), "grid.masses", ["masses", "from 2 to 200"]),
        (_with(POPULATION, paces=[]), "paces", ["paces", "empty"]),
        (_with(POPULATION, paces=[{"phase2_duration_s": 0}] * 11), "paces", ["paces", "at most 10"]),
        (
            _with(POPULATION, rating={"assist_fraction": 50}),
            "rating.assist_fraction",
            ["assist_fraction", "fraction", "0.9"],
        ),
    ),
    *_at(
        "/api/v1/motor-check",
        (
            _with(MOTOR_CHECK, duty_cycle={"rises_per_hour": 0}),
            "duty_cycle.rises_per_hour",
            ["rises_per_hour", "from 0.01 to 600 per hour"],
        ),
        (
            _with(MOTOR_CHECK, duty_cycle={"rises_per_hour": 6, "standing_dwell_s": -1}),
            "duty_cycle.standing_dwell_s",
            ["standing_dwell_s", "from 0 to 3600 s"],
        ),
        ({"request": DEFAULT, "motors": [MOTOR]}, "duty_cycle", ["duty_cycle", "required"]),
        (_with(MOTOR_CHECK, motors=[]), "motors", ["motors", "empty"]),
        (_motor(name=""), "motors[0].name", ["name", "empty"]),
        (_motor(name="x" * 81), "motors[0].name", ["name", "at most 80 characters"]),
        (_motor(max_speed_rpm=0), "motors[0].max_speed_rpm", ["max_speed_rpm", "from 1 to 100000 rpm"]),
        (_motor(max_power_w=0), "motors[0].max_power_w", ["max_power_w", "from 0.1 to 100000 W"]),
        (_motor(continuous_torque_nm=2), "motors[0]", ["continuous_torque_nm", "peak_torque_nm"]),
        (_motor(peak_torque_nm=0), "motors[0].peak_torque_nm", ["peak_torque_nm", "from 0.0001 to 5000 N·m"]),
    ),
    *_at(
        "/api/v1/simulate",
        (_with(SIMULATE, sample_rate_hz=50), "sample_rate_hz", ["sample_rate_hz", "from 100 to 10000 Hz"]),
        (_with(SIMULATE, controller={"kind": "pid"}), "controller.kind", ["kind", "computed_torque", "pd"]),
        (
            _with(SIMULATE, controller={"bandwidth_hz": 0}),
            "controller.bandwidth_hz",
            ["bandwidth_hz", "above 0 and at most 100 Hz"],
        ),
        (
            _with(SIMULATE, motors={"knee": {**MOTOR, "gear_ratio": 0}}),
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
    problem = _problem(client.post(path, json=body))
    assert_refuses(problem, field, words)
    assert field in problem["detail"]


def test_assist_fraction_in_per_cent_is_told_it_is_a_fraction() -> None:
    problem = _problem(client.post("/api/v1/estimate", json=_with(DEFAULT, rating={"assist_fraction": 90})))
    assert problem["errors"] == [
        {
            "field": "rating.assist_fraction",
            "message": "assist_fraction is a fraction above 0 and at most 1 (90 % is 0.9)",
        }
    ]


MALFORMED = '{\n  "patient": {\n    "body_mass_kg" 75,\n    "height_m": 1.75\n  }\n}'


def test_malformed_json_says_line_and_column() -> None:
    r = client.post("/api/v1/estimate", content=MALFORMED, headers={"Content-Type": "application/json"})
    problem = _problem(r)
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
    problem = _problem(r)
    assert_own_words(problem)
    assert [e["field"] for e in problem["errors"]] == ["(body)"]
    assert problem["errors"][0]["message"].startswith(message)


def test_a_refused_batch_item_speaks_our_words() -> None:
    requests = [
        DEFAULT,
        _patient(height_m=9),
        "not an object",
        _with(DEFAULT, rating={"assist_fraction": 90}),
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


def _motor_csv(request: Any, csv: str) -> dict[str, Any]:
    text = request if isinstance(request, str) else json.dumps(request)
    r = client.post(
        "/api/v1/motor-check/csv", data={"request": text}, files={"file": ("motors.csv", csv, "text/csv")}
    )
    return _problem(r)


MOTOR_CSV = {"request": DEFAULT, "duty_cycle": DUTY}
GOOD_ROW = "M1,0.5,1.5,6000,100\n"


@pytest.mark.parametrize(
    ("request_part", "csv", "field", "words"),
    [
        ('{"request": {"patient": ', CSV_HEADER + GOOD_ROW, "request", ["request", "line 1, column 25"]),
        (
            _with(MOTOR_CSV, duty_cycle={"rises_per_hour": 6, "x": 1}),
            CSV_HEADER + GOOD_ROW,
            "request.duty_cycle.x",
            ["x", "not a field of duty_cycle", "rises_per_hour"],
        ),
        (
            _with(MOTOR_CSV, duty_cycle={"rises_per_hour": 6000}),
            CSV_HEADER + GOOD_ROW,
            "request.duty_cycle.rises_per_hour",
            ["rises_per_hour", "from 0.01 to 600 per hour"],
        ),
        ({"duty_cycle": DUTY}, CSV_HEADER + GOOD_ROW, "request.request", ["request", "required"]),
        (
            MOTOR_CSV,
            CSV_HEADER + "M1,0.5,0,6000,100\n",
            "file.line_2.peak_torque_nm",
            ["peak_torque_nm", "from 0.0001 to 5000 N·m"],
        ),
        (
            MOTOR_CSV,
            CSV_HEADER + "M1,0.5,1.5,6000,0.5\n",
            "file.line_2.gear_ratio",
            ["gear_ratio", "from 1 to 10000"],
        ),
        (
            MOTOR_CSV,
            CSV_HEADER + "M1,2,1.5,6000,100\n",
            "file.line_2",
            ["continuous_torque_nm", "peak_torque_nm"],
        ),
    ],
)
def test_a_refused_motor_list_is_named_in_our_words(
    request_part: Any, csv: str, field: str, words: list[str]
) -> None:
    problem = _motor_csv(request_part, csv)
    assert_refuses(problem, field, words)


def test_the_json_part_of_an_upload_says_line_and_column() -> None:
    problem = _motor_csv(MALFORMED, CSV_HEADER + GOOD_ROW)
    assert problem["errors"] == [
        {
            "field": "request",
            "message": "request is not valid JSON: line 3, column 20: Expecting ':' delimiter",
        }
    ]


@pytest.mark.parametrize(
    ("data", "files", "field", "words"),
    [
        (
            {"request": json.dumps(_with(DEFAULT, rating={"assist_fraction": 90}))},
            True,
            "request.rating.assist_fraction",
            ["assist_fraction", "fraction", "0.9"],
        ),
        ({"request": "{"}, True, "request", ["request", "not valid JSON", "line 1, column 2"]),
        (
            {"request": json.dumps(DEFAULT), "cutoff_hz": "abc"},
            True,
            "cutoff_hz",
            ["cutoff_hz", "a number", "at most 50 Hz"],
        ),
        (
            {"request": json.dumps(DEFAULT), "cutoff_hz": "60"},
            True,
            "cutoff_hz",
            ["cutoff_hz", "at most 50 Hz"],
        ),
        (
            {"request": json.dumps(DEFAULT), "seat_off_time_s": "soon"},
            True,
            "seat_off_time_s",
            ["seat_off_time_s", "a number", "s"],
        ),
        ({"request": json.dumps(DEFAULT)}, False, "file", ["file", "required"]),
        ({"cutoff_hz": "4"}, True, "request", ["request", "required"]),
    ],
)
def test_a_refused_recording_upload_is_named_in_our_words(
    data: dict[str, str], files: bool, field: str, words: list[str]
) -> None:
    upload = (
        {"file": ("rise.csv", RECORDING, "text/csv")} if files else {"other": ("x.txt", "x", "text/plain")}
    )
    problem = _problem(client.post("/api/v1/estimate/recorded", data=data, files=upload))
    assert_refuses(problem, field, words)


@pytest.mark.parametrize(
    ("params", "field", "words"),
    [
        (
            {"body_mass_kg": "heavy", "height_m": 1.8, "sex": "male"},
            "body_mass_kg",
            ["body_mass_kg", "a number", "from 10 to 350 kg"],
        ),
        ({"body_mass_kg": 80, "height_m": 18, "sex": "male"}, "height_m", ["height_m", "from 0.8 to 2.5 m"]),
        ({"body_mass_kg": 80, "height_m": 1.8, "sex": "f"}, "sex", ["sex", "female", "male"]),
        ({"body_mass_kg": 80, "height_m": 1.8}, "sex", ["sex", "required"]),
    ],
)
def test_a_refused_query_is_named_in_our_words(params: dict[str, Any], field: str, words: list[str]) -> None:
    problem = _problem(client.get("/api/v1/anthropometry", params=params))
    assert_refuses(problem, field, words)


class _Colour(enum.Enum):
    RED = "red"
    BLUE = "blue"


class _Probe(BaseModel):
    """Lax fields (as query strings and form parts are read) for the error types JSON cannot reach."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    count: int = Field(default=3, ge=1, le=5, description="How many.")
    flag: bool = Field(default=True, description="Yes or no.")
    colour: _Colour = Field(default=_Colour.RED, description="Paint.")
    dwell_s: float = Field(default=1.0, gt=0.0, lt=10.0, description="Wait [s].")
    tags: list[str] = Field(default_factory=lambda: ["a"], min_length=2, description="Labels.")

    @model_validator(mode="after")
    def _odd(self) -> _Probe:
        if self.count == 4:
            raise ValueError("count must be odd")
        return self


@pytest.mark.parametrize(
    ("value", "field", "message"),
    [
        ({"count": "many"}, "count", "count must be a whole number from 1 to 5"),
        ({"count": 9}, "count", "count must be from 1 to 5"),
        ({"count": 2.5}, "count", "count must be a whole number from 1 to 5"),
        ({"count": 4}, "(body)", "count must be odd"),
        ({"flag": "maybe"}, "flag", "flag must be true or false"),
        ({"colour": "green"}, "colour", "colour must be one of 'red' or 'blue'"),
        ({"dwell_s": "soon"}, "dwell_s", "dwell_s must be a number above 0 and below 10 s"),
        ({"dwell_s": 10}, "dwell_s", "dwell_s must be above 0 and below 10 s"),
        (
            {"dwell_s": "nan"},
            "dwell_s",
            "dwell_s must be a number above 0 and below 10 s (NaN and infinities are refused)",
        ),
        ({"tags": ["a"]}, "tags", "tags needs at least 2"),
        ({"tags": "a"}, "tags", "tags must be a list [...]"),
        (
            {"shade": 1},
            "shade",
            "shade is not a field of this request; check the spelling against its fields: "
            "count, flag, colour, dwell_s, tags",
        ),
        ([], "(body)", "The body must be a JSON object {...}"),
    ],
)
def test_each_error_type_in_our_words(value: Any, field: str, message: str) -> None:
    with pytest.raises(ProblemError) as refused:
        validated(_Probe, value)
    assert_own_words(refused.value.problem.model_dump())
    assert [(e.field, e.message) for e in refused.value.problem.errors] == [(field, message)]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (MALFORMED, "The body is not valid JSON: line 3, column 20: Expecting ':' delimiter"),
        (
            json.dumps({"patient": {**PATIENT, "rating": 1}}),
            "rating is not a field of patient; check the spelling against its fields: "
            "body_mass_kg, height_m, sex, anthropometry",
        ),
        (
            json.dumps(_with(DEFAULT, rating={"assist_fraction": 75})),
            "assist_fraction is a fraction above 0 and at most 1 (90 % is 0.9)",
        ),
    ],
)
def test_the_cli_speaks_the_same_words(text: str, message: str, tmp_path: Path) -> None:
    path = tmp_path / "request.json"
    path.write_text(text)
    script = Path(sys.executable).with_name("sts-torque")
    done = subprocess.run([str(script), "estimate", str(path)], capture_output=True, text=True, check=False)
    assert done.returncode == 2
    problem = json.loads(done.stderr)
    assert_own_words(problem)
    assert [e["message"] for e in problem["errors"]] == [message]
