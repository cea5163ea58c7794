"""The two phase-2 trajectories: the joint-space rise reproduces the earlier answers to the bit."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from app.contract.estimate import EstimateRequest
from app.service.estimate import export_text, run
from estimator import __version__

#: API answers and .mot exports of the joint-space rise, written at commit e2a6c87 (before the
#: balanced rise) by tests/data/make_joint_minimum_jerk_answers.py.
ANSWERS = json.loads(
    (Path(__file__).resolve().parents[2] / "data" / "joint_minimum_jerk_answers.json").read_text()
)


#: The standing posture every archived answer ended in: upright, the default before issue 26
#: (the default now leans the body forward at the ankle, docs/design/standing.md).
UPRIGHT = {"ankle_dorsiflexion_deg": 0.0, "knee_flexion_deg": 0.0, "hip_flexion_deg": 0.0}


def _joint_space(body: dict[str, Any]) -> EstimateRequest:
    motion = {**body.get("motion", {}), "trajectory": "joint_minimum_jerk"}
    given = {k: v for k, v in motion.get("standing", {}).items() if v is not None}
    motion["standing"] = {**UPRIGHT, **given}
    return EstimateRequest.model_validate({**body, "motion": motion})


#: The simpler models of a modelled rise are computed from the patient's own samples since
#: issue 17 (before: from the unit rise's lines scaled, a second path kept equal to 1e-9),
#: which orders the arithmetic differently: equal to 1e-12 there, bit for bit elsewhere. The
#: single pendulum's theta'' is a second difference over 1e-3 s steps of angles rounded to
#: 1e-16, so it carries some 1e-10 of rounding itself: 1e-9 for it.
REORDERED = "response.simpler_models."


def _same(earlier: Any, now: Any, where: str) -> None:
    """Every value the earlier answer had, now bit for bit equal (fields added since are free)."""
    if where.startswith(REORDERED) and isinstance(earlier, float):
        rounding = 1e-9 if where.startswith(REORDERED + "sip_") else 1e-12
        assert now == pytest.approx(earlier, rel=rounding), where
        return
    if isinstance(earlier, dict):
        assert isinstance(now, dict), where
        for key, value in earlier.items():
            assert key in now, f"{where}.{key} is gone"
            _same(value, now[key], f"{where}.{key}")
    elif isinstance(earlier, list):
        assert isinstance(now, list), where
        assert len(now) == len(earlier), where
        for i, (a, b) in enumerate(zip(earlier, now, strict=True)):
            _same(a, b, f"{where}[{i}]")
    else:
        assert now == earlier, f"{where}: {now!r} != {earlier!r}"


#: The balance warning's advice changed with the balanced rise (it now names the pace that
#: would be balanced); what it reports up to there is as before.
BALANCE_ADVICE = "(armrests, a frame or the device itself)"
#: A patient unlike the tables' population is now told so first (issue 29): the child and the
#: heaviest patient of the earlier answers.
OUTSIDE_TABLES = "Uncertain for this patient"


@pytest.mark.parametrize("answer", ANSWERS["estimates"], ids=lambda a: json.dumps(a["request"])[:90])
def test_joint_minimum_jerk_gives_the_earlier_answers(answer: dict[str, Any]) -> None:
    now = run(_joint_space(answer["request"])).model_dump(mode="json")
    earlier = dict(answer["response"])
    warnings, now_warnings = earlier.pop("warnings"), now.pop("warnings")
    if now_warnings and now_warnings[0].startswith(OUTSIDE_TABLES):  # issue 29: said first, and
        now_warnings = now_warnings[1:]  # in place of the body-mass index caution it goes beyond
        warnings = [w for w in warnings if not w.startswith("Body-mass index")]
    _same(earlier, now, "response")
    assert now["model"]["trajectory"] == "joint_minimum_jerk"
    assert len(now_warnings) == len(warnings)
    for before, after in zip(warnings, now_warnings, strict=True):
        if before.startswith("Balance:"):
            cut = before.index(BALANCE_ADVICE) + len(BALANCE_ADVICE)
            assert after[:cut] == before[:cut]
        else:
            assert after == before


def test_joint_minimum_jerk_gives_the_earlier_motion_files() -> None:
    # Every line as before but the provenance comment, which now names the trajectory (and
    # the product's version, 0.1.0 then).
    for answer in ANSWERS["exports"]:
        now = export_text(_joint_space(answer["request"]), "mot").splitlines()
        earlier = answer["mot"].splitlines()
        comment = [i for i, line in enumerate(earlier) if line.startswith("comment=")]
        assert comment == [5]
        assert now[6:] == earlier[6:]
        assert now[:5] == earlier[:5]
        named = " s, phase 2 trajectory joint_minimum_jerk. No identifying data."
        expected = earlier[5].replace(" s. No identifying data.", named)
        assert now[5] == expected.replace("STS Torque 0.1.0.", f"STS Torque {__version__}.")


def test_the_reference_covers_what_it_claims() -> None:
    # Both tables and sexes, overrides, seat heights, postures, gears, profiles.
    requests = [a["request"] for a in ANSWERS["estimates"]]
    assert len(requests) >= 70
    assert {r["patient"].get("anthropometry") for r in requests} == {"de_leva_1996", "winter_2009", None}
    assert any("segments" in r for r in requests)
    assert any(r.get("motion", {}).get("seat_height_m") for r in requests)
    assert any(r.get("include_profile") for r in requests)
