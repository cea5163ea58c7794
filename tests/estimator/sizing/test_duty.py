"""Duty cycle against an independent integration, and the motor check at its boundaries."""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np
import pytest

from app.contract.sizing import MotorIn
from app.service.sizing import motors_from_csv, to_motor
from estimator.errors import InputError
from estimator.estimate.compute import Estimate, estimate
from estimator.estimate.inputs import EstimateInput
from estimator.estimate.rating import RPM_PER_RAD_S, Rating
from estimator.joints import JOINTS
from estimator.mechanics.dynamics import gravity_moments, joint_moments
from estimator.sizing.duty import (
    DutyCycle,
    Motor,
    ShaftSamples,
    check_motor,
    cycle,
    shaft_needs,
    smallest_passing,
)

DUTY = DutyCycle(rises_per_hour=24.0, standing_dwell_s=45.0)


@pytest.fixture(scope="module")
def result() -> Estimate:
    return estimate(EstimateInput(82.0, 1.80, "male", rating=Rating(gear_ratio=120.0, safety_factor=1.3)))


def _dense(result: Estimate, n: int = 100_001) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    sc = result.scenario
    t = np.linspace(0.0, sc.duration_s, n)
    m = sc.motion_at(t)
    moments = joint_moments(sc.chain, m.q, m.qd, m.qdd)
    moments[t < sc.phase1_duration_s, :2] = 0.0  # the seat carries ankle and knee in phase 1
    return t, moments, m.qd


def test_cycle_rms_and_work(result: Estimate) -> None:
    c = cycle(result, DUTY)
    t, m, qd = _dense(result)
    sc = result.scenario
    stand = gravity_moments(sc.chain, sc.standing.q[None])[0]
    seat = gravity_moments(sc.chain, sc.seated.q[None])[0] * np.array([0.0, 0.0, 1.0])
    period = 3600.0 / 24.0
    sitting = period - 2 * sc.duration_s - 45.0
    assert c.sitting_dwell_s == pytest.approx(sitting)
    for j, name in enumerate(JOINTS):
        squares = 2 * np.trapezoid(m[:, j] ** 2, t) + stand[j] ** 2 * 45.0 + seat[j] ** 2 * sitting
        assert c.cycle_rms_nm[name] == pytest.approx(np.sqrt(squares / period), rel=1e-4)
        assert c.rated_cycle_rms_torque_nm[name] == pytest.approx(c.cycle_rms_nm[name] * 0.5 * 1.3)
        power = -m[:, j] * qd[:, j]
        assert c.positive_work_j[name] == pytest.approx(
            np.trapezoid(np.maximum(power, 0), t), rel=1e-3, abs=1e-3
        )
        assert c.negative_work_j[name] == pytest.approx(
            np.trapezoid(np.minimum(power, 0), t), rel=1e-3, abs=1e-3
        )
    # Rising from rest to rest: the joints' net work is the links' gain of potential energy.
    from estimator.mechanics.dynamics import centre_of_mass

    com = centre_of_mass(sc.chain, np.stack([sc.seated.q, sc.standing.q]))
    lift = 9.80665 * float(np.sum(sc.chain.mass)) * float(com[1, 1] - com[0, 1])
    net = sum(c.positive_work_j.values()) + sum(c.negative_work_j.values())
    # Phase 1's leg joints are carried by the seat, so that share of the work is not counted.
    assert net == pytest.approx(lift, rel=0.05)


def test_too_many_rises_per_hour_is_refused(result: Estimate) -> None:
    with pytest.raises(InputError) as info:
        cycle(result, DutyCycle(rises_per_hour=1200.0))
    assert info.value.field == "duty_cycle.rises_per_hour"


def _fitting(result: Estimate, joint: str) -> Motor:
    """A motor sized exactly to ``joint``'s needs, found from a generous one."""
    roomy = Motor(
        "roomy", 50.0, 100.0, 100_000.0, gear_ratio=120.0, gear_efficiency=0.85, rotor_inertia_kg_m2=3e-5
    )
    checks = check_motor(result, DUTY, roomy, joint).checks
    return replace(
        roomy,
        name="exact",
        peak_torque_nm=checks["peak_torque_nm"].need,
        continuous_torque_nm=checks["cycle_rms_torque_nm"].need,
        max_speed_rpm=1e9,
    )


@pytest.mark.parametrize("joint", JOINTS)
def test_motor_check_boundaries(result: Estimate, joint: str) -> None:
    exact = _fitting(result, joint)
    # Exactly enough peak and continuous torque, unlimited speed: passes with 0 % margins.
    check = check_motor(result, DUTY, exact, joint)
    assert check.checks["peak_torque_nm"].passes
    assert check.checks["peak_torque_nm"].margin_percent == pytest.approx(0.0, abs=1e-9)
    assert check.checks["cycle_rms_torque_nm"].passes
    assert not check_motor(
        result, DUTY, replace(exact, peak_torque_nm=exact.peak_torque_nm * 0.999), joint
    ).passes
    assert (
        not check_motor(
            result, DUTY, replace(exact, continuous_torque_nm=exact.continuous_torque_nm * 0.999), joint
        )
        .checks["cycle_rms_torque_nm"]
        .passes
    )
    speed_need = check.checks["speed_rpm"].need
    assert speed_need == pytest.approx(result.joints[joint].peak_speed_deg_s * 120 / 6.0, rel=1e-3)
    slow = replace(exact, max_speed_rpm=speed_need * 0.999, peak_torque_nm=exact.peak_torque_nm * 100)
    assert not check_motor(result, DUTY, slow, joint).checks["speed_rpm"].passes


def test_reflected_rotor_inertia_adds_torque(result: Estimate) -> None:
    base = Motor("m", 5.0, 10.0, 50_000.0, gear_ratio=120.0, rotor_inertia_kg_m2=0.0)
    heavy = replace(base, rotor_inertia_kg_m2=1e-3)
    # Independently: the extensor torque the motor gives is load / (n eta) minus J n qdd (the
    # rotor speeds up as the joint extends, q decreasing), peak and cycle RMS.
    t, m, _ = _dense(result)
    sc = result.scenario
    alpha = sc.motion_at(t).qdd[:, 2]
    load = 0.5 * 1.3 / (120.0 * 0.9)
    torque = m[:, 2] * load - 1e-3 * 120.0 * alpha
    need = np.max(np.abs(torque))
    light = check_motor(result, DUTY, base, "hip").checks["peak_torque_nm"].need
    assert need > light  # accelerating the rotor costs torque at the peak
    stand = gravity_moments(sc.chain, sc.standing.q[None])[0, 2] * load
    seat = gravity_moments(sc.chain, sc.seated.q[None])[0, 2] * load
    c = cycle(result, DUTY)
    rms = np.sqrt(
        (2 * np.trapezoid(torque**2, t) + stand**2 * 45.0 + seat**2 * c.sitting_dwell_s) / c.period_s
    )
    assert check_motor(result, DUTY, heavy, "hip").checks["cycle_rms_torque_nm"].need == pytest.approx(
        rms, rel=1e-4
    )
    assert check_motor(result, DUTY, heavy, "hip").checks["peak_torque_nm"].need == pytest.approx(
        need, rel=1e-4
    )


def test_torque_speed_limit(result: Estimate) -> None:
    # Just enough peak torque at standstill fails once the speed eats into it.
    exact = _fitting(result, "knee")
    need_rpm = check_motor(result, DUTY, exact, "knee").checks["speed_rpm"].need
    limited = replace(exact, max_speed_rpm=need_rpm * 1.05)
    check = check_motor(result, DUTY, limited, "knee")
    assert check.checks["speed_rpm"].passes
    assert not check.checks["torque_speed"].passes
    assert pytest.approx(9.5493, rel=1e-4) == RPM_PER_RAD_S


def test_smallest_passing(result: Estimate) -> None:
    motors = [
        Motor("big", 2.0, 6.0, 9000.0, 120.0),
        Motor("medium", 0.6, 3.0, 9000.0, 120.0),
        Motor("tiny", 0.01, 0.05, 9000.0, 120.0),
    ]
    assert smallest_passing(result, DUTY, motors) == {"ankle": "medium", "knee": "medium", "hip": "medium"}


def test_csv_rows_refused_line_by_line() -> None:
    text = (
        "name,continuous_torque_nm,peak_torque_nm,max_speed_rpm,gear_ratio,rotor_inertia_kg_m2\n"
        "ok,0.3,2.5,6000,100,\n"
        "letters,0.3,lots,6000,100,\n"
        "\n"
        "weak,0.5,0.4,6000,100,\n"
        "slow,0.3,2.5,-1,100,\n"
        "fine,0.2,1.5,8000,120,2e-5\n"
    )
    motors, problems = motors_from_csv(text)
    assert [m.name for m in motors] == ["ok", "fine"]
    assert motors[1].rotor_inertia_kg_m2 == 2e-5
    fields = [p.field for p in problems]
    assert fields == ["file.line_3.peak_torque_nm", "file.line_5", "file.line_6.max_speed_rpm"]
    assert "continuous_torque_nm must not exceed peak_torque_nm" in problems[1].message
    _, header = motors_from_csv("name,torque\nx,1\n")
    assert header[0].field == "file.line_1"
    assert "missing continuous_torque_nm" in header[0].message
    assert "unknown torque" in header[0].message
    assert motors_from_csv("")[1][0].field in ("file", "file.line_1")


def test_the_contract_motor_is_the_domain_motor_field_for_field() -> None:
    # to_motor, and the simulation's rated motors the other way, convert by field name.
    assert list(MotorIn.model_fields) == [f.name for f in fields(Motor)]
    motor = MotorIn(
        name="EC45", continuous_torque_nm=0.3, peak_torque_nm=2.5, max_speed_rpm=6000.0, gear_ratio=100.0
    )
    assert to_motor(motor) == Motor("EC45", 0.3, 2.5, 6000.0, 100.0, 0.9, 0.0, None)
    assert to_motor(motor.model_copy(update={"max_power_w": 200.0})).max_power_w == 200.0


def test_the_duty_cycle_carries_the_device(result: Estimate) -> None:
    from estimator.device import Device, DevicePart
    from estimator.mechanics.dynamics import Chain, centre_of_mass

    exo = Device(
        kind="exoskeleton", parts=(DevicePart("thigh", 3.0, 0.2, 0.03), DevicePart("hat", 6.0, 0.1, 0.05))
    )
    wearing = estimate(replace(result.request, device=exo))
    alone, worn = cycle(result, DUTY), cycle(wearing, DUTY)
    for name in JOINTS:
        assert worn.rated_cycle_rms_torque_nm[name] > alone.rated_cycle_rms_torque_nm[name]
    # Rest to rest, the work done lifts the patient and the device: the worn chain's weight,
    # the device's parts added to the patient's own links by hand.
    sc = wearing.scenario
    assert sc.worn is not None
    patient = Chain.from_body(sc.worn.patient)
    thigh_com = sc.worn.patient.thigh.length_m - 0.2  # from the knee
    lumped = Chain(
        mass=patient.mass + np.array([0.0, 6.0, 6.0]),
        length=patient.length,
        com=(patient.mass * patient.com + np.array([0.0, 6.0 * thigh_com, 6.0 * 0.1]))
        / (patient.mass + np.array([0.0, 6.0, 6.0])),
        inertia=patient.inertia,  # the potential energy needs no inertia
    )
    com = centre_of_mass(lumped, np.stack([sc.seated.q, sc.standing.q]))
    lift = 9.80665 * float(np.sum(lumped.mass)) * float(com[1, 1] - com[0, 1])
    net = sum(worn.positive_work_j.values()) + sum(worn.negative_work_j.values())
    assert net == pytest.approx(lift, rel=0.05)
    # A motor with just the knee's peak the patient alone needs passes alone, fails wearing it.
    big = Motor("big", 1e9, 1e9, 1e9, 120.0, 1.0, 0.0)
    need = check_motor(result, DUTY, big, "knee").checks["peak_torque_nm"].need
    assert check_motor(wearing, DUTY, big, "knee").checks["peak_torque_nm"].need > 1.02 * need
    just = replace(big, peak_torque_nm=1.001 * need)
    assert check_motor(result, DUTY, just, "knee").passes
    assert not check_motor(wearing, DUTY, just, "knee").passes


def test_shaft_needs_by_hand() -> None:
    # Phase 1: 1 s of a constant 2 N*m at 100 rad/s; phase 2: 2 s of a torque growing as
    # 3 t (t from 0), at 200 rad/s, in a batch of two rises, the second at half the torque
    # of phase 2. Simpson's rule is exact for t^2: the phases' squared integrals are 4 and
    # 9 * 8 / 3 = 24 (6 for the second rise).
    motor = Motor("m", 1.0, 10.0, 6000.0, 1.0, max_power_w=2000.0)
    s = np.linspace(0.0, 1.0, 9)
    top = motor.max_speed_rpm / RPM_PER_RAD_S  # [rad/s]
    duty = DutyCycle(rises_per_hour=360.0, standing_dwell_s=2.0)  # a 10 s cycle, 2 s standing
    samples = ShaftSamples(
        torque=[np.full((1, 9), 2.0), np.array([[3.0], [1.5]]) * (2.0 * s)],
        omega=[np.full((1, 9), 100.0), np.full((2, 9), 200.0)],
        time=[s, 2.0 * s],
        still=(np.asarray(0.5), np.asarray(1.0)),
        duration_s=np.array([3.0, 3.0]),
    )
    needs = shaft_needs(samples, motor, duty)
    # Moving twice (the sit-down), standing 2 s at 0.5, sitting 10 - 6 - 2 = 2 s at 1.
    rms = np.sqrt((2.0 * np.array([4.0 + 24.0, 4.0 + 6.0]) + 0.25 * 2.0 + 1.0 * 2.0) / 10.0)
    np.testing.assert_allclose(needs["cycle_rms_torque_nm"], rms, rtol=1e-14)
    np.testing.assert_array_equal(needs["peak_torque_nm"], [6.0, 3.0])
    np.testing.assert_allclose(needs["speed_rpm"], [200.0 * RPM_PER_RAD_S] * 2, rtol=1e-15)
    # The largest share: phase 2's end, 6 N*m of 10 (1 - 200 / top), or phase 1's 2 of 10 (1 - 100 / top).
    share = np.array([6.0, 3.0]) / (10.0 * (1.0 - 200.0 / top))
    np.testing.assert_allclose(needs["torque_speed"], np.maximum(share, 2.0 / (10.0 * (1.0 - 100.0 / top))))
    np.testing.assert_array_equal(needs["power_w"], [1200.0, 600.0])
    # No time left to sit: no cycle RMS; one rise of the batch is the rise alone, bit for bit.
    longer = replace(samples, duration_s=np.array([3.0, 5.0]))
    assert np.isnan(shaft_needs(longer, motor, duty)["cycle_rms_torque_nm"][1])
    one = replace(
        samples, torque=[samples.torque[0][0], samples.torque[1][1]], omega=[w[0] for w in samples.omega]
    )
    alone = shaft_needs(replace(one, duration_s=np.asarray(3.0)), motor, duty)
    for name, need in alone.items():
        assert need == needs[name][1], name
