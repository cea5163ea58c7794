"""The device profile the fit's tests fit: a 12 kg knee-hip exoskeleton with two example drives.

docs/validation_device.py's Indego split scaled to 12 kg (hip 3.0 kg, per leg thigh 3.3 kg
and shank 1.2 kg) with bench/run.py's example drive (``bench_fit``) at knee and hip: the
drive is ours, not a datasheet's. :data:`WEAK_DRIVE` is one a tenth as strong at its peak.
"""

from __future__ import annotations

from typing import Any, Final

DRIVE: Final[dict[str, Any]] = {
    "name": "drive",
    "continuous_torque_nm": 0.6,
    "peak_torque_nm": 2.5,
    "max_speed_rpm": 10_000.0,
    "gear_ratio": 120.0,
    "gear_efficiency": 0.85,
    "rotor_inertia_kg_m2": 3.3e-5,
}
#: A drive that cannot carry the default man's knee (its joint-side peak 25.5 N*m).
WEAK_DRIVE: Final[dict[str, Any]] = {
    **DRIVE,
    "name": "weak drive",
    "continuous_torque_nm": 0.06,
    "peak_torque_nm": 0.25,
}
KNEE_HIP: Final[dict[str, Any]] = {
    "name": "Knee-hip exoskeleton 12 kg",
    "device": {
        "name": "Indego split, 12 kg",
        "kind": "exoskeleton",
        "legs": "both",
        "parts": [
            {"segment": "hat", "mass_kg": 3.0, "com_from_joint_m": 0.05},
            {"segment": "thigh", "mass_kg": 3.3, "com_from_joint_m": 0.15},
            {"segment": "shank", "mass_kg": 1.2, "com_from_joint_m": 0.15},
        ],
    },
    "actuators": {"knee": {"motor": DRIVE}, "hip": {"motor": DRIVE}},
    "safety_factor": 1.5,
    "notes": "The fit's test profile.",
}
#: The default man of the contract.
MAN: Final[dict[str, Any]] = {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}


def weak(**changes: Any) -> dict[str, Any]:
    """Return :data:`KNEE_HIP` with the weak drive at the knee, and ``changes``."""
    actuators = {"knee": {"motor": WEAK_DRIVE}, "hip": {"motor": DRIVE}}
    return {**KNEE_HIP, "name": "Weak knee exoskeleton", "actuators": actuators, **changes}
