"""The exoskeleton the page tests enter in the Device section, and the same device in the contract's words.

2 x (1.5 + 2) kg on the legs and 6 kg on the trunk, all of it moving; the thigh part's centre
and the trunk part's inertia given, the others left to their defaults.
"""

from __future__ import annotations

from typing import Any, Final

#: As typed in the form: a decimal comma, as elsewhere in it.
FORM: Final = {
    "device": "exoskeleton",
    "device_legs": "both",
    "dev_shank_mass": "1,5",
    "dev_thigh_mass": "2",
    "dev_thigh_com": "0.20",
    "dev_hat_mass": "6",
    "dev_hat_inertia": "0.1",
}
#: The device the form makes, as the API takes it.
JSON: Final[dict[str, Any]] = {
    "kind": "exoskeleton",
    "legs": "both",
    "parts": [
        {"segment": "shank", "mass_kg": 1.5},
        {"segment": "thigh", "mass_kg": 2.0, "com_from_joint_m": 0.20},
        {"segment": "hat", "mass_kg": 6.0, "inertia_kg_m2": 0.1},
    ],
}
#: The inputs of its parts alone, as the browser tests type them.
PART_INPUTS: Final = {name: value for name, value in FORM.items() if name.startswith("dev_")}
