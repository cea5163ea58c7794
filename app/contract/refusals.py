"""The domain's refusals in the request's language: an InputError's sentence, read back and translated.

The estimator refuses a physically impossible request with an English sentence
(:class:`estimator.errors.InputError`); the problem document's ``errors[].message`` and the
pages say it in the request's language. Each of :data:`REFUSALS` is one of those sentences
with its values as ``{placeholders}`` (:func:`app.i18n.read_back`); a refusal not listed here
yet is given as the domain words it, in English.
"""

from __future__ import annotations

from typing import Final

from app.i18n import N_, read_back

#: The refusals a technician meets on the calculator and the recorded rise, the domain's words.
REFUSALS: Final = (
    # estimator/estimate/inputs.py
    N_("the centre of mass ({com} m from the {joint}) must lie within the segment ({length} m long)"),
    N_("two shanks, two thighs and the HAT ({links} kg) would weigh more than the patient ({mass} kg)"),
    N_("the foot's length ({length} m) must equal toe_m - heel_m ({span} m); give two of the three"),
    N_("the heel ({heel} m from the ankle, x forward) must lie behind the toe ({toe} m)"),
    N_(
        "give either the seat height or the seated knee flexion, not both: the seat height decides the "
        "knee flexion"
    ),
    # estimator/motion/posture.py and trajectory.py
    N_(
        "no forward lean of the trunk brings the centre of mass over the ankle from this seated posture "
        "(feet too far forward); draw the feet back (more ankle dorsiflexion) or give the seat-off hip "
        "flexion explicitly"
    ),
    N_(
        "no trunk tilt keeps the centre of mass on a balanced path from this seat-off posture to this "
        "standing one (the trunk would have to lean past the horizontal); change the seated, seat-off "
        "or standing angles, or choose the joint_minimum_jerk trajectory"
    ),
    # estimator/recorded/smoothing.py
    N_("{value} s lies outside the recording ({span})"),
    N_("{end} s must come after start_time_s, {start} s"),
    N_("the part analysed ({start}-{end} s) lasts {length} s; a rise needs at least {least} s"),
    N_(
        "the recording's {rate} Hz is too coarse for a {cutoff} Hz cut-off: record at {needed} Hz or "
        "more, or lower the cut-off"
    ),
    # estimator/sizing/duty.py
    N_(
        "{rises} rises per hour leave no time to sit: each cycle needs {needed} s for rising, standing "
        "and sitting down"
    ),
    # The joints a refusal names, as the domain names them.
    N_("knee"),
    N_("hip"),
    N_("ankle"),
)


def translated(message: str) -> str:
    """Return an InputError's ``message`` in the request's language (as it is if not listed)."""
    return read_back(message, REFUSALS)
