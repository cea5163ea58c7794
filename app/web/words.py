"""What the device profile pages say from Python: field names in messages, refusals, changes.

Also the upload pages' refusal of a file over the server's limits (:func:`file_too_large`).

The pages' other sentences are in their templates; these are the ones the code composes
(a refused value beside its field, a row of a version's changes), kept here together so
they can be read, and translated, in one place.
"""

from __future__ import annotations

from typing import Final

from app.contract.profiles import MIN_JOINT_PEAK_TORQUE_NM, MIN_JOINT_SPEED_RPM, NAME_LENGTH, NOTES_LENGTH
from app.contract.words import plain_number
from app.i18n import N_

# Beside a field of the profile form.
NAME_MISSING: Final = "Enter a name for the device: it is chosen by it."
NAME_TOO_LONG: Final = f"Shorten the name to at most {NAME_LENGTH} characters."
NAME_ONE_LINE: Final = "Write the name on one line, without tabs."
NOTES_TOO_LONG: Final = f"Shorten the notes to at most {NOTES_LENGTH} characters."
SAFETY_FACTOR: Final = "the safety factor"
KIND_MISSING: Final = "Choose what the device is: an exoskeleton or a leg prosthesis."
NO_POWERED_JOINT: Final = (
    "Tick at least one powered joint and enter its motor: a device profile drives a joint."
)
STALE: Final = (
    "Someone changed this device since you opened it (now version {version}); your changes were not saved."
)
WRONG_KEY: Final = "That is not an editor key: type the key you were given, exactly as it is."
TAKEN: Final = "Another device is already called {name!r}: choose another name (or retire that one first)."


def motor_owner(joint: str) -> str:
    """Return how messages name a joint's motor: "the knee motor's"."""
    return f"the {joint} motor's"


def motor_name_missing(joint: str) -> str:
    """Return the message for a powered joint whose motor has no name."""
    return f"Enter the {joint} motor's name (as it is ordered: motor and gearbox)."


def actuator_count(joint: str) -> str:
    """Return how messages name a joint's number of actuators."""
    return f"the number of {joint} actuators on each leg"


def too_weak(joint: str, at_joint_nm: float) -> str:
    """Return the message for a motor too weak to be an actuator (at ``at_joint_nm`` through its gear)."""
    return (
        f"The {joint} motor gives {plain_number(at_joint_nm, 4)} N·m at the {joint} through its gearbox "
        f"(peak torque × gear ratio × efficiency); an actuator needs at least "
        f"{plain_number(MIN_JOINT_PEAK_TORQUE_NM)} N·m there. Motor values are at the motor shaft, in N·m "
        "(not mN·m)."
    )


def too_slow(joint: str, at_joint_rpm: float) -> str:
    """Return the message for a motor too slow to be an actuator (at ``at_joint_rpm`` through its gear)."""
    return (
        f"The {joint} motor turns the {joint} at {plain_number(at_joint_rpm, 4)} rpm through its gearbox "
        f"(no-load speed ÷ gear ratio); an actuator needs at least {plain_number(MIN_JOINT_SPEED_RPM)} "
        "rpm there, or even the slowest rise takes longer than a minute."
    )


# A backup that was not restored: the reason first, then any details.
RESTORE_REFUSED: Final = {
    "no_file": "Choose the backup file to restore.",
    "too_large": "This file is larger than this server takes ({limit_mb:g} MB): choose the file "
    "“Download backup” saved.",
    "not_json": "This file is not a backup: a backup is JSON text, and this is not. Choose the file "
    "“Download backup” saved (its name begins sts-torque-devices-).",
    "not_a_backup": "This file is not an STS Torque device backup. Choose the file “Download backup” "
    "saved (its name begins sts-torque-devices-).",
    "damaged": "This backup is damaged, so nothing in it was restored. What is wrong in it:",
}


def restore_refused(
    reason: str, details: list[str] | None = None, limit_mb: float = 0.0
) -> tuple[str, list[str]]:
    """Return what the page says of a backup not restored for ``reason``: the sentence, and details."""
    return RESTORE_REFUSED[reason].format(limit_mb=limit_mb), (details or [] if reason == "damaged" else [])


# The rows of a profile shown whole or compared, version with version.
PROFILE_ROWS: Final = {
    "name": "Name",
    "notes": "Notes",
    "safety_factor": "Safety factor",
    "kind": "Device",
    "device_name": "Device name",
    "legs": "Worn on",
    "side": "Which leg",
    "replaces": "The prosthesis replaces",
    "residual": "Residual limb's remaining length",
}
LEGS: Final = {"both": "both legs", "one": "one leg"}
SIDES: Final = {"left": "left", "right": "right"}
#: The unit of a factor.
TIMES: Final = "×"
UNPOWERED: Final = "not powered"
NOT_GIVEN: Final = "not given"


def joint_row(joint: str, what: str) -> str:
    """Return the label of a row of a joint's actuators: "Knee motor peak torque"."""
    return f"{joint.capitalize()} {what}"


def part_row(label: str, n: int) -> str:
    """Return a part's row label, numbered from the second part on the same segment."""
    return label if n == 1 else f"{label} (part {n})"


def file_too_large(limit_bytes: int, whole_form: bool = False) -> str:
    """Return the message for an uploaded file over ``limit_bytes`` (``whole_form``: the request's limit)."""
    size = f"{plain_number(limit_bytes / 1e6)} MB"
    if whole_form:
        return f"The upload is larger than this server takes in one form ({size}): choose a shorter file."
    return f"The file is larger than this server takes ({size}): choose a shorter file."


# A value that looks typed in another unit: the question a page asks before it computes. A value
# in per cent carries its sign ({typed_percent}: "0.3 %"): gettext reads "% is" as a format.
PERCENT_QUESTION: Final = N_(
    "Did you mean {suggested} %? {noun} is in per cent: {typed_percent} is less than a hundredth."
)
HEIGHT_QUESTION: Final = N_("Did you mean {metres} m ({centimetres} cm)? {typed} {unit} is not a height.")
#: The answers offered beside the question: the value suggested, or the value as typed.
YES: Final = N_("Yes, {value} {unit}")
NO: Final = N_("No, {value} {unit} is right")
