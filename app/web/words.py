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
from app.i18n import N_, _

# Beside a field of the profile form.
# Each is marked here and translated where it is shown: ``_(words.NAME_MISSING)``.
NAME_MISSING: Final = N_("Enter a name for the device: it is chosen by it.")
NAME_TOO_LONG: Final = N_("Shorten the name to at most {n} characters.")
NAME_ONE_LINE: Final = N_("Write the name on one line, without tabs.")
NOTES_TOO_LONG: Final = N_("Shorten the notes to at most {n} characters.")
SAFETY_FACTOR: Final = N_("the safety factor")
KIND_MISSING: Final = N_("Choose what the device is: an exoskeleton or a leg prosthesis.")
NO_POWERED_JOINT: Final = N_(
    "Tick at least one powered joint and enter its motor: a device profile drives a joint."
)
STALE: Final = N_(
    "Someone changed this device since you opened it (now version {version}); your changes were not saved."
)
WRONG_KEY: Final = N_("That is not an editor key: type the key you were given, exactly as it is.")
TAKEN: Final = N_(
    "Another device is already called {name!r}: choose another name (or retire that one first)."
)


def name_too_long() -> str:
    """Return the message for a name over :data:`NAME_LENGTH` characters."""
    return _(NAME_TOO_LONG).format(n=NAME_LENGTH)


def notes_too_long() -> str:
    """Return the message for notes over :data:`NOTES_LENGTH` characters."""
    return _(NOTES_TOO_LONG).format(n=NOTES_LENGTH)


def motor_owner(joint: str) -> str:
    """Return how messages name a joint's motor, "the knee motor's", marked (motor_fields translates)."""
    return {"ankle": N_("the ankle motor's"), "knee": N_("the knee motor's"), "hip": N_("the hip motor's")}[
        joint
    ]


def motor_name_missing(joint: str) -> str:
    """Return the message for a powered joint whose motor has no name."""
    return _("Enter the {joint} motor's name (as it is ordered: motor and gearbox).").format(joint=_(joint))


def actuator_count(joint: str) -> str:
    """Return how messages name a joint's number of actuators."""
    return _("the number of {joint} actuators on each leg").format(joint=_(joint))


def too_weak(joint: str, at_joint_nm: float) -> str:
    """Return the message for a motor too weak to be an actuator (at ``at_joint_nm`` through its gear)."""
    return _(
        "The {joint} motor gives {torque} N·m at the {joint} through its gearbox "
        "(peak torque × gear ratio × efficiency); an actuator needs at least "
        "{least} N·m there. Motor values are at the motor shaft, in N·m "
        "(not mN·m)."
    ).format(
        joint=_(joint), torque=plain_number(at_joint_nm, 4), least=plain_number(MIN_JOINT_PEAK_TORQUE_NM)
    )


def too_slow(joint: str, at_joint_rpm: float) -> str:
    """Return the message for a motor too slow to be an actuator (at ``at_joint_rpm`` through its gear)."""
    return _(
        "The {joint} motor turns the {joint} at {speed} rpm through its gearbox "
        "(no-load speed ÷ gear ratio); an actuator needs at least {least} "
        "rpm there, or even the slowest rise takes longer than a minute."
    ).format(joint=_(joint), speed=plain_number(at_joint_rpm, 4), least=plain_number(MIN_JOINT_SPEED_RPM))


# A backup that was not restored: the reason first, then any details.
RESTORE_REFUSED: Final = {
    "no_file": N_("Choose the backup file to restore."),
    "too_large": N_(
        "This file is larger than this server takes ({limit_mb:g} MB): choose the file "
        "“Download backup” saved."
    ),
    "not_json": N_(
        "This file is not a backup: a backup is JSON text, and this is not. Choose the file "
        "“Download backup” saved (its name begins sts-torque-devices-)."
    ),
    "not_a_backup": N_(
        "This file is not an STS Torque device backup. Choose the file “Download backup” "
        "saved (its name begins sts-torque-devices-)."
    ),
    "damaged": N_("This backup is damaged, so nothing in it was restored. What is wrong in it:"),
}


def restore_refused(
    reason: str, details: list[str] | None = None, limit_mb: float = 0.0
) -> tuple[str, list[str]]:
    """Return what the page says of a backup not restored for ``reason``: the sentence, and details."""
    return _(RESTORE_REFUSED[reason]).format(limit_mb=limit_mb), (
        details or [] if reason == "damaged" else []
    )


# The rows of a profile shown whole or compared, version with version.
PROFILE_ROWS: Final = {
    "name": N_("Name"),
    "notes": N_("Notes"),
    "safety_factor": N_("Safety factor"),
    "kind": N_("Device"),
    "device_name": N_("Device name"),
    "legs": N_("Worn on"),
    "side": N_("Which leg"),
    "replaces": N_("The prosthesis replaces"),
    "residual": N_("Residual limb's remaining length"),
}
LEGS: Final = {"both": N_("both legs"), "one": N_("one leg")}
SIDES: Final = {"left": N_("left"), "right": N_("right")}
#: The unit of a factor.
TIMES: Final = "×"
UNPOWERED: Final = N_("not powered")
NOT_GIVEN: Final = N_("not given")
#: What a row of a joint's actuators names, after the joint: "Knee" + "peak torque".
JOINT_ROWS: Final = {
    "motor": N_("{Joint} motor"),
    "continuous torque": N_("{Joint} continuous torque"),
    "peak torque": N_("{Joint} peak torque"),
    "no-load speed": N_("{Joint} no-load speed"),
    "gear ratio": N_("{Joint} gear ratio"),
    "gear efficiency": N_("{Joint} gear efficiency"),
    "rotor inertia": N_("{Joint} rotor inertia"),
    "power limit (optional)": N_("{Joint} power limit (optional)"),
    "actuators on each leg": N_("{Joint} actuators on each leg"),
}


def joint_row(joint: str, what: str) -> str:
    """Return the label of a row of a joint's actuators: "Knee motor peak torque"."""
    return _(JOINT_ROWS[what]).format(Joint=_(joint.capitalize()))


def part_row(label: str, n: int) -> str:
    """Return a part's row label, numbered from the second part on the same segment."""
    return _(label) if n == 1 else _("{label} (part {n})").format(label=_(label), n=n)


def file_too_large(limit_bytes: int, whole_form: bool = False) -> str:
    """Return the message for an uploaded file over ``limit_bytes`` (``whole_form``: the request's limit)."""
    size = f"{plain_number(limit_bytes / 1e6)} MB"
    if whole_form:
        return _(
            "The upload is larger than this server takes in one form ({size}): choose a shorter file."
        ).format(size=size)
    return _("The file is larger than this server takes ({size}): choose a shorter file.").format(size=size)


# A value that looks typed in another unit: the question a page asks before it computes. A value
# in per cent carries its sign ({typed_percent}: "0.3 %"): gettext reads "% is" as a format.
PERCENT_QUESTION: Final = N_(
    "Did you mean {suggested} %? {noun} is in per cent: {typed_percent} is less than a hundredth."
)
HEIGHT_QUESTION: Final = N_("Did you mean {metres} m ({centimetres} cm)? {typed} {unit} is not a height.")
#: The answers offered beside the question: the value suggested, or the value as typed.
YES: Final = N_("Yes, {value} {unit}")
NO: Final = N_("No, {value} {unit} is right")
