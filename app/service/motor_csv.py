"""A candidate-motor list uploaded as a spreadsheet file, read into contract motors row by row.

The header names the columns by their contract names (``peak_torque_nm``) or in words with
the unit in brackets, as a datasheet prints them ("Peak torque (Nm)", "Max speed [rpm]",
"Rotor inertia (g*cm^2)"); a value in another unit the header names is converted to the
contract's. The file's dialect (separator, decimal mark, thousands separators, Excel's
``sep=`` line) is :func:`estimator.spreadsheet.dialect_of`'s. Every refusal names the line and
column (``file.line_4.peak_torque_nm``) and quotes the cell it refused; values no motor shaft
has (:data:`PLAUSIBLE`) are refused too, since they are a unit or a separator misread.
"""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Mapping
from typing import Final

from pydantic import ValidationError

from app.contract.problems import FieldProblem, field_problems
from app.contract.sizing import MotorIn
from app.contract.words import allowed_range, model_schema
from app.i18n import N_
from estimator.spreadsheet import Dialect, dialect_of, grouped_number, too_many_cells

#: Columns of an uploaded motor list; the first five are required.
MOTOR_COLUMNS: Final = (
    "name",
    "continuous_torque_nm",
    "peak_torque_nm",
    "max_speed_rpm",
    "gear_ratio",
    "gear_efficiency",
    "rotor_inertia_kg_m2",
    "max_power_w",
)
MAX_MOTORS: Final = 500
#: The motor CSV's format in words, for the page and the API's description.
MOTOR_CSV_FORMAT: Final = N_(
    "Header: name, continuous_torque_nm, peak_torque_nm, max_speed_rpm, gear_ratio; optional "
    "gear_efficiency in per cent (0-1 also accepted), rotor_inertia_kg_m2, max_power_w. Headers "
    'in words with the unit in brackets are read too ("Peak torque (Nm)", "Rotor inertia '
    '(g*cm^2)"). Cells separated by commas, tabs, or semicolons with decimal commas (as '
    "spreadsheets save them)."
)
#: Each column's names in words (lower case), as datasheets and spreadsheets head them.
COLUMN_WORDS: Final = {
    "name": ("name", "motor", "model", "motor name"),
    "continuous_torque_nm": ("continuous torque", "rated torque", "nominal torque"),
    "peak_torque_nm": ("peak torque", "stall torque", "max torque", "maximum torque"),
    "max_speed_rpm": ("max speed", "maximum speed", "top speed", "no-load speed", "no load speed", "speed"),
    "gear_ratio": ("gear ratio", "ratio", "reduction"),
    "gear_efficiency": ("gear efficiency", "efficiency"),
    "rotor_inertia_kg_m2": ("rotor inertia", "inertia"),
    "max_power_w": ("max power", "maximum power", "power limit", "power"),
}
_TORQUE: Final = {"nm": 1.0, "n*m": 1.0, "n.m": 1.0, "mnm": 1e-3, "mn*m": 1e-3}
#: Each column's units as a header may name them (normalised by :func:`_unit_key`), and the
#: factor to the contract's unit; the first is the contract's own.
UNITS: Final[Mapping[str, Mapping[str, float]]] = {
    "name": {},
    "continuous_torque_nm": _TORQUE,
    "peak_torque_nm": _TORQUE,
    "max_speed_rpm": {"rpm": 1.0, "1/min": 1.0, "min^-1": 1.0, "r/min": 1.0},
    "gear_ratio": {":1": 1.0},
    "gear_efficiency": {"%": 1.0},
    "rotor_inertia_kg_m2": {"kg*m^2": 1.0, "g*cm^2": 1e-7, "kg*cm^2": 1e-4, "g*mm^2": 1e-9},
    "max_power_w": {"w": 1.0, "kw": 1e3},
}
#: What no motor shaft has: a top speed below this is a gearbox output or a lost thousands
#: separator, [rpm] ...
MIN_MOTOR_SPEED_RPM: Final = 50.0
#: ... and a rotor inertia above this one in g*cm^2 read as kg*m^2. [kg*m^2]
MAX_ROTOR_INERTIA_KG_M2: Final = 0.01

_BY_WORDS: Final = {words: column for column, names in COLUMN_WORDS.items() for words in names}
_HEADING: Final = re.compile(r"(?P<words>[^(\[]*?)\s*(?:[(\[](?P<unit>[^)\]]*)[)\]])?\s*")


def gear_efficiency(value: float) -> float:
    """Return a gear efficiency typed in per cent (above 1) or as a fraction (0-1) as a fraction.

    The pages and the motor CSV take per cent, as datasheets print it, and accept a fraction
    too; 1 is read as the fraction 1 (100 %), since a 1 % gearbox is not one.
    """
    return value / 100.0 if value > 1.0 else value


def _unit_key(unit: str) -> str:
    """Return a unit as :data:`UNITS` keys it: lower case, ``*`` for any product, ``^2`` for a square."""
    text = unit.strip().lower().replace("²", "^2").replace("**", "^").replace("·", "*")
    text = re.sub(r"\s*\*\s*|\s+", "*", text)
    return re.sub(r"(?<=[a-z])2$", "^2", text)


def _column(heading: str) -> tuple[str | None, float, str]:
    """Return a header cell's column, its unit's factor, and what is wrong with it ("" if nothing)."""
    text = heading.strip()
    if text in MOTOR_COLUMNS:
        return text, 1.0, ""
    match = _HEADING.fullmatch(text)
    words = " ".join((match.group("words") if match else text).lower().replace("_", " ").split())
    column = _BY_WORDS.get(words)
    if column is None:
        return None, 1.0, "unknown"
    unit = (match.group("unit") if match else None) or ""
    if not unit.strip():
        return column, 1.0, ""
    factor = UNITS[column].get(_unit_key(unit))
    if factor is None:
        known = ", ".join(UNITS[column]) or "none"
        return column, 1.0, f'"{text}": unit "{unit.strip()}" not known (known: {known})'
    return column, factor, ""


def _header(cells: list[str]) -> tuple[list[tuple[str, float] | None], FieldProblem | None]:
    """Return each header cell's column and unit factor, and the problem with the header, if any."""
    columns: list[tuple[str, float] | None] = []
    unknown: list[str] = []
    faults: list[str] = []
    for cell in cells:
        column, factor, fault = _column(cell)
        if column is None:
            unknown.append(cell.strip())
        elif fault:
            faults.append(fault)
        if column is not None and column in [c[0] for c in columns if c is not None]:
            faults.append(f'"{cell.strip()}" names {column} again')
        columns.append(None if column is None else (column, factor))
    named = {c[0] for c in columns if c is not None}
    missing = [c for c in MOTOR_COLUMNS[:5] if c not in named]
    words = [
        *([f"missing {', '.join(missing)}"] if missing else []),
        *([f"unknown {', '.join(unknown)}"] if unknown else []),
        *faults,
    ]
    problem = FieldProblem(field="file.line_1", message=f"header: {'; '.join(words)}") if words else None
    return columns, problem


def _gear_efficiency_problem(problem: FieldProblem) -> FieldProblem:
    """Return a refused gear efficiency's problem in per cent, as the CSV takes it."""
    schema = model_schema(MotorIn)
    node = schema["properties"]["gear_efficiency"]
    span = allowed_range(schema, node, "gear_efficiency", 0.01, "%")
    return FieldProblem(field=problem.field, message=f"gear_efficiency must be {span} (or the fraction)")


def _implausible(values: Mapping[str, object]) -> dict[str, str]:
    """Return, per column, why a row's value there is none a motor has (empty when all may be).

    A speed of 0 or less is left to the contract's range, which says it plainly.
    """
    out = {}
    speed, inertia = values.get("max_speed_rpm"), values.get("rotor_inertia_kg_m2")
    if isinstance(speed, float) and 0.0 < speed < MIN_MOTOR_SPEED_RPM:
        out["max_speed_rpm"] = (
            f"max_speed_rpm below {MIN_MOTOR_SPEED_RPM:g} rpm is no motor's top speed: give the "
            "motor shaft's speed, not the gearbox output's"
        )
    if isinstance(inertia, float) and inertia > MAX_ROTOR_INERTIA_KG_M2:
        out["rotor_inertia_kg_m2"] = (
            f"rotor_inertia_kg_m2 over {MAX_ROTOR_INERTIA_KG_M2:g} kg*m^2 is no motor's rotor: "
            'in g*cm^2, name the unit in the header ("Rotor inertia (g*cm^2)")'
        )
    return out


def _quoted(field: str, message: str, cells: Mapping[str, str], where: str) -> FieldProblem:
    """Return the problem at ``field`` with the cells it refused quoted as the file has them."""
    column = field.removeprefix(where).removeprefix(".")
    if column in cells:
        return FieldProblem(field=field, message=f'{message}; the cell reads "{cells[column]}"')
    quoted = ", ".join(f'{c} "{cells.get(c, "")}"' for c in ("continuous_torque_nm", "peak_torque_nm"))
    return FieldProblem(field=field, message=f"{message}; the row reads {quoted}")


def _values(
    cells: Mapping[str, str], factors: Mapping[str, float], where: str, dialect: Dialect
) -> tuple[dict[str, object], list[FieldProblem]]:
    """Return one row's values in the contract's units, and its cells that are no numbers."""
    values: dict[str, object] = {"name": cells.get("name", "")}
    problems = []
    for column in MOTOR_COLUMNS[1:]:
        text_value = cells.get(column, "")
        if not text_value:
            continue
        try:
            value = grouped_number(text_value, dialect.decimal) * factors.get(column, 1.0)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            problems.append(_quoted(f"{where}.{column}", f"{column} must be a number", cells, where))
        values[column] = gear_efficiency(value) if column == "gear_efficiency" else value
    return values, problems


def _motor_row(
    cells: dict[str, str], factors: Mapping[str, float], where: str, dialect: Dialect
) -> tuple[MotorIn | None, list[FieldProblem]]:
    """Return the motor of one row's cells, or None and the problems of the row at ``where``."""
    values, problems = _values(cells, factors, where, dialect)
    if problems:
        return None, problems
    odd = _implausible(values)
    problems = [_quoted(f"{where}.{c}", why, cells, where) for c, why in odd.items()]
    try:
        motor = MotorIn.model_validate(values)
    except ValidationError as exc:
        errors = exc.errors(include_url=False, include_input=False)
        refused = field_problems(errors, model_schema(MotorIn), prefix=where, whole="the row")
        worded = [_gear_efficiency_problem(p) if p.field.endswith(".gear_efficiency") else p for p in refused]
        said = {f"{where}.{c}" for c in odd}  # the misreading is the better word for it
        problems += [_quoted(p.field, p.message, cells, where) for p in worded if p.field not in said]
        return None, problems
    return (None, problems) if problems else (motor, [])


def motors_from_csv(text: str) -> tuple[list[MotorIn], list[FieldProblem]]:
    """Return the motors of an uploaded CSV and, line by line, the rows refused.

    The first line names the columns (:data:`MOTOR_COLUMNS` or :data:`COLUMN_WORDS` with a
    unit, any order; name, continuous torque, peak torque, top speed and gear ratio
    required). Empty optional cells take the default; gear_efficiency is in per cent (0-1
    also accepted, see :func:`gear_efficiency`). Problems name the line:
    ``file.line_4.peak_torque_nm``.
    """
    dialect = dialect_of(text)
    lines = io.StringIO(text)
    for _ in range(dialect.skipped_lines):
        lines.readline()
    reader = csv.reader(lines, delimiter=dialect.delimiter)
    columns, refused = _header(next(reader, []))
    if refused is not None:
        refused = FieldProblem(field=f"file.line_{1 + dialect.skipped_lines}", message=refused.message)
        return [], [refused]
    factors = {c[0]: c[1] for c in columns if c is not None}
    motors: list[MotorIn] = []
    problems: list[FieldProblem] = []
    for row in reader:
        where = f"file.line_{reader.line_num + dialect.skipped_lines}"  # physical line, blanks counted
        if not any(cell.strip() for cell in row):
            continue
        if any(cell.strip() for cell in row[len(columns) :]):
            message = too_many_cells(len(row), len(columns), dialect.delimiter)
            problems.append(FieldProblem(field=where, message=message))
            continue
        cells = {c[0]: cell.strip() for c, cell in zip(columns, row, strict=False) if c is not None}
        motor, row_problems = _motor_row(cells, factors, where, dialect)
        problems.extend(row_problems)
        if motor is not None:
            motors.append(motor)
    if not motors and not problems:
        problems.append(FieldProblem(field="file", message="no motor rows"))
    if len(motors) > MAX_MOTORS:
        problems.append(FieldProblem(field="file", message=f"at most {MAX_MOTORS} motors per file"))
    return motors, problems
