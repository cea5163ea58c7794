"""Every sentence the fit says outside its templates: its refusals, and the names of what it checks.

The API's problems, the pages' messages beside a field and the names of the motor checks
and pace limits live here, in one place, so that a translation of the product has one
module to read besides the templates (``templates/fit*.html``, ``_fit_*.html``). Each is
marked ``N_`` and translated where it is shown: the pages ``|t`` the words, the service
``gettext``s a refusal as it makes it.
"""

from __future__ import annotations

from typing import Final

from app.i18n import N_

#: Each motor check in words (the motor check page's and the fit's).
CHECK_WORDS: Final = {
    "peak_torque_nm": N_("peak torque"),
    "cycle_rms_torque_nm": N_("continuous torque"),
    "speed_rpm": N_("speed"),
    "torque_speed": N_("torque at speed"),
    "power_w": N_("power"),
}
#: Each limit of the fastest pace in words (docs/design/physics.md, Fastest pace a device can deliver).
PACE_WORDS: Final = {
    "torque": N_("the actuators' peak torque"),
    "speed": N_("the motors' top speed"),
    "power": N_("the motors' power limit"),
    "torque_speed": N_("the motors' torque at speed"),
    "balance": N_("the patient's balance"),
}

#: A retired profile asked to fit (409, on ``id``).
RETIRED: Final = N_(
    "Device profile {id} is retired: it is kept as it was, and no longer fitted to patients. Choose a "
    "live profile (GET /api/v1/devices lists them)."
)
#: The closed loop's rate, named as the fit's request names it.
CONTROL_RATE: Final = "control_rate_hz"

# The fit page's fields beyond the calculator's, as its messages name them.
#: Field name to how a message names it.
FIELD_NOUNS: Final = {
    "rises": N_("the rises per hour"),
    "stand": N_("the standing time after each rise"),
    "rate": N_("the controller's rate"),
}
#: A fit page's sheet or setpoints asked for before the patient was given.
ENTER_MASS: Final = N_("Enter the body mass.")
#: A stored device the fit cannot put on this patient (a part beyond this patient's segment).
PROFILE_REFUSED: Final = N_("The stored device cannot be worn by this patient: {message}.")
#: The calculator's choice of a stored device that no longer answers (removed or retired since).
CHOICE_GONE: Final = N_("The device chosen cannot be fitted: {detail}")
