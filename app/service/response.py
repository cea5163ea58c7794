"""The contract response of an estimate: the document every front end answers with.

:func:`respond` builds the response as plain data (:func:`document`) and validates it into
:class:`~app.contract.estimate.EstimateResponse` once. The API returns that model, and
FastAPI serialises it against the route's ``response_model`` without validating it again;
the pages and the CLI read the same model. Only what the request asks for is built: the
sampled profile and the simpler models on request (the simpler models always for a
recording), the recording's block for a recording, the cross-check when it was run.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any, Final

import numpy as np

from app.contract.estimate import ClosedFormJoint, EstimateRequest, EstimateResponse, PostureOut, ProfileOut
from estimator.body.anthropometry import Body, contract_name
from estimator.device import WornBody
from estimator.estimate.closed_form import Law
from estimator.estimate.compute import Estimate
from estimator.estimate.profile import profile
from estimator.estimate.sensitivity import PARAMETERS
from estimator.estimate.simple_models import compare as compare_simpler
from estimator.joints import JOINTS
from estimator.mechanics.dynamics import Chain
from estimator.mechanics.engine import CrossCheck
from estimator.motion.posture import Posture
from estimator.recorded.analysis import RecordedEstimate
from estimator.recorded.uncertainty import PeakBand

#: Words for the sign of each joint's peak (docs/design/physics.md: positive is the first).
DIRECTIONS = {
    "ankle": ("plantarflexor", "dorsiflexor"),
    "knee": ("extensor", "flexor"),
    "hip": ("extensor", "flexor"),
}


#: The response as plain data, validated into EstimateResponse once (:func:`respond`).
Document = dict[str, Any]


@lru_cache(maxsize=1024)
def _posture(p: Posture) -> PostureOut:
    """Return the posture in degrees, validated once per posture (cached).

    Table patients of one kind share their rise's postures, so most responses find theirs
    here; a response's validation takes the instance as it is. Shared, so never changed in place.
    """
    ankle, knee, hip = p.degrees()
    return PostureOut(ankle_dorsiflexion_deg=ankle, knee_flexion_deg=knee, hip_flexion_deg=hip)


def _finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


def _joints(result: Estimate) -> Document:
    mass = result.request.body_mass_kg
    recorded = isinstance(result, RecordedEstimate)  # no closed form for a recording
    out = {}
    for name in JOINTS:
        need, rated = result.joints[name], result.ratings[name]
        positive, negative = DIRECTIONS[name]
        out[name] = {
            "phase1_peak_moment_nm": need.phase1_peak_nm,
            "phase2_peak_moment_nm": need.phase2_peak_nm,
            "peak_moment_nm": need.peak_nm,
            "peak_moment_nm_per_kg": need.peak_nm / mass,
            "peak_moment_per_leg_nm": need.peak_nm / 2.0,
            "peak_moment_direction": positive if need.peak_signed_nm >= 0.0 else negative,
            "peak_time_s": need.peak_time_s,
            "rms_moment_nm": need.rms_nm,
            "peak_speed_deg_s": need.peak_speed_deg_s,
            "peak_power_w": need.peak_power_w,
            "closed_form_peak_moment_nm": None if recorded else result.closed_form.peak_nm[name],
            "rated_peak_torque_nm": rated.rated_peak_torque_nm,
            "rated_rms_torque_nm": rated.rated_rms_torque_nm,
            "rated_peak_power_w": rated.rated_peak_power_w,
            "motor_peak_torque_nm": rated.motor_peak_torque_nm,
            "motor_rms_torque_nm": rated.motor_rms_torque_nm,
            "motor_peak_speed_rpm": rated.motor_peak_speed_rpm,
        }
    return out


def segments_document(body: Body) -> Document:
    """Return the segments the model assumed, as the contract's plain document."""
    s, t, h, f = body.shank, body.thigh, body.hat, body.foot
    return {
        "shank": {
            "mass_kg": s.mass_kg,
            "length_m": s.length_m,
            "com_from_knee_m": s.com_m,
            "inertia_kg_m2": s.inertia_kg_m2,
        },
        "thigh": {
            "mass_kg": t.mass_kg,
            "length_m": t.length_m,
            "com_from_hip_m": t.com_m,
            "inertia_kg_m2": t.inertia_kg_m2,
        },
        "hat": {
            "mass_kg": h.mass_kg,
            "length_m": h.length_m,
            "com_from_hip_m": h.com_m,
            "inertia_kg_m2": h.inertia_kg_m2,
        },
        "foot": {
            "mass_kg": f.mass_kg,
            "length_m": f.length_m,
            "ankle_height_m": f.ankle_height_m,
            "heel_m": f.heel_m,
            "toe_m": f.toe_m,
        },
    }


def chain_document(chain: Chain) -> Document:
    """Return the lumped chain the dynamics ran on, as the contract's plain document.

    The chain's centres are from each link's lower joint; the contract's shank centre is from
    the knee and the thigh's from the hip, so those two are turned end for end.
    """
    (ms, mt, mh), (ls, lt, lh) = chain.mass.tolist(), chain.length.tolist()
    (cs, ct, ch), (js, jt, jh) = chain.com.tolist(), chain.inertia.tolist()
    return {
        "shank": {"mass_kg": ms, "length_m": ls, "com_from_knee_m": ls - cs, "inertia_kg_m2": js},
        "thigh": {"mass_kg": mt, "length_m": lt, "com_from_hip_m": lt - ct, "inertia_kg_m2": jt},
        "hat": {"mass_kg": mh, "length_m": lh, "com_from_hip_m": ch, "inertia_kg_m2": jh},
    }


def device_document(req: EstimateRequest, worn: WornBody) -> Document:
    """Return the device as the model took it: the request's, its legs resolved, its masses."""
    given = req.device.model_dump() if req.device is not None else {}
    return {
        **given,
        "legs": worn.device.legs or worn.device.kind_entry.default_legs,
        "total_mass_kg": worn.total_mass_kg,
        "moving_mass_kg": worn.moving_mass_kg,
        "removed_mass_kg": worn.removed_mass_kg,
    }


def _model(req: EstimateRequest, result: Estimate) -> Document:
    sc = result.scenario
    own = sc.worn.patient if sc.worn is not None else sc.body  # what goes back in as segments
    return {
        "anthropometry": result.request.anthropometry,
        "gravity_m_s2": sc.gravity,
        "segments": segments_document(own),
        "device": None if sc.worn is None else device_document(req, sc.worn),
        "chain": chain_document(Chain.from_body(sc.body)),
        "trajectory": "recorded" if isinstance(result, RecordedEstimate) else sc.trajectory,
        "seated": _posture(sc.seated),
        "seat_off": _posture(sc.seat_off),
        "standing": _posture(sc.standing),
        "phase1_duration_s": sc.phase1_duration_s,
        "phase2_duration_s": sc.phase2_duration_s,
    }


@lru_cache(maxsize=256)
def _law_joints(law: Law) -> dict[str, ClosedFormJoint]:
    """Return the law's equations and coefficients per joint, validated once per law (cached).

    They depend on the law alone, which every patient of its kind shares; a response's
    validation takes the instances as they are. Shared, so never changed in place.
    """
    return {
        name: ClosedFormJoint(equation=law.equation(name), coefficients=law.coefficients(name))
        for name in JOINTS
    }


def _closed_form(result: Estimate) -> Document:
    return {
        "joints": _law_joints(result.closed_form.law),
        "max_relative_error": result.closed_form.max_relative_error,
    }


def _nullable(values: np.ndarray) -> list[float | None]:
    """Return the values as a list, NaN (not defined there) as None."""
    missing = np.isnan(values)
    if not missing.any():
        return list(values.tolist())
    out = values.astype(object)
    out[missing] = None
    return list(out.tolist())


def profile_document(result: Estimate) -> Document:
    """Return the sampled rise as the contract's plain document."""
    p = profile(result)
    return {
        "time_s": p.time_s.tolist(),
        "phase": [int(x) for x in p.phase],
        "ankle_dorsiflexion_deg": p.angles_deg[:, 0].tolist(),
        "knee_flexion_deg": p.angles_deg[:, 1].tolist(),
        "hip_flexion_deg": p.angles_deg[:, 2].tolist(),
        "ankle_moment_nm": _nullable(p.moment_nm[:, 0]),
        "knee_moment_nm": _nullable(p.moment_nm[:, 1]),
        "hip_moment_nm": p.moment_nm[:, 2].tolist(),
        "cop_m": _nullable(p.cop_m),
    }


#: The contract's name of each sensitivity parameter, e.g. "thigh.com_from_hip_m", in PARAMETERS' order.
_SENSITIVITY_NAMES: Final = tuple(f"{seg}.{contract_name(seg, name)}" for seg, name in PARAMETERS)


def _sensitivity(result: Estimate) -> Document:
    sens = result.sensitivity
    by_joint = sens.segment_table.tolist()  # (3 joints, parameters)
    mass, height = sens.body_mass_nm_per_kg.tolist(), sens.height_nm_per_m.tolist()
    return {
        joint: {
            "body_mass_nm_per_kg": mass[j],
            "height_nm_per_m": height[j],
            "segments": dict(zip(_SENSITIVITY_NAMES, by_joint[j], strict=True)),
        }
        for j, joint in enumerate(JOINTS)
    }


def _simpler(result: Estimate) -> Document:
    sc = result.scenario
    models = compare_simpler(sc.chain, result.phases[1], sc.gravity)
    return {
        "three_link_ankle_peak_nm": models.three_link_ankle_nm,
        "tip_ankle_peak_nm": models.tip_ankle_nm,
        "tip_leg_force_peak_n": models.tip_leg_force_n,
        "tip_difference_percent": models.tip_difference_percent,
        "sip_ankle_peak_nm": models.sip_ankle_nm,
        "sip_difference_percent": models.sip_difference_percent,
    }


def _band(band: PeakBand | None) -> Document | None:
    if band is None:
        return None
    out: Document = {
        name: {
            "peak_low_nm": float(band.low_nm[j]),
            "peak_high_nm": float(band.high_nm[j]),
            "angle_noise_deg": math.degrees(float(band.noise_rad[j])),
        }
        for j, name in enumerate(JOINTS)
    }
    out["draws"] = band.draws
    return out


def _rises(result: RecordedEstimate) -> list[Document]:
    """Return each rise found: its part of the file, seat-off, standing and peaks, earliest first."""
    return [
        {
            "start_time_s": rise.motion.start_s,
            "seat_off_time_s": rise.seat_off_s if rise.chair else None,
            "standing_time_s": rise.standing_s,
            "end_time_s": rise.motion.end_s,
            "peak_moment_nm": dict(zip(JOINTS, rise.summary.peak_nm[0].tolist(), strict=True)),
        }
        for rise in result.rises
    ]


def _recording(result: RecordedEstimate) -> Document:
    rise = result.recorded
    plates = rise.plates
    start, end = result.part_s
    return {
        "uncertainty": _band(rise.band),
        "seat_off_time_s": rise.seat_off_s if rise.chair else None,
        "seat_off_detected": rise.seat_off_detected,
        "chair": rise.chair,
        "cutoff_hz": rise.motion.cutoff_hz,
        "start_time_s": start,
        "end_time_s": end,
        "duration_s": end - start,
        "rises": _rises(result),
        "force_plates": plates is not None,
        "top_down": None
        if plates is None
        else {name: {"peak_moment_nm": float(plates.top_down_peak_nm[j])} for j, name in enumerate(JOINTS)},
        "residual": None
        if plates is None
        else {
            "force_peak_n": plates.residual_force_peak_n,
            "force_rms_n": plates.residual_force_rms_n,
            "ankle_moment_peak_nm": plates.residual_moment_peak_nm,
        },
    }


def _cross_check(check: CrossCheck) -> Document:
    return {
        "engine": check.engine,
        "version": check.version,
        "max_abs_difference_nm": check.max_abs_difference_nm,
        "max_relative_difference": check.max_relative_difference,
        "samples": check.samples,
        "agrees": check.agrees,
    }


def respond(req: EstimateRequest, result: Estimate, check: CrossCheck | None = None) -> EstimateResponse:
    """Return the contract response for ``result`` (and the engine's ``check`` if run), validated once."""
    return EstimateResponse.model_validate(document(req, result, check))


def profile_out(result: Estimate) -> ProfileOut:
    """Return the sampled rise of ``result`` alone, for an answer that is the profile (a CSV)."""
    return ProfileOut.model_validate(profile_document(result))


def document(req: EstimateRequest, result: Estimate, check: CrossCheck | None = None) -> Document:
    """Return :func:`respond`'s response as plain data, before validation into the model.

    The profile and the simpler models are built only when ``req`` asks for them.
    """
    recorded = isinstance(result, RecordedEstimate)
    warnings = list(result.warnings)
    if check is not None and not check.agrees:
        warnings.append(
            f"The Pinocchio cross-check differs by {check.max_abs_difference_nm:.3g} N*m: "
            "do not use these numbers, and report this request to the maintainers."
        )
    b = result.balance
    return {
        "joints": _joints(result),
        "model": _model(req, result),
        "closed_form": None if recorded else _closed_form(result),
        "sensitivity": _sensitivity(result),
        "balance": {
            "cop_min_m": _finite(b.cop_min_m),
            "cop_max_m": _finite(b.cop_max_m),
            "heel_m": b.heel_m,
            "toe_m": b.toe_m,
            "within_support": b.within_support,
            "fastest_balanced_phase2_duration_s": b.fastest_balanced_phase2_duration_s,
            "slowest_balanced_phase2_duration_s": b.slowest_balanced_phase2_duration_s,
        },
        "cross_check": None if check is None else _cross_check(check),
        "warnings": warnings,
        "profile": profile_document(result) if req.include_profile else None,
        "simpler_models": _simpler(result) if req.include_simpler_models or recorded else None,
        "recording": _recording(result) if isinstance(result, RecordedEstimate) else None,
    }
