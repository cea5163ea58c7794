"""Motor verdicts in numbers, and no signed zero on any page (issue 29)."""

from __future__ import annotations

import re

from bs4 import BeautifulSoup
from fastapi.testclient import TestClient

from app.contract.sizing import CheckOut, MotorJoint
from app.main import app
from app.web.templating import TEMPLATES
from app.web.verdicts import criterion_verdict, verdict

client = TestClient(app)
QUERY = "mass=75&height=175&sex=male"
MOTOR_FORM = {
    "rises": "20",
    "stand": "30",
    "m_name": "EC45",
    "m_cont": "0.3",
    "m_peak": "2.5",
    "m_speed": "6000",
    "m_ratio": "100",
}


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
