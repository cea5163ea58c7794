"""Spreadsheet CSV dialects: separators, the sep= line, decimal marks and thousands separators (issue 29)."""

from __future__ import annotations

import pytest

from estimator.spreadsheet import Dialect, dialect_of, grouped_number


@pytest.mark.parametrize(
    ("cell", "decimal", "value"),
    [
        ("4.000", ",", 4000.0),  # a thousands separator, as a decimal-comma spreadsheet saves 4000
        ("12.500,5", ",", 12500.5),
        ("1.234.567", ",", 1234567.0),
        ("1,000", ".", 1000.0),  # quoted in a comma-separated file
        ("0,3", ",", 0.3),
        ("2.5", ",", 2.5),  # not the thousands shape: a decimal point, as before
        ("0.500", ",", 0.5),  # led by a zero: no thousands
        ("4.00", ",", 4.0),  # a group of two: no thousands
        ("6000", ".", 6000.0),
    ],
)
def test_thousands_separators_are_read_only_in_their_shape(cell: str, decimal: str, value: float) -> None:
    assert grouped_number(cell, decimal) == value


def test_a_number_with_two_decimal_marks_is_refused() -> None:
    with pytest.raises(ValueError, match="could not convert"):
        grouped_number("4.00,0.5", ",")


def test_the_dialect_of_a_spreadsheet_file() -> None:
    assert dialect_of("name;a\nx;0,3\n") == Dialect(";", ",")
    assert dialect_of("name,a\nx,0.3\n") == Dialect(",", ".")
    assert dialect_of("sep=;\nname;a\nx;0,3\n") == Dialect(";", ",", skipped_lines=1)
    assert dialect_of("SEP=,\nname,a\n") == Dialect(",", ".", skipped_lines=1)
    assert dialect_of("name\ta\nx\t0,3\n") == Dialect("\t", ",")
    assert dialect_of("name\ta\nx\t0.3\n") == Dialect("\t", ".")
    assert dialect_of("") == Dialect(",", ".")
