"""The cautions an estimate carries: where its inputs or its motion call for care, and what to do."""

from __future__ import annotations

from typing import Final

from estimator.body.anthropometry import anthropometric_table, total_mass_kg
from estimator.estimate.envelope import DURATION_RANGE_S, HEIGHT_RANGE_M
from estimator.estimate.inputs import EstimateInput
from estimator.mechanics.balance import Balance
from estimator.motion.scenario import Scenario
from estimator.motion.trajectory import trajectory_kind

#: Closed-form error above which the response warns (issue #2).
CLOSED_FORM_WARNING: Final = 0.01
#: Body-mass index outside which the response warns that the tables may not fit. [kg/m^2]
BMI_RANGE: Final = (16.0, 40.0)
#: The patients the tables were measured on: none shorter than this (children are), none with a
#: body-mass index outside the range. Beyond them the tables' proportions are a guess, so the
#: response says so first. [m], [kg/m^2]
TABLE_MIN_HEIGHT_M: Final = 1.4
TABLE_BMI_RANGE: Final = (15.0, 45.0)


def collect(
    request: EstimateInput, scenario: Scenario, law_error: float | None, balance: Balance
) -> list[str]:
    """Return the cautions for one estimate, in plain words, each saying what to do.

    ``law_error`` is the closed-form law's largest relative error for this request, or
    None where the law does not apply (a recorded motion): then nothing is said of the law.
    """
    return [
        *_patient(request),
        *_closed_form(request, law_error),
        *_inputs(request, scenario),
        *_balance(request, balance),
    ]


def _patient(request: EstimateInput) -> list[str]:
    """Return what the table and the patient's build call for: the table's caution, the BMI."""
    out: list[str] = []
    table = anthropometric_table(request.anthropometry)
    bmi = request.body_mass_kg / request.height_m**2
    outside = _outside_tables(request.height_m, bmi, table.population, table.summary)
    if outside is not None:
        out.append(outside)
    caution = table.caution.get(request.sex)
    if caution is not None:
        out.append(caution)
    if outside is None and not BMI_RANGE[0] <= bmi <= BMI_RANGE[1]:
        out.append(
            f"Body-mass index {bmi:.0f} kg/m^2 is outside {BMI_RANGE[0]:.0f}-{BMI_RANGE[1]:.0f}: "
            "the anthropometric tables describe typical builds; measure and override the "
            "segment masses if you can."
        )
    return out


def _outside_tables(height_m: float, bmi: float, population: str, table: str) -> str | None:
    """Return the caution for a patient unlike anyone the table was measured on, None if alike.

    A child or a very short adult (under :data:`TABLE_MIN_HEIGHT_M`) and a body-mass index
    outside :data:`TABLE_BMI_RANGE` are beyond the tables (de Leva 1996: young adult athletes;
    Winter 2009: adults), so every segment mass and length is uncertain.
    """
    if height_m < TABLE_MIN_HEIGHT_M:
        who = f"shorter than {TABLE_MIN_HEIGHT_M:.2f} m (a child, or a very short adult)"
    elif not TABLE_BMI_RANGE[0] <= bmi <= TABLE_BMI_RANGE[1]:
        low, high = TABLE_BMI_RANGE
        who = f"with a body-mass index of {bmi:.0f} kg/m^2 (outside {low:.0f}-{high:.0f})"
    else:
        return None
    return (
        f"Uncertain for this patient: the segment table ({table}) was measured on {population}, "
        f"and this patient is {who}. Its segment masses, lengths and centres of mass may not fit, "
        "so every torque here may be off. Measure the segments and enter them under Advanced if you can."
    )


def _closed_form(request: EstimateInput, law_error: float | None) -> list[str]:
    """Return where the closed-form law is not to be relied on: outside its envelope, or off."""
    if law_error is None:
        return []
    out: list[str] = []
    in_envelope = HEIGHT_RANGE_M[0] <= request.height_m <= HEIGHT_RANGE_M[1] and all(
        DURATION_RANGE_S[0] <= t <= DURATION_RANGE_S[1]
        for t in (request.phase1_duration_s, request.phase2_duration_s)
    )
    if not in_envelope:
        out.append(
            "The closed-form equation is validated for heights "
            f"{HEIGHT_RANGE_M[0]}-{HEIGHT_RANGE_M[1]} m and phase durations "
            f"{DURATION_RANGE_S[0]}-{DURATION_RANGE_S[1]} s; outside them rely on the "
            "inverse-dynamics values."
        )
    if law_error > CLOSED_FORM_WARNING:
        out.append(
            "The closed-form equation differs from the inverse dynamics by "
            f"{100 * law_error:.1f} % for this request (segment overrides or postures unlike "
            "the table's); use the inverse-dynamics values for sizing."
        )
    return out


def _inputs(request: EstimateInput, scenario: Scenario) -> list[str]:
    """Return what looks wrong in the inputs as resolved: the masses given, the postures."""
    out: list[str] = []
    # The mass budget is the patient's own: a device's parts are extra.
    if total_mass_kg(scenario.patient_body) > request.body_mass_kg * (1.0 + 1e-9):
        out.append(
            "The segment masses given, with the table's other segments and feet, add up to more "
            "than the body mass: check the overrides, or override the other segments too."
        )
    if scenario.seat_off.hip < scenario.seated.hip:
        out.append(
            "The seat-off hip flexion is less than the seated one: phase 1 leans the trunk "
            "backwards. Check the postures."
        )
    return out


def no_patient_can_follow(balance: Balance) -> bool:
    """Return True when no patient, supported or not, can follow the motion: the floor would pull.

    Its ratings answer a motion that cannot happen, so a page shows this caution in their place.
    """
    return balance.floor_pulls


def _balance(request: EstimateInput, balance: Balance) -> list[str]:
    """Return whether a free-standing patient could follow the motion, and what pace would do."""
    if no_patient_can_follow(balance):
        return [
            "This rise is too fast: the floor would have to pull the feet down. No patient can "
            "follow it; lengthen phase 2."
        ]
    if balance.within_support:
        return []
    behind = balance.heel_m - balance.cop_min_m
    ahead = balance.cop_max_m - balance.toe_m
    where = f"{100 * behind:.1f} cm behind the heel" if behind > 0 else f"{100 * ahead:.1f} cm past the toes"
    return [
        f"Balance: in this motion the centre of pressure passes {where}, outside the feet. "
        "A free-standing patient could not follow it and would need support (armrests, "
        f"a frame or the device itself). {_balanced_pace(request, balance)} The torques "
        "are those of the motion as given."
    ]


def _balanced_pace(request: EstimateInput, balance: Balance) -> str:
    """Return what pace, if any, would keep this motion on the feet, in words."""
    fastest, slowest = balance.fastest_balanced_phase2_duration_s, balance.slowest_balanced_phase2_duration_s
    if fastest is None:
        other = trajectory_kind(request.trajectory).off_the_feet
        return f"No pace of this motion keeps it on the feet: change the postures{other}."
    span = f"{fastest:.2f} s or longer" if slowest is None else f"{fastest:.2f}-{slowest:.2f} s"
    return f"It stays on the feet with a rise (phase 2) of {span}."
