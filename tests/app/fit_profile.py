"""The device profile the fit's tests fit: a 12 kg knee-hip exoskeleton with two example drives.

bench/example_profile.py's (the one bench/fit_load.py stores): docs/validation_device.py's
Indego split scaled to 12 kg with bench/run.py's example drive (``bench_fit``) at knee and
hip, here with the device's name and legs, a safety factor and notes too.
:data:`WEAK_DRIVE` is one a tenth as strong at its peak.
"""

from __future__ import annotations

from typing import Any, Final

from bench.example_profile import DRIVE as DRIVE  # the example drive, for the fit tests too
from bench.example_profile import KNEE_HIP as BENCH_PROFILE

#: A drive that cannot carry the default man's knee (its joint-side peak 25.5 N*m).
WEAK_DRIVE: Final[dict[str, Any]] = {
    **DRIVE,
    "name": "weak drive",
    "continuous_torque_nm": 0.06,
    "peak_torque_nm": 0.25,
}
KNEE_HIP: Final[dict[str, Any]] = {
    **BENCH_PROFILE,
    "device": {"name": "Indego split, 12 kg", **BENCH_PROFILE["device"], "legs": "both"},
    "safety_factor": 1.5,
    "notes": "The fit's test profile.",
}
#: The default man of the contract.
MAN: Final[dict[str, Any]] = {"body_mass_kg": 75.0, "height_m": 1.75, "sex": "male"}


def weak(**changes: Any) -> dict[str, Any]:
    """Return :data:`KNEE_HIP` with the weak drive at the knee, and ``changes``."""
    actuators = {"knee": {"motor": WEAK_DRIVE}, "hip": {"motor": DRIVE}}
    return {**KNEE_HIP, "name": "Weak knee exoskeleton", "actuators": actuators, **changes}
