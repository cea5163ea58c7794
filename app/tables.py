"""The result page's three number tables as HTML rows: ratings, needs and "what if".

Written here rather than in ``_results.html`` for the same reason as :mod:`app.widgets`:
each cell of a template costs an escape call and an attribute look-up, which for these
tables (some 150 cells) took a fifth of a result page's time, while the numbers
themselves need no escaping once formatted. What is not a number (the muscles' name, a
change's key and label) is escaped here. The markup is character for character what the
template wrote (a test compares the tables with the API's numbers through their
``data-field`` cells).
"""

from __future__ import annotations

from collections.abc import Sequence

from markupsafe import Markup, escape

from app.schemas import EstimateResponse

JOINTS = ("ankle", "knee", "hip")


def _td(field: str, text: str, big: bool = False) -> str:
    """Return one number cell on its own line, named by its contract field."""
    return f'\n        <td class="num{" big" if big else ""}" data-field="{field}">{text}</td>'


def _head(name: str) -> str:
    return f'\n      <tr data-joint="{name}">\n        <th scope="row">{name.capitalize()}</th>'


def ratings_rows(response: EstimateResponse, geared: bool) -> Markup:
    """Return the rows of the ratings table: per actuator, rated torques and, if geared, motor values."""
    rows = []
    for name in JOINTS:
        j = getattr(response.joints, name)
        motor = (
            _td("motor_peak_torque_nm", f"{j.motor_peak_torque_nm:.3f} N·m")
            + _td("motor_rms_torque_nm", f"{j.motor_rms_torque_nm:.3f} N·m")
            + _td("motor_peak_speed_rpm", f"{j.motor_peak_speed_rpm:.0f} rpm")
            if geared
            else ""
        )
        rows.append(
            _head(name)
            + _td("rated_peak_torque_nm", f"{j.rated_peak_torque_nm:.1f} N·m", big=True)
            + _td("rated_rms_torque_nm", f"{j.rated_rms_torque_nm:.1f} N·m")
            + f"{motor}\n      </tr>"
        )
    return Markup("".join(rows))  # nosec B704: numbers and the joints' own names only


def needs_rows(response: EstimateResponse, body_mass_kg: float) -> Markup:
    """Return the rows of the needs table: per joint, peak moments, timing, RMS, speed and power."""
    seat_off = response.model.phase1_duration_s
    rows = []
    for name in JOINTS:
        j = getattr(response.joints, name)
        when = "seated lean" if j.peak_time_s < seat_off else "rising"
        rows.append(
            _head(name)
            + _td("peak_moment_nm", f"{j.peak_moment_nm:.1f} N·m")
            + _td("peak_moment_per_leg_nm", f"{j.peak_moment_per_leg_nm:.1f} N·m")
            + f'\n        <td class="num">{j.peak_moment_per_leg_nm / body_mass_kg:.2f} N·m/kg</td>'
            + f"\n        <td>{escape(j.peak_moment_direction)}</td>"
            + f'\n        <td class="num">{j.peak_time_s:.2f} s ({when})</td>'
            + _td("rms_moment_nm", f"{j.rms_moment_nm:.1f} N·m")
            + _td("peak_speed_deg_s", f"{j.peak_speed_deg_s:.0f} °/s")
            + _td("peak_power_w", f"{j.peak_power_w:.0f} W")
            + "\n      </tr>"
        )
    return Markup("".join(rows))  # nosec B704: numbers, the joints' names and an escaped word


def what_if_rows(changes: Sequence[tuple[str, str, Sequence[tuple[str, float]]]]) -> Markup:
    """Return the rows of the "what if" table: per change (key, label), each joint's change. [N*m]"""
    rows = []
    for key, label, cells in changes:
        k = escape(key)
        rows.append(f'\n        <tr><th scope="row">{escape(label)}</th>')
        rows.extend(
            f'\n          <td class="num" data-joint="{joint}" data-change="{k}">{change:+.1f} N·m</td>'
            for joint, change in cells
        )
        rows.append("</tr>")
    return Markup("".join(rows))  # nosec B704: numbers and escaped words only
