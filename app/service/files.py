"""Files a user takes away: the sampled rise and a batch's peaks as CSV, export names and types.

Every number in a CSV is written to :data:`CSV_DECIMALS` decimal places with trailing zeros
dropped and never in exponent notation (``105``, ``0.3``, ``12.345679``): a millionth of
the column's unit (s, deg, N*m, W, rpm, m), finer than any input is known and far coarser
than the floating-point noise of the sums behind it. Empty cells stand for null.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable
from typing import Final

from app.contract.estimate import BatchResponse, JointOut, ProfileOut
from app.contract.words import plain_number
from estimator.joints import JOINTS

#: Decimal places of every number in a CSV.
CSV_DECIMALS: Final = 6

#: Column order of the profile CSV: the profile's fields; units are in the names (s, deg, N*m as nm, m).
PROFILE_COLUMNS: Final = tuple(ProfileOut.model_fields)
#: Fields of each joint in the peaks CSV, in the contract's order (``knee_peak_moment_nm``).
JOINT_FIELDS: Final = tuple(JointOut.model_fields)
#: Column order of the peaks CSV of a batch: one row per request, in order.
PEAK_COLUMNS: Final = (
    "request",
    "ok",
    *(f"{joint}_{name}" for joint in JOINTS for name in JOINT_FIELDS),
    "problem",
)
#: Media type and file name of each export format.
EXPORTS: Final = {
    "urdf": ("application/xml", "sts-torque-model.urdf"),
    "osim": ("application/xml", "sts-torque-model.osim"),
    "mot": ("text/plain", "sts-torque-rise.mot"),
}


def profile_csv(profile: ProfileOut) -> str:
    """Return the profile as CSV: a header naming each column with its unit, empty cells for null.

    Moments are net joint moments of both legs (ankle plantarflexor, knee and hip extensor
    positive); ankle and knee moments and the centre of pressure are empty in phase 1.
    """
    columns = [getattr(profile, name) for name in PROFILE_COLUMNS]
    return rows_csv(PROFILE_COLUMNS, zip(*columns, strict=True))


def peaks_csv(batch: BatchResponse) -> str:
    """Return a batch's answers as CSV, one row per request in order: each joint's needs and ratings.

    Columns are :data:`PEAK_COLUMNS`: ``request`` (its index in the batch), ``ok``, every field
    of each joint's answer (units in the names; null ones empty), and for a refused request
    its ``problem`` (each field and message) with the joints' cells empty.
    """
    rows = []
    for i, item in enumerate(batch.results):
        if item.result is not None:
            joints = item.result.joints
            needs = [getattr(getattr(joints, j), name) for j in JOINTS for name in JOINT_FIELDS]
        else:
            needs = [None] * (len(JOINTS) * len(JOINT_FIELDS))
        refused = item.problem.errors if item.problem is not None else []
        rows.append([i, item.ok, *needs, "; ".join(f"{e.field}: {e.message}" for e in refused)])
    return rows_csv(PEAK_COLUMNS, rows)


def csv_cell(value: object) -> str:
    """Return one CSV cell: a number to CSV_DECIMALS places, true or false, text, or empty for null."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return plain_number(value, CSV_DECIMALS)
    return str(value)


def rows_csv(header: Iterable[str], rows: Iterable[Iterable[object]]) -> str:
    """Return a CSV of ``header`` and ``rows``, every cell as :func:`csv_cell` writes it."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    writer.writerows([csv_cell(v) for v in row] for row in rows)
    return out.getvalue()


def attachment(filename: str) -> dict[str, str]:
    """Return the Content-Disposition header that saves a download as ``filename``."""
    return {"Content-Disposition": f'attachment; filename="{filename}"'}
