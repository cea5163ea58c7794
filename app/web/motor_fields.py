"""A motor and its gearbox as the pages take them: the motor check's candidate, each joint's on /simulate.

Both pages show the same fields under a prefix of their own (``m_peak``, ``knee_peak``), read
them by the same rules (gear efficiency in per cent, a fraction also accepted) and say a
refused value in the same words, the range in the page's unit.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Final

from app.contract.words import page_message
from app.i18n import N_, _
from app.service.sizing import gear_efficiency
from app.web.forms import page_number

#: Each field: form suffix, contract field, label, unit shown.
MOTOR_FIELDS: Final = (
    ("cont", "continuous_torque_nm", N_("Continuous torque"), "N·m"),
    ("peak", "peak_torque_nm", N_("Peak torque"), "N·m"),
    ("speed", "max_speed_rpm", N_("No-load speed"), "rpm"),
    ("ratio", "gear_ratio", N_("Gear ratio"), ":1"),
    ("eff", "gear_efficiency", N_("Gear efficiency"), "%"),
    ("inertia", "rotor_inertia_kg_m2", N_("Rotor inertia"), "kg·m²"),
    ("power", "max_power_w", N_("Power limit (optional)"), "W"),
)
_BY_KEY: Final = {key: (suffix, label, unit) for suffix, key, label, unit in MOTOR_FIELDS}


#: How messages name a motor's field, per label: "peak torque" of "the knee motor's".
NOUNS: Final = {
    N_("Continuous torque"): N_("{owner} continuous torque"),
    N_("Peak torque"): N_("{owner} peak torque"),
    N_("No-load speed"): N_("{owner} no-load speed"),
    N_("Gear ratio"): N_("{owner} gear ratio"),
    N_("Gear efficiency"): N_("{owner} gear efficiency"),
    N_("Rotor inertia"): N_("{owner} rotor inertia"),
    N_("Power limit (optional)"): N_("{owner} power limit"),
}
#: Whose motor: the motor check's candidate, or a joint's on /simulate.
OWNER: Final = N_("the motor's")
JOINT_OWNERS: Final = {
    "ankle": N_("the ankle motor's"),
    "knee": N_("the knee motor's"),
    "hip": N_("the hip motor's"),
}


def _noun(owner: str, label: str) -> str:
    """Return how a message names a field: "the knee motor's peak torque" (the request's language)."""
    return _(NOUNS[label]).format(owner=_(owner))


def read(values: Mapping[str, str], prefix: str, owner: str, errors: dict[str, str]) -> dict[str, float]:
    """Return the motor fields typed under ``prefix`` as contract values; refusals go to ``errors``.

    ``owner`` names the motor in messages ("the motor's", "the knee motor's").
    """
    motor: dict[str, float] = {}
    for suffix, key, label, _unit in MOTOR_FIELDS:
        x = page_number(values.get(prefix + suffix, ""), _noun(owner, label), prefix + suffix, errors)
        if x is not None:
            motor[key] = gear_efficiency(x) if suffix == "eff" else x
    return motor


def refusal(
    err: Mapping[str, Any], schema: Mapping[str, Any], within: Sequence[int | str], prefix: str, owner: str
) -> tuple[str, str]:
    """Return the form field and message for a motor value the contract refused.

    ``within`` is the error's location inside the motor (empty for the check of the whole
    motor, that its continuous torque is at most its peak).
    """
    if not within:
        return prefix + "peak", _("Enter a peak torque no smaller than the continuous torque.")
    suffix, label, unit = _BY_KEY.get(str(within[0]), _BY_KEY["peak_torque_nm"])
    if err.get("type") == "missing":  # a motor needs it and it was left empty
        return prefix + suffix, _("Enter {noun}.").format(noun=_noun(owner, label))
    scale = 0.01 if suffix == "eff" else 1.0  # the pages take per cent
    return prefix + suffix, page_message(err, schema, _noun(owner, label), scale, unit)
