"""bench_fit's exoskeleton and drives as a stored device profile: bench/fit_load.py's, and the fit tests'.

docs/validation_device.py's Indego split scaled to 12 kg (hip 3.0 kg, per leg thigh 3.3 kg
and shank 1.2 kg) with bench/run.py's example drive (``bench_fit``) at knee and hip: the
drive is ours, not a datasheet's. tests/app/fit_profile.py builds its profile on this one
(and imports it as ``bench.example_profile``), so the bench and the tests fit the same device.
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
KNEE_HIP: Final[dict[str, Any]] = {
    "name": "Knee-hip exoskeleton 12 kg",
    "device": {
        "kind": "exoskeleton",
        "parts": [
            {"segment": "hat", "mass_kg": 3.0, "com_from_joint_m": 0.05},
            {"segment": "thigh", "mass_kg": 3.3, "com_from_joint_m": 0.15},
            {"segment": "shank", "mass_kg": 1.2, "com_from_joint_m": 0.15},
        ],
    },
    "actuators": {"knee": {"motor": DRIVE}, "hip": {"motor": DRIVE}},
}
