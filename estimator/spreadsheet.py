"""CSV files as spreadsheets save them: comma-separated, or semicolon-separated with decimal commas.

A spreadsheet set to a decimal comma (most of Europe) saves ``0,3`` and, so that the comma
stays a decimal mark, separates the cells by semicolons. The header line tells which: a
semicolon in it makes the file semicolon-separated, and then ``,`` in a number is its
decimal mark. In a comma-separated file a decimal comma splits every number in two, so a row
with more cells than the header is answered with :data:`DECIMAL_COMMA_HINT`.

:func:`dialect_of` reads a file's dialect more widely, for tables of numbers such as a motor
list: Excel's ``sep=;`` first line, tab-separated files, and ``4.000`` (four thousand) where
the decimal mark is a comma. The separator is :class:`csv.Sniffer`'s, kept to the three a
spreadsheet saves. A thousands separator is read only in the shape a spreadsheet writes it:
one to three digits, not led by a zero, then groups of exactly three (``4.000``,
``12.500,5``; ``1,000`` quoted in a comma-separated file); any other ``.`` in a decimal-comma
file stays a decimal point (``2.5``), as before.
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from typing import Final

#: What to say of a comma-separated row with more cells than its header.
DECIMAL_COMMA_HINT: Final = (
    "numbers with a decimal comma (0,5) need the cells separated by semicolons (;), "
    "as a spreadsheet set to a decimal comma saves them"
)


def delimiter_of(text: str) -> str:
    """Return the cell separator of a CSV: ``;`` when its first non-blank line has one, else ``,``."""
    first = next((line for line in text.splitlines() if line.strip()), "")
    return ";" if ";" in first else ","


def number(cell: str, delimiter: str) -> float:
    """Return the number in ``cell``; with semicolon separators, ``,`` is the decimal mark.

    Raises
    ------
    ValueError
        When the cell is not a number.
    """
    text = cell.strip()
    return float(text.replace(",", ".") if delimiter == ";" else text)


def too_many_cells(cells: int, header: int, delimiter: str) -> str:
    """Return the message for a row of ``cells`` cells under a header of ``header`` names."""
    message = f"has {cells} cells; the header names {header}"
    return f"{message}: {DECIMAL_COMMA_HINT}" if delimiter == "," else message


#: The separators a spreadsheet saves cells with; the sniffer chooses among them only.
SEPARATORS: Final = ",;\t"
#: Excel's first line naming the separator ("sep=;"), which is not part of the table.
_SEP_LINE: Final = re.compile(r"\s*sep=(.)\s*", re.IGNORECASE)


@dataclass(frozen=True)
class Dialect:
    """How a CSV file separates its cells and writes its numbers."""

    #: The cell separator: ",", ";" or a tab.
    delimiter: str
    #: The decimal mark: "." or ",".
    decimal: str
    #: Lines before the table (Excel's ``sep=`` line): 0 or 1.
    skipped_lines: int = 0


def dialect_of(text: str) -> Dialect:
    """Return the dialect of a CSV's ``text``: its separator, decimal mark and any ``sep=`` line.

    A ``sep=`` first line names the separator; otherwise the sniffer reads the header line
    (``;`` or ``,`` when it cannot tell, as :func:`delimiter_of`). Semicolon files have the
    decimal comma; comma files the decimal point; tab files the decimal comma when a number
    in them has a comma that is not a thousands separator (``0,3``), else the point.
    """
    lines = text.splitlines()
    declared = _SEP_LINE.fullmatch(lines[0]) if lines else None
    if declared is not None and declared.group(1) in SEPARATORS:
        delimiter, skipped = declared.group(1), 1
    else:
        header = next((line for line in lines if line.strip()), "")
        try:
            delimiter, skipped = csv.Sniffer().sniff(header, delimiters=SEPARATORS).delimiter, 0
        except csv.Error:
            delimiter, skipped = delimiter_of(text), 0
    if delimiter == "\t":
        decimal_comma = re.search(r"\d,(?!\d{3}(?!\d))\d", text) is not None
        return Dialect(delimiter, "," if decimal_comma else ".", skipped)
    return Dialect(delimiter, "," if delimiter == ";" else ".", skipped)


def grouped_number(cell: str, decimal: str) -> float:
    """Return the number in ``cell`` with ``decimal`` as its decimal mark, thousands separators read.

    The other mark is a thousands separator where it has the thousands-group shape (module
    notes): ``4.000`` is 4000 with a decimal comma; ``2.5`` is still 2.5.

    Raises
    ------
    ValueError
        When the cell is not a number.
    """
    text = cell.strip()
    group = "." if decimal == "," else ","
    g, d = re.escape(group), re.escape(decimal)
    if re.fullmatch(rf"[+-]?[1-9]\d{{0,2}}(?:{g}\d{{3}})+(?:{d}\d*)?", text):
        text = text.replace(group, "")
    return float(text.replace(",", ".") if decimal == "," else text)
