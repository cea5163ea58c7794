"""A recorded rise read from a file: a CSV of joint angles or segment tilts, or an OpenSim motion.

Input: joint angles (our names and signs) or segment tilts from vertical, against time,
from a CSV or an OpenSim ``.mot``/``.sto`` file. Bad files are refused with the line and
column: missing columns, non-numbers, time that does not increase, gaps, angles out of
range, too short. Nothing read is kept: the file's content lives only for the request.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import NDArray

from estimator.errors import InputError
from estimator.mechanics.dynamics import FloatArray
from estimator.recorded.trunk import TrunkAngles, hat_tilt
from estimator.spreadsheet import delimiter_of, number, too_many_cells

MIN_DURATION_S: Final = 0.5
MIN_SAMPLES: Final = 20
#: A time step this many times the median one is a gap in the recording.
GAP_FACTOR: Final = 3.0
#: Anatomical ranges of the joint angles (the request limits). [deg]
RANGES_DEG: Final = {
    "ankle_dorsiflexion_deg": (-30.0, 60.0),
    "knee_flexion_deg": (-10.0, 160.0),
    "hip_flexion_deg": (-30.0, 180.0),
}
ANGLE_COLUMNS: Final = tuple(RANGES_DEG)
TILT_COLUMNS: Final = ("shank_tilt_deg", "thigh_tilt_deg", "hat_tilt_deg")
MOT_COLUMNS: Final = ("ankle_dorsiflexion", "knee_flexion", "hip_flexion")
#: OpenSim full-body coordinates (gait2392, Rajagopal 2016 and descendants) that are read.
#: Per side: hip flexion and knee angle (required), shoulder and elbow flexion (optional).
OPENSIM_SIDED: Final = ("hip_flexion", "knee_angle")
OPENSIM_ARMS: Final = ("arm_flex", "elbow_flex")
SIDES: Final = ("mean", "r", "l")


@dataclass(frozen=True)
class Recording:
    """A recorded rise as read."""

    #: Strictly increasing; ndarray (n,). [s]
    time_s: FloatArray
    #: Ankle dorsiflexion, knee flexion, hip flexion; ndarray (n, 3). [rad]
    angles: FloatArray
    #: The file line of each sample, for messages; ndarray (n,).
    lines: NDArray[np.int_]


def _fail(line: int | None, message: str, column: str | None = None) -> InputError:
    where = "file" if line is None else f"file.line_{line}" + (f".{column}" if column else "")
    return InputError(where, message)


def from_tilts(shank: FloatArray, thigh: FloatArray, hat: FloatArray) -> FloatArray:
    """Return joint angles from segment tilts.

    docs/design/physics.md: thigh = ankle - knee, HAT = thigh + hip.
    """
    return np.stack([shank, shank - thigh, hat - thigh], axis=-1)


def _rows(text: str, start_line: int, delimiter: str | None) -> tuple[list[str], list[tuple[int, list[str]]]]:
    body = io.StringIO(text)
    reader = csv.reader(body, delimiter=delimiter) if delimiter else csv.reader(body)
    header: list[str] | None = None
    rows: list[tuple[int, list[str]]] = []
    for cells in reader:
        line = start_line + reader.line_num - 1
        if not any(c.strip() for c in cells):
            continue
        if header is None:
            header = [c.strip() for c in cells]
            continue
        rows.append((line, cells))
    if header is None:
        raise _fail(None, "the file is empty")
    return header, rows


def _table(
    header: list[str], rows: list[tuple[int, list[str]]], names: tuple[str, ...], delimiter: str | None = None
) -> tuple[FloatArray, FloatArray, NDArray[np.int_]]:
    index = {name: header.index(name) for name in ("time_s", *names)}
    values = np.empty((len(rows), len(index)))
    for r, (line, cells) in enumerate(rows):
        if len(cells) < len(header):
            raise _fail(line, f"has {len(cells)} cells; the header names {len(header)}")
        if delimiter is not None and any(c.strip() for c in cells[len(header) :]):
            raise _fail(line, too_many_cells(len(cells), len(header), delimiter))
        for c, (name, i) in enumerate(index.items()):
            try:
                values[r, c] = number(cells[i], delimiter or ",")
            except ValueError:
                raise _fail(line, f"{cells[i].strip()!r} is not a number", name) from None
            if not math.isfinite(values[r, c]):
                raise _fail(line, "must be a finite number", name)
    return values[:, 0], values[:, 1:], np.array([line for line, _ in rows])


def read_csv(text: str) -> Recording:
    """Return the recording in a CSV: ``time_s`` and three joint angles or three tilts [deg].

    Comma-separated, or semicolon-separated with decimal commas (:mod:`estimator.spreadsheet`).

    Raises
    ------
    InputError
        With the file line: missing columns, non-numbers, non-increasing time, gaps,
        angles outside the anatomical ranges, or too short a recording.
    """
    delimiter = delimiter_of(text)
    header, rows = _rows(text, 1, delimiter)
    if "time_s" not in header:
        raise _fail(1, "the header has no time_s column", "time_s")
    if all(c in header for c in ANGLE_COLUMNS):
        t, values, lines = _table(header, rows, ANGLE_COLUMNS, delimiter)
        angles = values
    elif all(c in header for c in TILT_COLUMNS):
        t, values, lines = _table(header, rows, TILT_COLUMNS, delimiter)
        angles = from_tilts(values[:, 0], values[:, 1], values[:, 2])
    else:
        raise _fail(
            1,
            "the header needs time_s and either "
            + ", ".join(ANGLE_COLUMNS)
            + " or "
            + ", ".join(TILT_COLUMNS),
        )
    return _checked(t, angles, lines)


def read_mot(text: str, sex: str | None = None, side: str = "mean") -> Recording:
    """Return the recording in an OpenSim motion or storage file.

    The header runs to ``endheader``; ``inDegrees=no`` means radians. Columns ``time`` and
    either our coordinates (ankle_dorsiflexion, knee_flexion, hip_flexion) or the OpenSim
    full-body model's (:func:`from_opensim`, which needs ``sex`` for the trunk's segments
    and reads right and left averaged, or one ``side``: "r" or "l"). Other columns are ignored.
    """
    lines = text.splitlines()
    try:
        end = next(i for i, line in enumerate(lines) if line.strip().lower() == "endheader")
    except StopIteration:
        raise _fail(None, "no endheader line: not an OpenSim motion file") from None
    degrees = not any(line.strip().lower() == "indegrees=no" for line in lines[:end])
    body = "\n".join(lines[end + 1 :])
    header, rows = _rows(body, end + 2, "\t" if "\t" in body else None)
    if len(header) == 1:  # whitespace-separated
        header, rows = header[0].split(), [(line, cells[0].split()) for line, cells in rows]
    if "time" not in header:
        raise _fail(end + 2, "the columns need time", "time")
    if not all(c in header for c in MOT_COLUMNS) and "pelvis_tilt" in header:
        if sex is None:
            raise ValueError("an OpenSim full-body motion needs the patient's sex for its trunk")
        return _opensim(header, rows, end + 2, degrees, sex, side)
    if not all(c in header for c in MOT_COLUMNS):
        raise _fail(
            end + 2,
            "the columns need time and either " + ", ".join(MOT_COLUMNS) + " or the OpenSim model's "
            "pelvis_tilt, hip_flexion_r/_l, knee_angle_r/_l, lumbar_extension",
        )
    header = ["time_s" if h == "time" else h for h in header]
    t, values, numbers = _table(header, rows, MOT_COLUMNS)
    return _checked(t, values if degrees else np.degrees(values), numbers)


def _sided(header: list[str], name: str, side: str, line: int, required: bool) -> list[str]:
    wanted = [f"{name}_r", f"{name}_l"] if side == "mean" else [f"{name}_{side}"]
    missing = [c for c in wanted if c not in header]
    if missing and required:
        raise _fail(line, "the OpenSim motion has no column " + " or ".join(missing), missing[0])
    return [] if missing else wanted


def _opensim(
    header: list[str], rows: list[tuple[int, list[str]]], line: int, degrees: bool, sex: str, side: str
) -> Recording:
    if side not in SIDES:
        raise InputError("side", f"{side!r} is not a side; valid: {', '.join(SIDES)}")
    for name in ("pelvis_tilt", "lumbar_extension"):
        if name not in header:
            raise _fail(line, f"the OpenSim motion has no column {name}", name)
    sided = {n: _sided(header, n, side, line, True) for n in OPENSIM_SIDED}
    arms = {n: _sided(header, n, side, line, False) for n in OPENSIM_ARMS}
    names = (
        "pelvis_tilt",
        "lumbar_extension",
        *(c for cols in (*sided.values(), *arms.values()) for c in cols),
    )
    table = ["time_s" if h == "time" else h for h in header]
    t, values, numbers = _table(table, rows, names)
    column = dict(zip(names, values.T, strict=True))
    _units(column, degrees, line)
    rad = {k: np.radians(v) if degrees else v for k, v in column.items()}

    def mean(cols: list[str]) -> FloatArray | None:
        return np.mean([rad[c] for c in cols], axis=0) if cols else None

    knee = np.mean([rad[c] for c in sided["knee_angle"]], axis=0)
    hip = np.mean([rad[c] for c in sided["hip_flexion"]], axis=0)
    # gait2392 counts knee flexion negative, Rajagopal 2016 positive: the sign of the
    # recording's largest knee angle tells which (a rise flexes the knee far more than any
    # hyperextension).
    knee = -knee if knee[np.argmax(np.abs(knee))] < 0.0 else knee
    trunk = TrunkAngles(
        rad["pelvis_tilt"], rad["lumbar_extension"], mean(arms["arm_flex"]), mean(arms["elbow_flex"])
    )
    thigh = -(trunk.pelvis_tilt + hip)
    shank = thigh + knee
    angles = from_tilts(shank, thigh, hat_tilt(trunk, sex))
    return _checked(t, np.degrees(angles), numbers)


#: Largest |angle| a column in radians can hold (a turn) [rad], and the smallest range of
#: hip and knee in a rise [deg]: less, in a file marked in degrees, means radians.
RADIANS_LIMIT: Final = 2.0 * math.pi
RISE_RANGE_DEG: Final = 20.0


def _units(columns: dict[str, FloatArray], degrees: bool, line: int) -> None:
    """Refuse columns whose values contradict the header's inDegrees."""
    for name, v in columns.items():
        if not degrees and np.max(np.abs(v)) > RADIANS_LIMIT:
            raise _fail(
                line,
                f"holds values up to {np.max(np.abs(v)):.1f}, degrees in a file marked inDegrees=no",
                name,
            )
    if degrees:
        # Every hip and knee column moves more than this in a rise: one that does not holds
        # radians, alone (mixed units) or with the others.
        still = [n for n in columns if n.startswith(OPENSIM_SIDED) and np.ptp(columns[n]) < RISE_RANGE_DEG]
        if still:
            raise _fail(
                line,
                f"moves less than {RISE_RANGE_DEG:g} over the recording: radians in a file marked "
                "inDegrees=yes, or no rise",
                still[0],
            )


def _checked(t: FloatArray, angles_deg: FloatArray, lines: NDArray[np.int_]) -> Recording:
    if len(t) < MIN_SAMPLES:
        raise _fail(None, f"has {len(t)} samples; a rise needs at least {MIN_SAMPLES}")
    steps = np.diff(t)
    bad = np.flatnonzero(steps <= 0.0)
    if bad.size:
        raise _fail(int(lines[bad[0] + 1]), "time must increase from one row to the next", "time_s")
    if t[-1] - t[0] < MIN_DURATION_S:
        raise _fail(None, f"lasts {t[-1] - t[0]:.2f} s; a rise needs at least {MIN_DURATION_S} s")
    gaps = np.flatnonzero(steps > GAP_FACTOR * np.median(steps))
    if gaps.size:
        k = int(gaps[0])
        raise _fail(
            int(lines[k + 1]),
            f"a gap of {steps[k]:.3f} s after t = {t[k]:.3f} s (the usual step is {np.median(steps):.4f} s)",
            "time_s",
        )
    for c, (name, (lo, hi)) in enumerate(RANGES_DEG.items()):
        outside = np.flatnonzero((angles_deg[:, c] < lo) | (angles_deg[:, c] > hi))
        if outside.size:
            k = int(outside[0])
            raise _fail(
                int(lines[k]), f"{angles_deg[k, c]:.1f} deg is outside the range {lo:g} to {hi:g} deg", name
            )
    return Recording(time_s=t, angles=np.radians(angles_deg), lines=lines)
