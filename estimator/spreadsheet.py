"""CSV files as spreadsheets save them: comma-separated, or semicolon-separated with decimal commas.

A spreadsheet set to a decimal comma (most of Europe) saves ``0,3`` and, so that the comma
stays a decimal mark, separates the cells by semicolons. The header line tells which: a
semicolon in it makes the file semicolon-separated, and then ``,`` in a number is its
decimal mark. In a comma-separated file a decimal comma splits every number in two, so a row
with more cells than the header is answered with :data:`DECIMAL_COMMA_HINT`.
"""

from __future__ import annotations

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
