"""The motor-check form the page tests send: one EC45-like motor with a gearbox, 20 rises an hour."""

from __future__ import annotations

from typing import Final

MOTOR_FORM: Final = {
    "rises": "20",
    "stand": "30",
    "m_name": "EC45",
    "m_cont": "0.3",
    "m_peak": "2.5",
    "m_speed": "6000",
    "m_ratio": "100",
}
