"""The cautions registry: a patient unlike the tables' population is told so, first."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from app.main import create_app
from app.settings import Settings
from estimator.estimate.compute import estimate
from estimator.estimate.inputs import EstimateInput


def _outside(warnings: list[str]) -> list[str]:
    return [w for w in warnings if w.startswith("Uncertain for this patient")]


@pytest.mark.parametrize(
    ("mass_kg", "height_m", "why"),
    [
        (25.0, 1.20, "shorter than 1.40 m"),  # a child: issue 29
        (38.0, 1.38, "shorter than 1.40 m"),
        (40.0, 1.75, "body-mass index of 13"),
        (150.0, 1.75, "body-mass index of 49"),
    ],
)
def test_a_patient_beyond_the_tables_is_warned_first(mass_kg: float, height_m: float, why: str) -> None:
    warnings = estimate(EstimateInput(mass_kg, height_m, "male")).warnings
    assert _outside(warnings) == warnings[:1]
    assert why in warnings[0]
    assert "young adult athletes" in warnings[0]  # de Leva 1996, the default table


def test_the_winter_table_names_its_own_population() -> None:
    warnings = estimate(EstimateInput(25.0, 1.20, "male", "winter_2009")).warnings
    assert "measured on adults" in _outside(warnings)[0]


@pytest.mark.parametrize(("mass_kg", "height_m"), [(75.0, 1.75), (50.0, 1.40), (130.0, 1.75)])
def test_a_patient_like_the_tables_is_not(mass_kg: float, height_m: float) -> None:
    assert _outside(estimate(EstimateInput(mass_kg, height_m, "female")).warnings) == []


def test_the_api_warns_of_a_child() -> None:
    client = TestClient(create_app(Settings(access_log=False)))
    body = {"patient": {"body_mass_kg": 25.0, "height_m": 1.20, "sex": "female"}}
    answer = client.post("/api/v1/estimate", json=body)
    assert answer.status_code == 200
    assert "a child" in _outside(answer.json()["warnings"])[0]
