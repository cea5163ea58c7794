"""Uploads, query strings, lax validation and the CLI refuse in the same words as the JSON API.

The motor CSV and the recorded rise's form parts, the anthropometry query, every error type
JSON cannot reach, and the command line: each message names its field and what it takes, in
the product's words (:mod:`tests.app.api.test_api_words`).
"""

from __future__ import annotations

import enum
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.contract.problems import ProblemError, validated
from tests.app.api.test_api_words import (
    DEFAULT,
    DUTY,
    MALFORMED,
    PATIENT,
    assert_own_words,
    assert_refuses,
    changed,
    client,
    refusal,
)

CSV_HEADER = "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio\n"
RECORDING = "time_s,ankle_dorsiflexion_deg,knee_flexion_deg,hip_flexion_deg\n0,20,100,40\n"


def _motor_csv(request: Any, csv: str) -> dict[str, Any]:
    text = request if isinstance(request, str) else json.dumps(request)
    r = client.post(
        "/api/v1/motor-check/csv", data={"request": text}, files={"file": ("motors.csv", csv, "text/csv")}
    )
    return refusal(r)


MOTOR_CSV = {"request": DEFAULT, "duty_cycle": DUTY}
GOOD_ROW = "M1,0.5,1.5,6000,100\n"


@pytest.mark.parametrize(
    ("request_part", "csv", "field", "words"),
    [
        ('{"request": {"patient": ', CSV_HEADER + GOOD_ROW, "request", ["request", "line 1, column 25"]),
        (
            changed(MOTOR_CSV, duty_cycle={"rises_per_hour": 6, "x": 1}),
            CSV_HEADER + GOOD_ROW,
            "request.duty_cycle.x",
            ["x", "not a field of duty_cycle", "rises_per_hour"],
        ),
        (
            changed(MOTOR_CSV, duty_cycle={"rises_per_hour": 6000}),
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
            {"request": json.dumps(changed(DEFAULT, rating={"assist_fraction": 90}))},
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
    problem = refusal(client.post("/api/v1/estimate/recorded", data=data, files=upload))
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
    problem = refusal(client.get("/api/v1/anthropometry", params=params))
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
            json.dumps(changed(DEFAULT, rating={"assist_fraction": 75})),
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
