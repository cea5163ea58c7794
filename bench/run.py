"""Measurements: figures printed beside their budgets, never asserted (`make bench`).

Budgets (issue 17) are printed as ``[budget ...: met]`` or ``missed``. Sections:
- estimate: in-process time of one default estimate beside Pinocchio's RNEA called sample
  by sample in a Python loop on the same motion samples, interleaved in rounds (budget:
  the estimate at least 5x faster);
- crosscheck: the Pinocchio cross-check's time beside the numpy estimate's;
- simulate: one default closed-loop simulation (issue 19: motors at the rating,
  computed_torque, 1 kHz) beside the estimate it starts from, interleaved in rounds
  (budget: the simulation at most 0.5 s);
- batch: 10,000 table patients as one array batch beside 10,000 single estimates,
  interleaved (a batch, then a fifth of the singles) (budget: 30x);
- sweep: a million-patient population sweep, chunked, its time and the process's peak
  memory (budget: under 30 s, the same worst case as the scaling-law answer);
- law: cold derivation time of the closed-form law per table and sex;
- population: a 50 x 50 population answer beside the brute-force grid it replaces;
- envelope: worst closed-form error over a dense sweep of the validity envelope;
- defaults: the default patient's per-leg peak moments per kg;
- fit: one device fit in-process (issue 27: the default man wearing a 12 kg knee-hip
  exoskeleton with two example drives, no closed loop), the minimum over repeats beside
  the estimate it contains (budget: under 10 ms).
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import time
from collections.abc import Callable

import numpy as np

from estimator.estimate import closed_form
from estimator.estimate.compute import cross_check, estimate
from estimator.estimate.envelope import DURATION_RANGE_S, HEIGHT_RANGE_M
from estimator.estimate.inputs import EstimateInput
from estimator.joints import JOINTS
from estimator.motion.trajectory import TRAJECTORIES

TABLES = [
    ("de_leva_1996", "female"),
    ("de_leva_1996", "male"),
    ("winter_2009", "female"),
    ("winter_2009", "male"),
]


def budget(met: bool, text: str) -> str:
    """Return ``[budget text: met]`` or ``[budget text: missed]``."""
    return f"[budget {text}: {'met' if met else 'missed'}]"


def _median_seconds(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def bench_estimate(repeat: int, rounds: int = 30) -> None:
    """One estimate beside RNEA sample by sample, interleaved in ``rounds`` (the machine drifts).

    Each round times ``repeat // 10`` estimates and three RNEA passes and takes their
    medians; the ratio printed is the median of the rounds' ratios, with their range.
    """
    from estimator.mechanics import engine

    request = EstimateInput(75.0, 1.75, "male")
    result = estimate(request)  # warm: law derived and cached
    p1, p2 = result.phases
    q, qd, qdd = (
        np.concatenate([getattr(p1.samples, k), getattr(p2.samples, k)]) for k in ("q", "qd", "qdd")
    )
    model = engine.build_model(engine.links(result.body))

    def rnea_pass() -> object:
        return engine.rnea_moments(model, q, qd, qdd)

    rnea_pass()  # warm: engine imported
    for _ in range(50):
        estimate(request)
    ours, theirs = [], []
    for _ in range(rounds):
        ours.append(_median_seconds(lambda: estimate(request), max(repeat // 10, 5)))
        theirs.append(_median_seconds(rnea_pass, 3))
    ratios = sorted(t / o for o, t in zip(ours, theirs, strict=True))
    print(
        f"estimate   one default estimate in-process: {statistics.median(ours) * 1e3:.3f} ms; "
        f"pinocchio.rnea sample by sample on its {len(q)} motion samples: "
        f"{statistics.median(theirs) * 1e3:.2f} ms (ratio {statistics.median(ratios):.1f}, rounds "
        f"{ratios[0]:.1f}-{ratios[-1]:.1f}; {rounds} interleaved rounds) "
        + budget(statistics.median(ratios) >= 5.0, "ratio >= 5")
    )


def bench_simulate(rounds: int = 7) -> None:
    """The default simulation beside the default estimate, alternating, over ``rounds``."""
    from estimator.simulate import rated_motor, simulate

    request = EstimateInput(75.0, 1.75, "male")
    result = estimate(request)
    motors = {j: rated_motor(result, j) for j in JOINTS}

    def one() -> object:
        return simulate(estimate(request), motors)

    one()  # warm: engine imported
    sims, ests = [], []
    for _ in range(rounds):
        sims.append(_timed(one))
        ests.append(_median_seconds(lambda: estimate(request), 20))
    sims.sort()
    print(
        f"simulate   one default simulation (rated motors, computed_torque, 1 kHz): "
        f"{statistics.median(sims):.3f} s (rounds {sims[0]:.3f}-{sims[-1]:.3f}), beside the estimate's "
        f"{statistics.median(ests) * 1e3:.2f} ms; {rounds} alternating rounds "
        + budget(statistics.median(sims) <= 0.5, "at most 0.5 s")
    )


def bench_batch(patients: int, rounds: int = 5) -> None:
    """A batch beside the same patients one by one, interleaved: a batch, then a slice of singles.

    Every patient is estimated once alone over the ``rounds`` slices; the batch time is the
    median of its ``rounds`` runs.
    """
    from estimator.estimate.compute import estimate_table_patients

    rng = np.random.default_rng(1)
    mass, height = rng.uniform(30.0, 250.0, patients), rng.uniform(1.2, 2.1, patients)
    durations = rng.uniform(0.3, 5.0, (patients, 2))
    template = EstimateInput(75.0, 1.75, "male")
    estimate_table_patients(template, mass[:10], height[:10], durations[:10])  # warm
    singles = [
        EstimateInput(float(m), float(h), "male", phase1_duration_s=float(t1), phase2_duration_s=float(t2))
        for m, h, (t1, t2) in zip(mass, height, durations, strict=True)
    ]
    together, one_by_one = [], 0.0
    for part in np.array_split(np.arange(patients), rounds):
        together.append(_timed(lambda: estimate_table_patients(template, mass, height, durations)))
        t = time.perf_counter()
        for i in part.tolist():
            estimate(singles[i])
        one_by_one += time.perf_counter() - t
    batch = statistics.median(together)
    print(
        f"batch      {patients} patients as one array batch: {batch * 1e3:.0f} ms; as {patients} "
        f"single estimates: {one_by_one:.2f} s (ratio {one_by_one / batch:.0f}; {rounds} interleaved rounds) "
        + budget(one_by_one / batch >= 30.0, "ratio >= 30")
    )


def bench_sweep(heights: int, masses: int) -> None:
    import resource

    from estimator.sizing.population import EXHAUSTIVE_CHUNK, Population, exhaustive, size

    population = Population(mass_range_kg=(40.0, 140.0), height_range_m=(1.5, 2.0), sexes=("female", "male"))
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    t = time.perf_counter()
    brute = exhaustive(population, heights=heights, masses=masses)
    seconds = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    agree = max(abs(brute.peak_nm[j] / size(population).peak_nm[j] - 1.0) for j in JOINTS)
    print(
        f"sweep      {brute.patients:,} patients ({masses} masses x {heights} heights x 2 sexes), "
        f"chunks of {EXHAUSTIVE_CHUNK}: {seconds:.1f} s ({seconds / brute.patients * 1e6:.1f} us per "
        f"patient); peak RSS {peak:.0f} MB (before {before:.0f} MB); worst case differs from "
        f"the scaling-law answer by {agree:.1e} "
        + budget(seconds < 30.0 and agree == 0.0, "under 30 s, same answer")
    )


def _timed(fn: Callable[[], object]) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def bench_cross_check(repeat: int) -> None:
    request = EstimateInput(75.0, 1.75, "male")
    result = estimate(request)
    check = cross_check(result)  # warm: engine imported once
    ours = _median_seconds(lambda: estimate(request), repeat)
    theirs = _median_seconds(lambda: cross_check(result), max(repeat // 10, 5))
    print(
        f"crosscheck Pinocchio RNEA on {check.samples} samples: {theirs * 1e3:.2f} ms, numpy estimate "
        f"{ours * 1e3:.2f} ms (ratio {theirs / ours:.1f}); "
        f"max |difference| {check.max_abs_difference_nm:.2e} N*m"
    )


def bench_population(brute: bool) -> None:
    from estimator.sizing.population import Population, size

    population = Population(mass_range_kg=(40.0, 140.0), height_range_m=(1.5, 2.0), sexes=("female", "male"))
    size(population, heights=5, masses=5)  # warm caches
    t = time.perf_counter()
    answer = size(population, heights=50, masses=50)
    fast = time.perf_counter() - t
    line = f"population 50 x 50 masses and heights, 2 sexes: {fast * 1e3:.0f} ms"
    if brute:
        t = time.perf_counter()
        best = 0.0
        for m in np.linspace(40.0, 140.0, 50):
            for h in np.linspace(1.5, 2.0, 50):
                for sex in ("female", "male"):
                    best = max(best, estimate(EstimateInput(float(m), float(h), sex)).joints["knee"].peak_nm)
        slow = time.perf_counter() - t
        agree = abs(best - answer.peak_nm["knee"]) / best
        line += f"; brute-force grid of 5000 single estimates {slow:.1f} s "
        line += f"(ratio {slow / fast:.0f}; knee differs {agree:.1e}) " + budget(
            agree == 0.0, "equal to brute force"
        )
    print(line)


def bench_law() -> None:
    from estimator.estimate import compute as estimate_module
    from estimator.motion import unit_rise

    for table, sex in TABLES:
        closed_form.derive.cache_clear()
        estimate_module._table_rise.cache_clear()
        unit_rise.unit_rise.cache_clear()
        t = time.perf_counter()
        estimate(EstimateInput(75.0, 1.75, sex, table))
        cold = time.perf_counter() - t
        print(
            f"law        {table:13s} {sex:6s} first estimate incl. law, envelopes and unit rise: "
            f"{cold * 1e3:.0f} ms"
        )


def bench_envelope(points: int) -> None:
    heights = np.linspace(*HEIGHT_RANGE_M, points)
    durations = np.geomspace(*DURATION_RANGE_S, points + 2)
    for trajectory, (table, sex) in itertools.product(TRAJECTORIES, TABLES):
        worst, where, count = 0.0, "", 0
        for h, t1, t2 in itertools.product(heights, durations, durations):
            result = estimate(
                EstimateInput(
                    75.0,
                    float(h),
                    sex,
                    table,
                    phase1_duration_s=float(t1),
                    phase2_duration_s=float(t2),
                    trajectory=trajectory,
                )
            )
            count += 1
            for j in JOINTS:
                err = abs(result.closed_form.peak_nm[j] - result.joints[j].peak_nm) / result.joints[j].peak_nm
                if err > worst:
                    worst, where = err, f"{j} H={h:.2f} T1={t1:.2f} T2={t2:.2f}"
        print(
            f"envelope   {trajectory:18s} {table:13s} {sex:6s} worst law error {100 * worst:.4f} % "
            f"(budget 0.1 %) over {count} patients ({where})"
        )


def bench_defaults() -> None:
    for sex in ("male", "female"):
        r = estimate(EstimateInput(75.0, 1.75, sex))
        per_leg = {j: r.joints[j].peak_nm / 2 / 75.0 for j in JOINTS}
        text = ", ".join(f"{j} {v:.3f}" for j, v in per_leg.items())
        print(f"defaults   75 kg 1.75 m {sex:6s} per leg [N*m/kg]: {text}")


#: New patients the cold fit is timed on (the device's technician fits a new one each time).
FIT_NEW_PATIENTS = 50


def bench_fit(repeat: int) -> None:
    """Device fits of new patients (cold: median and max) and of the one fitted before (warm, min)."""
    import timeit

    from estimator.device import Device, DevicePart
    from estimator.fit import DeviceProfile, JointActuators, fit
    from estimator.sizing.duty import DutyCycle, Motor

    # docs/validation_device.py's Indego split, to 12 kg; our example drive, not a datasheet.
    device = Device(
        kind="exoskeleton",
        parts=(DevicePart("hat", 3.0, 0.05), DevicePart("thigh", 3.3, 0.15), DevicePart("shank", 1.2, 0.15)),
    )
    drive = Motor("drive", 0.6, 2.5, 10_000.0, 120.0, 0.85, rotor_inertia_kg_m2=3.3e-5)
    profile = DeviceProfile(device, {"knee": JointActuators(drive), "hip": JointActuators(drive)})
    patient, duty = EstimateInput(75.0, 1.75, "male"), DutyCycle(rises_per_hour=20.0)
    answer = fit(profile, patient, duty)  # the first ever: modules and tables loaded
    # Each a patient never seen: their unit rises and worn law are derived in the fit.
    rng = np.random.default_rng(27)
    cold = []
    for _ in range(FIT_NEW_PATIENTS):
        new = EstimateInput(float(rng.uniform(50.0, 110.0)), float(rng.uniform(1.5, 1.9)), "male")
        t = time.perf_counter()
        fit(profile, new, duty)
        cold.append(time.perf_counter() - t)
    median, worst = statistics.median(cold), max(cold)
    print(
        f"fit        one device fit of a new patient in-process (50-110 kg, 1.5-1.9 m, 12 kg knee-hip "
        f"exoskeleton, 2 drives): median {median * 1e3:.1f} ms, max {worst * 1e3:.1f} ms over "
        f"{FIT_NEW_PATIENTS} patients " + budget(median < 0.010, "under 10 ms")
    )
    request = profile.worn_by(patient, 1.0)
    fits = min(timeit.repeat(lambda: fit(profile, patient, duty), number=1, repeat=repeat))
    alone = min(timeit.repeat(lambda: estimate(request), number=1, repeat=repeat))
    print(
        f"fit warm   the 75 kg man fitted again (his unit rises and worn law cached): "
        f"{fits * 1e3:.2f} ms (min of {repeat}; {'fits' if answer.fits else 'does not fit'}), of which its "
        f"estimate {alone * 1e3:.2f} ms"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=300)
    parser.add_argument("--envelope-points", type=int, default=10)
    parser.add_argument("--batch", type=int, default=10_000)
    parser.add_argument("--sweep-heights", type=int, default=500)
    parser.add_argument("--sweep-masses", type=int, default=1000)
    parser.add_argument("--no-brute", action="store_true", help="skip the slow brute-force population grid")
    args = parser.parse_args()
    bench_estimate(args.repeat)
    bench_cross_check(args.repeat)
    bench_simulate()
    bench_batch(args.batch)
    bench_sweep(args.sweep_heights, args.sweep_masses)
    bench_law()
    bench_population(not args.no_brute)
    bench_defaults()
    bench_fit(args.repeat)
    bench_envelope(args.envelope_points)


if __name__ == "__main__":
    main()
