"""The calculator form's fields: the choices offered, the numbers asked and what each fills.

Every number field names the contract field it fills (a dotted path of
:class:`app.contract.estimate.EstimateRequest`), so the form's messages and the API's name the
same limits. The choices read the registries (tables, trajectories, device kinds), so a new
entry there is offered here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Final

from app.i18n import N_, _
from estimator.body.anthropometry import TABLES
from estimator.device import KINDS, PART_REFERENCE, PART_SEGMENTS
from estimator.motion.trajectory import TRAJECTORIES, TRAJECTORY_KINDS

#: Paces offered: the whole sit-to-stand, trunk lean and rise [s]. Phase 1 takes 35 % of it,
#: as the docs/design/physics.md default 0.7 s of 2 s (seat-off at 27-40 % of the motion in healthy
#: adults). "Rise" is phase 2 alone, seat-off to standing, as docs/design/contract.md names it.
PACES: Final = {"brisk": 1.5, "typical": 2.0, "slow": 3.0, "very_slow": 4.5}
PHASE1_SHARE: Final = 0.35
PACE_LABELS: Final = {
    "brisk": N_("Brisk: sit-to-stand 1.5 s"),
    "typical": N_("Typical: sit-to-stand 2 s"),
    "slow": N_("Slow: sit-to-stand 3 s"),
    "very_slow": N_("Very slow: sit-to-stand 4.5 s"),
    "custom": N_("Explicit phase durations"),
}

#: Choice fields and their allowed values (the first is the default).
CHOICES: Final[dict[str, tuple[str, ...]]] = {
    "mass_unit": ("kg", "lb"),
    "height_unit": ("cm", "m", "ftin"),
    "seat_unit": ("cm", "in"),
    "sex": ("", "female", "male"),
    "table": TABLES,
    "pace": ("typical", "brisk", "slow", "very_slow", "custom"),
    "legs": ("both", "one"),
    "trajectory": TRAJECTORIES,
    # What the patient wears (docs/design/device.md): the kinds from the device registry.
    "device": ("none", *KINDS),
    "device_legs": ("both", "one"),
    "side": ("", "left", "right"),
    "replaces": ("foot", "shank_foot"),
    "device_unit": ("kg", "lb"),
}
#: What a prosthesis replaces, per choice of ``replaces`` (contract ``device.replaces``).
REPLACES: Final[Mapping[str, tuple[str, ...]]] = {"foot": ("foot",), "shank_foot": ("shank", "foot")}
#: The form's words for each device choice and replacement.
DEVICE_LABELS: Final = {
    "none": N_("Nothing: the patient alone"),
    "exoskeleton": N_("An exoskeleton"),
    "prosthesis": N_("A leg prosthesis"),
}
REPLACES_LABELS: Final = {
    "foot": N_("Ankle and foot (below the knee: transtibial or ankle disarticulation)"),
    "shank_foot": N_("Knee, shank and foot (knee disarticulation or transfemoral)"),
}
#: Text fields, kept as typed.
TEXTS: Final = ("device_name",)
TRAJECTORY_LABELS: Final = {name: kind.label for name, kind in TRAJECTORY_KINDS.items()}
#: The registries' words the pages show, marked for the catalogue: the domain (estimator/) stays
#: free of the web's gettext, so its tables' and trajectories' labels are listed here, and
#: tests/app/test_catalogue.py checks that every one the registries hold is.
REGISTRY_WORDS: Final = (
    N_("de Leva 1996 (J Biomech 29:1223), Table 4, sex-specific"),
    N_("Winter 2009 (Dempster), Table 4.1, one male table"),
    N_("young adult athletes"),
    N_("adults"),
    N_("Balanced: the trunk keeps the centre of mass over the feet (default)"),
    N_("All three joints together in joint space (to compare with joint-space studies)"),
    N_("de Leva 1996, sex-specific"),
    N_("Winter 2009 (Dempster), one male table"),
    N_(
        "balanced rise: minimum-jerk ankle and knee, the trunk keeping the centre of mass on a "
        "minimum-jerk path over the feet"
    ),
    N_("all three joints minimum jerk in joint space"),
    # The muscles a peak loads (the contract's peak_moment_direction).
    N_("extensor"),
    N_("flexor"),
    N_("plantarflexor"),
    N_("dorsiflexor"),
)


@dataclass(frozen=True)
class NumberField:
    """A numeric form field and the contract field it fills.

    Attributes
    ----------
    name : str
        Query parameter.
    path : str
        Dotted contract path.
    label : str
        What the technician reads.
    unit : str
        Unit shown beside it (for unit-switchable fields, the SI one).
    """

    name: str
    path: str
    label: str
    unit: str


SEGMENT_FIELDS: Final = (
    *(
        NumberField(f"{seg}_{key}", f"segments.{seg}.{contract}", f"{seg_label} {label}", unit)
        for seg, seg_label, com in (
            ("shank", "Shank", "knee"),
            ("thigh", "Thigh", "hip"),
            ("hat", "Trunk (HAT)", "hip"),
        )
        for key, contract, label, unit in (
            ("mass", "mass_kg", "mass", "kg"),
            ("length", "length_m", "length", "m"),
            ("com", f"com_from_{com}_m", f"centre of mass from {com}", "m"),
            ("inertia", "inertia_kg_m2", "inertia", "kg·m²"),
        )
    ),
    # The base of support: a shoe or a prosthetic foot is entered here.
    NumberField("foot_heel", "segments.foot.heel_m", N_("Heel from the ankle (behind it: negative)"), "m"),
    NumberField("foot_toe", "segments.foot.toe_m", N_("Toe tip from the ankle"), "m"),
)
POSTURE_FIELDS: Final = (
    *(
        NumberField(f"{pose}_{joint}", f"motion.{pose}.{contract}", f"{pose_label} {joint_label}", "°")
        for pose, pose_label in (("seated", "Seated"), ("standing", "Standing"))
        for joint, contract, joint_label in (
            ("ankle", "ankle_dorsiflexion_deg", "ankle dorsiflexion"),
            ("knee", "knee_flexion_deg", "knee flexion"),
            ("hip", "hip_flexion_deg", "hip flexion"),
        )
    ),
    NumberField("seat_off_hip", "motion.seat_off_hip_flexion_deg", N_("Seat-off hip flexion"), "°"),
)
#: Words for the segment a device part rides on.
PART_LABELS: Final[Mapping[str, str]] = {
    "shank": N_("Shank"),
    "thigh": N_("Thigh"),
    "hat": N_("Trunk"),
    "foot": N_("Foot"),
}
#: One part per segment the form offers (the API takes any number): its mass (per leg on a
#: leg), centre and own inertia; an empty centre is the middle of the link, an empty inertia a
#: point mass. The order is the registry's, and the request's parts list keeps it.
DEVICE_PART_FIELDS: Final = tuple(
    NumberField(f"dev_{seg}_{key}", f"device.parts.{contract}", label, unit)
    for seg in PART_SEGMENTS
    for key, contract, label, unit in (
        ("mass", "mass_kg", f"{PART_LABELS[seg]} part mass{'' if seg == 'hat' else ', per leg'}", "kg"),
        (
            "com",
            "com_from_joint_m",
            f"{PART_LABELS[seg]} part centre {'ahead of' if seg == 'foot' else 'from'} "
            f"the {PART_REFERENCE[seg]}",
            "m",
        ),
        ("inertia", "inertia_kg_m2", f"{PART_LABELS[seg]} part inertia", "kg·m²"),
    )
)
DEVICE_FIELDS: Final = (
    NumberField("residual", "device.residual_length_fraction", N_("Residual limb's remaining length"), "%"),
    *DEVICE_PART_FIELDS,
)
NUMBERS: Final = (
    NumberField("mass", "patient.body_mass_kg", N_("Body mass"), "kg"),
    NumberField("height", "patient.height_m", N_("Height"), "m"),
    NumberField("height_ft", "patient.height_m", N_("Height, feet"), "ft"),
    NumberField("height_in", "patient.height_m", N_("Height, inches"), "in"),
    NumberField("t1", "motion.phase1_duration_s", N_("Phase 1 (trunk lean) duration"), "s"),
    NumberField("t2", "motion.phase2_duration_s", N_("Phase 2 (rise) duration"), "s"),
    NumberField("seat", "motion.seat_height_m", N_("Chair seat height"), "m"),
    NumberField("assist", "rating.assist_fraction", N_("Assist level"), "%"),
    NumberField("sf", "rating.safety_factor", N_("Safety factor"), "×"),
    NumberField("gear", "rating.gear_ratio", N_("Gear ratio"), ":1"),
    NumberField("eff", "rating.gear_efficiency", N_("Gear efficiency"), "%"),
    *SEGMENT_FIELDS,
    *POSTURE_FIELDS,
)
BY_NAME: Final = {f.name: f for f in (*NUMBERS, *DEVICE_FIELDS)}
FIELD_NAMES: Final = (
    tuple(f.name for f in NUMBERS) + tuple(CHOICES) + TEXTS + tuple(f.name for f in DEVICE_FIELDS)
)
#: Percent fields are fractions in the contract.
PERCENT: Final = ("assist", "eff", "residual")
#: Fields whose label does not read as a noun in a sentence.
NOUNS: Final = {
    "height_ft": "the height in feet",
    "height_in": "the height's inches",
    **{
        f"dev_{seg}_{key}": f"the {PART_LABELS[seg].lower()} part's {what}"
        for seg in PART_SEGMENTS
        for key, what in (("mass", "mass"), ("com", "centre"), ("inertia", "inertia"))
    },
}


def noun(name: str) -> str:
    """Return how a message names field ``name``, in the request's language: "the body mass"."""
    if name in NOUNS:
        return _(NOUNS[name])
    label = _(BY_NAME[name].label)
    return _("the {label}").format(label=label[0].lower() + label[1:])


#: The labels and nouns the comprehensions above compose, each marked for the catalogue:
#: the pages translate a field's label as a whole (``|t``), as Malay orders its words otherwise.
COMPOSED: Final = (
    N_("Shank mass"),
    N_("Shank length"),
    N_("Shank centre of mass from knee"),
    N_("Shank inertia"),
    N_("Thigh mass"),
    N_("Thigh length"),
    N_("Thigh centre of mass from hip"),
    N_("Thigh inertia"),
    N_("Trunk (HAT) mass"),
    N_("Trunk (HAT) length"),
    N_("Trunk (HAT) centre of mass from hip"),
    N_("Trunk (HAT) inertia"),
    N_("Seated ankle dorsiflexion"),
    N_("Seated knee flexion"),
    N_("Seated hip flexion"),
    N_("Standing ankle dorsiflexion"),
    N_("Standing knee flexion"),
    N_("Standing hip flexion"),
    N_("Shank part mass, per leg"),
    N_("Shank part centre from the knee"),
    N_("Shank part inertia"),
    N_("Thigh part mass, per leg"),
    N_("Thigh part centre from the hip"),
    N_("Thigh part inertia"),
    N_("Trunk part mass"),
    N_("Trunk part centre from the hip"),
    N_("Trunk part inertia"),
    N_("Foot part mass, per leg"),
    N_("Foot part centre ahead of the ankle"),
    N_("Foot part inertia"),
    N_("female"),
    N_("male"),
    N_("Ankle"),
    N_("Knee"),
    N_("Hip"),
    N_("ankle"),
    N_("knee"),
    N_("hip"),
    N_("shank"),
    N_("thigh"),
    N_("hat"),
    N_("foot"),
    N_("Exoskeleton"),
    N_("Prosthesis"),
    N_("exoskeleton"),
    N_("prosthesis"),
    N_("the height in feet"),
    N_("the height's inches"),
    N_("the shank part's mass"),
    N_("the shank part's centre"),
    N_("the shank part's inertia"),
    N_("the thigh part's mass"),
    N_("the thigh part's centre"),
    N_("the thigh part's inertia"),
    N_("the trunk part's mass"),
    N_("the trunk part's centre"),
    N_("the trunk part's inertia"),
    N_("the foot part's mass"),
    N_("the foot part's centre"),
    N_("the foot part's inertia"),
)


def field_for(path: str, values: Mapping[str, str]) -> str:
    """Return the form field that fills contract field ``path``."""
    if path == "patient.height_m":
        return "height_ft" if values.get("height_unit") == "ftin" else "height"
    if path == "patient.sex":
        return "sex"
    for f in NUMBERS:
        if f.path == path:
            return f.name
    return "mass"
