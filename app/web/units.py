"""The form's units: exact factors to SI, and each typed value shown in the other unit.

1 lb = 0.45359237 kg and 1 in = 0.0254 m exactly (the international yard and pound, 1959).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Final

KG_PER_LB: Final = 0.45359237
M_PER_IN: Final = 0.0254


def kilograms(mass: float, unit: str) -> float:
    """Return a body mass typed in ``unit`` ("kg" or "lb") in kilograms. [kg]"""
    return mass * (KG_PER_LB if unit == "lb" else 1.0)


def metres(height: float, unit: str) -> float:
    """Return a length typed in ``unit`` ("cm" or "m") in metres. [m]"""
    return height * (0.01 if unit == "cm" else 1.0)


def feet_and_inches(feet: float | None, inches: float | None) -> float:
    """Return a height typed in feet and inches (either left empty: None) in metres. [m]"""
    return ((feet or 0.0) * 12.0 + (inches or 0.0)) * M_PER_IN


def _feet_inches(metres: float) -> str:
    """Return a length in feet and inches to 0.1 in: "5 ft 8.9 in"."""
    tenths = round(metres / M_PER_IN * 10)  # whole tenths of an inch, so 11.96 in is 1 ft 0.0 in
    feet, rest = divmod(tenths, 120)
    return f"{feet} ft {rest / 10:.1f} in"


def _in_both(
    typed: tuple[str, float], units: tuple[str, str], per_other: tuple[float, ...], in_other: bool
) -> tuple[str, str]:
    """Return a value as typed and in the other of ``units``; ``per_other`` multiplied: first per second."""
    text, value = typed
    first, other = units
    if in_other:
        for factor in per_other:
            value *= factor
        return f"{text} {other}", f"{value:.1f} {first}"
    return f"{text} {first}", f"{value / math.prod(per_other):.1f} {other}"


def conversions(values: Mapping[str, str]) -> dict[str, tuple[str, str]]:
    """Return each unit-switchable value as typed, with its unit, and in the other unit.

    Keys are "mass", "height" and "seat", present when the value reads as a number:
    ("264 lb", "119.7 kg"), ("6 ft 1 in", "185.4 cm"), ("18 in", "45.7 cm"). The page
    shows them beside the fields and in the report, so the technician sees what a unit means
    for the number they typed; static/app.js writes the same as they type.
    """

    def read(name: str) -> tuple[str, float] | None:
        text = values.get(name, "").strip().replace(",", ".")
        try:
            value = float(text)
        except ValueError:
            return None
        return (text, value) if math.isfinite(value) else None

    out: dict[str, tuple[str, str]] = {}
    mass = read("mass")
    if mass is not None:
        out["mass"] = _in_both(mass, ("kg", "lb"), (KG_PER_LB,), values.get("mass_unit") == "lb")
    unit = values.get("height_unit")
    if unit == "ftin":
        feet, inches = read("height_ft"), read("height_in")
        if feet is not None or inches is not None:
            typed = " ".join(
                f"{part[0]} {u}" for part, u in ((feet, "ft"), (inches, "in")) if part is not None
            )
            total_in = (feet[1] if feet else 0.0) * 12.0 + (inches[1] if inches else 0.0)
            out["height"] = (typed, f"{total_in * M_PER_IN * 100:.1f} cm")
    else:
        height = read("height")
        if height is not None:
            text, value = height
            metres = value / 100 if unit == "cm" else value
            out["height"] = (f"{text} {'cm' if unit == 'cm' else 'm'}", _feet_inches(metres))
    seat = read("seat")
    if seat is not None:
        out["seat"] = _in_both(seat, ("cm", "in"), (M_PER_IN, 100), values.get("seat_unit") == "in")
    return out
