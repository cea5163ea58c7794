"""The domain's sentences in the page's language: cautions and a population's method, read back.

The cautions are made by the domain (:mod:`estimator.estimate.cautions`), which stays free of
the web's gettext, and the JSON API gives them in English as they are. A page shows each in
its own language: :func:`translated` finds which of :data:`CAUTIONS` the sentence is (each a
template of the domain's words, its numbers and names as ``{placeholders}``), reads the values
back out of it and fills the catalogue's translation of that template with them; a value that
is itself a sentence of the catalogue (the table's population, the pace's sentence) is
translated too. A sentence none of them matches (a caution added to the domain since) is
shown as it is, in English: ``tests/app/web/test_cautions_words.py`` makes every caution the
domain can give and fails on one left untranslated.
"""

from __future__ import annotations

from typing import Final

from app.i18n import N_, read_back

#: The domain's cautions as templates of its own words (estimator/estimate/cautions.py), the
#: nested sentences first, so that :func:`translated` reads them out of the others.
CAUTIONS: Final = (
    N_("It stays on the feet with a rise (phase 2) of {span}."),
    N_("No pace of this motion keeps it on the feet: change the postures{other}."),
    N_(
        "Body-mass index {bmi} kg/m^2 is outside {low}-{high}: the anthropometric tables describe "
        "typical builds; measure and override the segment masses if you can."
    ),
    N_(
        "Uncertain for this patient: the segment table ({table}) was measured on {population}, "
        "and this patient is {who}. Its segment masses, lengths and centres of mass may not fit, "
        "so every torque here may be off. Measure the segments and enter them under Advanced if you can."
    ),
    N_(
        "The closed-form equation is validated for heights {heights} m and phase durations "
        "{durations} s; outside them rely on the inverse-dynamics values."
    ),
    N_(
        "The closed-form equation differs from the inverse dynamics by {percent} for this request "
        "(segment overrides or postures unlike the table's); use the inverse-dynamics values for sizing."
    ),
    N_(
        "The segment masses given, with the table's other segments and feet, add up to more than the "
        "body mass: check the overrides, or override the other segments too."
    ),
    N_(
        "The seat-off hip flexion is less than the seated one: phase 1 leans the trunk backwards. "
        "Check the postures."
    ),
    N_(
        "This rise is too fast: the floor would have to pull the feet down. No patient can follow it; "
        "lengthen phase 2."
    ),
    N_(
        "Balance: in this motion the centre of pressure passes {where}, outside the feet. A "
        "free-standing patient could not follow it and would need support (armrests, a frame or the "
        "device itself). {pace} The torques are those of the motion as given."
    ),
    N_(
        "Winter 2009 (Dempster) is one table measured on male cadavers; it ignores sex and may "
        "misstate a woman's segments: prefer de_leva_1996."
    ),
    N_("Winter 2009 (Dempster) is one table measured on male cadavers; it ignores sex."),
    # A recorded rise's (estimator/recorded/analysis.py, several.py).
    N_("Recorded motion ({cut}); seat-off at {time} s (the file's time), {how}."),
    N_("Recorded motion ({cut}); no chair: the whole recording is the rise."),
    N_(
        "Recorded motion ({cut}); {n} rises found, seat-off at {times} s (the file's time), {how}. The "
        "sit-downs between them are left out; each joint reports and is rated from its largest peak of "
        "any rise, and the postures and profile shown are rise {k}'s, the largest knee moment."
    ),
    N_(
        "No force plates: the ankle's moment carries the whole body's momentum through differentiated "
        "angles and is unreliable; upload the plates (forces) for a lab-grade ankle."
    ),
    N_(
        "The file {end}s in motion (at {time} s): had the patient stood still {side} it, the peaks would "
        "differ by {by}; a filter can only guess what a file does not hold. Record half a second more "
        "{side} the rise and give {field} for the part to analyse."
    ),
    # The population's method (estimator/sizing/population.py), shown as "How it was found".
    N_("{mass}; {height}; every sex and pace given is evaluated"),
    N_(
        "every grid patient ({masses} masses x {heights} heights per sex, every pace given) computed "
        "with the device worn: its fixed mass breaks the scaling law (moments are not proportional to "
        "body mass, and the postures move with it), so the worst grid patient is reported; exact on the "
        "grid, with no proof that a corner governs between its points"
    ),
    # app/service/response.py's, for a cross-check that disagrees.
    N_(
        "The Pinocchio cross-check differs by {difference} N*m: do not use these numbers, and report "
        "this request to the maintainers."
    ),
)
#: The values that are words, not numbers, each a sentence of its own in the catalogue.
PARTS: Final = (
    N_("shorter than {height} m (a child, or a very short adult)"),
    N_("with a body-mass index of {bmi} kg/m^2 (outside {low}-{high})"),
    N_("{distance} cm behind the heel"),
    N_("{distance} cm past the toes"),
    N_("{fastest} s or longer"),
    N_("{fastest}-{slowest} s"),
    N_(" or the foot"),
    N_(" or the balanced trajectory"),
    N_("no filter"),
    N_("a {hz} Hz zero-lag low-pass filter"),
    N_("detected at the onset of knee extension"),
    N_("as given"),
    N_("each detected at the onset of knee extension"),
    N_("rise {n}'s as given, the others detected at the onset of knee extension"),
    N_("start"),
    N_("end"),
    N_("before"),
    N_("after"),
    N_("moments are linear in body mass, so the largest mass governs"),
    N_(
        "the peak grows with height at each of {heights} grid heights per sex and pace, so the tallest "
        "patient governs (scaling law M g H F(H / (g T^2)) with F non-decreasing)"
    ),
    N_(
        "the peak does not grow with height everywhere, so the worst of {heights} grid heights per sex "
        "and pace is reported (grid search)"
    ),
    N_("de Leva 1996 (sex-specific)"),
    N_("Winter 2009 (Dempster, one male table)"),
    N_("young adult athletes"),
    N_("adults"),
    # A recorded file cut in motion: each joint's change, listed (estimator/recorded/edges.py); the
    # list's shapes last, so that a part above with a comma in it is read as that part first, and
    # the list before its item (whose percentage would read the rest of the list).
    N_("knee"),
    N_("hip"),
    N_("ankle"),
    N_("{first}, {rest}"),
    N_("{joint} {percent} %"),
)


def translated(sentence: str) -> str:
    """Return ``sentence``, a caution or a part of one, in the request's language (as it is if unknown)."""
    return read_back(sentence, (*CAUTIONS, *PARTS))
