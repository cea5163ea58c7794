"""A motor's verdict against a joint in words and numbers: what it gives beside what is needed.

"fails: gives 2.5 N·m peak, needs 3.1 N·m" says what to look for in a catalogue, where a
margin ("24 % short") says only how far off it is, and rounds a near miss to "0 % short".
The two numbers are shown to as many figures as it takes to tell them apart (three to six), so
a fail never reads as if the motor had what is needed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Final

from app.contract.sizing import CheckOut, MotorJoint, SpeedPointOut
from app.i18n import N_, _

#: Each criterion's sentence: what the motor gives, what the joint needs (motor-shaft values).
SENTENCES: Final = {
    "peak_torque_nm": N_("gives {capacity} N·m peak, needs {need} N·m"),
    "cycle_rms_torque_nm": N_("gives {capacity} N·m continuous, needs {need} N·m (RMS over the cycle)"),
    "speed_rpm": N_("reaches {capacity} rpm, needs {need} rpm"),
    "torque_speed": N_("needs {need_percent} of the torque it gives at speed (torque-speed line)"),
    "torque_at_speed": N_("gives {capacity} N·m at {speed} rpm, needs {need} N·m"),
    "power_w": N_("gives {capacity} W, needs {need} W"),
}
#: The fewest and most significant figures a verdict's numbers are shown to.
FIGURES: Final = (3, 6)


def figures(value: float, digits: int) -> str:
    """Return ``value`` to ``digits`` significant figures, as people write it: no exponent, never "-0"."""
    if value == 0.0 or not math.isfinite(value):
        return "0" if value == 0.0 else str(value)
    places = digits - 1 - math.floor(math.log10(abs(value)))
    rounded = round(value, places)
    text = f"{rounded:.{max(places, 0)}f}"
    text = text.rstrip("0").rstrip(".") if "." in text else text
    return "0" if float(text) == 0.0 else text


def _pair(need: float, capacity: float) -> tuple[str, str]:
    """Return ``need`` and ``capacity`` to the fewest figures that tell them apart (module notes)."""
    low, high = FIGURES
    for digits in range(low, high + 1):
        shown = figures(need, digits), figures(capacity, digits)
        if shown[0] != shown[1] or need == capacity:
            return shown
    near = _("just over {value}") if need > capacity else _("just under {value}")
    return near.format(value=shown[0]), shown[1]


def verdict(criterion: str, check: CheckOut, at_speed: SpeedPointOut | None = None) -> str:
    """Return one criterion in words: "gives 2.5 N·m peak, needs 3.1 N·m".

    The torque-speed criterion is worded at ``at_speed``, the instant it is found, when given:
    "gives 0.38 N·m at 5400 rpm, needs 1.22 N·m".
    """
    if criterion == "torque_speed" and at_speed is not None:
        need, capacity = _pair(at_speed.torque_nm, at_speed.available_torque_nm)
        speed = figures(at_speed.speed_rpm, FIGURES[0])
        return _(SENTENCES["torque_at_speed"]).format(need=need, capacity=capacity, speed=speed)
    need, capacity = _pair(check.need, check.capacity)
    percent = _pair(100.0 * check.need, 100.0 * check.capacity)[0]
    return _(SENTENCES[criterion]).format(need=need, capacity=capacity, need_percent=f"{percent} %")


def closest(checks: Mapping[str, CheckOut]) -> str:
    """Return the criterion closest to its limit (the least margin), the one a verdict words.

    Past the top speed the motor gives no torque, so the torque-speed share is capped there:
    when the speed check fails, it is the cause to name.
    """
    speed = checks.get("speed_rpm")
    named = [c for c in checks if not (c == "torque_speed" and speed is not None and not speed.passes)]
    return min(named, key=lambda name: checks[name].margin_percent)


def criterion_verdict(joint: MotorJoint) -> str:
    """Return a motor's verdict at a joint without its pass or fail: "reaches 6000 rpm, needs 4210 rpm"."""
    name = closest(joint.checks)
    return verdict(name, joint.checks[name], joint.at_speed)
