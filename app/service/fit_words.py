"""Every sentence the fit says outside its templates: its refusals, and the names of what it checks.

The API's problems, the pages' messages beside a field and the names of the motor checks
and pace limits live here, in one place, so that a translation of the product has one
module to read besides the templates (``templates/fit*.html``, ``_fit_*.html``).
"""

from __future__ import annotations

from typing import Final

#: Each motor check in words (the motor check page's and the fit's).
CHECK_WORDS: Final = {
    "peak_torque_nm": "peak torque",
    "cycle_rms_torque_nm": "continuous torque",
    "speed_rpm": "speed",
    "torque_speed": "torque at speed",
    "power_w": "power",
}
#: Each limit of the fastest pace in words (docs/design/physics.md, Fastest pace a device can deliver).
PACE_WORDS: Final = {
    "torque": "the actuators' peak torque",
    "speed": "the motors' top speed",
    "power": "the motors' power limit",
    "torque_speed": "the motors' torque at speed",
    "balance": "the patient's balance",
}

#: A retired profile asked to fit (409, on ``id``).
RETIRED: Final = (
    "Device profile {id} is retired: it is kept as it was, and no longer fitted to patients. Choose a "
    "live profile (GET /api/v1/devices lists them)."
)
#: The closed loop's rate, named as the fit's request names it.
CONTROL_RATE: Final = "control_rate_hz"

# The fit page's fields beyond the calculator's, as its messages name them.
#: Field name to how a message names it.
FIELD_NOUNS: Final = {
    "rises": "the rises per hour",
    "stand": "the standing time after each rise",
    "rate": "the controller's rate",
}
#: A fit page's sheet or setpoints asked for before the patient was given.
ENTER_MASS: Final = "Enter the body mass."
#: A stored device the fit cannot put on this patient (a part beyond this patient's segment).
PROFILE_REFUSED: Final = "The stored device cannot be worn by this patient: {message}."
#: The calculator's choice of a stored device that no longer answers (removed or retired since).
CHOICE_GONE: Final = "The device chosen cannot be fitted: {detail}"
