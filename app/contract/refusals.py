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
    # estimator/recorded/recording.py and estimator/spreadsheet.py: a recorded file that cannot be read
    N_("the file is empty"),
    N_(
        "has {cells} cells; the header names {header}: numbers with a decimal comma (0,5) need the cells "
        "separated by semicolons (;), as a spreadsheet set to a decimal comma saves them"
    ),
    N_("has {cells} cells; the header names {header}"),
    N_("{cell} on data row {row} is not a number"),
    N_("{value} is not a number"),
    N_("must be a finite number"),
    N_("the header has no time_s column"),
    N_("the header needs time_s and either {angles} or {tilts}"),
    N_("no endheader line: not an OpenSim motion file"),
    N_("the columns need time"),
    N_(
        "the columns need time and either {columns} or the OpenSim model's pelvis_tilt, "
        "hip_flexion_r/_l, knee_angle_r/_l, lumbar_extension"
    ),
    N_("the OpenSim motion has no column {name}"),
    N_("{side} is not a side; valid: {sides}"),
    N_("holds values up to {value}, degrees in a file marked inDegrees=no"),
    N_("moves less than {range} over the recording: radians in a file marked inDegrees=yes, or no rise"),
    N_("has {samples} samples; a rise needs at least {least}"),
    N_("time must increase from one row to the next"),
    N_("lasts {length} s; a rise needs at least {least} s"),
    N_("a gap of {gap} s after t = {time} s (the usual step is {step} s)"),
    N_("{angle} deg is outside the range {low} to {high} deg"),
    # estimator/mechanics/forces.py: a forces file
    N_("the forces file has no rows"),
    N_("the forces file needs a time (or time_s) column"),
    N_(
        "no plate found: an OpenSim external-loads file needs <plate>_vx, _vy, _px (and _py), a CSV "
        "time_s, grf_x_n, grf_z_n, cop_x_m"
    ),
    N_("data row {row} is empty or not finite"),
    N_("the plates carry no vertical force: is the foot on them, and y (z) up?"),
    N_("the forces run {first}-{last} s; the motion needs {start}-{end} s"),
    N_(
        "every centre of pressure lies over {length} m (a foot's length) from the ankle (nearest "
        "{nearest} m): is the ankle in the forces' frame, forward as x?"
    ),
    # estimator/recorded/analysis.py and several.py: the seat-off
    N_(
        "seat-off at {time} s leaves no trunk lean or no rise inside {part} ({start}-{end} s, the file's "
        "own time); give seat_off_time_s, or say the rise has no chair"
    ),
    N_(
        "seat-off at {time} s leaves no trunk lean or no rise inside {part} ({start}-{end} s, the file's "
        "own time)"
    ),
    N_(
        "seat-off at {time} s lies in none of the {n} rises found ({found} s, the file's own time); give "
        "one inside a rise, or leave it out to detect each rise's"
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
    # estimator/motion/posture.py: the standing and seated postures
    N_(
        "no ankle angle puts the centre of mass in front of the ankle as people stand with these "
        "standing knee and hip angles; give the standing ankle dorsiflexion as well"
    ),
    N_(
        "the seat is higher than this patient's legs reach when seated; the hip would have to sit above "
        "the straight thigh"
    ),
    N_("the seat is too low for this patient: the knee would have to flex past {limit} degrees"),
    # estimator/estimate/compute.py and estimator/sizing/population.py: many patients at once
    N_("patients computed together take the table's segments, not overrides"),
    N_(
        "patients computed together share the table's proportions; a device's fixed mass gives each "
        "patient their own: estimate them one by one"
    ),
    N_("patients computed together take postures, not a seat height"),
    N_("population sizing takes postures, not a seat height"),
    N_(
        "a population wearing a device computes every grid patient, at most {most} masses x heights per "
        "sex ({asked} asked): take a coarser grid, e.g. {masses} x {heights}"
    ),
    # estimator/fit/: the device profile and its fit
    N_("must lie within {low}-{high} Hz"),
    N_("the device's share of the moment: more than 0, at most 1"),
    N_("the fit puts the profile's device on the patient: leave the patient's own out"),
    N_("a device profile powers at least one joint: give its actuators"),
    N_("unknown joint {joint}; valid: {joints}"),
    N_("at least one actuator drives a powered joint on each leg"),
    N_("the motor must give torque: peak torque, gear ratio and efficiency above 0"),
    N_("the safety factor multiplies the need: 1 or more"),
    # estimator/simulate/: the closed loop
    N_(
        "these gains make the loop so stiff that it needs {steps} integration steps per sample, more "
        "than {most} in all: lower the gains or the bandwidth"
    ),
    N_("this rise at {rate} Hz takes {samples} samples, more than {most}: lower the rate"),
    N_(
        "no actuator at the {joint}, but rating.assist_fraction {assist} asks the device for {share} of "
        "its moment: give a motor"
    ),
    # estimator/device/: a device's parts
    N_("the device's name must be at most {most} characters"),
    N_("unknown device kind {kind}; valid: {kinds}"),
    N_("unknown legs {legs}; valid: {valid}"),
    N_("a {kind} is worn on {legs_worn}; legs {legs} is not possible"),
    N_("{kind} is worn over the patient's own legs and replaces nothing; leave replaces out"),
    N_("only a prosthesis leaves a residual limb; leave it out for {kind}"),
    N_("a {kind} {what} which segments of its leg it replaces: {choices}"),
    N_("the residual limb's length is a fraction of the whole segment's: more than 0, at most 1"),
    N_("unknown segment {segment}; valid: {segments}"),
    N_("a part's mass must be zero or more kilograms"),
    N_("a part's moment of inertia must be zero or more"),
    N_("a part's centre of mass must be a distance in metres"),
    N_(
        "the residual {segment} is modelled as a tapered segment, whose centre of mass lies {low} to "
        "{high} of its length from the {joint}; this patient's {segment} has it at {at}"
    ),
    N_(
        "a foot part's centre ({com} m ahead of the ankle) must lie on the foot, from the heel ({heel} m) "
        "to the toe ({toe} m)"
    ),
    N_(
        "a {segment} part's centre ({com} m from the {joint}) must lie on the patient's {segment}, 0 to "
        "{length} m from the {joint}"
    ),
    # The parts a refusal names, as the domain names them.
    N_("{first}-{last} s, the file's own time"),
    N_("the part analysed"),
    N_("rise {n}"),
    N_("shank"),
    N_("thigh"),
    N_("foot"),
    N_("exoskeleton"),
    N_("prosthesis"),
    N_("an exoskeleton"),
    N_("a prosthesis"),
    N_("both legs"),
    N_("one leg"),
    N_("must say"),
    N_("cannot replace {segments}; it must say"),
    N_("an ankle-foot prosthesis below the knee (transtibial or ankle disarticulation)"),
    N_("a knee-ankle-foot prosthesis (knee disarticulation or transfemoral)"),
    N_("{segments} for {summary}"),
    # A list of choices, last: a sentence or part above with "or" in it is read as itself first.
    N_("{first}; or {rest}"),
    N_("{first} or {second}"),
    # The joints a refusal names, as the domain names them.
    N_("knee"),
    N_("hip"),
    N_("ankle"),
)


#: Why a simulated rise fails (estimator/simulate/result.py's reasons), the domain's words.
REASONS: Final = (
    N_(
        "the {joint} motor reached its torque limit first, at {time} s: use a larger {joint} motor or "
        "gearbox, or a slower rise; {own}"
    ),
    N_(
        "the {joint} motor reached its torque limit first, at {time} s: use a larger {joint} motor or "
        "gearbox, or a slower rise"
    ),
    N_(
        "the {joint} left its range of motion at {time} s: the patient collapses; the simulation stopped "
        "there"
    ),
    N_("the {joint} ends {error} deg from standing (at most {most}), at its torque limit for {limit} s"),
    N_("the {joint} ends {error} deg from standing (at most {most})"),
    N_(
        "the {joint} trails the plan by up to {error} deg (at most {most}), at its torque limit for {limit} s"
    ),
    N_("the {joint} trails the plan by up to {error} deg (at most {most})"),
    N_("the patient would fall without support: {where}"),
    N_("the floor would have to pull the feet down"),
    N_(
        "the centre of pressure runs from {low} to {high} cm from the ankle, off the feet ({heel} to "
        "{toe} cm)"
    ),
)


#: Where in an uploaded file a refusal points (an InputError's ``field`` under ``file`` or ``forces``),
#: the column version first, so that the line's number never reads the column too.
PLACES: Final = (
    N_("file.line_{line}.{column}"),
    N_("file.line_{line}"),
    N_("file"),
    N_("forces.{column}"),
)


#: Why the cross-check cannot run (estimator/mechanics/engine.py's EngineUnavailableError), the
#: package's name and where it is published kept as the domain names them.
ENGINE: Final = (
    N_("the Pinocchio engine is not installed on this server ({registry} package {name})"),
    N_("the Pinocchio engine is not installed on this server"),
)


def engine(message: str) -> str:
    """Return why the cross-check engine is unavailable in the request's language (as it is if unknown)."""
    return read_back(message, ENGINE)


def place(field: str) -> str:
    """Return where in an uploaded file a refusal points, in the request's language (as it is if unknown)."""
    return read_back(field, PLACES)


def reason(message: str) -> str:
    """Return a simulated rise's reason for failing in the request's language (as it is if not listed)."""
    return read_back(message, (*REASONS, *REFUSALS))


def translated(message: str) -> str:
    """Return an InputError's ``message`` in the request's language (as it is if not listed)."""
    return read_back(message, REFUSALS)
