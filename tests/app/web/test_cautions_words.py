"""Every caution the domain gives an estimate, read back and translated (app/web/cautions.py)."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any, cast

from app.i18n import speaking
from app.web.cautions import translated
from estimator.body.anthropometry import ANTHROPOMETRIC_TABLES
from estimator.estimate import cautions
from estimator.estimate.compute import estimate
from estimator.estimate.inputs import EstimateInput, SegmentValues
from estimator.recorded.edges import cut_caution


def _balance(**fields: Any) -> Any:
    base = {"floor_pulls": False, "within_support": False, "heel_m": -0.05, "toe_m": 0.2}
    return cast(Any, SimpleNamespace(**{**base, **fields}))


def _request(**fields: Any) -> Any:
    base = {"height_m": 1.75, "phase1_duration_s": 0.7, "phase2_duration_s": 1.3, "trajectory": "balanced"}
    return cast(Any, SimpleNamespace(**{**base, **fields}))


def _every_caution() -> list[str]:
    """Return one of each caution the domain words, each kind of value in it too."""
    out: list[str] = []
    for table in ANTHROPOMETRIC_TABLES.values():
        for height_m, bmi in ((1.2, 20.0), (1.7, 50.0)):  # a child; a body-mass index past the tables'
            outside = cautions._outside_tables(height_m, bmi, table.population, table.summary)
            assert outside is not None
            out.append(outside)
        out += list(table.caution.values())
    out += estimate(EstimateInput(body_mass_kg=130.0, height_m=1.75, sex="male")).warnings
    out += cautions._closed_form(_request(height_m=2.4), 0.02)
    out += cautions._closed_form(_request(phase2_duration_s=9.0), 0.0)
    out += cautions._balance(_request(), _balance(floor_pulls=True))
    for slowest in (None, 1.9):
        fast = {"fastest_balanced_phase2_duration_s": 0.83, "slowest_balanced_phase2_duration_s": slowest}
        out += cautions._balance(_request(), _balance(cop_min_m=-0.08, cop_max_m=0.1, **fast))
        out += cautions._balance(_request(), _balance(cop_min_m=0.0, cop_max_m=0.25, **fast))
    for trajectory in ("balanced", "joint_minimum_jerk"):
        none = {"fastest_balanced_phase2_duration_s": None, "slowest_balanced_phase2_duration_s": None}
        out += cautions._balance(
            _request(trajectory=trajectory), _balance(cop_min_m=-0.1, cop_max_m=0, **none)
        )
    heavy_shank = {"shank": SegmentValues(mass_kg=3.75)}  # the links fit the 75 kg, the feet no longer
    out += estimate(
        EstimateInput(body_mass_kg=75.0, height_m=1.75, sex="male", segments=heavy_shank)
    ).warnings
    out += estimate(
        EstimateInput(body_mass_kg=75.0, height_m=1.75, sex="male", seat_off_hip_flexion_deg=40)
    ).warnings
    motion = cast(Any, SimpleNamespace(recorded_s=(0.0, 3.2)))
    out += [cut_caution(end, {"knee": 0.12}, motion) for end in ("start", "end")]
    return out


def test_every_caution_is_found_in_the_catalogue() -> None:
    found = _every_caution()
    assert len(found) >= 15
    with speaking("ms"):
        left = [text for text in found if translated(text) == text]
    assert left == []


def test_in_english_every_caution_is_as_the_domain_words_it() -> None:
    with speaking("en"):
        for text in _every_caution():
            assert translated(text) == text


def test_a_caution_keeps_its_numbers_and_translates_its_parts() -> None:
    text = cautions._balance(
        _request(),
        _balance(
            cop_min_m=-0.08,
            cop_max_m=0.1,
            fastest_balanced_phase2_duration_s=0.83,
            slowest_balanced_phase2_duration_s=None,
        ),
    )[0]
    with speaking("ms"):
        malay = translated(text)
    assert "3.0 cm" in malay
    assert "0.83 s" in malay
    assert "behind the heel" not in malay
    assert "Keseimbangan" in malay
