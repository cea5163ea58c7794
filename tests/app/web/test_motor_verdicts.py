"""Motor verdicts in numbers, and no signed zero on any page (issue 29)."""

from __future__ import annotations

import re

import pytest
from bs4 import BeautifulSoup
from fastapi.testclient import TestClient

from app.contract.estimate import EstimateRequest
from app.contract.sizing import CheckOut, DutyCycleIn, MotorCheckRequest, MotorIn, MotorJoint
from app.main import app
from app.service.sizing import motor_check
from app.web.templating import TEMPLATES
from app.web.verdicts import criterion_verdict, verdict
from tests.app.web.motor_form import MOTOR_FORM

client = TestClient(app)
QUERY = "mass=75&height=175&sex=male"


def _cells(html: str) -> list[str]:
    soup = BeautifulSoup(html, "html.parser")
    return [" ".join(td.get_text().split()) for td in soup.select("#motor-results td")]


def test_a_verdict_says_what_the_motor_gives_and_what_is_needed() -> None:
    cells = _cells(client.post(f"/motors?{QUERY}", data={**MOTOR_FORM, "m_power": "20"}).text)
    assert len(cells) == 3
    assert all("%" not in cell or "torque it gives at speed" in cell for cell in cells), cells
    assert any(re.fullmatch(r"fails: gives 20 W, needs [\d.]+ W", cell) for cell in cells), cells


def test_a_near_miss_is_never_worded_as_enough() -> None:
    # A margin of -0.004 % rounded to "0 % short"; the numbers keep the figures that differ.
    near = CheckOut(need=2.5001, capacity=2.5, margin_percent=-0.004, passes=False)
    assert verdict("peak_torque_nm", near) == "gives 2.5 N·m peak, needs 2.5001 N·m"
    nearer = CheckOut(need=2.500000001, capacity=2.5, margin_percent=-4e-8, passes=False)
    assert verdict("peak_torque_nm", nearer) == "gives 2.5 N·m peak, needs just over 2.5 N·m"
    speed = CheckOut(need=1.004, capacity=1.0, margin_percent=-0.4, passes=False)
    worded = "needs 100.4 % of the torque it gives at speed (torque-speed line)"
    assert verdict("torque_speed", speed) == worded
    checks = {
        "peak_torque_nm": CheckOut(need=122.0, capacity=38.0, margin_percent=-221.0, passes=False),
        "speed_rpm": CheckOut(need=30.0, capacity=60.0, margin_percent=50.0, passes=True),
    }
    assert criterion_verdict(MotorJoint(passes=False, checks=checks)) == "gives 38 N·m peak, needs 122 N·m"


def test_no_page_prints_a_signed_zero() -> None:
    text = '{{ "%.0f"|format(w) }} J, {{ "%.2f"|format(w) }} J, {{ "%.1f"|format(m) }}'
    template = TEMPLATES.env.from_string(text)
    assert template.render(w=-0.2, m=-0.05) == "0 J, -0.20 J, -0.1"
    assert template.render(w=-0.0, m=-0.04) == "0 J, 0.00 J, 0.0"
    assert template.render(w=-12.0, m=10.0) == "-12 J, -12.00 J, 10.0"
    rounded = TEMPLATES.env.from_string("{{ a|round(1) }}°, {{ b|round(1) }}°")
    assert rounded.render(a=-0.04, b=-2.26) == "0.0°, -2.3°"


def test_a_torque_speed_fail_names_the_speed_and_both_torques() -> None:
    # Fast enough at top speed, but too weak on its torque-speed line near it: the verdict
    # names that instant's speed, what the motor gives there and what is needed.
    patient = EstimateRequest.model_validate(
        {"patient": {"body_mass_kg": 75, "height_m": 1.75, "sex": "male"}}
    )
    motor = MotorIn(
        name="m", continuous_torque_nm=0.3, peak_torque_nm=2.5, max_speed_rpm=9000.0, gear_ratio=100.0
    )
    duty = DutyCycleIn(rises_per_hour=20, standing_dwell_s=30)
    need_rpm = motor_check(MotorCheckRequest(request=patient, duty_cycle=duty, motors=[motor])).motors[0]
    limited = motor.model_copy(
        update={"max_speed_rpm": need_rpm.joints["knee"].checks["speed_rpm"].need * 1.05}
    )
    knee = (
        motor_check(MotorCheckRequest(request=patient, duty_cycle=duty, motors=[limited]))
        .motors[0]
        .joints["knee"]
    )
    assert knee.checks["speed_rpm"].passes
    assert not knee.checks["torque_speed"].passes
    point = knee.at_speed
    assert point is not None
    # The share the check reports is the one at the instant named.
    assert point.torque_nm / point.available_torque_nm == pytest.approx(
        knee.checks["torque_speed"].need, rel=1e-9
    )
    assert point.torque_nm > point.available_torque_nm
    worded = criterion_verdict(knee)
    assert re.fullmatch(r"gives [\d.]+ N·m at \d+ rpm, needs [\d.]+ N·m", worded), worded


def test_too_slow_a_motor_is_named_too_slow() -> None:
    # Past its top speed a motor gives no torque: the verdict names the speed, not the share.
    checks = {
        "speed_rpm": CheckOut(need=3500.0, capacity=3000.0, margin_percent=-16.7, passes=False),
        "torque_speed": CheckOut(need=1000.0, capacity=1.0, margin_percent=-99900.0, passes=False),
    }
    assert criterion_verdict(MotorJoint(passes=False, checks=checks)) == "reaches 3000 rpm, needs 3500 rpm"
