"""Force plates: the measured floor force and its moment about the ankle, and bottom-up moments.

Read from an OpenSim external-loads motion (per plate ``<p>_vx``, ``<p>_vy``, ``<p>_px``, and
the free moment ``<p>_mz`` or OpenSim's ``ground_torque_z`` naming; ground x forward, y up, z
to the right; one or more plates added) or a sagittal CSV (``time_s``, ``grf_x_n``,
``grf_z_n``, ``cop_x_m``). The floor is at height 0 of the file's frame; the ankle joint
centre's position in that frame (``ankle_x_m`` forward, ``ankle_z_m`` up) comes with it.

Bottom-up moments. The feet are massless and fixed, so with the floor's wrench on the feet
(force F, moment tau about the ankle, counter-clockwise seen with x forward and z up) every
joint's moment is linear in that wrench. Changing the wrench from the one the kinematics
imply (the top-down solution, :func:`estimator.mechanics.dynamics.floor_force`, whose moment about the
ankle is the plantarflexor moment) to the measured one changes each joint's moment by the
change of the floor's moment about that joint, delta_j = delta_tau + (r_ankle - r_j) x delta_F,
with the joint's sign: ankle +, knee -, hip + (docs/design/physics.md's plantarflexor, extensor,
extensor). That is OpenSim's Inverse Dynamics with the plates applied: the measured wrench
enters at the feet and the residual, the measured minus the implied wrench, is what the
kinematics and segment table could not account for.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass

import numpy as np

from estimator.errors import InputError
from estimator.mechanics.dynamics import Chain, FloatArray, floor_force, joint_positions


@dataclass(frozen=True)
class FloorWrench:
    """The measured floor force on both feet and its moment about the ankle."""

    #: On the file's own time axis; ndarray (n,). [s]
    time_s: FloatArray
    #: Forward and upward force of the floor, all plates; ndarray (n, 2). [N]
    force_n: FloatArray
    #: Its moment about the ankle joint centre, counter-clockwise seen with x forward and z up
    #: (the plantarflexor moment the feet need); ndarray (n,). [N*m]
    ankle_moment_nm: FloatArray


def _fail(column: str, message: str) -> InputError:
    return InputError(f"forces.{column}", message)


def _columns(text: str) -> tuple[list[str], FloatArray]:
    lines = text.splitlines()
    end = next((i for i, line in enumerate(lines) if line.strip().lower() == "endheader"), None)
    body = "\n".join(lines if end is None else lines[end + 1 :])
    delimiter = "\t" if "\t" in body else ","
    rows = [r for r in csv.reader(io.StringIO(body), delimiter=delimiter) if any(c.strip() for c in r)]
    if len(rows) < 2:
        raise _fail("file", "the forces file has no rows")
    header = [c.strip() for c in rows[0]]
    values = np.full((len(rows) - 1, len(header)), np.nan)
    for r, cells in enumerate(rows[1:]):
        for c, cell in enumerate(cells[: len(header)]):
            try:
                values[r, c] = float(cell)
            except ValueError:
                raise _fail(header[c], f"{cell.strip()!r} on data row {r + 1} is not a number") from None
    return header, values


def read_forces(text: str, ankle_x_m: float, ankle_z_m: float, x_backward: bool = False) -> FloorWrench:
    """Return the floor wrench of an external-loads motion or a sagittal CSV.

    Raises
    ------
    InputError
        Naming the ``forces`` part and the column: no plates, non-numbers, non-finite
        values, time that does not increase, no vertical force.
    """
    header, v = _columns(text)
    col = {name: v[:, i] for i, name in enumerate(header)}
    time_name = "time" if "time" in col else "time_s"
    if time_name not in col:
        raise _fail("time", "the forces file needs a time (or time_s) column")
    t = col[time_name]
    sign = -1.0 if x_backward else 1.0
    ax = sign * ankle_x_m
    if {"grf_x_n", "grf_z_n", "cop_x_m"} <= col.keys():
        fx, fz = sign * col["grf_x_n"], col["grf_z_n"]
        moment = (sign * col["cop_x_m"] - ax) * fz + ankle_z_m * fx
        used = ["grf_x_n", "grf_z_n", "cop_x_m"]
    else:
        plates = [n[: -len("_vx")] for n in header if n.endswith("_vx")]
        plates = [p for p in plates if {f"{p}_vy", f"{p}_px"} <= col.keys()]
        if not plates:
            raise _fail(
                "file",
                "no plate found: an OpenSim external-loads file needs <plate>_vx, _vy, _px (and _py), "
                "a CSV time_s, grf_x_n, grf_z_n, cop_x_m",
            )
        fx, fz, moment, used = np.zeros_like(t), np.zeros_like(t), np.zeros_like(t), []
        for p in plates:
            names = (f"{p}_mz", p.replace("force", "torque", 1) + "_z")
            free = next((n for n in names if n in col), None)
            px, py = sign * col[f"{p}_px"], col.get(f"{p}_py", np.zeros_like(t))
            vx, vy = sign * col[f"{p}_vx"], col[f"{p}_vy"]
            mz = sign * col[free] if free else 0.0
            fx, fz = fx + vx, fz + vy
            moment = moment + (px - ax) * vy - (py - ankle_z_m) * vx + mz
            used += [f"{p}_vx", f"{p}_vy", f"{p}_px", *([free] if free else [])]
    for name in (time_name, *used):
        bad = np.flatnonzero(~np.isfinite(col[name]))
        if bad.size:
            raise _fail(name, f"data row {bad[0] + 1} is empty or not finite")
    if np.any(np.diff(t) <= 0.0):
        raise _fail(time_name, "time must increase from one row to the next")
    vertical = used[1]
    if np.max(fz) <= 0.0:
        raise _fail(vertical, "the plates carry no vertical force: is the foot on them, and y (z) up?")
    return FloorWrench(t, np.stack([fx, fz], axis=-1), moment)


def check_against(wrench: FloorWrench, start_s: float, end_s: float, foot_length_m: float) -> None:
    """Refuse forces that do not cover the motion, or whose centre of pressure is far from the ankle."""
    t = wrench.time_s
    if t[0] > start_s + 1e-9 or t[-1] < end_s - 1e-9:
        raise _fail(
            "time",
            f"the forces run {t[0]:.3f}-{t[-1]:.3f} s; the motion needs {start_s:.3f}-{end_s:.3f} s",
        )
    loaded = wrench.force_n[:, 1] > 0.1 * np.max(wrench.force_n[:, 1])
    cop = wrench.ankle_moment_nm[loaded] / wrench.force_n[loaded, 1]
    if np.min(np.abs(cop)) > foot_length_m:
        raise InputError(
            "ankle_x_m",
            f"every centre of pressure lies over {foot_length_m:.2f} m (a foot's length) from the ankle "
            f"(nearest {np.min(np.abs(cop)):.2f} m): is the ankle in the forces' frame, forward as x?",
        )


#: Sign of each joint's moment against the floor's moment about it: plantarflexor, extensor, extensor.
JOINT_SIGN = np.array([1.0, -1.0, 1.0])


def bottom_up(
    top_down_nm: FloatArray,
    implied_n: FloatArray,
    joints_m: FloatArray,
    measured_n: FloatArray,
    measured_ankle_nm: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return bottom-up moments (..., n, 3), residual force (..., n, 2) and ankle moment (..., n).

    ``joints_m`` (..., n, 3, 2) holds ankle, knee and hip positions relative to the ankle [m];
    ``top_down_nm`` (..., n, 3) the kinematics-only moments, whose ankle column is the implied
    floor moment about the ankle; ``implied_n`` (..., n, 2) the implied floor force; the
    measured force (n, 2) and moment (n,) broadcast over any leading axes (noise draws).
    """
    d_force = measured_n - implied_n
    d_ankle = measured_ankle_nm - top_down_nm[..., 0]
    arm = joints_m[..., :1, :] - joints_m  # (..., n, 3, 2): from each joint to the ankle
    d_joint = d_ankle[..., None] + arm[..., 0] * d_force[..., None, 1] - arm[..., 1] * d_force[..., None, 0]
    return top_down_nm + JOINT_SIGN * d_joint, d_force, d_ankle


def plated_moments(
    chain: Chain,
    q: FloatArray,
    qd: FloatArray,
    qdd: FloatArray,
    gravity: float,
    top_down_nm: FloatArray,
    measured: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return :func:`bottom_up`'s moments and residuals for motion ``q, qd, qdd`` (..., n, 3) [rad].

    ``top_down_nm`` (..., n, 3) are that motion's kinematics-only moments [N*m] and ``measured``
    (n, 3) the measured floor force x, z [N] and moment about the ankle [N*m].
    """
    implied = floor_force(chain, q, qd, qdd, gravity)
    joints = joint_positions(chain, q)[..., :3, :]
    return bottom_up(top_down_nm, implied, joints, measured[:, :2], measured[:, 2])
