"""The kinds of device a patient can wear, as registry entries (docs/design/device.md).

Each kind says on how many legs it is worn and which of the leg's biological segments it may
take the place of. The contract's choices, the forms and the cautions read :data:`KINDS`; an
unknown name is refused with the valid ones, never replaced by a default.

- **exoskeleton**: strapped over the patient's own legs and trunk. Worn on both legs (the
  default) or on one; it replaces nothing.
- **prosthesis**: worn on one leg, in place of that leg's lost segments. ``replaces`` says
  which, as one of two sets (the foot is fixed to the floor in this model, so every lower-limb
  prosthesis replaces at least the foot):

  - ``("foot",)``: an ankle-foot prosthesis below the knee (transtibial amputation or ankle
    disarticulation). The biological shank stays, whole or as a residual limb.
  - ``("shank", "foot")``: a knee-ankle-foot prosthesis (knee disarticulation or transfemoral
    amputation). The biological thigh stays, whole or as a residual limb.

  The biological segment just above the prosthesis is the *residual* one
  (:attr:`Replacement.residual`); ``Device.residual_length_fraction`` shortens it
  (:mod:`estimator.device.residual_limb`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Final

from estimator.errors import InputError

#: Leg counts a device can name (contract ``device.legs``).
LEGS: Final = ("both", "one")
#: Legs per name.
LEG_COUNT: Final[Mapping[str, int]] = {"both": 2, "one": 1}


@dataclass(frozen=True)
class Replacement:
    """What a prosthesis takes the place of on its leg."""

    #: The biological segments of that leg it replaces, bottom last ("shank", "foot").
    replaces: tuple[str, ...]
    #: The biological segment just above it, the one a residual limb shortens.
    residual: str
    #: What such a prosthesis is, in a clinician's words.
    summary: str


@dataclass(frozen=True)
class DeviceKind:
    """One kind of device: where it is worn and what it may replace."""

    #: The contract's name (``device.kind``).
    name: str
    #: The leg counts it can be worn on, its default first.
    legs: tuple[str, ...]
    #: The sets of biological segments it may replace; empty when it replaces nothing.
    replacements: tuple[Replacement, ...]
    #: What the kind is, in a clinician's words.
    summary: str

    @property
    def default_legs(self) -> str:
        """Return the legs it is worn on when a request does not say."""
        return self.legs[0]

    def replacement(self, replaces: tuple[str, ...]) -> Replacement | None:
        """Return the entry whose segments are ``replaces`` (in any order), or None."""
        wanted = sorted(replaces)
        if len(set(replaces)) != len(replaces):
            return None
        return next((r for r in self.replacements if sorted(r.replaces) == wanted), None)


ANKLE_FOOT: Final = Replacement(
    replaces=("foot",),
    residual="shank",
    summary="an ankle-foot prosthesis below the knee (transtibial or ankle disarticulation)",
)
KNEE_ANKLE_FOOT: Final = Replacement(
    replaces=("shank", "foot"),
    residual="thigh",
    summary="a knee-ankle-foot prosthesis (knee disarticulation or transfemoral)",
)

#: The device kinds by contract name.
KINDS: Final[Mapping[str, DeviceKind]] = {
    "exoskeleton": DeviceKind(
        name="exoskeleton",
        legs=("both", "one"),
        replacements=(),
        summary="worn over the patient's own legs and trunk; adds its parts, removes nothing",
    ),
    "prosthesis": DeviceKind(
        name="prosthesis",
        legs=("one",),
        replacements=(ANKLE_FOOT, KNEE_ANKLE_FOOT),
        summary="worn on one leg in place of its lost segments, which it removes",
    ),
}


def device_kind(name: str) -> DeviceKind:
    """Return the registry entry called ``name``.

    Raises
    ------
    InputError
        ``device.kind``, when no kind has that name; the message lists the valid ones.
    """
    try:
        return KINDS[name]
    except KeyError:
        raise InputError("device.kind", f"unknown device kind {name!r}; valid: {', '.join(KINDS)}") from None
